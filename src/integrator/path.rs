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

use super::interaction::SurfaceInteraction;
use super::media::{medium_sigma_a, MediumStack};
use super::power_heuristic;
use super::sampler::Sampler;
use super::shadow::unoccluded;
use crate::geometry::Ray;
use crate::material::Shading;
use crate::optics::{beer_transmittance, reflect};
use crate::scene::{Emitter, LightSampler, Scene, Surface};
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::{Vec3, Vec4};

/// The radiance arriving along the camera ray `ray` (starting in `media`),
/// at the wavelengths `wl`, which the path may reduce to its hero.
pub fn path_radiance(
    scene: &Scene,
    ray: Ray,
    media: MediumStack,
    wl: &mut SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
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
        let si = SurfaceInteraction::new(scene, &ray, &hit, material, object, &media, wl);
        beta *= si.segment_transmittance(scene, wl);
        // A rough interface that refracts each wavelength its own way: only
        // the hero goes on (the sampled direction is its own)
        if si.rough_dispersive() && !wl.secondary_terminated() {
            wl.terminate_secondary();
        }

        if depth == scene.settings.max_depth {
            // A shadow ray or a continuation would add a segment too many
            break;
        }

        // What can follow: a lobe, the mirror ray or the refracted ray, in
        // proportion to their weights
        let eta = si.eta_it().0;
        let dispersive = si.interface && eta != Vec4::splat(eta.x) && !wl.secondary_terminated();
        let refracted = si.refracted(eta.x);
        let (_, split) = si.split(refracted.is_none(), wl);
        let sh = si.shading();
        let weights = si.mat.lobe_weights(&sh, wl);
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
                si: &si,
                sh,
                weights,
                lobe_share,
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
            let Some(s) = si
                .mat
                .sample_f(&sh, wl, sampler.next_1d(), sampler.next_2d())
            else {
                break;
            };
            if !si.keeps(s.wi) {
                break;
            }
            let p = s.pdf * lobe_share;
            beta *= s.f * (s.wi.dot(si.n).abs() / p);
            lobe_pdf = Some(p);
            media = si.media_towards(s.wi, media);
            s.wi
        } else if u < w_lobe + w_reflect {
            beta *= split.reflect * (total / w_reflect);
            lobe_pdf = None;
            reflect(si.wo, si.n)
        } else {
            if dispersive {
                // Only the hero refracts along this direction
                wl.terminate_secondary();
            }
            beta *= split.transmit * (total / w_transmit);
            lobe_pdf = None;
            media = si.cross.after;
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
        origin = si.p;
        ray = si.spawn(dir);
    }
    l
}

/// A path vertex as next-event estimation sees it: the surface, and what
/// the lobe sampling's density there needs.
struct Vertex<'a> {
    si: &'a SurfaceInteraction<'a>,
    /// Where the material's BSDF is evaluated.
    sh: Shading,
    weights: (f32, f32),
    /// The probability that the path continues through the lobes.
    lobe_share: f32,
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
        let si = self.si;
        let Some(s) = light.sample_li(si.p, sampler.next_2d(), wl) else {
            return SampledSpectrum::ZERO;
        };
        if !si.lit_from(s.wi) {
            return SampledSpectrum::ZERO;
        }
        let (f_d, f_s) = si.mat.f(&self.sh, s.wi, wl);
        let f = f_d + f_s;
        if f.is_black() || !unoccluded(scene, si.p, si.n_geom, s.wi, s.distance, Some(k), sampler) {
            return SampledSpectrum::ZERO;
        }
        let w = s.pdf.map_or(1.0, |q| {
            power_heuristic(q * selection, self.lobe_share * self.lobe_pdf(s.wi, wl))
        });
        // Through the medium the shadow ray travels in, to the light
        let sigma = si.sigma_a_towards(scene, s.wi, wl);
        let li = s.li * beer_transmittance(sigma, s.distance);
        beta * f * li * (s.wi.dot(si.n).abs() * w / selection)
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
        let si = self.si;
        let (wi, pdf) = scene.background.sample_direction(sampler.next_2d());
        if pdf <= 0.0 || !si.lit_from(wi) {
            return SampledSpectrum::ZERO;
        }
        let (f_d, f_s) = si.mat.f(&self.sh, wi, wl);
        let f = f_d + f_s;
        if f.is_black() || !unoccluded(scene, si.p, si.n_geom, wi, f32::INFINITY, None, sampler) {
            return SampledSpectrum::ZERO;
        }
        // Through the medium the ray arrived in, to infinity
        let sigma = si.sigma_a_towards(scene, wi, wl);
        let le = scene.background.eval(wi, wl) * beer_transmittance(sigma, f32::INFINITY);
        let pdf = pdf * selection;
        let w = power_heuristic(pdf, self.lobe_share * self.lobe_pdf(wi, wl));
        beta * f * le * (wi.dot(si.n).abs() * w / pdf)
    }

    /// The lobes' solid-angle density of `wi`.
    fn lobe_pdf(&self, wi: Vec3, wl: &SampledWavelengths) -> f32 {
        self.si.mat.pdf(&self.sh, wi, self.weights, wl)
    }
}
