//! Shadow rays: whether, and how much of, a light sampled from a surface
//! point reaches it.
//!
//! - [`unoccluded`]: an any-hit query that any surface blocks (the path
//!   tracer's, as in pbrt-v4 and Mitsuba 3: light through glass is found by
//!   paths);
//! - [`transmittance`]: the Whitted tree's visibility V, which transparent
//!   objects attenuate by their interface transmittance and Beer–Lambert
//!   absorption without bending the ray (the lecture's transparent shadows).

use super::media::{crossing, medium_sigma_a, Crossing, MediumStack};
use super::sampler::Sampler;
use crate::geometry::{offset_origin, Ray};
use crate::optics::beer_transmittance;
use crate::scene::{Light, Scene, Surface};
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::Vec3;

/// The most transparent interfaces a shadow ray crosses before it is taken as
/// blocked.
pub const MAX_SHADOW_CROSSINGS: usize = 32;

/// How far a shadow ray that has `remaining` metres to go to its light
/// looks: a sphere light's surface is itself a primitive, and near its
/// silhouette the sampled distance and the ray's hit are both
/// ill-conditioned, so the ray is traced a little past the sampled point
/// and reaches the light if the first thing it meets is the light itself;
/// other lights have no surface, and only hits short of them count.
#[inline]
pub fn shadow_reach(remaining: f32, sphere_light: bool) -> f32 {
    if sphere_light {
        remaining * (1.0 + 1e-3)
    } else {
        remaining * (1.0 - 1e-4)
    }
}

/// The shadow-ray visibility V of light `light` (`None`: the background,
/// at an infinite `distance`) from the hit at `p` (with the unit geometric
/// normal `n_geom`), reached by a ray in `media`: 1 if
/// the ray reaches the sampled point `distance` away in direction `wi`, 0
/// behind an opaque object, and the transmittance of the transparent objects
/// in between otherwise (interface transmittance times Beer–Lambert,
/// unbent).
///
/// The ray looks as far as [`shadow_reach`] says; a ray towards a sphere
/// light that meets nothing (a grazing one that rounding makes miss) reaches
/// it.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn transmittance(
    scene: &Scene,
    p: Vec3,
    n_geom: Vec3,
    wi: Vec3,
    distance: f32,
    light: Option<u32>,
    media: &MediumStack,
    wl: &SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    let eps = scene.settings.eps_scale;
    let is_sphere = light.is_some_and(|k| matches!(scene.lights[k as usize], Light::Sphere { .. }));
    let target = p + wi * distance;
    let mut origin = offset_origin(p, n_geom, wi, eps);
    let mut media = *media;
    // Through an air atmosphere the light is dimmed on its way
    let mut v = match &scene.atmosphere {
        Some(air) if media.top().is_none() => {
            super::curved::shadow_transmittance(air, p, wi, distance, wl)
        }
        _ => SampledSpectrum::ONE,
    };
    if v.is_black() {
        return v;
    }
    for _ in 0..MAX_SHADOW_CROSSINGS {
        let remaining = if distance.is_finite() {
            (target - origin).dot(wi)
        } else {
            f32::INFINITY
        };
        let t_max = shadow_reach(remaining, is_sphere);
        let ray = Ray::new(origin, wi);
        sampler.rays += 1;
        let Some(h) = scene.accel.intersect(&ray, 0.0, t_max) else {
            let sigma = medium_sigma_a(scene, media.top(), wl);
            return v * beer_transmittance(sigma, remaining);
        };
        let (material, object) = match scene.surfaces[h.prim as usize] {
            Surface::Emitter(l) if Some(l) == light => {
                let sigma = medium_sigma_a(scene, media.top(), wl);
                return v * beer_transmittance(sigma, h.t);
            }
            Surface::Emitter(_) => return SampledSpectrum::ZERO,
            Surface::Object { material, object } => (material, object),
        };
        let mat = &scene.materials[material as usize];
        // With caustics on, light through transparent objects is the photons'
        if scene.settings.whitted.opaque_shadows
            || scene.settings.caustics.is_some()
            || !mat.is_transmissive()
        {
            return SampledSpectrum::ZERO;
        }
        // An interface into (or out of) a medium, or a thin transmitting
        // sheet, crossed unbent: only the geometric normal matters
        let entering = h.n_geom.dot(wi) < 0.0;
        let c = if mat.has_medium() {
            crossing(scene, &media, object, material, entering, wl)
        } else {
            Crossing::sheet(scene, &media, wl)
        };
        v *= beer_transmittance(medium_sigma_a(scene, c.before, wl), h.t);
        let cos = h.n_geom.dot(wi).abs();
        let at = c.interface(scene, object, (h.p, h.uv), cos, entering, false);
        v *= mat.shadow_transmittance(&at, wl);
        media = c.after;
        if v.is_black() {
            return v;
        }
        origin = offset_origin(h.p, h.n_geom, wi, eps);
    }
    SampledSpectrum::ZERO
}

/// Whether a shadow ray from the hit at `p` (with the unit geometric normal
/// `n_geom`) along `wi` reaches `distance` (or, for a sphere light `light`,
/// the light's own surface) without meeting anything: an any-hit query,
/// which stops at the first blocker and computes no normal or texture
/// coordinates.
#[inline]
pub fn unoccluded(
    scene: &Scene,
    p: Vec3,
    n_geom: Vec3,
    wi: Vec3,
    distance: f32,
    light: Option<u32>,
    sampler: &mut Sampler,
) -> bool {
    let origin = offset_origin(p, n_geom, wi, scene.settings.eps_scale);
    let surface = light.and_then(|k| scene.light_primitives[k as usize]);
    let remaining = if distance.is_finite() {
        (p + wi * distance - origin).dot(wi)
    } else {
        f32::INFINITY
    };
    let t_max = shadow_reach(remaining, surface.is_some());
    sampler.rays += 1;
    !scene
        .accel
        .occluded_except(&Ray::new(origin, wi), 0.0, t_max, surface)
}
