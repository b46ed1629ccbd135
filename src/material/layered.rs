//! `layered`: a dielectric coat over a diffuse or metal base — plastic,
//! lacquer, clear-coated and pearlescent paint — evaluated by a stochastic
//! random walk between the two interfaces, as pbrt-v4's `LayeredBxDF`
//! (Pharr, Jakob & Humphreys 2023, §14.3; after Guo, Hašan & Zhao 2018,
//! "Position-free Monte Carlo simulation for arbitrary layered BSDFs").
//!
//! The coat is a `dielectric` (smooth or rough, of any index) or a `coated`
//! surface on a dielectric base (thin-film layers on the coat, smooth or
//! rough); between it and the base lies the coat's medium, `thickness_um`
//! thick, absorbing by its `sigma_a_per_m` (Beer–Lambert along each
//! segment, exp(−σ_a d / |cos θ|)). The base is a `diffuse` or `conductor`
//! material (smooth or rough), seen from inside the coat: a metal's
//! Fresnel reflectance takes its index relative to the coat's.
//!
//! - `f(wo, wi)` is estimated, unbiased, by `samples` random walks: the
//!   coat's own reflection, then for each walk a refraction into the coat
//!   from wo, bounces between base and coat, and at each bounce off the
//!   base next-event estimation towards a refraction into the coat sampled
//!   from wi (MIS-weighted against the walk's own continuation, pbrt-v4's
//!   `LayeredBxDF::f`). The refraction sampled from wi is the adjoint
//!   direction: its BTDF is f(wi, x)/η² by the generalised reciprocity of
//!   newton's transport (docs/design.md §3).
//! - `sample_f` follows one walk from wo until it leaves through the coat;
//!   its weight is the walk's product of f cos/pdf, exact in expectation.
//!   The density it reports is the stochastic estimate of `pdf` (below), as
//!   MIS needs a density and the walk's own is not known in closed form.
//! - `pdf(wo, wi)` is pbrt-v4's estimate: the coat's reflection, plus one
//!   transmission–reflection–transmission term per walk, mixed with the
//!   uniform density 1/(4π) (weight 0.1) so that it is never 0 where f
//!   is not.
//! - The walks draw their numbers from a generator seeded by wo and wi
//!   (by wo and the sample's numbers in `sample_f`), so that an
//!   evaluation repeats exactly.
//!
//! A smooth coat's own mirror reflection is a delta component (the
//! integrators trace it as the mirror ray, weight R(θo) of the coat); the
//! lobe is what enters the coat, and `sample_f` enters by refraction only.
//!
//! The walk's directions follow the first wavelength's index (the others
//! take their own Fresnel factors along them): exact for a coat of constant
//! index; a lacquer's dispersion (Abbe number ~50) moves its refraction by
//! well under a degree. Russian roulette ends walks whose weight has
//! fallen below 1/4 after three bounces, unbiased; `max_depth` caps a walk
//! at that many interface events (pbrt-v4: 10; newton 64 by default, so that
//! a lossless coat over a white base keeps its light, tests/layered.rs).

use super::bsdf::{BsdfFlags, BsdfSample, Shading};
use super::microfacet::{RoughInterface, TrowbridgeReitz};
use super::multiple_scattering::{conductor_factor, dielectric_factor};
use super::scalar_map::{microfacets_at, Roughness};
use super::{Coated, Conductor, Dielectric, Diffuse, Interface, Split, TexCoord};
use crate::geometry::sampling::{cosine_hemisphere, power_heuristic};
use crate::optics::refract;
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::{Vec2, Vec3, Vec4};
use rand::Rng;
use rand_pcg::Pcg32;
use std::f32::consts::{FRAC_1_PI, PI};

/// The default cap on a walk's interface events.
pub const DEFAULT_MAX_DEPTH: u32 = 64;

/// A coat over a base.
#[derive(Clone, Debug, PartialEq)]
pub struct Layered {
    /// The coat's interface and medium.
    pub coat: Coat,
    /// What the coat covers.
    pub base: LayeredBase,
    /// The coat's thickness, m.
    pub thickness_m: f32,
    /// Random walks per evaluation of f and of the pdf (1 or more).
    pub samples: u32,
    /// The most interface events a walk follows.
    pub max_depth: u32,
}

