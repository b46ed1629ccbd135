//! `soap_film`: a free-standing thin film with the same medium on both sides,
//! the wall of a soap bubble.
//!
//! The light reflected by the film's two faces interferes, so the reflectance
//! R(λ, θ) and the transmittance T(λ, θ) oscillate with the optical path
//! 2 n₁ d cos θ₁ against the wavelength: the colours of a bubble. Both are
//! evaluated by the exact Airy summation for s and p polarisation
//! ([`crate::optics::thin_film`], Born & Wolf §7.6.1) at the ray's own four
//! wavelengths and averaged over the polarisations, at the film thickness
//! d(p) of a [`ThicknessField`] evaluated at the hit point in the object's
//! frame.
//!
//! The film is a few hundred nanometres thick, so the transmitted light goes
//! straight on: the ambient medium is the same on both sides, refraction into
//! the film and out of it cancels, and the lateral shift (less than d) is far
//! below a pixel. The material is therefore a thin sheet for the ray tree: it
//! has no inside medium, the reflected ray carries R and the straight-on ray
//! T, and a shadow ray through it keeps T. Lossless films (k = 0) have
//! R + T = 1; a dye in the film is an extinction coefficient k(λ), for which
//! R + T < 1.
//!
//! | key         | type        | default         | unit                                |
//! |-------------|-------------|-----------------|-------------------------------------|
//! | `type`      | string      | —               | `"soap_film"`                       |
//! | `ior`       | number or index table | `{ type = "named", name = "water" }` | n(λ) of the film (soap solution is water to within 0.01) |
//! | `k`         | spectrum    | 0               | extinction coefficient k(λ) ≥ 0 (σ_a = 4πk/λ) |
//! | `thickness` | number or thickness table | — | d(p), nm (`material::thickness`), or a map of the hit's (u, v) |
//! | `roughness` | number, two or map | 0    | GGX α, dimensionless, [0, 1]; 0 is smooth; a map (`scalar_map.rs`) |
//!
//! A rough film (α ≥ 10⁻³) is a crumpled sheet: both faces follow the same
//! microfacets, each a parallel-sided film. It reflects by the microfacet
//! BRDF (Walter et al. 2007) with the film's exact R at the angle between
//! wo and the microfacet, sampled by visible normals. What it transmits
//! still goes straight on, whatever the microfacet (the two faces are
//! parallel), so transmission stays a delta component: its weight is the
//! film's T averaged over the normals visible from wo, E_m[T(wo·m)],
//! estimated at each hit by 4 × 4 stratified visible normals, jittered by
//! a hash of the hit point (of the isotropic α √(α_u α_v) for an
//! anisotropic film). Light that a microfacet reflects
//! into a neighbour is lost, as in every single-scattering model; a film
//! reflects a few per cent, so that is a small part of the light.
//!
//! ```toml
//! [materials.bubble]
//! type = "soap_film"
//! thickness = { type = "drainage", top_nm = 40, bottom_nm = 900, y_top_m = 1.0, y_bottom_m = -1.0 }
//! ```

use super::bsdf::Shading;
use super::microfacet::{RoughInterface, TrowbridgeReitz};
use super::scalar_map::{microfacets_at, Roughness};
use super::{Interface, Split, ThicknessField};
use crate::optics::thin_film::{free_standing_film_reflectance4, thin_film4, ComplexIor4};
use crate::optics::IorModel;
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use crate::util::hash::mix64;
use glam::{Vec2, Vec3};

/// Strata per axis of the quadrature of a rough film's transmittance.
const T_STRATA: usize = 4;

/// The largest f32 below 1.
const ONE_MINUS_EPS: f32 = 1.0 - f32::EPSILON / 2.0;

/// The flat film at the shading point `at` met at `cos_theta_i`: the same
/// medium on both sides, no critical angle.
fn flat_at(at: &Shading, cos_theta_i: f32) -> Interface {
    Interface {
        cos_theta_i,
        n_incident: at.n_incident,
        n_transmitted: at.n_incident,
        from_outside: at.from_outside,
        tir: false,
        p_object: at.p_object,
        tex: at.tex,
    }
}

/// Where in its stratum each point of the transmittance quadrature lies,
/// the same for every stratum, in [0, 1)²: a hash of the hit point and the
/// angle, so that it is a new uniform draw at every hit (the estimate of
/// E_m[T] is then unbiased, where fixed midpoints are biased on a thick
/// film whose T oscillates with angle) and the same on every run.
fn strata_shift(p: Vec3, cos: f32) -> Vec2 {
    let a = u64::from(p.x.to_bits()) | u64::from(p.y.to_bits()) << 32;
    let b = u64::from(p.z.to_bits()) | u64::from(cos.to_bits()) << 32;
    let h = mix64(mix64(a) ^ b);
    let unit = |bits: u64| (bits & 0xff_ffff) as f32 / (1u32 << 24) as f32;
    Vec2::new(unit(h >> 40), unit(h))
}

