//! `conductor`: a metal, reflecting by the Fresnel equations for a complex
//! index of refraction η + ik (Born & Wolf, *Principles of Optics*, §14.2;
//! pbrt-v4 §9.3.6 `FrComplex`), smooth or rough.
//!
//! The reflectance depends on the wavelength through η(λ) and k(λ), which gives
//! gold and copper their colour, and on the angle: every metal tends to white at
//! grazing incidence. Nothing is transmitted. A metal under water or inside
//! glass reflects with its index relative to that medium, (η + ik) / n.
//!
//! η and k come either from a named metal, tabulated in `spectra/metals/` from
//! the refractiveindex.info database with the original papers cited (Ag, Al, Au,
//! Cr, Cu, Fe, Ni, Ti, Pt, brass), or as two spectra.
//!
//! | key     | type     | default | unit                                         |
//! |---------|----------|---------|----------------------------------------------|
//! | `type`  | string   | —       | `"conductor"`                                |
//! | `metal` | string   | —       | a named metal (or give `eta` and `k`)        |
//! | `eta`   | spectrum | —       | real part η(λ) of the index, > 0             |
//! | `k`     | spectrum | —       | extinction coefficient k(λ), ≥ 0             |
//! | `roughness` | number, two or map | 0 | GGX α, dimensionless, [0, 1]; 0 is smooth; `[α_u, α_v]` along the tangent and bitangent; a map `{ type = "image", path, black, white, … }` (`scalar_map.rs`) |
//! | `multiple_scattering` | bool | false | compensate the energy lost between microfacets |
//!
//! A rough metal (α ≥ 10⁻³) reflects by the microfacet BRDF of Walter,
//! Marschner, Li & Torrance (2007), f = F(wo·m) D(m) G2(wo, wi) /
//! (4 cos θo cos θi) at the half vector m, with the GGX distribution and
//! height-correlated Smith G2 of `microfacet.rs` and the same complex
//! Fresnel reflectance at the microfacet's angle; it is sampled by visible
//! normals (Heitz 2018), the estimator's weight F G2 / G1(wo). Light that
//! would scatter more than once between the microfacets is lost, as in
//! Mitsuba 3's `roughconductor` and pbrt-v4's `conductor`, unless
//! `multiple_scattering = true` gives it back (`multiple_scattering.rs`).
//!
//! ```toml
//! [materials.gold]
//! type = "conductor"
//! metal = "Au"
//! ```

use super::bsdf::Shading;
use super::multiple_scattering::conductor_factor;
use super::scalar_map::{microfacets_at, Roughness};
use crate::optics::fr_conductor4;
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use glam::{Vec2, Vec3};

/// A metal of complex index η(λ) + i k(λ) relative to vacuum.
#[derive(Clone, Debug, PartialEq)]
pub struct Conductor {
    /// η(λ), the real part of the index.
    pub eta: Spectrum,
    /// k(λ), the extinction coefficient.
    pub k: Spectrum,
    /// The microfacet distribution of a rough metal; `None` for a smooth
    /// one (a delta reflection).
    pub roughness: Option<Roughness>,
    /// Whether the rough lobe gives back the light lost between its
    /// microfacets (`multiple_scattering.rs`).
    pub multiple_scattering: bool,
}

impl Conductor {
    /// A smooth metal of index η + ik.
    pub fn smooth(eta: Spectrum, k: Spectrum) -> Self {
        Self {
            eta,
            k,
            roughness: None,
            multiple_scattering: false,
        }
    }

    /// The rough metal's BRDF f(wo, wi), sr⁻¹ (zero for a smooth one, whose
    /// reflection is a delta, or below the surface).
    #[inline]
    pub fn f(&self, at: &Shading, wi: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        let Some(m) = microfacets_at(&self.roughness, at.tex.uv) else {
            return SampledSpectrum::ZERO;
        };
        let (wo, wi) = (at.frame.to_local(at.wo), at.frame.to_local(wi));
        let Some((f, cos_m)) = m.reflection(wo, wi) else {
            return SampledSpectrum::ZERO;
        };
        let single = self.reflectance(cos_m, at.n_incident, wl) * f;
        if !self.multiple_scattering {
            return single;
        }
        single * conductor_factor(&m, wo, self.reflectance(1.0, at.n_incident, wl))
    }

    /// The density of [`Self::sample`] drawing `wi`, per steradian.
    #[inline]
    pub fn pdf(&self, at: &Shading, wi: Vec3) -> f32 {
        let Some(m) = microfacets_at(&self.roughness, at.tex.uv) else {
            return 0.0;
        };
        let (wo, wi) = (at.frame.to_local(at.wo), at.frame.to_local(wi));
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        m.reflection_pdf(wo, wi)
    }