/// The coat's interface: a dielectric, or a dielectric under thin-film
/// layers (a `coated` material with a dielectric base).
#[derive(Clone, Debug, PartialEq)]
pub enum Coat {
    /// A smooth or rough dielectric.
    Dielectric(Dielectric),
    /// Thin-film layers on the coat (its base the coat's dielectric).
    Filmed(Coated),
}

/// What the coat covers.
#[derive(Clone, Debug, PartialEq)]
pub enum LayeredBase {
    /// A Lambertian base.
    Diffuse(Diffuse),
    /// A smooth or rough metal.
    Conductor(Conductor),
}

/// Which parts of an interface a sample may take (pbrt-v4's
/// `BxDFReflTransFlags`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Only {
    Any,
    Reflection,
    Transmission,
}

/// A direction drawn at one interface of the walk: f (sr⁻¹, a delta's
/// weight over |cos θ| for a specular one) and the pdf (the choice's
/// probability for a specular one).
#[derive(Clone, Copy, Debug)]
struct Step {
    wi: Vec3,
    f: SampledSpectrum,
    pdf: f32,
}

impl Step {
    /// f |cos θi| / pdf.
    #[inline]
    fn weight(&self) -> SampledSpectrum {
        self.f * (self.wi.z.abs() / self.pdf)
    }

    /// True if it crossed the interface (z changed sign).
    #[inline]
    fn crossed(&self, wo: Vec3) -> bool {
        (self.wi.z > 0.0) != (wo.z > 0.0)
    }
}

/// The mirror image of `v` in the interface's plane.
#[inline]
fn flip(v: Vec3) -> Vec3 {
    Vec3::new(v.x, v.y, -v.z)
}

/// One shading point's walk: the layer's frame has z along the surface's
/// normal, the outside above, the base at the bottom.
pub(super) struct Walk<'a> {
    layered: &'a Layered,
    wl: &'a SampledWavelengths,
    tex: TexCoord,
    p_object: Vec3,
    /// Index of the medium outside, per wavelength.
    n_outside: SampledSpectrum,
    /// Index of the coat, per wavelength.
    n_coat: SampledSpectrum,
    /// σ_a of the coat times its thickness.
    optical_depth: SampledSpectrum,
}

impl Layered {
    /// The coat's dielectric (the base of a filmed coat).
    fn dielectric(&self) -> &Dielectric {
        match &self.coat {
            Coat::Dielectric(d) => d,
            Coat::Filmed(c) => match &c.base {
                super::CoatedBase::Dielectric(d) => d,
                // The builder admits only a dielectric base under a coat's films
                super::CoatedBase::Conductor(_) => unreachable!("a filmed coat on a metal"),
            },
        }
    }

    /// The coat's roughness; `None` for a smooth coat.
    pub fn coat_roughness(&self) -> Option<&Roughness> {
        match &self.coat {
            Coat::Dielectric(d) => d.roughness.as_ref(),
            Coat::Filmed(c) => c.roughness.as_ref(),
        }
    }

    /// True if every path through it is specular (a smooth coat over a
    /// smooth metal): a mirror, which the builder refuses.
    pub fn is_delta(&self) -> bool {
        let smooth_base = matches!(&self.base, LayeredBase::Conductor(c) if c.roughness.is_none());
        self.coat_roughness().is_none() && smooth_base
    }

    /// The roughness that shapes the lobe: the coat's, else the base's.
    pub fn microfacets(&self) -> Option<&Roughness> {
        self.coat_roughness().or(match &self.base {
            LayeredBase::Conductor(c) => c.roughness.as_ref(),
            LayeredBase::Diffuse(_) => None,
        })
    }

    /// True if the base's colour, a roughness or a film's thickness varies
    /// with the surface coordinates.
    pub fn uses_uv(&self) -> bool {
        let map = |r: Option<&Roughness>| r.is_some_and(Roughness::uses_uv);
        let base = match &self.base {
            LayeredBase::Diffuse(d) => d.reflectance.uses_uv(),
            LayeredBase::Conductor(c) => map(c.roughness.as_ref()),
        };
        let films = matches!(&self.coat, Coat::Filmed(c) if c.uses_uv());
        base || films || map(self.coat_roughness())
    }

