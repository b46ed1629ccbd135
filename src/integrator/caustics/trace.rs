//! Tracing photons through the specular and rough parts of the scene.

use super::super::interaction::SurfaceInteraction;
use super::{Photon, PhotonSource};
use crate::geometry::{offset_origin, Ray};
use crate::optics::reflect;
use crate::scene::{Scene, Surface};
use crate::spectrum::SampledWavelengths;
use crate::util::hash::mix64;
use glam::Vec2;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;
use rayon::prelude::*;

/// Photons traced with one random sequence, seeded from (scene seed, pass,
/// chunk): the unit of parallel work, so a pass's photons never depend on
/// the number of threads.
pub const PHOTON_CHUNK: u32 = 1024;

/// Distinguishes the photon sequences from the camera's.
const PHOTON_STREAM: u64 = 0x7068_6f74_6f6e_0000;

/// Traces the photons of pass `k` in parallel and returns those stored, in
/// an order that depends only on the scene, its seed and `k`; `buffer` is
/// reused for them.
pub fn photon_pass(
    scene: &Scene,
    source: &PhotonSource,
    k: u32,
    mut buffer: Vec<Photon>,
) -> Vec<Photon> {
    buffer.clear();
    let Some(settings) = scene.settings.caustics else {
        return buffer;
    };
    if source.is_empty() {
        return buffer;
    }
    let n = settings.photons;
    let chunks = n.div_ceil(PHOTON_CHUNK);
    let scale = 1.0 / n as f32;
    let stored: Vec<Vec<Photon>> = (0..chunks)
        .into_par_iter()
        .map(|c| {
            let seed =
                mix64(scene.settings.seed ^ mix64(PHOTON_STREAM ^ ((k as u64) << 32 | c as u64)));
            let mut rng = Pcg32::seed_from_u64(seed);
            let mut out = Vec::new();
            let end = ((c + 1) * PHOTON_CHUNK).min(n);
            for _ in c * PHOTON_CHUNK..end {
                trace_photon(scene, source, scale, &mut rng, &mut out);
            }
            out
        })
        .collect();
    for v in stored {
        buffer.extend_from_slice(&v);
    }
    buffer
}

/// Emits one photon with `scale` times its light's share of the power (1/N
/// for a pass of N photons) and follows it through specular and rough
/// surfaces, pushing onto `out` a copy of it at every diffuse surface it
/// meets after one of them.
pub fn trace_photon(
    scene: &Scene,
    source: &PhotonSource,
    scale: f32,
    rng: &mut Pcg32,
    out: &mut Vec<Photon>,
) {
    let (u_light, u_lambda) = (rng.gen(), rng.gen());
    let (u_pos, u_dir) = (
        Vec2::new(rng.gen(), rng.gen()),
        Vec2::new(rng.gen(), rng.gen()),
    );
    let Some(launch) = source.sample(scene, u_light, u_lambda, u_pos, u_dir) else {
        return;
    };
    let s = &scene.settings;
    let w = &s.whitted;
    let wl = SampledWavelengths::single(launch.lambda_nm);
    let origin = match launch.normal {
        Some(n) => offset_origin(launch.origin, n, launch.dir, s.eps_scale),
        None => launch.origin,
    };
    let mut ray = Ray::new(origin, launch.dir);
    let mut media = launch.media;
    let mut power = launch.power * scale;
    let mut specular = 0;
    while specular <= s.max_depth {
        let Some(hit) = scene.accel.intersect(&ray, 0.0, f32::INFINITY) else {
            return;
        };
        let Surface::Object { material, object } = scene.surfaces[hit.prim as usize] else {
            // Lights absorb what reaches them.
            return;
        };
        let si = SurfaceInteraction::new(scene, &ray, &hit, material, object, &media, &wl);
        // Beer–Lambert absorption on the way, as Russian roulette.
        let sigma = si.sigma_a_before(scene, &wl).0.x;
        if sigma > 0.0 && rng.gen::<f32>() >= (-sigma * si.t).exp() {
            return;
        }
        // Stored where the camera tree gathers: at lobes that are not a
        // rough surface's (whose distribution rays find caustics themselves)
        if specular > 0 && si.has_lobes() && !si.mat.is_rough() {
            out.push(Photon {
                p: si.p,
                wi: si.wo,
                n: si.n_geom,
                lambda_nm: launch.lambda_nm,
                power,
            });
        }
        // A rough surface scatters the photon on by its BSDF, sampled as
        // from the camera, with probability min(weight, 1): newton's BSDFs
        // leave out the 1/η² of radiance at a refraction (docs/design.md §3),
        // so they are pbrt-v4's importance-mode BSDFs, the ones power
        // follows, as T is at a smooth interface
        //
        // A rough surface with a delta part too (a rough film's straight-on
        // ray, a smooth coat's mirror over a rough base) first chooses
        // between the lobe and the deltas by their weights
        let refracted = si.refracted(si.eta_it().0.x);
        let (_, split) = si.split(refracted.is_none(), &wl);
        let rough = si.mat.is_rough().then(|| si.shading());
        let mut lobe = rough.is_some();
        let has_deltas = !(split.reflect.is_black() && split.transmit.is_black());
        if let (Some(sh), true) = (&rough, has_deltas) {
            let (d, g) = si.mat.lobe_weights(sh, &wl);
            let deltas = split.reflect.0.x + refracted.map_or(0.0, |_| split.transmit.0.x);
            let p_lobe = (d + g) / (d + g + deltas);
            lobe = rng.gen::<f32>() < p_lobe;
            power *= if lobe {
                1.0 / p_lobe
            } else {
                1.0 / (1.0 - p_lobe)
            };
        }
        if let (Some(sh), true) = (&rough, lobe) {
            let Some(s) = si
                .mat
                .sample_f(sh, &wl, rng.gen(), Vec2::new(rng.gen(), rng.gen()))
            else {
                return;
            };
            if !si.keeps(s.wi) {
                return;
            }
            let weight = s.weight(si.n).0.x * w.kr;
            let q = weight.min(1.0);
            if q.is_nan() || q <= 0.0 || rng.gen::<f32>() >= q {
                return;
            }
            power *= weight / q;
            media = si.media_towards(s.wi, media);
            ray = si.spawn(s.wi);
            specular += 1;
            continue;
        }
        // The specular parts: reflect or refract, chosen by their weights.
        let r = split.reflect.0.x * w.kr;
        let t = if refracted.is_some() {
            split.transmit.0.x * w.kt
        } else {
            0.0
        };
        let total = r + t;
        if total.is_nan() || total <= 0.0 {
            return;
        }
        // Continue with probability min(total, 1), so that power only grows
        // where the weights sum to more than one
        let q = total.min(1.0);
        if rng.gen::<f32>() >= q {
            return;
        }
        power *= total / q;
        let dir = if rng.gen::<f32>() * total < r {
            reflect(si.wo, si.n)
        } else {
            media = si.cross.after;
            refracted.unwrap_or(ray.dir)
        };
        ray = si.spawn(dir);
        specular += 1;
    }
}
