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
//! - **next-event estimation** on the material's non-delta lobes, to the
//!   emitters (the lights but the ambient ones, and the background unless
//!   it is black): with `[render.path] light_sampler = "all"` one shadow
//!   ray to each of them; with `"uniform"` one to an emitter chosen with
//!   probability 1/n (Mitsuba 3's `path`, pbrt-v4's `UniformLightSampler`),
//!   with `"power"` one chosen in proportion to its power (pbrt-v4's
//!   `PowerLightSampler`), its estimate divided by that probability. Point,
//!   spot, beam and directional lights are deltas, weight 1; sphere lights
//!   are sampled over the cone they subtend and the background uniformly
//!   over the sphere (a sky's sun disc gets half the samples, over its own
//!   cone), both MIS-weighted against the lobes' pdf, with the choice's
//!   probability in the light's density on both sides of the heuristic;
//! - **continuation**: a lobe (drawn from the material's lobe pdf), the
//!   mirror ray or the refracted ray, chosen in proportion to the lobes'
//!   weight and the mean Fresnel (or thin-film) R and T, the throughput
//!   divided by that choice's probability. A refraction whose index varies
//!   over the path's wavelengths keeps the hero only (pbrt-v4's
//!   `TerminateSecondary`); Beer–Lambert absorbs along every segment.
//! - **termination**: at `max_depth` segments (as Mitsuba's `max_depth`
//!   counts them: 1 sees only emitters) or by Russian roulette from the
//!   `rr_depth`-th surface vertex on (Mitsuba's `rr_depth`; newton's default
//!   is 4, Mitsuba's 5), with survival probability max β (at most 0.95).
//!
//! Shadow rays stop at any surface: light through glass is found by paths
//! (as in pbrt-v4 and Mitsuba 3). The ambient lights and the
//! `[render.whitted]` scales and rules are the Whitted tree's and are not
//! used.

