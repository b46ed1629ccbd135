//! Materials: how a surface scatters light, one file per material.
//!
//! Each material is a variant of [`Material`] (static dispatch, docs/design.md §8)
//! and evaluates its scattering at a ray's four wavelengths. Directions follow
//! docs/design.md §3: `wo` towards the viewer, `wi` towards the light, `n` the unit
//! shading normal on the side of `wo`.
//!
//! A material answers the questions of the material contract (`bsdf.rs`):
//! its components ([`Material::flags`]), the BSDF of its lobes
//! ([`Material::f`]), their sampling and density ([`Material::sample_f`],
//! [`Material::pdf`]), and the weights of its delta components
//! ([`Material::split`]: how much of the light follows the mirror ray and how
//! much the transmitted ray, k_r and k_t or Fresnel's R and T). Besides
//! them, for the Whitted tree and the media:
//!
//! - [`Material::ambient`]: the weight on the ambient radiance (k_a);
//! - [`Material::ior`] and [`Material::sigma_a`]: the medium behind the surface,
//!   for refraction and Beer–Lambert absorption;
//! - [`Material::shadow_transmittance`]: what a shadow ray keeps crossing it.
//!
//! No `match` on a material has a wildcard arm, so the compiler names every
//! answer a new material must give. Adding a material touches its own file,
//! this enum, the scene format and the builder.

mod bsdf;
mod checker;
mod coated;
mod conductor;
mod dielectric;
mod diffuse;
mod layered;
mod microfacet;
mod mirror;
mod multiple_scattering;
mod noise;
mod normal_map;
mod phong;
mod scalar_map;
mod soap_film;
mod texture;
mod thickness;

pub use bsdf::{BsdfFlags, BsdfSample, Shading};
pub use checker::Checker;
pub use coated::{Coated, CoatedBase, CoatingLayer, MAX_LAYERS};
pub use conductor::Conductor;
pub use dielectric::{Dielectric, FresnelModel};
pub use diffuse::Diffuse;
pub use layered::{Coat, Layered, LayeredBase, DEFAULT_MAX_DEPTH};
pub use microfacet::{TrowbridgeReitz, SMOOTH_ALPHA};
pub use mirror::Mirror;
pub use noise::{PerlinNoise, MAX_OCTAVES, NOISE_BOUND, NOISE_LIPSCHITZ};
pub use normal_map::{adapt_to_view, NormalMap};
pub use phong::Phong;
pub use scalar_map::{microfacets_at, Roughness, ScalarTexture};
pub use soap_film::SoapFilm;
pub use texture::{ImageTexture, TexCoord, TextureError, Textured, UvTransform, Wrap};
pub use thickness::{
    BaseField, BlackFilm, Swirl, ThicknessError, ThicknessField, BLACK_FILM_THICKNESS_NM,
    BLACK_FILM_THRESHOLD_NM, DRAINAGE_EXPONENT, SWIRL_OCTAVES, SWIRL_WARP,
};

use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::Vec3;

/// Any material newton can render.
#[derive(Clone, Debug, PartialEq)]
pub enum Material {
    /// Lambertian reflector.
    Diffuse(Diffuse),
    /// Phong / Whitted "look" material with k_a, k_d, k_s, k_r, k_t.
    Phong(Phong),
    /// Perfect specular reflector.
    Mirror(Mirror),
    /// Glass-like interface with Fresnel reflection and refraction.
    Dielectric(Dielectric),
    /// Metal: Fresnel reflection with a complex index η + ik.
    Conductor(Conductor),
    /// A free-standing thin film (soap bubble): interference in R and T
    /// (boxed, as its thickness field with noise is the largest material).
    SoapFilm(Box<SoapFilm>),
    /// Thin-film layers on a dielectric or conductor base.
    Coated(Coated),
    /// A dielectric coat over a diffuse or metal base (a random walk).
    Layered(Box<Layered>),
}

