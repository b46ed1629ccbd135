//! `mirror`: a perfect specular reflector.
//!
//! All the light that is not absorbed leaves along the mirror direction
//! D_r = D − 2 (D·N) N, weighted by a reflectance ρ(λ) that does not depend on
//! the angle (an idealised silvered mirror; for the angle-dependent reflectance
//! of real metals use `conductor`). It has no diffuse, specular or ambient term.
//!
//! | key           | type              | default | unit                  |
//! |---------------|-------------------|---------|-----------------------|
//! | `type`        | string            | —       | `"mirror"`            |
//! | `reflectance` | spectrum or image | 1.0     | dimensionless, [0, 1] |
//!
//! `reflectance` may be an image texture, RGB or spectral (`texture/`): a
//! tarnished or painted mirror, ρ(u, v, λ), looked up at the hit's (u, v)
//! and MIP-filtered by its footprint.
//!
//! ```toml
//! [materials.silvered]
//! type = "mirror"
//! reflectance = 0.95
//! ```

use super::texture::{TexCoord, Textured};
use super::Split;
use crate::spectrum::{SampledSpectrum, SampledWavelengths};

/// A perfect mirror of reflectance ρ(λ).
#[derive(Clone, Debug, PartialEq)]
pub struct Mirror {
    /// Reflectance ρ(λ), in [0, 1]: constant or an image texture.
    pub reflectance: Textured,
}

impl Mirror {
    /// The mirror ray's weight ρ(tex), dimensionless; nothing is transmitted.
    #[inline]
    pub fn split(&self, tex: TexCoord, wl: &SampledWavelengths) -> Split {
        Split {
            reflect: self.reflectance.sample(tex, wl),
            transmit: SampledSpectrum::ZERO,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{ImageTexture, Interface, Material, UvTransform, Wrap};
    use crate::spectrum::rgb::RgbToSpectrumTable;
    use glam::{Vec2, Vec3, Vec4};
    use std::sync::Arc;

    /// The mirror ray's weight at the first wavelength of the split at `tex`.
    fn reflect_at(m: &Material, tex: TexCoord) -> f32 {
        let wl = SampledWavelengths {
            lambda: Vec4::new(450.0, 520.0, 600.0, 680.0),
            pdf: Vec4::ONE,
        };
        let at = Interface {
            cos_theta_i: 0.8,
            n_incident: SampledSpectrum::ONE,
            n_transmitted: SampledSpectrum::ONE,
            from_outside: true,
            tir: false,
            p_object: Vec3::ZERO,
            tex,
        };
        m.split(&at, &wl).reflect.0.x
    }

    #[test]
    fn the_split_reads_the_picture_at_the_interface_and_its_footprint() {
        // Two grey texels 0.2 | 0.6: at each texel's centre the weight is
        // that texel; a footprint two texels wide reads level 1, their mean
        // 0.4. Greys fit as constants: 1e-6
        let rgb = [[0.2f32; 3], [0.6; 3]];
        let table = RgbToSpectrumTable::srgb();
        let image = ImageTexture::rgb((2, 1), &rgb, table, Wrap::Repeat, UvTransform::IDENTITY);
        let m = Material::Mirror(Mirror {
            reflectance: Textured::Image(Arc::new(image.unwrap())),
        });
        assert!(m.uses_uv());
        let wide = TexCoord {
            uv: Vec2::new(0.25, 0.5),
            duv_dx: Vec2::new(1.0, 0.0),
            duv_dy: Vec2::new(0.0, 1.0),
        };
        for (tex, expected) in [
            (TexCoord::at(Vec2::new(0.25, 0.5)), 0.2),
            (TexCoord::at(Vec2::new(0.75, 0.5)), 0.6),
            (wide, 0.4),
        ] {
            let r = reflect_at(&m, tex);
            assert!((r - expected).abs() < 1e-6, "{tex:?}: {r}");
        }
    }
}
