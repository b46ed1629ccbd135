//! 8-bit sRGB PNG output (docs/design.md §6): exposure, clamp to [0, 1], the
//! piecewise sRGB transfer curve of IEC 61966-2-1 (not gamma 2.2), 8 bits.

use std::path::Path;

use image::codecs::png::PngEncoder;
use image::{ExtendedColorType, ImageEncoder, ImageError};

use super::{check_image_size, FilmError};
use crate::spectrum::color::srgb_encode;
use crate::util::atomic::{stage, Staged};

/// Encodes one linear sRGB value to an 8-bit sRGB code value: clamp to [0, 1]
/// (NaN counts as 0), apply the sRGB transfer curve, then round,
/// ⌊255·v + 0.5⌋.
#[inline]
pub fn encode_srgb8(linear: f64) -> u8 {
    let v = if linear.is_nan() {
        0.0
    } else {
        linear.clamp(0.0, 1.0)
    };
    (srgb_encode(v) * 255.0 + 0.5).floor() as u8
}

/// Encodes a row-major linear sRGB buffer to interleaved 8-bit sRGB (R, G, B
/// bytes per pixel), multiplying by 2^`exposure_stops` before clamping.
///
/// Refuses a NaN or infinite exposure.
pub fn to_srgb8(linear_srgb: &[[f32; 3]], exposure_stops: f32) -> Result<Vec<u8>, FilmError> {
    if !exposure_stops.is_finite() {
        return Err(FilmError::InvalidExposure {
            stops: exposure_stops,
        });
    }
    let scale = 2f64.powf(f64::from(exposure_stops));
    Ok(linear_srgb
        .iter()
        .flat_map(|rgb| rgb.map(|c| encode_srgb8(f64::from(c) * scale)))
        .collect())
}

/// Writes a `width` × `height` row-major linear sRGB buffer as an RGB 8-bit
/// PNG at `path`, atomically (see [`crate::util::atomic`]).
///
/// Each value is multiplied by 2^`exposure_stops`, clamped to [0, 1] and
/// sRGB-encoded ([`encode_srgb8`]). Refuses a zero size, a buffer whose length
/// is not `width * height`, and a non-finite exposure.
pub fn write_png(
    path: &Path,
    width: u32,
    height: u32,
    linear_srgb: &[[f32; 3]],
    exposure_stops: f32,
) -> Result<(), FilmError> {
    Ok(stage_png(path, width, height, linear_srgb, exposure_stops)?.commit()?)
}

/// [`write_png`] up to the commit: the PNG written beside `path`, to be put
/// in place by [`Staged::commit`] (see [`stage`]).
pub fn stage_png(
    path: &Path,
    width: u32,
    height: u32,
    linear_srgb: &[[f32; 3]],
    exposure_stops: f32,
) -> Result<Staged, FilmError> {
    check_image_size(width, height, linear_srgb.len())?;
    let bytes = to_srgb8(linear_srgb, exposure_stops)?;
    stage_png8(path, width, height, &bytes, Png8::Rgb)
}

/// The pixel layout of an 8-bit PNG written from code values ([`stage_png8`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Png8 {
    /// One byte per pixel, grey.
    Grey,
    /// Three bytes per pixel, R, G, B.
    Rgb,
}