/// A free-standing thin film.
#[derive(Clone, Debug, PartialEq)]
pub struct SoapFilm {
    /// Index of refraction n(λ) of the film.
    pub ior: IorModel,
    /// Extinction coefficient k(λ) of the film (0: lossless).
    pub k: Spectrum,
    /// Thickness d(p), nm, over the object.
    pub thickness: ThicknessField,
    /// True when k is 0 at every wavelength: R and T then come from the
    /// closed form of the lossless symmetric film, T = 1 − R.
    pub lossless: bool,
    /// The microfacets of a crumpled film; `None` for a smooth one.
    pub roughness: Option<Roughness>,
}

impl SoapFilm {
    /// The delta components at the interface `at`: a smooth film's mirror
    /// ray R and straight-on ray T; a rough film's straight-on ray, the
    /// mean T over the microfacets visible from `wo` (its reflection is a
    /// lobe).
    #[inline]
    pub fn split(&self, at: &Interface, wl: &SampledWavelengths) -> Split {
        let Some(d) = microfacets_at(&self.roughness, at.tex.uv) else {
            return self.smooth_split(at, wl);
        };
        let alpha = (d.alpha_x * d.alpha_y).sqrt();
        let d = TrowbridgeReitz::new(alpha, alpha);
        let cos = at.cos_theta_i.clamp(0.0, 1.0);
        let wo = Vec3::new((1.0 - cos * cos).sqrt(), 0.0, cos);
        let shift = strata_shift(at.p_object, cos);
        let mut transmit = SampledSpectrum::ZERO;
        for i in 0..T_STRATA * T_STRATA {
            let cell = Vec2::new((i / T_STRATA) as f32, (i % T_STRATA) as f32);
            let u = ((cell + shift) * (1.0 / T_STRATA as f32)).min(Vec2::splat(ONE_MINUS_EPS));
            let cos_m = wo.dot(d.sample_visible(wo, u)).max(0.0);
            transmit += self
                .smooth_split(
                    &Interface {
                        cos_theta_i: cos_m,
                        ..*at
                    },
                    wl,
                )
                .transmit;
        }
        Split {
            reflect: SampledSpectrum::ZERO,
            transmit: transmit * (1.0 / (T_STRATA * T_STRATA) as f32),
        }
    }

