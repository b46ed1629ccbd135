//! Unidirectional spectral path tracing (Kajiya 1986; pbrt-v4 §13.4
//! `PathIntegrator`, Mitsuba 3's `path`), `integrator = "path"`.
//!
//! A path starts at the camera and at every vertex:
//!
//! - **emission**: a sphere light hit adds its radiance, and an escaping ray
//!   the background's, weighted by multiple importance sampling against the
//!   light sampling that could have found the same direction (Veach 1997,
//!   the power heuristic with β = 2); after a delta event (mirror,
//!   refraction) the weight is 1;
//! - **next-event estimation** on the material's non-delta lobes: one
//!   shadow ray to every light (point, spot, beam and directional lights are
//!   deltas, weight 1; sphere lights are sampled over the cone they subtend)
//!   and one to the background, sampled uniformly over the sphere, both
//!   MIS-weighted against the lobes' pdf;
//! - **continuation**: a lobe (drawn from the material's lobe pdf), the
//!   mirror ray or the refracted ray, chosen in proportion to the lobes'
//!   weight and the mean Fresnel (or thin-film) R and T, the throughput
//!   divided by that choice's probability. A refraction whose index varies
//!   over the path's wavelengths keeps the hero only (pbrt-v4's
//!   `TerminateSecondary`); Beer–Lambert absorbs along every segment.
//! - **termination**: at `max_depth` segments (as Mitsuba's `max_depth`
//!   counts them: 1 sees only emitters) or by Russian roulette after three
//!   bounces, with survival probability max β (at most 0.95).
//!
//! Shadow rays stop at any surface: light through glass is found by paths
//! (as in pbrt-v4 and Mitsuba 3). The ambient lights and the
//! `[render.whitted]` scales and rules are the Whitted tree's and are not
//! used.

use super::media::{crossing, medium_sigma_a, Crossing, MediumStack};
use super::whitted::{facing, shadow_reach, Sampler};
use crate::geometry::sampling::uniform_sphere;
use crate::geometry::{offset_origin, Ray};
use crate::optics::{beer_transmittance, reflect, refract};
use crate::scene::{Scene, Surface};
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::{Vec3, Vec4};
use std::f32::consts::PI;

/// The solid-angle density of the background's next-event estimation
/// (uniform over the sphere).
const BACKGROUND_PDF: f32 = 1.0 / (4.0 * PI);

/// Russian roulette starts after this many bounces.
const ROULETTE_DEPTH: u32 = 3;

/// Veach's power heuristic (β = 2) for a sample of density `a` against a
/// competing strategy of density `b`.
#[inline]
fn power_heuristic(a: f32, b: f32) -> f32 {
    let (a2, b2) = (a * a, b * b);
    if a2 + b2 == 0.0 {
        0.0
    } else {
        a2 / (a2 + b2)
    }
}

