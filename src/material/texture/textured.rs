//! A colour key's value over the surface: one spectrum, a checkerboard of
//! two, or an image texture.
//!
//! Every reflectance a material takes (`diffuse.reflectance`, `phong`'s
//! `diffuse`, `specular`, `mirror` and `transmission`, `mirror.reflectance`)
//! is a [`Textured`]: an enum, so a lookup dispatches statically and
//! allocates nothing. A constant key evaluates its spectrum exactly as a
//! bare [`Spectrum`] does, so a scene without textures renders as it did
//! before the keys took them.

use super::super::checker::Checker;
use super::{ImageTexture, TexCoord};
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use std::sync::Arc;

/// A reflectance ρ(λ) over the surface, dimensionless, in [0, 1].
#[derive(Clone, Debug, PartialEq)]
pub enum Textured {
    /// The same spectrum everywhere.
    Constant(Spectrum),
    /// A checkerboard: the spectrum on the even squares, the checker's own
    /// on the odd ones (boxed: it is twice a constant's size, and rarer).
    Checker(Box<(Spectrum, Checker)>),
    /// An image texture, RGB or spectral, MIP-filtered by the footprint.
    Image(Arc<ImageTexture>),
}

impl Textured {
    /// ρ at `tex`, at the ray's wavelengths: the image's trilinear lookup
    /// at `tex`'s footprint, the checker's square at `tex.uv`, or the
    /// constant spectrum.
    #[inline]
    pub fn sample(&self, tex: TexCoord, wl: &SampledWavelengths) -> SampledSpectrum {
        match self {
            Textured::Constant(s) => s.sample(wl),
            Textured::Checker(c) => {
                let (even, checker) = &**c;
                if checker.is_odd(tex.uv) {
                    checker.reflectance.sample(wl)
                } else {
                    even.sample(wl)
                }
            }
            Textured::Image(t) => t.sample(tex, wl),
        }
    }

    /// True unless the value is the same everywhere: the surface must then
    /// compute (u, v) and their footprint.
    #[inline]
    pub fn uses_uv(&self) -> bool {
        !matches!(self, Textured::Constant(_))
    }
}

impl From<Spectrum> for Textured {
    fn from(s: Spectrum) -> Self {
        Textured::Constant(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{UvTransform, Wrap};
    use crate::spectrum::rgb::RgbToSpectrumTable;
    use glam::{Vec2, Vec4};

    fn wl() -> SampledWavelengths {
        SampledWavelengths {
            lambda: Vec4::new(420.0, 505.0, 590.0, 700.0),
            pdf: Vec4::ONE,
        }
    }

    #[test]
    fn a_constant_is_its_spectrum_bit_for_bit() {
        // The same f32 operations as `Spectrum::sample`: equal, not close
        let s = Spectrum::rgb_reflectance([0.7, 0.2, 0.1]).unwrap();
        let t = Textured::from(s.clone());
        let tex = TexCoord::at(Vec2::new(0.3, 0.8));
        assert_eq!(t.sample(tex, &wl()), s.sample(&wl()));
        assert!(!t.uses_uv());
    }

    #[test]
    fn a_checker_alternates_its_two_spectra() {
        let checker = Checker {
            size: 0.5,
            reflectance: Spectrum::constant(0.1).unwrap(),
        };
        let t = Textured::Checker(Box::new((Spectrum::constant(0.8).unwrap(), checker)));
        let at = |u: f32, v: f32| t.sample(TexCoord::at(Vec2::new(u, v)), &wl()).0;
        assert_eq!(at(0.1, 0.1), Vec4::splat(0.8));
        assert_eq!(at(0.6, 0.1), Vec4::splat(0.1));
        assert!(t.uses_uv());
    }

    #[test]
    fn an_image_is_its_texture() {
        // Two texels, 0.2 and 0.6 (greys fit as constants): each texel's
        // centre gives its value; the image's own lookup is tested in
        // `texture/tests.rs`. Tolerance: the sigmoid of a grey, 1e-6
        let rgb = [[0.2f32; 3], [0.6; 3]];
        let table = RgbToSpectrumTable::srgb();
        let image = ImageTexture::rgb((2, 1), &rgb, table, Wrap::Clamp, UvTransform::IDENTITY);
        let t = Textured::Image(Arc::new(image.unwrap()));
        for (u, expected) in [(0.25, 0.2), (0.75, 0.6)] {
            let r = t.sample(TexCoord::at(Vec2::new(u, 0.5)), &wl()).0;
            assert!(
                (r - Vec4::splat(expected)).abs().max_element() < 1e-6,
                "{r}"
            );
        }
        assert!(t.uses_uv());
    }
}
