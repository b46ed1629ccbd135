//! `phong`: the Phong / Whitted shading model with its "look" coefficients.
//!
//! The radiance towards the viewer at a hit is the lecture's sum (Whitted 1980,
//! "An improved illumination model for shaded display"; Phong 1975):
//!
//! L = k_a ρ_d L_a · [ambient rule]
//!   + Σ_lights V_l L_l (k_d ρ_d/π + k_s ρ_s (n+2)/(2π) cosⁿα) cos θ_l
//!   + k_r ρ_r L(reflected ray) + k_t ρ_t L(transmitted ray)
//!
//! each term also multiplied by the scene's `[render.whitted]` scale of the same
//! name.
//!
//! - The specular lobe is the normalised modified Phong BRDF (Lafortune &
//!   Willems 1994), α the angle between the mirror direction of the light and
//!   `wo`; the factor (n+2)/(2π) makes it reflect at most k_s ρ_s at normal
//!   incidence, so the coefficients keep their meaning when lights are physical.
//! - V_l is the shadow ray's visibility: 1 if it reaches light l, 0 if an opaque
//!   object blocks it, the transmittance of the transparent objects it crosses
//!   otherwise (see `[render.whitted].shadows`).
//! - **The ambient rule.** L_a is the summed radiance of the scene's `ambient`
//!   lights. With `ambient = "shadowed"` (the default) the ambient term is added
//!   only where no other light reaches the point, Π_l (1 − V_l) ≠ 0 with every
//!   V_l = 0: each light is blocked by opaque objects, behind the surface, or a
//!   sphere light the point lies inside (a scene without other lights adds it
//!   everywhere). With `ambient = "always"` it is added at every hit.
//! - The reflected ray D_r = D − 2 (D·N) N and the transmitted ray are traced
//!   recursively like camera rays. Without `ior` the transmitted ray goes
//!   straight through (a thin sheet); with `ior` it refracts by Snell's law into
//!   a medium of that index, and where Snell's law has no solution (total
//!   internal reflection) the k_t ρ_t weight joins the reflected ray.
//!
//! | key            | type              | default | unit                       |
//! |----------------|-------------------|---------|----------------------------|
//! | `type`         | string            | —       | `"phong"`                  |
//! | `diffuse`      | spectrum or image | 0.5     | ρ_d, dimensionless, [0, 1] |
//! | `specular`     | spectrum or image | 1.0     | ρ_s, dimensionless, [0, 1] |
//! | `mirror`       | spectrum or image | 1.0     | ρ_r, dimensionless, [0, 1] |
//! | `transmission` | spectrum or image | 1.0     | ρ_t, dimensionless, [0, 1] |
//! | `ka`           | number            | 0.0     | k_a, ambient weight, ≥ 0   |
//! | `kd`           | number            | 1.0     | k_d, diffuse weight, ≥ 0   |
//! | `ks`           | number            | 0.0     | k_s, specular weight, ≥ 0  |
//! | `kr`           | number            | 0.0     | k_r, mirror weight, ≥ 0    |
//! | `kt`           | number            | 0.0     | k_t, transmission weight, ≥ 0 |
//! | `shininess`    | number            | 32      | Phong exponent n, ≥ 0      |
//! | `ior`          | number            | none    | index behind the surface, ≥ 1 |
//! | `checker`      | table             | none    | a checkerboard of ρ_d (`checker.rs`) |
//!
//! Each of the four colours may be an image texture, RGB or spectral
//! (`texture/`), looked up at the hit's (u, v) and MIP-filtered by its
//! footprint: ρ_d, ρ_s, ρ_r or ρ_t above is then ρ(u, v, λ). The checker
//! belongs to `diffuse`, which then takes no image.
//!
//! ```toml
//! [materials.plastic]
//! type = "phong"
//! diffuse = { type = "rgb", rgb = [0.1, 0.3, 0.8] }
//! specular = { type = "image", path = "scratches.png" }
//! ka = 0.1
//! kd = 0.8
//! ks = 0.2
//! shininess = 64
//! ```