/// Stages an 8-bit PNG of code values as they are (no transfer curve, no
/// exposure): `codes` row-major, one byte per pixel for [`Png8::Grey`], three
/// for [`Png8::Rgb`]; written beside `path`, to be put in place by
/// [`Staged::commit`] (see [`stage`]). Refuses a zero size or a buffer of
/// another length than `width * height` pixels.
pub fn stage_png8(
    path: &Path,
    width: u32,
    height: u32,
    codes: &[u8],
    layout: Png8,
) -> Result<Staged, FilmError> {
    let (per_pixel, colour) = match layout {
        Png8::Grey => (1, ExtendedColorType::L8),
        Png8::Rgb => (3, ExtendedColorType::Rgb8),
    };
    if !codes.len().is_multiple_of(per_pixel) {
        return Err(FilmError::BufferSize {
            width,
            height,
            len: codes.len(),
        });
    }
    check_image_size(width, height, codes.len() / per_pixel)?;
    stage(path, |w| {
        PngEncoder::new(w)
            .write_image(codes, width, height, colour)
            .map_err(|e| match e {
                ImageError::IoError(error) => FilmError::io(path, error),
                other => FilmError::Encode {
                    path: path.to_path_buf(),
                    format: "PNG",
                    message: other.to_string(),
                },
            })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::util::atomic::tests::TestDir;

    #[test]
    fn known_code_values() {
        assert_eq!(encode_srgb8(0.0), 0);
        assert_eq!(encode_srgb8(1.0), 255);
        // IEC 61966-2-1 eq. 5: 1.055 · 0.5^(1/2.4) − 0.055 = 0.735357,
        // × 255 = 187.516, rounds to 188.
        assert_eq!(encode_srgb8(0.5), 188);
        // Linear segment: 12.92 · 0.001 · 255 = 3.29 → 3.
        assert_eq!(encode_srgb8(0.001), 3);
        // Clamping, and NaN as black.
        assert_eq!(encode_srgb8(-1.0), 0);
        assert_eq!(encode_srgb8(7.0), 255);
        assert_eq!(encode_srgb8(f64::NAN), 0);
        assert_eq!(encode_srgb8(f64::INFINITY), 255);
    }

    #[test]
    fn exposure_doubles_before_clamping() {
        // +1 stop turns 0.25 into 0.5 (188) and 0.6 into 1.2, clamped to 255.
        assert_eq!(to_srgb8(&[[0.25, 0.6, 0.0]], 1.0).unwrap(), [188, 255, 0]);
        assert_eq!(to_srgb8(&[[0.25, 0.6, 0.0]], 0.0).unwrap(), [137, 203, 0]);
        // −2 stops quarters: 2.0 → 0.5.
        assert_eq!(to_srgb8(&[[2.0, 2.0, 2.0]], -2.0).unwrap(), [188; 3]);
        assert!(matches!(
            to_srgb8(&[], f32::NAN),
            Err(FilmError::InvalidExposure { .. })
        ));
    }

    #[test]
    fn png_round_trip() {
        let dir = TestDir::new("png");
        let path = dir.0.join("round.png");
        let (w, h) = (5u32, 3u32);
        let rgb: Vec<[f32; 3]> = (0..w * h)
            .map(|i| [i as f32 / 14.0, 1.0 - i as f32 / 14.0, (i % 3) as f32 * 0.4])
            .collect();
        write_png(&path, w, h, &rgb, 0.0).unwrap();
        let img = image::open(&path).unwrap();
        let img = img.as_rgb8().expect("an RGB8 PNG");
        assert_eq!(img.dimensions(), (w, h));
        let expected = to_srgb8(&rgb, 0.0).unwrap();
        assert_eq!(img.as_raw(), &expected);
        // Pixel (x, y) = (1, 2) is row-major index 11.
        let [r, g, b] = rgb[11].map(f64::from);
        assert_eq!(
            img.get_pixel(1, 2).0,
            [encode_srgb8(r), encode_srgb8(g), encode_srgb8(b)]
        );
        assert_eq!(dir.entries(), ["round.png"]);
    }

    #[test]
    fn bad_sizes_are_refused_before_writing() {
        let dir = TestDir::new("png-size");
        let path = dir.0.join("x.png");
        let err = write_png(&path, 2, 2, &[[0.0; 3]; 3], 0.0).unwrap_err();
        assert!(matches!(err, FilmError::BufferSize { len: 3, .. }), "{err}");
        assert!(matches!(
            write_png(&path, 0, 2, &[], 0.0),
            Err(FilmError::ZeroSize { .. })
        ));
        assert!(dir.entries().is_empty());
    }
}
