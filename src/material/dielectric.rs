//! `dielectric`: a smooth interface to a transparent medium such as glass or
//! water, with Fresnel reflection and Snell refraction, and Beer–Lambert
//! absorption inside.
//!
//! At each hit the light splits between the mirror ray (weight R) and the
//! refracted ray (weight T = 1 − R), with R from the exact Fresnel equations
//! for unpolarised light (the mean of R_s and R_p; Hecht, *Optics*, §4.6) or
//! from Schlick's approximation (Schlick 1994) for comparison. R depends on the
//! angle of incidence, so the reflected fraction varies across a curved surface,
//! and on the wavelength through the index. Beyond the critical angle all the
//! light is reflected (total internal reflection). Inside, the light is
//! attenuated by exp(−σ_a(λ) d) over the distance d it travels (Beer–Lambert),
//! on recursive and shadow rays alike.
//!
//! The index of the medium outside is that of the medium the ray travels in
//! (1 in the scene's vacuum, the enclosing object's inside nested media), so a
//! glass sphere in water refracts with n_glass / n_water.
//!
//! | key             | type     | default   | unit                               |
//! |-----------------|----------|-----------|------------------------------------|
//! | `type`          | string   | —         | `"dielectric"`                     |
//! | `ior`           | number or index table | 1.5 | n(λ): constant, Cauchy, Sellmeier, Abbe, tabulated, file or a named glass (`optics::dispersion`) |
//! | `sigma_a_per_m` | spectrum | 0         | absorption coefficient σ_a, 1/m, ≥ 0 |
//! | `fresnel`       | string   | `"exact"` | `"exact"` or `"schlick"`           |
//! | `roughness`     | number, two or map | 0 | GGX α, dimensionless, [0, 1]; 0 is smooth; `[α_u, α_v]` along the tangent and bitangent; a map (`scalar_map.rs`) |
//! | `multiple_scattering` | bool | false | compensate the energy lost between microfacets |
//!
//! A rough interface (α ≥ 10⁻³) reflects and refracts by the microfacet
//! BSDF of Walter, Marschner, Li & Torrance (2007) with the GGX
//! distribution and height-correlated Smith G2 of `microfacet.rs`: at each
//! microfacet normal m the light splits by the same Fresnel R and T at the
//! angle wo·m. Sampling draws a visible normal (Heitz 2018), then the
//! reflection or the refraction through it with probability R and T. The
//! index ratio is the ray's own at every wavelength in `f`; the sampled
//! direction follows the first wavelength's (the hero's), so where the
//! wavelengths refract differently the integrators first split the ray into
//! single-wavelength branches (the Whitted tree) or keep the hero only (the
//! path tracer), as at a smooth interface. Beer–Lambert absorption inside
//! is unchanged. Light that would scatter more than once between the
//! microfacets is lost, as in Mitsuba 3's `roughdielectric` and pbrt-v4's
//! `dielectric`, unless `multiple_scattering = true` gives it back
//! (`multiple_scattering.rs`).
//!
//! ```toml
//! [materials.green_glass]
//! type = "dielectric"
//! ior = 1.52
//! sigma_a_per_m = { type = "tabulated", wavelengths_nm = [400, 550, 700], values = [40, 4, 30] }
//! ```

use super::bsdf::{BsdfFlags, Shading};
use super::microfacet::{RoughInterface, TrowbridgeReitz};
use super::multiple_scattering::dielectric_factor;
use super::scalar_map::{microfacets_at, Roughness};
use super::Split;
use crate::optics::{fr_dielectric4, fr_schlick4, IorModel};
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use glam::{Vec2, Vec3};

/// How the reflected fraction is computed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum FresnelModel {
    /// The Fresnel equations, (R_s + R_p) / 2.
    #[default]
    Exact,
    /// Schlick's approximation R₀ + (1 − R₀)(1 − cos θ)⁵.
    Schlick,
}