use super::texture::{TexCoord, Textured};
use super::Split;
use crate::optics::reflect;
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::Vec3;
use std::f32::consts::{FRAC_1_PI, PI};

/// The Phong / Whitted material.
#[derive(Clone, Debug, PartialEq)]
pub struct Phong {
    /// Diffuse reflectance ρ_d(λ): constant, a checkerboard or an image.
    pub diffuse: Textured,
    /// Specular reflectance ρ_s(λ).
    pub specular: Textured,
    /// Mirror reflectance ρ_r(λ).
    pub mirror: Textured,
    /// Ambient weight k_a.
    pub ka: f32,
    /// Diffuse weight k_d.
    pub kd: f32,
    /// Specular weight k_s.
    pub ks: f32,
    /// Mirror weight k_r.
    pub kr: f32,
    /// Transmission ρ_t(λ).
    pub transmission: Textured,
    /// Transmission weight k_t.
    pub kt: f32,
    /// Index of refraction behind the surface, if the transmitted ray refracts.
    pub ior: Option<f32>,
    /// Phong exponent n.
    pub shininess: f32,
}

impl Phong {
    /// The diffuse colour ρ_d at `tex`.
    #[inline]
    pub fn diffuse_at(&self, tex: TexCoord, wl: &SampledWavelengths) -> SampledSpectrum {
        self.diffuse.sample(tex, wl)
    }

    /// True if any of the four colours varies over the surface.
    pub fn uses_uv(&self) -> bool {
        [
            &self.diffuse,
            &self.specular,
            &self.mirror,
            &self.transmission,
        ]
        .iter()
        .any(|c| c.uses_uv())
    }

    /// The two lobes (f_d, f_s) = (k_d ρ_d/π, k_s ρ_s (n+2)/(2π) max(0, r·wo)ⁿ)
    /// with r = reflect(wi, n), sr⁻¹.
    #[inline]
    pub fn eval(
        &self,
        wo: Vec3,
        wi: Vec3,
        n: Vec3,
        tex: TexCoord,
        wl: &SampledWavelengths,
    ) -> (SampledSpectrum, SampledSpectrum) {
        let mut f_d = SampledSpectrum::ZERO;
        let mut f_s = SampledSpectrum::ZERO;
        if self.kd > 0.0 {
            f_d = self.diffuse_at(tex, wl) * (self.kd * FRAC_1_PI);
        }
        if self.ks > 0.0 {
            let cos_alpha = reflect(wi, n).dot(wo).max(0.0);
            let lobe = (self.shininess + 2.0) / (2.0 * PI) * cos_alpha.powf(self.shininess);
            f_s = self.specular.sample(tex, wl) * (self.ks * lobe);
        }
        (f_d, f_s)
    }

    /// The index behind the surface, when the transmitted ray refracts.
    #[inline]
    pub fn ior(&self) -> Option<SampledSpectrum> {
        match self.ior {
            Some(n) if self.kt > 0.0 => Some(SampledSpectrum::splat(n)),
            _ => None,
        }
    }

    /// (k_r ρ_r(tex), k_t ρ_t(tex)); under total internal reflection
    /// (`tir`) the transmitted weight joins the reflected one.
    #[inline]
    pub fn split(&self, tex: TexCoord, tir: bool, wl: &SampledWavelengths) -> Split {
        let mut reflect = SampledSpectrum::ZERO;
        let mut transmit = SampledSpectrum::ZERO;
        if self.kr > 0.0 {
            reflect = self.mirror.sample(tex, wl) * self.kr;
        }
        if self.kt > 0.0 {
            transmit = self.transmission.sample(tex, wl) * self.kt;
        }
        if tir {
            reflect += transmit;
            transmit = SampledSpectrum::ZERO;
        }
        Split { reflect, transmit }
    }

