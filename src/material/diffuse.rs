//! `diffuse`: the Lambertian reflector.
//!
//! Light is scattered equally into every direction of the hemisphere:
//! f_r = ρ(λ) / π, with ρ the hemispherical reflectance (Lambert 1760; pbrt-v4
//! §9.2 `DiffuseBxDF`). Energy is conserved for ρ ≤ 1.
//!
//! | key           | type              | default | unit                   |
//! |---------------|-------------------|---------|------------------------|
//! | `type`        | string            | —       | `"diffuse"`            |
//! | `reflectance` | spectrum or image | 0.5     | dimensionless, [0, 1]  |
//! | `checker`     | table             | none    | a checkerboard (`checker.rs`) |
//!
//! `reflectance` may be an image texture, RGB or spectral (`texture/`).
//!
//! ```toml
//! [materials.wall]
//! type = "diffuse"
//! reflectance = { type = "rgb", rgb = [0.8, 0.2, 0.2] }
//! ```

use super::texture::{TexCoord, Textured};
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use std::f32::consts::FRAC_1_PI;

/// A Lambertian surface of reflectance ρ(λ).
#[derive(Clone, Debug, PartialEq)]
pub struct Diffuse {
    /// Hemispherical reflectance ρ(λ), in [0, 1]: constant, a
    /// checkerboard or an image texture.
    pub reflectance: Textured,
}

impl Diffuse {
    /// A Lambertian material. The reflectance's range is checked by the scene
    /// builder, which knows where it was written.
    pub fn new(reflectance: Spectrum) -> Self {
        Self {
            reflectance: reflectance.into(),
        }
    }

    /// f_r = ρ(tex) / π, sr⁻¹.
    #[inline]
    pub fn eval(&self, tex: TexCoord, wl: &SampledWavelengths) -> SampledSpectrum {
        self.reflectance.sample(tex, wl) * FRAC_1_PI
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{Material, Shading};
    use glam::Vec3;

    #[test]
    fn brdf_integrates_to_the_albedo() {
        // ∫ f_r cos θ dω = ρ over the hemisphere (midpoint rule in θ; the
        // integrand is smooth, so 1e-4 covers the quadrature error).
        let m = Material::Diffuse(Diffuse::new(Spectrum::constant(0.6).unwrap()));
        let wl = SampledWavelengths::sample_visible(0.5);
        let n = Vec3::Z;
        let wo = Vec3::new(0.3, 0.0, 0.9).normalize();
        let at = Shading::about_z(wo);
        let steps = 2000;
        let mut total = 0.0f32;
        for i in 0..steps {
            let theta = (i as f32 + 0.5) / steps as f32 * std::f32::consts::FRAC_PI_2;
            let wi = Vec3::new(theta.sin(), 0.0, theta.cos());
            let f = m.f(&at, wi, &wl).0 .0.x;
            // dω = 2π sin θ dθ for an azimuth-independent integrand.
            total += f
                * theta.cos()
                * 2.0
                * std::f32::consts::PI
                * theta.sin()
                * (std::f32::consts::FRAC_PI_2 / steps as f32);
        }
        assert!((total - 0.6).abs() < 1e-4, "{total}");
        // Nothing is reflected to or from below the surface.
        assert!(m.f(&at, -n, &wl).0.is_black());
    }
}