/// The radiance arriving along the camera ray `ray` (starting in `media`),
/// at the wavelengths `wl`, which the path may reduce to its hero.
pub fn path_radiance(
    scene: &Scene,
    ray: Ray,
    media: MediumStack,
    wl: &mut SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    let eps = scene.settings.eps_scale;
    let mut l = SampledSpectrum::ZERO;
    let mut beta = SampledSpectrum::ONE;
    let mut ray = ray;
    let mut media = media;
    // The density of the lobe sample that made the current ray (None after a
    // delta event or for the camera ray), and where it left from
    let mut lobe_pdf: Option<f32> = None;
    let mut origin = ray.origin;
    for depth in 1..=scene.settings.max_depth.max(1) {
        sampler.rays += 1;
        let Some(hit) = scene.accel.intersect(&ray, 0.0, f32::INFINITY) else {
            let sigma = medium_sigma_a(scene, media.top(), wl);
            let le = scene.background.eval(ray.dir, wl) * beer_transmittance(sigma, f32::INFINITY);
            let w = lobe_pdf.map_or(1.0, |p| power_heuristic(p, BACKGROUND_PDF));
            l += beta * le * w;
            break;
        };
        let (material, object) = match scene.surfaces[hit.prim as usize] {
            Surface::Emitter(k) => {
                let light = &scene.lights[k as usize];
                let sigma = medium_sigma_a(scene, media.top(), wl);
                let w = match (lobe_pdf, light.pdf_li(origin)) {
                    (Some(p), Some(q)) => power_heuristic(p, q),
                    _ => 1.0,
                };
                l += beta * light.emitted(wl) * beer_transmittance(sigma, hit.t) * w;
                break;
            }
            Surface::Object { material, object } => (material, object),
        };
        let mat = &scene.materials[material as usize];
        let wo = -ray.dir;
        let (entering, n_geom, n) = facing(&hit, wo);
        let interface = mat.has_medium();
        let cross = if interface {
            crossing(scene, &media, object, material, entering, wl)
        } else {
            Crossing::sheet(scene, &media, wl)
        };
        beta *= beer_transmittance(medium_sigma_a(scene, cross.before, wl), hit.t);

        if depth == scene.settings.max_depth {
            // A shadow ray or a continuation would add a segment too many
            break;
        }

        // What can follow: a lobe, the mirror ray or the refracted ray, in
        // proportion to their weights
        let eta = cross.eta_it().0;
        let dispersive = interface && eta != Vec4::splat(eta.x) && !wl.secondary_terminated();
        let refracted = if interface {
            refract(wo, n, eta.x)
        } else {
            Some(ray.dir)
        };
        let at = cross.interface(
            scene,
            object,
            hit.p,
            wo.dot(n),
            entering,
            refracted.is_none(),
        );
        let split = mat.split(&at, wl);
        let weights = mat.lobe_weights(hit.uv, wl);
        let w_lobe = weights.0 + weights.1;
        let w_reflect = split.reflect.average();
        let w_transmit = if refracted.is_some() {
            split.transmit.average()
        } else {
            0.0
        };
        let total = w_lobe + w_reflect + w_transmit;
        if total.is_nan() || total <= 0.0 {
            break;
        }
        // The lobes are drawn with probability w_lobe / total: the density
        // a lobe sample has, for the MIS weights of both strategies
        let lobe_share = w_lobe / total;
        // Next-event estimation on the lobes
        if w_lobe > 0.0 {
            for (k, light) in scene.lights.iter().enumerate() {
                if light.is_ambient() {
                    continue;
                }
                let Some(s) = light.sample_li(hit.p, sampler.next_2d(), wl) else {
                    continue;
                };
                if s.wi.dot(n_geom) <= 0.0 {
                    continue;
                }
                let (f_d, f_s) = mat.direct(wo, s.wi, n, hit.uv, wl);
                let f = f_d + f_s;
                if f.is_black()
                    || !unoccluded(
                        scene,
                        hit.p,
                        n_geom,
                        s.wi,
                        s.distance,
                        Some(k as u32),
                        sampler,
                    )
                {
                    continue;
                }
                let w = s.pdf.map_or(1.0, |q| {
                    power_heuristic(q, lobe_share * mat.lobe_pdf(wo, s.wi, n, weights))
                });
                l += beta * f * s.li * (s.wi.dot(n) * w);
            }
            // The background, as a light at infinity
            let wi = uniform_sphere(sampler.next_2d());
            if wi.dot(n_geom) > 0.0 {
                let (f_d, f_s) = mat.direct(wo, wi, n, hit.uv, wl);
                let f = f_d + f_s;
                if !f.is_black()
                    && unoccluded(scene, hit.p, n_geom, wi, f32::INFINITY, None, sampler)
                {
                    // Through the medium the ray arrived in, to infinity
                    let sigma = medium_sigma_a(scene, cross.before, wl);
                    let le =
                        scene.background.eval(wi, wl) * beer_transmittance(sigma, f32::INFINITY);
                    let w = power_heuristic(
                        BACKGROUND_PDF,
                        lobe_share * mat.lobe_pdf(wo, wi, n, weights),
                    );
                    l += beta * f * le * (wi.dot(n) * w / BACKGROUND_PDF);
                }
            }
        }
        // Continue along one of them
        let u = sampler.next_1d() * total;
        let dir = if u < w_lobe {
            let Some(s) = mat.sample_lobes(wo, n, hit.uv, wl, sampler.next_1d(), sampler.next_2d())
            else {
                break;
            };
            let p = s.pdf * lobe_share;
            beta *= s.f * (s.wi.dot(n) / p);
            lobe_pdf = Some(p);
            s.wi
        } else if u < w_lobe + w_reflect {
            beta *= split.reflect * (total / w_reflect);
            lobe_pdf = None;
            reflect(wo, n)
        } else {
            if dispersive {
                // Only the hero refracts along this direction
                wl.terminate_secondary();
            }
            beta *= split.transmit * (total / w_transmit);
            lobe_pdf = None;
            media = cross.after;
            refracted.unwrap_or(ray.dir)
        };
        if beta.is_black() {
            break;
        }
        // Russian roulette
        if depth > ROULETTE_DEPTH {
            let q = beta.max_value().min(0.95);
            if sampler.next_1d() >= q {
                break;
            }
            beta *= 1.0 / q;
        }
        origin = hit.p;
        ray = Ray::new(offset_origin(hit.p, n_geom, dir, eps), dir);
    }
    l
}

/// Whether a shadow ray from `p` along `wi` reaches `distance` (or, for a
/// sphere light `light`, the light's own surface) without meeting anything:
/// an any-hit query, which stops at the first blocker and computes no
/// normal or texture coordinates.
fn unoccluded(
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
