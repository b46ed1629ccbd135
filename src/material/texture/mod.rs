//! Image textures: a picture on a surface as its diffuse reflectance.
//!
//! A texture holds a reflectance spectrum per texel, in one of two forms
//! (an enum, so a lookup dispatches statically):
//!
//! - **RGB** pictures (PNG, RGB OpenEXR): every texel's linear sRGB colour
//!   is turned into a reflectance spectrum once, when the scene is built
//!   (Jakob & Hanika 2019's sigmoid polynomial, from the table newton
//!   ships, `spectrum::rgb`), three coefficients of 4 bytes per texel.
//!   Values above 1 are held at 1 (a reflectance).
//! - **Spectral** pictures (an OpenEXR with the reflectance channels
//!   `T.<λ>` of Fichet et al. 2021): every texel keeps the file's own
//!   spectrum, linear between its wavelengths (`spectral.rs`), so a
//!   multispectral capture is rendered under any light without passing
//!   through RGB.
//!
//! A lookup evaluates the four texels around the point at the ray's
//! wavelengths and blends them bilinearly: the blend of reflectance
//! spectra, which is what an area of the picture reflects.
//!
//! Texture coordinates are those of the shape (`material::checker` lists
//! them), mapped by the texture's own scale, rotation and offset:
//! (u′, v′) = R(θ) (s_u u, s_v v) + (o_u, o_v), R a rotation by θ
//! counter-clockwise in the (u, v) plane. The picture covers
//! [0, 1]² of (u′, v′), its first row at v′ = 1 (an image's top is up,
//! as in pbrt-v4 and Mitsuba 3), and beyond it repeats or clamps.
//!
//! Filtering is bilinear between texel centres; there are no MIP maps yet,
//! so a texture seen much smaller than its texels aliases.

mod spectral;

use spectral::SpectralTexels;

use super::checker::{pick, Checker};
use crate::spectrum::rgb::RgbSigmoid;
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use glam::{Vec2, Vec4};
use std::sync::Arc;
use thiserror::Error;

/// The diffuse colour of `diffuse` and `phong` surfaces at `uv`: the image
/// texture's where there is one, else the checker's or the material's own.
#[inline]
pub fn diffuse_colour(
    base: &Spectrum,
    checker: &Option<Checker>,
    texture: &Option<Arc<ImageTexture>>,
    uv: Vec2,
    wl: &SampledWavelengths,
) -> SampledSpectrum {
    match texture {
        Some(t) => t.sample(uv, wl),
        None => pick(base, checker, uv).sample(wl),
    }
}

/// What a texture does beyond [0, 1]² of its coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wrap {
    /// The picture tiles the plane.
    Repeat,
    /// The edge texels extend outwards.
    Clamp,
}

/// The map from a shape's (u, v) to the texture's: scale, then rotation,
/// then offset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    /// Multiplier of u and of v.
    pub scale: Vec2,
    /// Rotation, radians counter-clockwise.
    pub rotate_rad: f32,
    /// Added after scaling and rotating.
    pub offset: Vec2,
}

impl UvTransform {
    /// The identity.
    pub const IDENTITY: Self = Self {
        scale: Vec2::ONE,
        rotate_rad: 0.0,
        offset: Vec2::ZERO,
    };

    /// (u′, v′) for the shape's `uv`.
    #[inline]
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        let p = uv * self.scale;
        let (s, c) = self.rotate_rad.sin_cos();
        Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y) + self.offset
    }
}

/// A texture's texels that cannot be used.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum TextureError {
    /// As many bands as wavelengths are needed, and at least one.
    #[error("{bands} bands for {wavelengths} wavelengths")]
    Bands {
        /// Wavelengths given.
        wavelengths: usize,
        /// Bands given.
        bands: usize,
    },
    /// The wavelengths are not finite and strictly increasing.
    #[error("the wavelengths are not finite and strictly increasing")]
    Wavelengths,
    /// A band of the wrong length.
    #[error("a band holds {found} values for {expected} texels")]
    Size {
        /// Texels of the picture.
        expected: usize,
        /// Values in the band.
        found: usize,
    },
    /// A value that is not a reflectance.
    #[error("texel {texel} holds {value} at band {band}; a reflectance is from 0 to 1")]
    Value {
        /// Index of the texel, row-major from the top.
        texel: usize,
        /// Index of the band.
        band: usize,
        /// The value.
        value: f32,
    },
}

/// What a texture's texels are.
#[derive(Clone, Debug, PartialEq)]
enum Texels {
    /// Jakob–Hanika coefficients, one set per texel.
    Rgb(Vec<RgbSigmoid>),
    /// A spectrum per texel on the file's wavelengths.
    Spectral(SpectralTexels),
}

/// A picture of reflectance spectra, one per texel, row-major from the top.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageTexture {
    width: usize,
    height: usize,
    texels: Texels,
    /// Beyond [0, 1]².
    pub wrap: Wrap,
    /// From the shape's coordinates to the texture's.
    pub transform: UvTransform,
}

