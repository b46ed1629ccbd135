//! Pixel accumulation and image writers (docs/design.md §5, §6, §7).
//!
//! - [`Film`]: width × height pixels, each a [`PixelSum`] of filter-weighted
//!   CIE XYZ and the weight sum, in f64.
//! - [`TileRect`] / [`Tile`]: the film is rendered in tiles in parallel; a worker
//!   fills a private [`Tile`] and the film merges it with [`Film::merge_tile`].
//!   Each pixel belongs to exactly one tile, so no floating-point sum ever spans
//!   two tiles and the image is bit-identical whatever order tiles finish in.
//! - [`sanitize`]: the guard that keeps NaN and infinity out of the film.
//! - [`write_png`], [`write_exr`]: 8-bit sRGB PNG and linear-sRGB f32 OpenEXR,
//!   both written through [`crate::util::atomic`] (temporary file in the
//!   target's folder, synced, then renamed), so a failure never leaves a
//!   truncated image; [`stage_png`], [`stage_exr`], [`stage_spectral_exr`]
//!   stop before the rename ([`Staged`](crate::util::atomic::Staged)), so
//!   that several outputs are put in place together.
//!
//! Film coordinates: pixel (x, y) has x ∈ [0, width) to the right and
//! y ∈ [0, height) downwards (row 0 is the top row of the image); buffers are
//! row-major, index `y * width + x`.

mod error;
mod exr;
#[allow(clippy::module_inception)]
mod film;
mod pixel;
mod png;
mod spectral;
pub mod spectral_exr;
mod tile;

pub use error::FilmError;
pub use exr::{spectral_channel_name, stage_exr, stage_spectral_exr, write_exr};
pub use film::{check_film_memory, film_bytes_per_pixel, Film, MAX_FILM_BYTES};
pub use pixel::{sanitize, PixelSum, MAX_EMISSION};
pub use png::{encode_srgb8, stage_png, stage_png8, to_srgb8, write_png, Png8};
pub use spectral::{SpectralBins, SpectralFilm, SpectralTile};
pub use tile::{Tile, TileRect};

/// Checks that a row-major buffer of `len` pixels matches a `width` × `height`
/// image with no zero dimension; shared by the writers.
fn check_image_size(width: u32, height: u32, len: usize) -> Result<(), FilmError> {
    if width == 0 || height == 0 {
        return Err(FilmError::ZeroSize { width, height });
    }
    let expected = u64::from(width) * u64::from(height);
    if u64::try_from(len).ok() != Some(expected) {
        return Err(FilmError::BufferSize { width, height, len });
    }
    Ok(())
}