use super::media::{crossing, medium_sigma_a, Crossing, Medium, MediumStack};
use super::whitted::{facing, shadow_reach, Sampler};
use crate::geometry::{offset_origin, Ray};
use crate::material::Material;
use crate::optics::{beer_transmittance, reflect, refract};
use crate::scene::{Emitter, LightSampler, Scene, Surface};
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::{Vec2, Vec3, Vec4};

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
    // The probability with which next-event estimation picks an emitter: 1
    // when it samples them all
    let sampling = scene.settings.path.light_sampler;
    let picked = |e: Emitter| scene.emitters.probability(sampling, e);
    for depth in 1..=scene.settings.max_depth.max(1) {
        sampler.rays += 1;
        let Some(hit) = scene.accel.intersect(&ray, 0.0, f32::INFINITY) else {
            let sigma = medium_sigma_a(scene, media.top(), wl);
            let le = scene.background.eval(ray.dir, wl) * beer_transmittance(sigma, f32::INFINITY);
            let w = lobe_pdf.map_or(1.0, |p| {
                let q = scene.background.direction_pdf(ray.dir) * picked(Emitter::Background);
                power_heuristic(p, q)
            });
            l += beta * le * w;
            break;
        };
        let (material, object) = match scene.surfaces[hit.prim as usize] {
            Surface::Emitter(k) => {
                let light = &scene.lights[k as usize];
                let sigma = medium_sigma_a(scene, media.top(), wl);
                let w = match (lobe_pdf, light.pdf_li(origin)) {
                    (Some(p), Some(q)) => power_heuristic(p, q * picked(Emitter::Light(k))),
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
            let vertex = Vertex {
                mat,
                p: hit.p,
                uv: hit.uv,
                wo,
                n,
                n_geom,
                weights,
                lobe_share,
                medium: cross.before,
            };
            if sampling == LightSampler::All {
                for &k in &scene.emitters.lights {
                    l += vertex.light(scene, k, 1.0, beta, wl, sampler);
                }
                if scene.emitters.background {
                    l += vertex.background(scene, 1.0, beta, wl, sampler);
                }
            } else if let Some((e, p)) = scene.emitters.choose(sampling, sampler.next_1d()) {
                // One emitter, picked with probability p
                l += match e {
                    Emitter::Light(k) => vertex.light(scene, k, p, beta, wl, sampler),
                    Emitter::Background => vertex.background(scene, p, beta, wl, sampler),
                };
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
        if depth >= scene.settings.path.rr_depth {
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

/// A path vertex as next-event estimation sees it: the surface, the
/// directions, and what the lobe sampling's density there needs.
struct Vertex<'a> {
    mat: &'a Material,
    p: Vec3,
    uv: Vec2,
    /// Towards where the path came from.
    wo: Vec3,
    /// Shading and geometric normals, on the side of `wo`.
    n: Vec3,
    n_geom: Vec3,
    weights: (f32, f32),
    /// The probability that the path continues through the lobes.
    lobe_share: f32,
    /// The medium the path arrived in, which the shadow rays cross.
    medium: Option<Medium>,
}

impl Vertex<'_> {
    /// The light `k`'s contribution through the lobes to a path of
    /// throughput `beta`, sampled with probability `selection` among the
    /// emitters: one shadow ray, MIS-weighted against the lobes.
    fn light(
        &self,
        scene: &Scene,
        k: u32,
        selection: f32,
        beta: SampledSpectrum,
        wl: &SampledWavelengths,
        sampler: &mut Sampler,
    ) -> SampledSpectrum {
        let light = &scene.lights[k as usize];
        let Some(s) = light.sample_li(self.p, sampler.next_2d(), wl) else {
            return SampledSpectrum::ZERO;
        };
        if s.wi.dot(self.n_geom) <= 0.0 {
            return SampledSpectrum::ZERO;
        }
        let (f_d, f_s) = self.mat.direct(self.wo, s.wi, self.n, self.uv, wl);
        let f = f_d + f_s;
        if f.is_black()
            || !unoccluded(
                scene,
                self.p,
                self.n_geom,
                s.wi,
                s.distance,
                Some(k),
                sampler,
            )
        {
            return SampledSpectrum::ZERO;
        }
        let w = s.pdf.map_or(1.0, |q| {
            power_heuristic(q * selection, self.lobe_share * self.lobe_pdf(s.wi))
        });
        beta * f * s.li * (s.wi.dot(self.n) * w / selection)
    }

    /// The background's contribution to a path of throughput `beta`, as a
    /// light at infinity sampled by
    /// [`crate::scene::Background::sample_direction`], itself chosen with
    /// probability `selection` among the emitters.
    fn background(
        &self,
        scene: &Scene,
        selection: f32,
        beta: SampledSpectrum,
        wl: &SampledWavelengths,
        sampler: &mut Sampler,
    ) -> SampledSpectrum {
        let (wi, pdf) = scene.background.sample_direction(sampler.next_2d());
        if wi.dot(self.n_geom) <= 0.0 {
            return SampledSpectrum::ZERO;
        }
        let (f_d, f_s) = self.mat.direct(self.wo, wi, self.n, self.uv, wl);
        let f = f_d + f_s;
        if f.is_black() || !unoccluded(scene, self.p, self.n_geom, wi, f32::INFINITY, None, sampler)
        {
            return SampledSpectrum::ZERO;
        }
        // Through the medium the ray arrived in, to infinity
        let sigma = medium_sigma_a(scene, self.medium, wl);
        let le = scene.background.eval(wi, wl) * beer_transmittance(sigma, f32::INFINITY);
        let pdf = pdf * selection;
        let w = power_heuristic(pdf, self.lobe_share * self.lobe_pdf(wi));
        beta * f * le * (wi.dot(self.n) * w / pdf)
    }

    /// The lobes' solid-angle density of `wi`.
    fn lobe_pdf(&self, wi: Vec3) -> f32 {
        self.mat.lobe_pdf(self.wo, wi, self.n, self.weights)
    }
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