/// A dielectric interface and the medium behind it.
#[derive(Clone, Debug, PartialEq)]
pub struct Dielectric {
    /// Index of refraction n(λ) of the medium behind the surface.
    pub ior: IorModel,
    /// Absorption coefficient σ_a(λ) of that medium, 1/m.
    pub sigma_a_per_m: Spectrum,
    /// Exact Fresnel or Schlick.
    pub fresnel: FresnelModel,
    /// The microfacet distribution of a rough interface; `None` for a
    /// smooth one (delta reflection and refraction).
    pub roughness: Option<Roughness>,
    /// Whether the rough interface gives back the light lost between its
    /// microfacets (`multiple_scattering.rs`).
    pub multiple_scattering: bool,
}

impl Dielectric {
    /// n(λ) at the ray's wavelengths.
    #[inline]
    pub fn ior(&self, wl: &SampledWavelengths) -> SampledSpectrum {
        self.ior.sample(wl)
    }

    /// σ_a(λ), 1/m.
    #[inline]
    pub fn sigma_a(&self, wl: &SampledWavelengths) -> SampledSpectrum {
        self.sigma_a_per_m.sample(wl)
    }

    /// R and T = 1 − R for a ray with cos θi > 0 on its own side and
    /// η = n_t / n_i; with `tir` (no refracted direction) everything reflects.
    #[inline]
    pub fn split(&self, cos_theta_i: f32, eta_it: SampledSpectrum, tir: bool) -> Split {
        if tir {
            return Split {
                reflect: SampledSpectrum::ONE,
                transmit: SampledSpectrum::ZERO,
            };
        }
        let r = match self.fresnel {
            FresnelModel::Exact => fr_dielectric4(cos_theta_i, eta_it.0),
            FresnelModel::Schlick => fr_schlick4(cos_theta_i, eta_it.0),
        };
        let r = SampledSpectrum(r);
        Split {
            reflect: r,
            transmit: SampledSpectrum::ONE - r,
        }
    }

    /// The rough interface of roughness `d` at `at`: Fresnel's R (or
    /// Schlick's) and T = 1 − R at each microfacet, with each wavelength's
    /// own index ratio.
    #[inline]
    fn rough<'a>(
        &'a self,
        d: &'a TrowbridgeReitz,
        at: &'a Shading,
    ) -> RoughInterface<'a, impl Fn(f32) -> Split + 'a> {
        RoughInterface {
            d,
            eta: at.eta.0.x,
            split: move |cos_m| self.split(cos_m, at.eta, false),
            transmits: true,
        }
    }

    /// The rough interface's f(wo, wi), sr⁻¹ (zero for a smooth interface).
    #[inline]
    pub fn f(&self, at: &Shading, wi: Vec3) -> SampledSpectrum {
        let Some(d) = microfacets_at(&self.roughness, at.tex.uv) else {
            return SampledSpectrum::ZERO;
        };
        let (wo, wi) = (at.frame.to_local(at.wo), at.frame.to_local(wi));
        if wo.z <= 0.0 || wi.z == 0.0 {
            return SampledSpectrum::ZERO;
        }
        let single = self.rough(&d, at).f(wo, wi);
        if !self.multiple_scattering {
            return single;
        }
        single * dielectric_factor(&d, wo, at.eta)
    }

    /// The density of [`Self::sample`] drawing `wi`, per steradian.
    pub fn pdf(&self, at: &Shading, wi: Vec3) -> f32 {
        let Some(d) = microfacets_at(&self.roughness, at.tex.uv) else {
            return 0.0;
        };
        let (wo, wi) = (at.frame.to_local(at.wo), at.frame.to_local(wi));
        if wo.z <= 0.0 {
            return 0.0;
        }
        let rough = self.rough(&d, at);
        rough.pdf(wo, wi)
    }

    /// A direction drawn from the rough interface (`u` for the microfacet,
    /// `u_choice` for reflection or refraction), with which of the two it
    /// is; `None` where it is lost.
    pub fn sample(&self, at: &Shading, u_choice: f32, u: Vec2) -> Option<(Vec3, BsdfFlags)> {
        let d = microfacets_at(&self.roughness, at.tex.uv)?;
        let wo = at.frame.to_local(at.wo);
        if wo.z <= 0.0 {
            return None;
        }
        let (wi, transmitted) = self.rough(&d, at).sample(wo, u_choice, u)?;
        let side = if transmitted {
            BsdfFlags::TRANSMISSION
        } else {
            BsdfFlags::REFLECTION
        };
        Some((at.frame.to_world(wi), side))
    }
}