    /// The lobe's weight for the integrators' choice between it and the
    /// smooth coat's mirror ray: what the coat lets in (1 for a rough coat,
    /// whose reflection is part of the lobe).
    pub fn lobe_weight(&self, at: &Shading, wl: &SampledWavelengths) -> f32 {
        if self.coat_roughness().is_some() {
            return 1.0;
        }
        let cos = at.wo.dot(at.n()).max(0.0);
        let n_coat = self.dielectric().ior(wl);
        let s = self.coat_split(true, cos, at.n_incident, n_coat, (at.p_object, at.tex), wl);
        1.0 - s.reflect.average()
    }

    /// f(wo, wi), sr⁻¹, estimated by the walk (zero below the surface).
    pub fn f(&self, at: &Shading, wi: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        let (wo, wi) = (at.frame.to_local(at.wo), at.frame.to_local(wi));
        self.walk(at, wl).f(wo, wi)
    }

    /// The estimated density of [`Self::sample_f`] drawing `wi`.
    pub fn pdf(&self, at: &Shading, wi: Vec3, wl: &SampledWavelengths) -> f32 {
        let (wo, wi) = (at.frame.to_local(at.wo), at.frame.to_local(wi));
        self.walk(at, wl).pdf(wo, wi)
    }

    /// A direction drawn by one walk, with f scaled so that f cos/pdf is
    /// the walk's own weight while the pdf is [`Self::pdf`]'s estimate (for
    /// MIS); `None` where the walk is lost.
    pub fn sample_f(
        &self,
        at: &Shading,
        wl: &SampledWavelengths,
        uc: f32,
        u: Vec2,
    ) -> Option<BsdfSample> {
        let walk = self.walk(at, wl);
        let wo = at.frame.to_local(at.wo);
        if wo.z <= 0.0 {
            return None;
        }
        let (wi, f, walk_pdf) = walk.sample(wo, uc, u)?;
        if wi.z <= 0.0 || walk_pdf.is_nan() || walk_pdf <= 0.0 {
            return None;
        }
        let pdf = walk.pdf(wo, wi);
        Some(BsdfSample {
            wi: at.frame.to_world(wi),
            f: f * (pdf / walk_pdf),
            pdf,
            flags: BsdfFlags::REFLECTION | BsdfFlags::GLOSSY,
        })
    }

    /// The walk at `at`.
    pub(super) fn walk<'a>(&'a self, at: &Shading, wl: &'a SampledWavelengths) -> Walk<'a> {
        let d = self.dielectric();
        Walk {
            layered: self,
            wl,
            tex: at.tex,
            p_object: at.p_object,
            n_outside: at.n_incident,
            n_coat: d.ior(wl),
            optical_depth: d.sigma_a(wl) * self.thickness_m,
        }
    }

    /// The smooth coat's split at cos θ from outside (its mirror ray): no
    /// transmitted ray leaves the surface.
    pub fn split(&self, at: &Interface, wl: &SampledWavelengths) -> Split {
        if self.coat_roughness().is_some() {
            return Split::NONE;
        }
        let n_coat = self.dielectric().ior(wl);
        let point = (at.p_object, at.tex);
        let s = self.coat_split(true, at.cos_theta_i, at.n_incident, n_coat, point, wl);
        Split {
            reflect: s.reflect,
            transmit: SampledSpectrum::ZERO,
        }
    }

    /// The coat's R and T at cos θ from above (outside) or below, at the
    /// object-frame point and surface coordinates `(p_object, tex)` (where
    /// its films' thicknesses are looked up).
    fn coat_split(
        &self,
        from_above: bool,
        cos: f32,
        n_outside: SampledSpectrum,
        n_coat: SampledSpectrum,
        (p_object, tex): (Vec3, TexCoord),
        wl: &SampledWavelengths,
    ) -> Split {
        let (n_i, n_t) = if from_above {
            (n_outside, n_coat)
        } else {
            (n_coat, n_outside)
        };
        let eta = n_t.0.x / n_i.0.x;
        let tir = 1.0 - cos * cos > eta * eta;
        match &self.coat {
            Coat::Dielectric(d) => d.split(cos, SampledSpectrum(n_t.0 / n_i.0), tir),
            Coat::Filmed(c) => c.split(
                &Interface {
                    cos_theta_i: cos,
                    n_incident: n_i,
                    n_transmitted: n_t,
                    from_outside: from_above,
                    tir,
                    p_object,
                    tex,
                },
                wl,
            ),
        }
    }
}

mod walk;

#[cfg(test)]
mod tests;