/// The split of the light at a specular interface: the weights of the mirror
/// and the transmitted rays at the four wavelengths.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Split {
    /// Weight of the reflected ray (k_r ρ_r, or Fresnel R).
    pub reflect: SampledSpectrum,
    /// Weight of the transmitted ray (k_t ρ_t, or Fresnel T = 1 − R).
    pub transmit: SampledSpectrum,
}

impl Split {
    /// Neither reflection nor transmission.
    pub const NONE: Split = Split {
        reflect: SampledSpectrum::ZERO,
        transmit: SampledSpectrum::ZERO,
    };
}

impl Material {
    /// The weight on the scene's ambient radiance at `tex`, k_a·ρ_d; zero
    /// for materials without an ambient term.
    #[inline]
    pub fn ambient(&self, tex: TexCoord, wl: &SampledWavelengths) -> SampledSpectrum {
        match self {
            Material::Phong(m) => m.ambient(tex, wl),
            Material::Diffuse(_)
            | Material::Mirror(_)
            | Material::Dielectric(_)
            | Material::Conductor(_)
            | Material::SoapFilm(_)
            | Material::Coated(_)
            | Material::Layered(_) => SampledSpectrum::ZERO,
        }
    }

    /// The index of refraction n(λ) of the medium behind the surface, if light
    /// can enter it (a dielectric, or a Phong surface with `kt` and `ior`).
    #[inline]
    pub fn ior(&self, wl: &SampledWavelengths) -> Option<SampledSpectrum> {
        match self {
            Material::Dielectric(m) => Some(m.ior(wl)),
            Material::Coated(m) => m.ior(wl),
            Material::Phong(m) => m.ior(),
            Material::Diffuse(_)
            | Material::Mirror(_)
            | Material::Conductor(_)
            | Material::SoapFilm(_)
            | Material::Layered(_) => None,
        }
    }

    /// True if the material varies with the surface coordinates `uv` (a
    /// checkerboard, an image texture on any colour key, a roughness or
    /// thickness map);
    /// surfaces of other materials need not compute them.
    pub fn uses_uv(&self) -> bool {
        let map = |r: &Option<Roughness>| r.as_ref().is_some_and(Roughness::uses_uv);
        match self {
            Material::Diffuse(m) => m.reflectance.uses_uv(),
            Material::Phong(m) => m.uses_uv(),
            Material::Layered(m) => m.uses_uv(),
            Material::Dielectric(m) => map(&m.roughness),
            Material::Conductor(m) => map(&m.roughness),
            Material::SoapFilm(m) => map(&m.roughness) || m.thickness.uses_uv(),
            Material::Coated(m) => map(&m.roughness) || m.uses_uv(),
            Material::Mirror(m) => m.reflectance.uses_uv(),
        }
    }

    /// True if light can enter a medium behind the surface, i.e. if
    /// [`Material::ior`] is `Some`; it evaluates no index.
    #[inline]
    pub fn has_medium(&self) -> bool {
        match self {
            Material::Dielectric(_) => true,
            Material::Coated(m) => m.is_transmissive(),
            Material::Phong(m) => m.ior.is_some() && m.kt > 0.0,
            Material::Diffuse(_)
            | Material::Mirror(_)
            | Material::Conductor(_)
            | Material::SoapFilm(_)
            | Material::Layered(_) => false,
        }
    }

    /// The absorption coefficient σ_a(λ) (1/m) of the medium behind the surface.
    #[inline]
    pub fn sigma_a(&self, wl: &SampledWavelengths) -> SampledSpectrum {
        match self {
            Material::Dielectric(m) => m.sigma_a(wl),
            Material::Coated(m) => m.sigma_a(wl),
            Material::Diffuse(_)
            | Material::Phong(_)
            | Material::Mirror(_)
            | Material::Conductor(_)
            | Material::SoapFilm(_)
            | Material::Layered(_) => SampledSpectrum::ZERO,
        }
    }

