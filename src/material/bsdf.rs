//! The material contract: every material's scattering as a BSDF at a ray's
//! wavelengths (pbrt-v4's `BxDF` interface, §9.1; Mitsuba 3's `BSDF`).
//!
//! A material answers, at a [`Shading`] point (the direction `wo` towards
//! the viewer, the shading frame, the surface coordinates and the index of
//! the medium `wo` lies in):
//!
//! - [`Material::flags`]: which components it has ([`BsdfFlags`]): diffuse,
//!   glossy or specular (a delta), reflecting or transmitting;
//! - [`Material::f`]: the BSDF f(wo, wi) of its non-delta lobes, sr⁻¹, as the
//!   diffuse and the glossy part (the Whitted tree scales them by `kd` and
//!   `ks`);
//! - [`Material::sample_f`]: a direction drawn from those lobes, with f, the
//!   weight f·|cos θi|/pdf and the pdf;
//! - [`Material::pdf`]: the density with which `sample_f` draws a direction;
//! - [`Material::split`] (`mod.rs`): the delta components, the weights of the
//!   mirror and the refracted ray (k_r and k_t, or Fresnel's or a thin
//!   film's R and T), which the Whitted tree follows both and the path and
//!   photon tracers choose between in proportion to their weights against
//!   [`Material::lobe_weights`].
//!
//! The lobes: Lambert's (cosine-weighted, pdf cos θ/π); Phong's (Lafortune &
//! Willems 1994, "Using the modified Phong reflectance model for physically
//! based rendering": directions about the mirror direction with pdf
//! (n + 1)/(2π) cos^n α), a material with both picking one in proportion to
//! its weight k·mean(ρ) and reporting the mixture's pdf; and the microfacet
//! lobes of the rough materials (`microfacet.rs`), sampled by their visible
//! normals.
//!
//! Every `match` on [`Material`] here and in `mod.rs` names every variant,
//! so that the compiler lists what a new material must answer.

use super::scalar_map::Roughness;
use super::{Material, TexCoord};
use crate::geometry::sampling::{cone_direction, cosine_hemisphere};
use crate::geometry::Frame;
use crate::optics::reflect;
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// The kinds of scattering a material has (pbrt-v4's `BxDFFlags`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct BsdfFlags(u8);

impl BsdfFlags {
    /// No scattering (a black surface).
    pub const NONE: BsdfFlags = BsdfFlags(0);
    /// Light leaves on the side it arrived from.
    pub const REFLECTION: BsdfFlags = BsdfFlags(1);
    /// Light crosses the surface.
    pub const TRANSMISSION: BsdfFlags = BsdfFlags(2);
    /// A lobe spread over the hemisphere (Lambert).
    pub const DIFFUSE: BsdfFlags = BsdfFlags(4);
    /// A lobe about a preferred direction (Phong, microfacets).
    pub const GLOSSY: BsdfFlags = BsdfFlags(8);
    /// A delta: one direction per wavelength (mirror, refraction).
    pub const SPECULAR: BsdfFlags = BsdfFlags(16);

    /// True if every flag of `other` is set.
    #[inline]
    pub fn contains(self, other: BsdfFlags) -> bool {
        self.0 & other.0 == other.0
    }

    /// True if any flag of `other` is set.
    #[inline]
    pub fn intersects(self, other: BsdfFlags) -> bool {
        self.0 & other.0 != 0
    }

    /// True if the material has a non-delta lobe, which lights illuminate
    /// through shadow rays.
    #[inline]
    pub fn has_lobes(self) -> bool {
        self.intersects(BsdfFlags(Self::DIFFUSE.0 | Self::GLOSSY.0))
    }
}

impl std::ops::BitOr for BsdfFlags {
    type Output = BsdfFlags;
    fn bitor(self, rhs: BsdfFlags) -> BsdfFlags {
        BsdfFlags(self.0 | rhs.0)
    }
}