    /// k_a ρ_d(tex): the weight on the ambient radiance.
    #[inline]
    pub fn ambient(&self, tex: TexCoord, wl: &SampledWavelengths) -> SampledSpectrum {
        if self.ka > 0.0 {
            self.diffuse_at(tex, wl) * self.ka
        } else {
            SampledSpectrum::ZERO
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::Spectrum;

    fn phong(kd: f32, ks: f32, shininess: f32) -> Phong {
        let one = Textured::from(Spectrum::constant(1.0).unwrap());
        Phong {
            diffuse: one.clone(),
            specular: one.clone(),
            mirror: one.clone(),
            transmission: one,
            ka: 0.0,
            kd,
            ks,
            kr: 0.0,
            kt: 0.0,
            ior: None,
            shininess,
        }
    }

    #[test]
    fn any_colour_with_a_picture_asks_for_uv() {
        // A one-texel picture on each key in turn: `uses_uv` is what makes
        // a hit compute (u, v) and its footprint
        let table = crate::spectrum::rgb::RgbToSpectrumTable::srgb();
        let t = crate::material::ImageTexture::rgb(
            (1, 1),
            &[[0.5; 3]],
            table,
            crate::material::Wrap::Repeat,
            crate::material::UvTransform::IDENTITY,
        );
        let image = Textured::Image(std::sync::Arc::new(t.unwrap()));
        assert!(!phong(1.0, 1.0, 8.0).uses_uv());
        for key in 0..4 {
            let mut m = phong(1.0, 1.0, 8.0);
            let colour = [
                &mut m.diffuse,
                &mut m.specular,
                &mut m.mirror,
                &mut m.transmission,
            ];
            *colour.into_iter().nth(key).unwrap() = image.clone();
            assert!(m.uses_uv(), "colour {key}");
        }
    }

    /// ∫ f_r cos θi dωi over the hemisphere for a given wo (midpoint rule).
    fn albedo(m: &Phong, wo: Vec3) -> f32 {
        let wl = SampledWavelengths::sample_visible(0.5);
        let (nt, np) = (400, 800);
        let mut total = 0.0;
        for i in 0..nt {
            let theta = (i as f32 + 0.5) / nt as f32 * std::f32::consts::FRAC_PI_2;
            for j in 0..np {
                let phi = (j as f32 + 0.5) / np as f32 * 2.0 * PI;
                let wi = Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.sin() * phi.sin(),
                    theta.cos(),
                );
                let (f_d, f_s) = m.eval(wo, wi, Vec3::Z, TexCoord::default(), &wl);
                let f = (f_d + f_s).0.x;
                total += f * theta.cos() * theta.sin();
            }
        }
        total * (std::f32::consts::FRAC_PI_2 / nt as f32) * (2.0 * PI / np as f32)
    }

    #[test]
    fn normalised_lobe_reflects_ks_at_normal_incidence() {
        // Lafortune & Willems 1994: with the (n+2)/(2π) factor, the lobe's
        // directional albedo at normal incidence is exactly 1 (times k_s).
        // Quadrature error of the 400×800 grid on a shininess-32 lobe: < 1e-2.
        let m = phong(0.0, 0.5, 32.0);
        let a = albedo(&m, Vec3::Z);
        assert!((a - 0.5).abs() < 1e-2, "{a}");
    }

    #[test]
    fn diffuse_part_is_lambertian() {
        let m = phong(0.7, 0.0, 32.0);
        let a = albedo(&m, Vec3::new(0.5, 0.0, 0.8).normalize());
        assert!((a - 0.7).abs() < 1e-3, "{a}");
    }

    #[test]
    fn lobe_peaks_in_the_mirror_direction() {
        let m = phong(0.0, 1.0, 50.0);
        let wl = SampledWavelengths::sample_visible(0.2);
        let wo = Vec3::new(0.6, 0.0, 0.8);
        let mirror = Vec3::new(-0.6, 0.0, 0.8);
        let off = Vec3::new(-0.5, 0.2, 0.84).normalize();
        assert!(
            m.eval(wo, mirror, Vec3::Z, TexCoord::default(), &wl).1 .0.x
                > m.eval(wo, off, Vec3::Z, TexCoord::default(), &wl).1 .0.x
        );
    }
}