    /// The rough film's reflection lobe at `at`: the film's R at each
    /// microfacet, nothing refracted (what the film transmits is the delta
    /// of [`Self::split`]).
    #[inline]
    fn rough<'a>(
        &'a self,
        d: &'a TrowbridgeReitz,
        at: &'a Shading,
        wl: &'a SampledWavelengths,
    ) -> RoughInterface<'a, impl Fn(f32) -> Split + 'a> {
        RoughInterface {
            d,
            eta: 1.0,
            split: move |cos_m| self.smooth_split(&flat_at(at, cos_m), wl),
            transmits: false,
        }
    }

    /// The rough film's reflection f(wo, wi), sr⁻¹ (zero for a smooth film
    /// and below the surface).
    pub fn f(&self, at: &Shading, wi: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        let Some(d) = microfacets_at(&self.roughness, at.tex.uv) else {
            return SampledSpectrum::ZERO;
        };
        let (wo, wi) = (at.frame.to_local(at.wo), at.frame.to_local(wi));
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return SampledSpectrum::ZERO;
        }
        let rough = self.rough(&d, at, wl);
        rough.f(wo, wi)
    }

    /// The density of [`Self::sample`] drawing `wi`, per steradian.
    pub fn pdf(&self, at: &Shading, wi: Vec3) -> f32 {
        let Some(d) = microfacets_at(&self.roughness, at.tex.uv) else {
            return 0.0;
        };
        let (wo, wi) = (at.frame.to_local(at.wo), at.frame.to_local(wi));
        if wo.z <= 0.0 || wi.z <= 0.0 {
            return 0.0;
        }
        d.reflection_pdf(wo, wi)
    }

    /// A direction reflected about a visible microfacet normal; `None`
    /// below the surface or for a smooth film.
    pub fn sample(&self, at: &Shading, u: Vec2) -> Option<Vec3> {
        let d = microfacets_at(&self.roughness, at.tex.uv)?;
        let wo = at.frame.to_local(at.wo);
        if wo.z <= 0.0 {
            return None;
        }
        let (wi, _) = d.sample_reflection(wo, u)?;
        Some(at.frame.to_world(wi))
    }

    /// The weight of the reflection lobe against the straight-on ray: the
    /// film's R at the macro-surface's angle, which the mean over the
    /// microfacets follows closely enough to choose between them.
    pub fn lobe_weight(&self, at: &Shading, wl: &SampledWavelengths) -> f32 {
        if self.roughness.is_none() {
            return 0.0;
        }
        let cos = at.wo.dot(at.n()).max(0.0);
        self.smooth_split(&flat_at(at, cos), wl).reflect.average()
    }

    /// R (reflected) and T (straight through) of the flat film at the
    /// interface `at`, with the medium the ray travels in on both sides.
    #[inline]
    fn smooth_split(&self, at: &Interface, wl: &SampledWavelengths) -> Split {
        let n0 = at.n_incident.0;
        let n1 = self.ior.sample(wl).0;
        let d = self.thickness.thickness_nm(at.p_object, at.tex.uv);
        if self.lossless {
            if let Some(r) = free_standing_film_reflectance4(n0, n1, d, at.cos_theta_i, wl.lambda) {
                let reflect = SampledSpectrum(r);
                return Split {
                    reflect,
                    transmit: SampledSpectrum::ONE - reflect,
                };
            }
        }
        let film = ComplexIor4::new(n1, self.k.sample(wl).0);
        let response = thin_film4(
            n0,
            film,
            d,
            ComplexIor4::real(n0),
            at.cos_theta_i,
            wl.lambda,
        );
        Split {
            reflect: SampledSpectrum(response.reflectance()),
            transmit: SampledSpectrum(response.transmittance()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::TexCoord;
    use crate::optics::Ior;
    use glam::{Vec3, Vec4};

    fn film(d_nm: f32) -> SoapFilm {
        SoapFilm {
            ior: Ior::constant(1.33).unwrap().into(),
            k: Spectrum::constant(0.0).unwrap(),
            thickness: ThicknessField::constant(d_nm).unwrap(),
            lossless: true,
            roughness: None,
        }
    }

    fn at(cos_theta_i: f32) -> Interface {
        Interface {
            cos_theta_i,
            n_incident: SampledSpectrum::ONE,
            n_transmitted: SampledSpectrum::ONE,
            from_outside: true,
            tir: false,
            p_object: Vec3::ZERO,
            tex: TexCoord::default(),
        }
    }

    fn wl(lambda: Vec4) -> SampledWavelengths {
        SampledWavelengths {
            lambda,
            pdf: Vec4::ONE,
        }
    }

    #[test]
    fn quarter_wave_film_reflects_most_at_its_design_wavelength() {
        // A film of optical thickness λ/4 at normal incidence in air reflects
        // R = ((n² − 1)/(n² + 1))² at λ (Hecht, Optics, §9.7.2, with the film
        // index n between two media of index 1): 0.0776 for n = 1.33, against
        // 4 × 0.02 for the two faces added incoherently; a half-wave film
        // reflects nothing (the "absent layer"). f32 output: 1e-6.
        let n = 1.33f32;
        let lambda = 550.0;
        let lanes = wl(Vec4::new(lambda, 450.0, 650.0, 700.0));
        let s = film(lambda / (4.0 * n)).split(&at(1.0), &lanes);
        let expected = ((n * n - 1.0) / (n * n + 1.0)).powi(2);
        assert!((s.reflect.0.x - expected).abs() < 1e-6, "{}", s.reflect.0.x);
        // The maximum: other wavelengths reflect less
        assert!(s.reflect.0.x > s.reflect.0.max_element() - 1e-7);
        assert!(s.reflect.0.y < s.reflect.0.x && s.reflect.0.w < s.reflect.0.x);
        // Lossless: R + T = 1 at every wavelength
        let sum = s.reflect.0 + s.transmit.0;
        assert!((sum - Vec4::ONE).abs().max_element() < 1e-6, "{sum}");
        let half = film(lambda / (2.0 * n)).split(&at(1.0), &lanes);
        assert!(half.reflect.0.x < 1e-6, "{}", half.reflect.0.x);
    }

    #[test]
    fn thin_black_film_hardly_reflects() {
        // Much thinner than λ, the two reflections nearly cancel (r₁₂ = −r₀₁):
        // with e^{2iδ} ≈ 1 + 2iδ the Airy sum gives
        // R ≈ 4 δ² r₀₁² / (1 − r₀₁²)², δ = 2π n d / λ (Born & Wolf §7.6.1),
        // whose relative error is O(δ²): 1.5 % for 10 nm at 700 nm, so 3 %
        let n = 1.33f32;
        let d = 10.0;
        let lanes = wl(Vec4::new(400.0, 500.0, 600.0, 700.0));
        let s = film(d).split(&at(1.0), &lanes);
        let r01 = (1.0 - n) / (1.0 + n);
        let delta = 2.0 * std::f32::consts::PI * n * d / 700.0;
        let small = 4.0 * delta * delta * r01 * r01 / (1.0 - r01 * r01).powi(2);
        assert!(
            (s.reflect.0.w - small).abs() < 0.03 * small,
            "{} vs {small}",
            s.reflect.0.w
        );
        // Black beside a coloured film: under 5 % of the quarter-wave maximum
        assert!(s.reflect.0.max_element() < 0.05 * 0.0776, "{}", s.reflect.0);
    }

    #[test]
    fn an_absorbing_film_loses_light() {
        let mut f = film(300.0);
        f.k = Spectrum::constant(0.05).unwrap();
        f.lossless = false;
        let s = f.split(&at(0.8), &wl(Vec4::new(400.0, 500.0, 600.0, 700.0)));
        let sum = s.reflect.0 + s.transmit.0;
        assert!(sum.max_element() < 0.99, "{sum}");
    }
}