/// Where a BSDF is evaluated.
#[derive(Clone, Copy, Debug)]
pub struct Shading {
    /// Unit direction towards the viewer.
    pub wo: Vec3,
    /// The shading frame: `frame.n` the unit shading normal on the side of
    /// `wo`, `frame.s` and `frame.t` the tangent and bitangent that
    /// anisotropic roughness is measured along.
    pub frame: Frame,
    /// The surface coordinates (see [`crate::geometry::Hit::uv`]) and
    /// their footprint, for textures.
    pub tex: TexCoord,
    /// The real index of the medium on the side of `wo`, per wavelength (1
    /// outside every object): a metal under water reflects with its index
    /// relative to the water.
    pub n_incident: SampledSpectrum,
    /// The index ratio η = n beyond the surface / n on `wo`'s side, per
    /// wavelength (1 at a thin sheet): what a rough interface refracts by.
    pub eta: SampledSpectrum,
    /// True when `wo` is on the side the surface's normal points to (a thin
    /// film's layers are met in the reverse order from the other side).
    pub from_outside: bool,
    /// The point in the object's own frame (before its `transform`), m:
    /// where film thicknesses are looked up.
    pub p_object: Vec3,
}

impl Shading {
    /// The unit shading normal on the side of `wo`.
    #[inline]
    pub fn n(&self) -> Vec3 {
        self.frame.n
    }

    /// The shading point for a branch that carries only wavelength `lane`:
    /// that wavelength's indices in every lane, so that a rough interface
    /// samples its refraction for it.
    #[inline]
    pub fn lane(self, lane: usize) -> Shading {
        Shading {
            n_incident: SampledSpectrum::splat(self.n_incident.0[lane]),
            eta: SampledSpectrum::splat(self.eta.0[lane]),
            ..self
        }
    }

    /// A shading point with the normal +z in vacuum, seen from `wo`: the
    /// materials' tests evaluate their BSDFs there.
    #[cfg(test)]
    pub(crate) fn about_z(wo: Vec3) -> Shading {
        Shading {
            wo,
            frame: Frame::from_normal(Vec3::Z),
            tex: TexCoord::default(),
            n_incident: SampledSpectrum::ONE,
            eta: SampledSpectrum::ONE,
            from_outside: true,
            p_object: Vec3::ZERO,
        }
    }
}

/// A direction drawn from a material's lobes.
#[derive(Clone, Copy, Debug)]
pub struct BsdfSample {
    /// Unit direction towards the light (the next path segment).
    pub wi: Vec3,
    /// The lobes' f(wo, wi) at `wi`, sr⁻¹.
    pub f: SampledSpectrum,
    /// The mixture's pdf of `wi`, per steradian.
    pub pdf: f32,
    /// Which lobe drew it: diffuse or glossy, reflection or transmission.
    pub flags: BsdfFlags,
}

impl BsdfSample {
    /// The estimator's weight f·|cos θi|/pdf about the shading normal `n`.
    #[inline]
    pub fn weight(&self, n: Vec3) -> SampledSpectrum {
        self.f * (self.wi.dot(n).abs() / self.pdf)
    }
}

impl Material {
    /// The components the material has.
    pub fn flags(&self) -> BsdfFlags {
        let (r, t, s) = (
            BsdfFlags::REFLECTION,
            BsdfFlags::TRANSMISSION,
            BsdfFlags::SPECULAR,
        );
        match self {
            Material::Diffuse(_) => r | BsdfFlags::DIFFUSE,
            Material::Phong(m) => {
                let mut f = BsdfFlags::NONE;
                if m.kd > 0.0 {
                    f = f | r | BsdfFlags::DIFFUSE;
                }
                if m.ks > 0.0 {
                    f = f | r | BsdfFlags::GLOSSY;
                }
                if m.kr > 0.0 {
                    f = f | r | s;
                }
                if m.kt > 0.0 {
                    f = f | t | s;
                }
                f
            }
            Material::Mirror(_) => r | s,
            Material::Dielectric(m) if m.roughness.is_some() => r | t | BsdfFlags::GLOSSY,
            // A rough film reflects by a lobe; it transmits straight on
            Material::SoapFilm(m) if m.roughness.is_some() => r | t | s | BsdfFlags::GLOSSY,
            Material::Dielectric(_) | Material::SoapFilm(_) => r | t | s,
            Material::Conductor(m) => match m.roughness {
                Some(_) => r | BsdfFlags::GLOSSY,
                None => r | s,
            },
            Material::Coated(m) => {
                let lobe = match m.roughness {
                    Some(_) => BsdfFlags::GLOSSY,
                    None => s,
                };
                if m.is_transmissive() {
                    r | t | lobe
                } else {
                    r | lobe
                }
            }
            // The walk's lobe, and a smooth coat's mirror reflection
            Material::Layered(m) => match m.coat_roughness() {
                Some(_) => r | BsdfFlags::GLOSSY,
                None => r | s | BsdfFlags::GLOSSY,
            },
        }
    }