    /// True if light passes through the surface (transmitted rays exist).
    #[inline]
    pub fn is_transmissive(&self) -> bool {
        match self {
            Material::Dielectric(_) | Material::SoapFilm(_) => true,
            Material::Coated(m) => m.is_transmissive(),
            Material::Phong(m) => m.kt > 0.0,
            Material::Diffuse(_)
            | Material::Mirror(_)
            | Material::Conductor(_)
            | Material::Layered(_) => false,
        }
    }

    /// The weights of the mirror and transmitted rays at the interface `at`.
    #[inline]
    pub fn split(&self, at: &Interface, wl: &SampledWavelengths) -> Split {
        match self {
            Material::Diffuse(_) => Split::NONE,
            Material::Phong(m) => m.split(at.tex, at.tir, wl),
            Material::Mirror(m) => m.split(at.tex, wl),
            // A rough interface has no delta component: it is a lobe
            Material::Dielectric(m) if m.roughness.is_some() => Split::NONE,
            Material::Dielectric(m) => m.split(at.cos_theta_i, at.eta_it(), at.tir),
            // A rough metal has no delta component: its reflection is a lobe
            Material::Conductor(m) if m.roughness.is_some() => Split::NONE,
            Material::Conductor(m) => Split {
                reflect: m.reflectance(at.cos_theta_i, at.n_incident, wl),
                transmit: SampledSpectrum::ZERO,
            },
            Material::SoapFilm(m) => m.split(at, wl),
            Material::Coated(m) if m.roughness.is_some() => Split::NONE,
            Material::Coated(m) => m.split(at, wl),
            // A smooth coat's mirror reflection; nothing leaves below
            Material::Layered(m) => m.split(at, wl),
        }
    }

    /// The fraction of light a shadow ray keeps when it crosses this surface
    /// at `at` unbent (the lecture's transparent shadows), before
    /// Beer–Lambert absorption inside: zero for opaque materials. `at.tir` is
    /// ignored: a shadow ray is not bent, so it has no critical angle.
    #[inline]
    pub fn shadow_transmittance(&self, at: &Interface, wl: &SampledWavelengths) -> SampledSpectrum {
        match self {
            Material::Dielectric(m) => m.split(at.cos_theta_i, at.eta_it(), false).transmit,
            Material::Phong(m) if m.kt > 0.0 => m.split(at.tex, false, wl).transmit,
            Material::SoapFilm(m) => m.split(at, wl).transmit,
            Material::Coated(m) => m.split(&Interface { tir: false, ..*at }, wl).transmit,
            Material::Diffuse(_)
            | Material::Phong(_)
            | Material::Mirror(_)
            | Material::Conductor(_)
            | Material::Layered(_) => SampledSpectrum::ZERO,
        }
    }
}

/// What a material needs to know about the interface a ray meets.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interface {
    /// cos θ_i of the ray with the normal on its own side, > 0.
    pub cos_theta_i: f32,
    /// Index of refraction on the side the ray arrives from, per wavelength
    /// (1 outside every object).
    pub n_incident: SampledSpectrum,
    /// Index on the far side: the medium behind a dielectric surface, or
    /// `n_incident` again for a thin sheet that light crosses without
    /// entering a medium.
    pub n_transmitted: SampledSpectrum,
    /// True when the ray arrives on the side the surface normal points to
    /// (from outside a closed object, on the front of a sheet).
    pub from_outside: bool,
    /// True when Snell's law has no transmitted direction for any wavelength
    /// the ray carries (total internal reflection).
    pub tir: bool,
    /// The hit point in the object's own frame (before its `transform`), m.
    pub p_object: Vec3,
    /// The hit's surface coordinates (see [`crate::geometry::Hit::uv`])
    /// and their footprint per pixel, where thickness maps and the colour
    /// textures of `mirror` and `phong` are looked up (zero derivatives
    /// where no footprint is known: the finest level).
    pub tex: TexCoord,
}

impl Interface {
    /// η = n_transmitted / n_incident per wavelength.
    #[inline]
    pub fn eta_it(&self) -> SampledSpectrum {
        SampledSpectrum(self.n_transmitted.0 / self.n_incident.0)
    }
}