impl ImageTexture {
    /// A texture of `width` × `height` texels, row-major from the top; `None`
    /// if the sizes do not match or one is 0.
    pub fn new(
        width: usize,
        height: usize,
        texels: Vec<RgbSigmoid>,
        wrap: Wrap,
        transform: UvTransform,
    ) -> Option<Self> {
        let count = checked_area(width, height)?;
        (texels.len() == count).then_some(Self {
            width,
            height,
            texels: Texels::Rgb(texels),
            wrap,
            transform,
        })
    }

    /// A spectral texture of `width` × `height` texels: `bands[b]` holds
    /// every texel's reflectance at `wavelengths_nm[b]`, row-major from the
    /// top (what [`SpectralTexels::new`] takes and checks).
    pub fn spectral(
        width: usize,
        height: usize,
        wavelengths_nm: &[f32],
        bands: &[&[f32]],
        wrap: Wrap,
        transform: UvTransform,
    ) -> Result<Self, TextureError> {
        let count = checked_area(width, height).ok_or(TextureError::Size {
            expected: width.saturating_mul(height),
            found: bands.first().map_or(0, |b| b.len()),
        })?;
        Ok(Self {
            width,
            height,
            texels: Texels::Spectral(SpectralTexels::new(wavelengths_nm, bands, count)?),
            wrap,
            transform,
        })
    }

    /// The reflectance at the shape's `uv`, at the ray's wavelengths.
    #[inline]
    pub fn sample(&self, uv: Vec2, wl: &SampledWavelengths) -> SampledSpectrum {
        let st = self.transform.apply(uv);
        SampledSpectrum(match &self.texels {
            Texels::Rgb(t) => self.bilinear(st, |k| t[k].eval4(wl.lambda)),
            Texels::Spectral(t) => {
                let w = t.weights(wl.lambda);
                self.bilinear(st, |k| t.eval(k, &w))
            }
        })
    }

    /// The blend of the four texels around the texture coordinates `st`,
    /// each texel `k` (row-major) evaluated by `texel`.
    #[inline]
    fn bilinear(&self, st: Vec2, texel: impl Fn(usize) -> Vec4) -> Vec4 {
        // Texel centres at (i + ½)/W across and (j + ½)/H down from the top
        let x = st.x * self.width as f32 - 0.5;
        let y = (1.0 - st.y) * self.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (i0, j0) = (x0 as i64, y0 as i64);
        let (i1, j1) = (i0.saturating_add(1), j0.saturating_add(1));
        let at = |i: i64, j: i64| {
            let (i, j) = (self.index(i, self.width), self.index(j, self.height));
            texel(j * self.width + i)
        };
        let top = at(i0, j0) * (1.0 - fx) + at(i1, j0) * fx;
        let bottom = at(i0, j1) * (1.0 - fx) + at(i1, j1) * fx;
        top * (1.0 - fy) + bottom * fy
    }

    /// Texel `i` of a row or column of `n`, wrapped or clamped.
    #[inline]
    fn index(&self, i: i64, n: usize) -> usize {
        match self.wrap {
            Wrap::Repeat => i.rem_euclid(n as i64) as usize,
            Wrap::Clamp => i.clamp(0, n as i64 - 1) as usize,
        }
    }
}