    /// True if the material's glossy lobe is a rough surface's (a
    /// microfacet lobe), whose reflected and transmitted light the Whitted
    /// tree gathers by distribution rays; Phong's lobe is the lecture's
    /// highlight, lit by shadow rays only.
    pub fn is_rough(&self) -> bool {
        self.microfacets().is_some()
    }

    /// The roughness of a rough surface (its microfacet distribution, or
    /// a map of it).
    pub fn microfacets(&self) -> Option<&Roughness> {
        match self {
            Material::Conductor(m) => m.roughness.as_ref(),
            Material::Dielectric(m) => m.roughness.as_ref(),
            Material::Coated(m) => m.roughness.as_ref(),
            Material::Layered(m) => m.microfacets(),
            Material::SoapFilm(m) => m.roughness.as_ref(),
            Material::Diffuse(_) | Material::Phong(_) | Material::Mirror(_) => None,
        }
    }

    /// True if the material's roughness differs along the surface's
    /// tangent and bitangent, so that its shading frame must follow the
    /// surface's tangent ∂p/∂u.
    pub fn is_anisotropic(&self) -> bool {
        self.microfacets().is_some_and(Roughness::is_anisotropic)
    }

    /// The lobes f(wo, wi), as the diffuse and the glossy part (sr⁻¹), for
    /// light from `wi` at `at`: zero when `wo` is below the surface, and
    /// when `wi` is, but for a rough interface's transmission. The caller
    /// multiplies by the incident radiance and |cos θi|, and the Whitted
    /// tree by its `kd` and `ks` scales.
    #[inline]
    pub fn f(
        &self,
        at: &Shading,
        wi: Vec3,
        wl: &SampledWavelengths,
    ) -> (SampledSpectrum, SampledSpectrum) {
        let zero = SampledSpectrum::ZERO;
        let n = at.n();
        if at.wo.dot(n) <= 0.0 {
            return (zero, zero);
        }
        // Only a rough interface's lobe reaches below the surface
        let above = wi.dot(n) > 0.0;
        match self {
            Material::Diffuse(m) if above => (m.eval(at.tex, wl), zero),
            Material::Phong(m) if above => m.eval(at.wo, wi, n, at.tex, wl),
            Material::Conductor(m) if above => (zero, m.f(at, wi, wl)),
            Material::Dielectric(m) => (zero, m.f(at, wi)),
            Material::Coated(m) => (zero, m.f(at, wi, wl)),
            Material::Layered(m) if above => (zero, m.f(at, wi, wl)),
            Material::SoapFilm(m) if above => (zero, m.f(at, wi, wl)),
            Material::Diffuse(_)
            | Material::Phong(_)
            | Material::Conductor(_)
            | Material::Layered(_)
            | Material::Mirror(_)
            | Material::SoapFilm(_) => (zero, zero),
        }
    }

    /// The weights of the diffuse and the glossy lobes (k·mean ρ over the
    /// wavelengths, 1 for a rough surface's): how often each is sampled, and
    /// with their sum, how often the path tracer takes a lobe rather than a
    /// delta component.
    pub fn lobe_weights(&self, at: &Shading, wl: &SampledWavelengths) -> (f32, f32) {
        match self {
            Material::Diffuse(m) => (m.eval(at.tex, wl).average() * PI, 0.0),
            Material::Phong(m) => {
                let d = if m.kd > 0.0 {
                    m.kd * m.diffuse_at(at.tex, wl).average()
                } else {
                    0.0
                };
                let s = if m.ks > 0.0 {
                    m.ks * m.specular.sample(at.tex, wl).average()
                } else {
                    0.0
                };
                (d, s)
            }
            Material::Conductor(m) => (0.0, if m.roughness.is_some() { 1.0 } else { 0.0 }),
            Material::Dielectric(m) => (0.0, if m.roughness.is_some() { 1.0 } else { 0.0 }),
            Material::Coated(m) => (0.0, if m.roughness.is_some() { 1.0 } else { 0.0 }),
            Material::Layered(m) => (0.0, m.lobe_weight(at, wl)),
            Material::SoapFilm(m) => (0.0, m.lobe_weight(at, wl)),
            Material::Mirror(_) => (0.0, 0.0),
        }
    }