    /// A reflected direction about a visible microfacet normal drawn with
    /// the uniform numbers `u`; `None` below the surface or for a smooth
    /// metal.
    #[inline]
    pub fn sample(&self, at: &Shading, u: Vec2) -> Option<Vec3> {
        let m = microfacets_at(&self.roughness, at.tex.uv)?;
        let wo = at.frame.to_local(at.wo);
        if wo.z <= 0.0 {
            return None;
        }
        let (wi, _) = m.sample_reflection(wo, u)?;
        Some(at.frame.to_world(wi))
    }

    /// The unpolarised reflectance (R_s + R_p)/2 at cos θi, seen from a
    /// medium of real index `n_incident` (1 in the scene's vacuum): the
    /// Fresnel equations take the relative index (η + ik) / n_incident.
    #[inline]
    pub fn reflectance(
        &self,
        cos_theta_i: f32,
        n_incident: SampledSpectrum,
        wl: &SampledWavelengths,
    ) -> SampledSpectrum {
        let n = n_incident.0;
        SampledSpectrum(fr_conductor4(
            cos_theta_i,
            self.eta.sample(wl).0 / n,
            self.k.sample(wl).0 / n,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::metals::named_conductor;
    use glam::Vec4;

    #[test]
    fn normal_incidence_matches_the_closed_form_for_tabulated_metals() {
        // At normal incidence the Fresnel equations for a complex index reduce
        // to R = ((n − 1)² + k²) / ((n + 1)² + k²) (Born & Wolf §14.2; Hecht
        // §4.8), here with Johnson & Christy's (Ag, Au, Cu) and Rakić's (Al)
        // n, k from spectra/metals/. f32 evaluation: 1e-5.
        let wl = SampledWavelengths {
            lambda: Vec4::new(450.0, 550.0, 650.0, 750.0),
            pdf: Vec4::ONE,
        };
        for name in ["Cu", "Au", "Ag", "Al"] {
            let (eta, k) = named_conductor(name).unwrap();
            let m = Conductor::smooth(eta.clone(), k.clone());
            let r = m.reflectance(1.0, SampledSpectrum::ONE, &wl);
            for i in 0..4 {
                let (n, k) = (eta.eval(wl.lambda[i]), k.eval(wl.lambda[i]));
                let expected = ((n - 1.0).powi(2) + k * k) / ((n + 1.0).powi(2) + k * k);
                assert!(
                    (r.0[i] - expected).abs() < 1e-5,
                    "{name} at {} nm: {} vs {expected}",
                    wl.lambda[i],
                    r.0[i]
                );
            }
        }
    }

    #[test]
    fn a_metal_under_water_reflects_with_the_relative_index() {
        // Normal incidence from a medium of index n₀ onto η + ik:
        // R = ((η − n₀)² + k²) / ((η + n₀)² + k²) (Born & Wolf §14.2 with the
        // relative index (η + ik)/n₀); silver under water (n₀ = 1.333)
        // reflects less than in air. f32: 1e-5.
        let wl = SampledWavelengths {
            lambda: Vec4::new(450.0, 550.0, 650.0, 750.0),
            pdf: Vec4::ONE,
        };
        let (eta, k) = named_conductor("Ag").unwrap();
        let m = Conductor::smooth(eta.clone(), k.clone());
        let n0 = 1.333f32;
        let r = m.reflectance(1.0, SampledSpectrum(Vec4::splat(n0)), &wl);
        let in_air = m.reflectance(1.0, SampledSpectrum::ONE, &wl);
        for i in 0..4 {
            let (n, k) = (eta.eval(wl.lambda[i]), k.eval(wl.lambda[i]));
            let expected = ((n - n0).powi(2) + k * k) / ((n + n0).powi(2) + k * k);
            assert!((r.0[i] - expected).abs() < 1e-5, "{} vs {expected}", r.0[i]);
            assert!(r.0[i] < in_air.0[i]);
        }
    }

    #[test]
    fn gold_is_yellow_and_every_metal_whitens_at_grazing_incidence() {
        let wl = SampledWavelengths {
            lambda: Vec4::new(450.0, 550.0, 650.0, 700.0),
            pdf: Vec4::ONE,
        };
        let (eta, k) = named_conductor("Au").unwrap();
        let gold = Conductor::smooth(eta, k);
        let r = gold.reflectance(1.0, SampledSpectrum::ONE, &wl).0;
        // Gold reflects red far better than blue (the interband edge near 500 nm).
        assert!(r.x < 0.45 && r.z > 0.9, "{r}");
        let grazing = gold.reflectance(1e-3, SampledSpectrum::ONE, &wl).0;
        assert!(grazing.min_element() > 0.98, "{grazing}");
    }
}