/// `width · height` if neither is 0 and it does not overflow.
fn checked_area(width: usize, height: usize) -> Option<usize> {
    (width > 0 && height > 0).then(|| width.checked_mul(height))?
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wl() -> SampledWavelengths {
        SampledWavelengths {
            lambda: Vec4::new(450.0, 520.0, 600.0, 680.0),
            pdf: Vec4::ONE,
        }
    }

    /// Two texels side by side, reflecting 0.2 and 0.6 at every wavelength.
    fn two(wrap: Wrap, transform: UvTransform) -> ImageTexture {
        let texels = vec![RgbSigmoid::constant(0.2), RgbSigmoid::constant(0.6)];
        ImageTexture::new(2, 1, texels, wrap, transform).unwrap()
    }

    #[test]
    fn texel_centres_give_their_texels_and_between_them_the_blend() {
        // Centres at u = 1/4 and 3/4; halfway, the mean of the two; a
        // quarter of the way, 3:1. f32 arithmetic: 1e-6
        let t = two(Wrap::Clamp, UvTransform::IDENTITY);
        for (u, expected) in [(0.25, 0.2), (0.75, 0.6), (0.5, 0.4), (0.375, 0.3)] {
            let r = t.sample(Vec2::new(u, 0.5), &wl()).0;
            assert!(
                (r - Vec4::splat(expected)).abs().max_element() < 1e-6,
                "u {u}: {r}"
            );
        }
    }

    #[test]
    fn beyond_the_picture_it_repeats_or_clamps() {
        let repeat = two(Wrap::Repeat, UvTransform::IDENTITY);
        let clamp = two(Wrap::Clamp, UvTransform::IDENTITY);
        let at = |t: &ImageTexture, u: f32| t.sample(Vec2::new(u, 0.5), &wl()).0.x;
        // Repeat: u + 1 is u, and between u = 3/4 and 5/4 it blends back
        assert!((at(&repeat, 1.25) - 0.2).abs() < 1e-6);
        assert!((at(&repeat, 1.0) - 0.4).abs() < 1e-6);
        assert!((at(&repeat, -0.25) - 0.6).abs() < 1e-6);
        // Clamp: the edge texel, whatever the distance
        assert!((at(&clamp, 1.0) - 0.6).abs() < 1e-6);
        assert!((at(&clamp, 7.5) - 0.6).abs() < 1e-6);
        assert!((at(&clamp, -3.0) - 0.2).abs() < 1e-6);
    }

    #[test]
    fn the_transform_scales_rotates_and_offsets() {
        // A quarter turn takes (u, v) to (−v, u): the shape's v = −3/4 then
        // reads u′ = 3/4, the right texel; a scale of 2 in u takes u = 3/8
        // there too; an offset of ½ takes u = 1/4 there
        let quarter = UvTransform {
            rotate_rad: std::f32::consts::FRAC_PI_2,
            ..UvTransform::IDENTITY
        };
        let scaled = UvTransform {
            scale: Vec2::new(2.0, 1.0),
            ..UvTransform::IDENTITY
        };
        let offset = UvTransform {
            offset: Vec2::new(0.5, 0.0),
            ..UvTransform::IDENTITY
        };
        for (transform, uv) in [
            (quarter, Vec2::new(0.5, -0.75)),
            (scaled, Vec2::new(0.375, 0.5)),
            (offset, Vec2::new(0.25, 0.5)),
        ] {
            let r = two(Wrap::Clamp, transform).sample(uv, &wl()).0.x;
            assert!((r - 0.6).abs() < 1e-5, "{transform:?} at {uv}: {r}");
        }
    }

    #[test]
    fn the_top_row_is_up() {
        // A column of two: the first row (top) at v = 3/4
        let texels = vec![RgbSigmoid::constant(0.9), RgbSigmoid::constant(0.1)];
        let t = ImageTexture::new(1, 2, texels, Wrap::Clamp, UvTransform::IDENTITY).unwrap();
        assert!((t.sample(Vec2::new(0.5, 0.75), &wl()).0.x - 0.9).abs() < 1e-6);
        assert!((t.sample(Vec2::new(0.5, 0.25), &wl()).0.x - 0.1).abs() < 1e-6);
    }

    #[test]
    fn a_spectral_texture_blends_spectra_bilinearly() {
        // Two texels, one flat at 0.2 and one rising from 0.4 at 400 nm to
        // 0.8 at 700 nm; halfway between their centres the mean of the two
        // spectra at each wavelength. Half floats: 2.4e-4
        let wavelengths = [400.0, 700.0];
        let bands: [&[f32]; 2] = [&[0.2, 0.4], &[0.2, 0.8]];
        let id = UvTransform::IDENTITY;
        let t = ImageTexture::spectral(2, 1, &wavelengths, &bands, Wrap::Clamp, id).unwrap();
        let r = t.sample(Vec2::new(0.5, 0.5), &wl()).0;
        let rising = |l: f32| 0.4 + 0.4 * (l - 400.0) / 300.0;
        let expected = wl().lambda.to_array().map(|l| 0.5 * (0.2 + rising(l)));
        assert!(
            (r - Vec4::from_array(expected)).abs().max_element() < 2.5e-4,
            "{r}"
        );
        let right = t.sample(Vec2::new(0.75, 0.5), &wl()).0;
        let expected = wl().lambda.to_array().map(rising);
        assert!((right - Vec4::from_array(expected)).abs().max_element() < 2.5e-4);
    }

    #[test]
    fn sizes_must_match_the_texels() {
        let texels = vec![RgbSigmoid::constant(0.5); 3];
        let id = UvTransform::IDENTITY;
        assert!(ImageTexture::new(2, 2, texels.clone(), Wrap::Clamp, id).is_none());
        assert!(ImageTexture::new(0, 3, texels.clone(), Wrap::Clamp, id).is_none());
        assert!(ImageTexture::new(3, 1, texels, Wrap::Clamp, id).is_some());
        let band: &[f32] = &[0.5; 3];
        assert!(ImageTexture::spectral(2, 2, &[500.0], &[band], Wrap::Clamp, id).is_err());
        assert!(ImageTexture::spectral(0, 3, &[500.0], &[band], Wrap::Clamp, id).is_err());
        assert!(ImageTexture::spectral(3, 1, &[500.0], &[band], Wrap::Clamp, id).is_ok());
    }
}