    /// The glossy lobe's own density of `wi` (per steradian).
    fn glossy_pdf(&self, at: &Shading, wi: Vec3, wl: &SampledWavelengths) -> f32 {
        match self {
            Material::Phong(m) => {
                let e = m.shininess;
                let cos_alpha = wi.dot(reflect(at.wo, at.n())).max(0.0);
                (e + 1.0) / (2.0 * PI) * cos_alpha.powf(e)
            }
            Material::Conductor(m) => m.pdf(at, wi),
            Material::Dielectric(m) => m.pdf(at, wi),
            Material::Coated(m) => m.pdf(at, wi, wl),
            Material::Layered(m) => m.pdf(at, wi, wl),
            Material::SoapFilm(m) => m.pdf(at, wi),
            Material::Diffuse(_) | Material::Mirror(_) => 0.0,
        }
    }

    /// A direction drawn from the glossy lobe's own density with the
    /// uniform numbers `u_choice` (reflection or transmission) and `u`,
    /// and which of the two it is.
    fn sample_glossy(
        &self,
        at: &Shading,
        wl: &SampledWavelengths,
        u_choice: f32,
        u: Vec2,
    ) -> Option<(Vec3, BsdfFlags)> {
        let r = BsdfFlags::REFLECTION;
        match self {
            Material::Phong(m) => {
                // cos α distributed as cos^e: cos α = u^(1/(e+1))
                let e = m.shininess;
                let local = cone_direction(u.x.powf(1.0 / (e + 1.0)), u.y);
                Some((
                    Frame::from_normal(reflect(at.wo, at.n())).to_world(local),
                    r,
                ))
            }
            Material::Conductor(m) => Some((m.sample(at, u)?, r)),
            Material::Dielectric(m) => m.sample(at, u_choice, u),
            Material::Coated(m) => m.sample(at, wl, u_choice, u),
            // Its walk gives f and the pdf with the direction: `sample_f`
            // draws from it before it comes here
            Material::Layered(_) => None,
            Material::SoapFilm(m) => Some((m.sample(at, u)?, r)),
            Material::Diffuse(_) | Material::Mirror(_) => None,
        }
    }

    /// The lobes' mixture density of direction `wi` (per steradian) given
    /// their weights `(d, s)` ([`Material::lobe_weights`]).
    pub fn pdf(&self, at: &Shading, wi: Vec3, weights: (f32, f32), wl: &SampledWavelengths) -> f32 {
        let (d, s) = weights;
        let total = d + s;
        if total <= 0.0 {
            return 0.0;
        }
        let mut pdf = 0.0;
        if d > 0.0 {
            pdf += d / total * wi.dot(at.n()).max(0.0) * FRAC_1_PI;
        }
        if s > 0.0 {
            pdf += s / total * self.glossy_pdf(at, wi, wl);
        }
        pdf
    }

    /// Draws a direction from the lobes with the uniform numbers `u_lobe`
    /// (which lobe) and `u` (where in it); `None` if the material has no lobe
    /// or the direction falls below the surface (where f = 0).
    pub fn sample_f(
        &self,
        at: &Shading,
        wl: &SampledWavelengths,
        u_lobe: f32,
        u: Vec2,
    ) -> Option<BsdfSample> {
        if let Material::Layered(m) = self {
            // The walk's own weight, which evaluating f and the pdf (both
            // estimates) at its direction would not give
            return m.sample_f(at, wl, u_lobe, u);
        }
        let weights = self.lobe_weights(at, wl);
        let (d, s) = weights;
        if d + s <= 0.0 {
            return None;
        }
        let diffuse = u_lobe * (d + s) < d;
        let (wi, side, kind) = if diffuse {
            let wi = at.frame.to_world(cosine_hemisphere(u));
            (wi, BsdfFlags::REFLECTION, BsdfFlags::DIFFUSE)
        } else {
            // What is left of u_lobe, uniform again, chooses within the lobe
            let u_choice = ((u_lobe * (d + s) - d) / s).clamp(0.0, 1.0);
            let (wi, side) = self.sample_glossy(at, wl, u_choice, u)?;
            (wi, side, BsdfFlags::GLOSSY)
        };
        let below = wi.dot(at.n()) <= 0.0;
        if below != (side == BsdfFlags::TRANSMISSION) {
            return None;
        }
        // A direction whose density rounds to 0 (a refraction at the edge of
        // the microfacets that can make it) carries no estimate
        let pdf = self.pdf(at, wi, weights, wl);
        if pdf.is_nan() || pdf <= 0.0 {
            return None;
        }
        let (f_d, f_s) = self.f(at, wi, wl);
        Some(BsdfSample {
            wi,
            f: f_d + f_s,
            pdf,
            flags: side | kind,
        })
    }
}

#[cfg(test)]
mod tests;
