//! The Whitted ray tree of one camera sample (Whitted 1980, "An improved
//! illumination model for shaded display"), evaluated at the ray's four
//! wavelengths.
//!
//! At every hit the radiance towards the viewer is the lecture's sum
//!
//! L = k_a·L_ambient + k_d·L_diffuse + k_s·L_specular + k_r·L_reflect + k_t·L_transmit
//!
//! with each k the material's coefficient (Fresnel's R and T for physical
//! materials) times the scene's global scale of the same name
//! (`[render.whitted]`):
//!
//! - L_diffuse and L_specular: one shadow ray to every light; the light's
//!   radiance is weighted by the visibility V_l: 0 behind an opaque occluder, the
//!   product of the interface transmittances and Beer–Lambert attenuations of the
//!   transparent objects crossed otherwise (shadow rays are attenuated, not
//!   bent), or 0 for them too with `shadows = "opaque"`.
//! - L_ambient: the ambient lights' radiance, added where every light has
//!   V_l = 0 (or everywhere with `ambient = "always"`).
//! - L_reflect along D_r = D − 2 (D·N) N and L_transmit along Snell's refracted
//!   direction are traced recursively like camera rays. Where Snell's law has no
//!   solution (total internal reflection) the transmitted weight joins the
//!   reflected ray. New rays start at the hit point moved by ε along ±N to the
//!   side they leave towards (`geometry::offset_origin`).
//! - Inside a medium, everything a segment of length d carries is attenuated by
//!   exp(−σ_a(λ) d) (Beer–Lambert); nested media are tracked by a
//!   [`MediumStack`].
//!
//! A branch is not traced when it would exceed `max_depth` (camera rays have
//! depth 0), when its weight on the pixel falls below `min_throughput`, or
//! when the sample has traced its [`RAY_BUDGET`] of rays (which bounds the
//! tree where neither cut-off does); it then returns the termination
//! radiance: the background in its direction, or the scene's constant
//! `termination` spectrum.
//!
//! Every hit is set up by the step all integrators share
//! ([`super::interaction`]); shadow rays are [`super::shadow`]'s.

use super::camera_path::PathNode;
use super::interaction::SurfaceInteraction;
use super::media::{medium_sigma_a, MediumStack};
use super::power_heuristic;
use super::sampler::Sampler;
use super::shadow;
use crate::geometry::{Hit, Ray};
use crate::material::{Material, Shading};
use crate::optics::gradient::Atmosphere;
use crate::optics::{beer_transmittance, reflect};
use crate::scene::Dispersion;
use crate::scene::{Scene, Surface, WhittedSettings};
use crate::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use glam::{Vec3, Vec4};

/// The most rays one camera sample's tree traces before it stops starting
/// new branches: 2^16 = 65 536. Counted are all the sample's rays (camera,
/// shadow, reflected, transmitted and the chords of curved rays, as in the
/// summary's ray count). The shipped scenes stay far below it: their
/// largest sample traces 243 rays (`dispersive-spheres` at 320×200, 4 spp),
/// and a hall of two facing mirrors traced to `max_depth = 1024` without a
/// cut-off needs 2 049. A tree that branches at every level with no
/// throughput cut-off (nested glass with `min_throughput = 0`) grows as
/// 2^depth and reaches it; then every reflected or transmitted branch that
/// would start later in the sample returns the termination radiance
/// instead of being traced, and [`Sampler::budget_reached`] records it.
/// Raising the budget k-fold would buy such a tree only log₂ k more levels,
/// at k times the cost per sample, so it is not a scene setting.
pub const RAY_BUDGET: u64 = 1 << 16;

/// Where a ray of the tree is and what it carries.
#[derive(Clone, Copy)]
pub struct Branch<'a> {
    /// The ray.
    pub ray: Ray,
    /// Its depth: 0 for camera rays.
    pub depth: u32,
    /// The product of the weights from the camera to this ray.
    pub throughput: SampledSpectrum,
    /// The media the ray travels in.
    pub media: MediumStack,
    /// `Some(i)` once a dispersive refraction has split the ray: the branch
    /// carries only wavelength `i` (its weight is zero at the others) and
    /// refracts with that wavelength's index; it never splits again.
    pub lane: Option<u8>,
    /// The hit the ray left, and the ones before it, to replay the
    /// throughput at other wavelengths ([`super::camera_path`]); `None` for
    /// camera rays and below a rough surface.
    pub path: Option<&'a PathNode<'a>>,
    /// True once the branch or one of its parents left a rough surface by a
    /// distribution ray: its throughput can no longer be replayed at a
    /// photon's wavelength, and later rough hits draw one ray each.
    pub glossy: bool,
    /// For a ray drawn from a rough surface's BSDF: what weighs the light
    /// it finds against the shadow rays that also found it.
    pub mis: Option<Mis>,
}

/// What a distribution ray carries for multiple importance sampling.
#[derive(Clone, Copy, Debug)]
pub struct Mis {
    /// The density of the surface's distribution rays in the ray's
    /// direction: the number drawn times the pdf, per steradian.
    pub bsdf: f32,
    /// The point the ray left.
    pub origin: Vec3,
    /// How many shadow rays that point sent to the background.
    pub env_rays: u32,
}

impl Branch<'_> {
    /// A camera ray starting in `media` (see [`super::media::media_at`]).
    pub fn camera(ray: Ray, media: MediumStack) -> Self {
        Self {
            ray,
            depth: 0,
            throughput: SampledSpectrum::ONE,
            media,
            lane: None,
            path: None,
            glossy: false,
            mis: None,
        }
    }
}

/// The transmitted direction(s) at an interface.
#[derive(Clone, Copy, Debug)]
enum Refraction {
    /// One direction for every wavelength the branch carries (`None`: total
    /// internal reflection): a constant index, a thin sheet, or a branch that
    /// already carries a single wavelength.
    Shared(Option<Vec3>),
    /// A dispersive interface met by a 4-wide branch: each wavelength's own
    /// refracted direction (`None` where it is totally internally reflected).
    PerWavelength([Option<Vec3>; N_WAVELENGTHS]),
}

impl Refraction {
    /// The refraction at `si` of a branch that carries the single
    /// wavelength `lane`, if any, or all four.
    #[inline]
    fn new(si: &SurfaceInteraction, lane: Option<u8>) -> Self {
        let eta = si.eta_it().0;
        if let Some(i) = lane {
            return Refraction::Shared(si.refracted(eta[i as usize]));
        }
        if !si.interface || eta == Vec4::splat(eta.x) {
            return Refraction::Shared(si.refracted(eta.x));
        }
        Refraction::PerWavelength(std::array::from_fn(|i| si.refracted(eta[i])))
    }

    /// True when no wavelength the branch carries is refracted.
    fn total_internal_reflection(&self) -> bool {
        match self {
            Refraction::Shared(d) => d.is_none(),
            Refraction::PerWavelength(d) => d.iter().all(Option::is_none),
        }
    }
}

/// The radiance arriving along the branch's ray.
pub fn radiance(
    scene: &Scene,
    branch: &Branch,
    wl: &SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    if let Some(hole) = &scene.black_hole {
        sampler.rays += 1;
        return super::lensed::radiance(scene, hole, &branch.ray, wl);
    }
    if let Some(air) = &scene.atmosphere {
        if branch.media.top().is_none() {
            return through_air(scene, air, branch, wl, sampler);
        }
    }
    sampler.rays += 1;
    let hit = scene.accel.intersect(&branch.ray, 0.0, f32::INFINITY);
    shade(scene, branch, &branch.ray, hit, wl, sampler)
}

/// The radiance along a branch through an atmosphere: the straight piece
/// that meets the hit, or the one the ray leaves the air along, is shaded
/// as the ray, dimmed by the air's extinction. Kept out of [`radiance`] so
/// that straight rays' stack frames stay small (the tree recurses up to
/// 1024 deep).
#[inline(never)]
fn through_air(
    scene: &Scene,
    air: &Atmosphere,
    branch: &Branch,
    wl: &SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    if air.profile.is_dispersive() && branch.lane.is_none() {
        return per_wavelength(scene, branch, wl, sampler);
    }
    sampler.rays += 1;
    let lane = branch.lane.unwrap_or(0) as usize;
    let path = super::curved::intersect(scene, air, &branch.ray, wl.lambda[lane] as f64);
    let transmittance = (-path.optical_depth).exp() as f32;
    if path.ground {
        return air.ground.sample(wl) * transmittance;
    }
    shade(scene, branch, &path.ray, path.hit, wl, sampler) * transmittance
}

/// Where a ray meets something that sends each wavelength its own way (a
/// dispersive refraction, a dispersive atmosphere), the single-wavelength
/// branches it splits into: each wavelength's lane and the mask that weighs
/// it. `Split` gives one branch per wavelength; `Terminate` (pbrt-v4's
/// rule) only the hero's, carrying 4 times its weight, so the 4-sample
/// estimator stays unbiased over the hero's rotations.
fn single_wavelength_branches(mode: Dispersion) -> impl Iterator<Item = (usize, SampledSpectrum)> {
    let (lanes, scale) = match mode {
        Dispersion::Split => (N_WAVELENGTHS, 1.0),
        Dispersion::Terminate => (1, N_WAVELENGTHS as f32),
    };
    (0..lanes).map(move |i| (i, SampledSpectrum::lane(i) * scale))
}

/// A branch through a dispersive atmosphere, where every wavelength bends
/// its own way: split as at a dispersive refraction
/// ([`single_wavelength_branches`]).
fn per_wavelength(
    scene: &Scene,
    branch: &Branch,
    wl: &SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    each_wavelength(scene, branch, |child| radiance(scene, child, wl, sampler))
}

/// A 4-wide branch's hit on a rough interface that refracts each
/// wavelength its own way: shaded once per single-wavelength branch
/// ([`single_wavelength_branches`]), each sampling its own refraction.
#[inline(never)]
fn per_wavelength_at(
    scene: &Scene,
    branch: &Branch,
    ray: &Ray,
    hit: Hit,
    wl: &SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    each_wavelength(scene, branch, |child| {
        shade(scene, child, ray, Some(hit), wl, sampler)
    })
}

/// The sum over the single-wavelength branches of `branch`
/// ([`single_wavelength_branches`]) of what `trace` finds along each,
/// masked to its wavelength.
#[inline]
fn each_wavelength(
    scene: &Scene,
    branch: &Branch,
    mut trace: impl FnMut(&Branch) -> SampledSpectrum,
) -> SampledSpectrum {
    let mut l = SampledSpectrum::ZERO;
    for (i, mask) in single_wavelength_branches(scene.settings.whitted.dispersion) {
        let child = Branch {
            throughput: branch.throughput * mask,
            lane: Some(i as u8),
            ..*branch
        };
        l += mask * trace(&child);
    }
    l
}

/// The radiance arriving along `ray` (the branch's ray, or the last chord
/// of its curve) that meets `hit`, or nothing.
#[inline(always)]
fn shade(
    scene: &Scene,
    branch: &Branch,
    ray: &Ray,
    hit: Option<Hit>,
    wl: &SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    let Some(hit) = hit else {
        // Leaving the scene inside an absorbing medium, nothing arrives; a
        // distribution ray's background is weighed against the shadow rays
        // that the point it left sent there
        let sigma = medium_sigma_a(scene, branch.media.top(), wl);
        let w = branch.mis.filter(|m| m.env_rays > 0).map_or(1.0, |m| {
            let q = m.env_rays as f32 * scene.background.direction_pdf(ray.dir);
            power_heuristic(m.bsdf, q)
        });
        return scene.background.eval(ray.dir, wl) * (beer_transmittance(sigma, f32::INFINITY) * w);
    };
    let (material, object) = match scene.surfaces[hit.prim as usize] {
        Surface::Emitter(light) => {
            let light = &scene.lights[light as usize];
            let sigma = medium_sigma_a(scene, branch.media.top(), wl);
            // A distribution ray's light, weighed against the shadow ray's
            let w = branch.mis.map_or(1.0, |m| {
                light
                    .pdf_li(m.origin)
                    .map_or(1.0, |q| power_heuristic(m.bsdf, q))
            });
            return light.emitted(wl) * (beer_transmittance(sigma, hit.t) * w);
        }
        Surface::Object { material, object } => (material, object),
    };
    let si = SurfaceInteraction::new(scene, ray, &hit, material, object, &branch.media, wl);
    if branch.lane.is_none() && si.rough_dispersive() {
        return per_wavelength_at(scene, branch, ray, hit, wl, sampler);
    }
    let w = &scene.settings.whitted;
    let segment = si.segment_transmittance(scene, wl);
    let throughput = branch.throughput * segment;

    let mut l = SampledSpectrum::ZERO;

    // Diffuse and specular terms, one shadow ray per light.
    let mut all_blocked = true;
    if si.has_lobes() {
        let sh = match branch.lane {
            Some(i) => si.shading().lane(i as usize),
            None => si.shading(),
        };
        // At a rough surface the distribution rays find the sphere lights
        // too: the two are weighed by the power heuristic
        let rays = glossy_rays(si.mat, branch, w);
        let mut diffuse = SampledSpectrum::ZERO;
        let mut specular = SampledSpectrum::ZERO;
        for (index, light) in scene.lights.iter().enumerate() {
            if light.is_ambient() {
                continue;
            }
            let Some(s) = light.sample_li(si.p, sampler.next_2d(), wl) else {
                continue;
            };
            let ray = ShadowRay {
                wi: s.wi,
                distance: s.distance,
                light: Some(index as u32),
                pdf: s.pdf,
                divisor: 1.0,
            };
            if let Some((f_d, f_s)) = ray.light(scene, &si, &sh, branch, rays, || s.li, wl, sampler)
            {
                all_blocked = false;
                diffuse += f_d;
                specular += f_s;
            }
        }
        let env_rays = env_rays(scene, branch);
        if env_rays > 0 {
            let (f_d, f_s, lit) =
                background_light(scene, &si, &sh, branch, env_rays, rays, wl, sampler);
            diffuse += f_d;
            specular += f_s;
            all_blocked &= !lit;
        }
        l += diffuse * w.kd + specular * w.ks;

        // Caustics: the light that photons brought here through specular
        // surfaces (a rough surface's distribution rays find it themselves)
        if let (Some((pass, sink)), 0) = (sampler.caustics.as_mut(), rays) {
            match (branch.lane, branch.glossy) {
                (None, false) => pass.gather_into(scene, &si, branch.path, sink),
                (Some(i), _) => l += pass.gather_lane(scene, &si, wl, i as usize),
                // Below a rough surface the record cannot be replayed at a
                // photon's wavelength: each lane gathers at its own
                (None, true) => {
                    for i in 0..N_WAVELENGTHS {
                        l += pass.gather_lane(scene, &si, wl, i);
                    }
                }
            }
        }
        if rays > 0 {
            l += distribution_rays(scene, &si, &sh, branch, throughput, rays, wl, sampler);
        }
    }

    // The ambient term, where no light reaches the point.
    if all_blocked || w.ambient_always {
        let ka = si.ambient(wl);
        if !ka.is_black() {
            l += ka * scene.ambient_radiance(wl) * w.ka;
        }
    }

    // Reflected and transmitted rays.
    let refraction = Refraction::new(&si, branch.lane);
    let (at, split) = si.split(refraction.total_internal_reflection(), wl);
    // The record of this hit for the children (see `camera_path`), kept
    // only where a caustic gather may replay it: with caustics on, for
    // branches that carry all their wavelengths
    let keep_record = sampler.caustics.is_some() && branch.lane.is_none() && !branch.glossy;
    let node = |reflect: bool, scale: f32| PathNode {
        parent: branch.path,
        medium: si.medium_before(),
        distance: si.t,
        material: si.material,
        cos_theta_i: at.cos_theta_i,
        from_outside: at.from_outside,
        tir: at.tir,
        p_object: at.p_object,
        tex: at.tex,
        incident: si.cross.incident,
        transmitted: si.cross.transmitted,
        reflect,
        scale,
    };
    if !split.reflect.is_black() {
        // The reflected branch keeps the wavelengths its parent carries.
        let wr = reflect(si.wo, si.n);
        let record = keep_record.then(|| node(true, w.kr));
        let child = Branch {
            ray: si.spawn(wr),
            depth: branch.depth + 1,
            throughput: throughput * split.reflect * w.kr,
            media: branch.media,
            lane: branch.lane,
            path: record.as_ref(),
            glossy: branch.glossy,
            mis: None,
        };
        l += split.reflect * w.kr * trace_or_terminate(scene, &child, wl, sampler);
    }
    if !split.transmit.is_black() {
        let media = si.cross.after;
        let record = keep_record.then(|| node(false, w.kt));
        let mut transmit = |dir: Vec3, weight: SampledSpectrum, lane: Option<u8>| {
            let child = Branch {
                ray: si.spawn(dir),
                depth: branch.depth + 1,
                throughput: throughput * weight,
                media,
                lane,
                path: record.as_ref(),
                glossy: branch.glossy,
                mis: None,
            };
            weight * trace_or_terminate(scene, &child, wl, sampler)
        };
        let weight = split.transmit * w.kt;
        match refraction {
            Refraction::Shared(Some(dir)) => l += transmit(dir, weight, branch.lane),
            Refraction::Shared(None) => {}
            Refraction::PerWavelength(dirs) => {
                // Each wavelength on its own refracted direction; one under
                // total internal reflection has T = 0 and no branch
                for (i, mask) in single_wavelength_branches(w.dispersion) {
                    if let Some(dir) = dirs[i] {
                        l += transmit(dir, weight * mask, Some(i as u8));
                    }
                }
            }
        }
    }
    l * segment
}

/// How many distribution rays (Cook, Porter & Carpenter 1984) a branch
/// draws from the BSDF of `mat`: `glossy_samples` at the first rough
/// surface it meets, one at rough surfaces below that (so a tree of rough
/// surfaces grows no faster than a ray per level), none at other surfaces.
#[inline]
fn glossy_rays(mat: &Material, branch: &Branch, w: &WhittedSettings) -> u32 {
    match (mat.is_rough(), branch.glossy) {
        (false, _) => 0,
        (true, false) => w.glossy_samples,
        (true, true) => 1,
    }
}

/// How many shadow rays a branch sends to the background at a surface
/// with lobes: `env_samples` at the first surface it meets, one below a
/// rough surface (as [`glossy_rays`]), none if the background is black.
#[inline]
fn env_rays(scene: &Scene, branch: &Branch) -> u32 {
    let n = scene.settings.whitted.env_samples;
    match (scene.emitters.background, branch.glossy) {
        (false, _) => 0,
        (true, false) => n,
        (true, true) => n.min(1),
    }
}

/// The background's light at `si` by `env_rays` shadow rays drawn from
/// its importance sampling ([`crate::scene::Background::sample_direction`]):
/// the diffuse and specular sums, each L f |cos θ| V / (n pdf), and whether
/// any ray got through. At a rough surface that also draws `rays`
/// distribution rays, both are weighed by the power heuristic.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn background_light(
    scene: &Scene,
    si: &SurfaceInteraction,
    sh: &Shading,
    branch: &Branch,
    env_rays: u32,
    rays: u32,
    wl: &SampledWavelengths,
    sampler: &mut Sampler,
) -> (SampledSpectrum, SampledSpectrum, bool) {
    let (mut diffuse, mut specular, mut lit) =
        (SampledSpectrum::ZERO, SampledSpectrum::ZERO, false);
    for _ in 0..env_rays {
        let (wi, pdf) = scene.background.sample_direction(sampler.next_2d());
        if pdf <= 0.0 {
            continue;
        }
        let q = env_rays as f32 * pdf;
        let ray = ShadowRay {
            wi,
            distance: f32::INFINITY,
            light: None,
            pdf: Some(q),
            divisor: q,
        };
        let radiance = || scene.background.eval(wi, wl);
        if let Some((f_d, f_s)) = ray.light(scene, si, sh, branch, rays, radiance, wl, sampler) {
            lit = true;
            diffuse += f_d;
            specular += f_s;
        }
    }
    (diffuse, specular, lit)
}

/// A shadow ray from a surface with lobes towards a light or the
/// background.
struct ShadowRay {
    /// Unit direction towards the emitter.
    wi: Vec3,
    /// Distance to it, m (infinite for the background).
    distance: f32,
    /// The light, an index into `Scene::lights` (`None`: the background).
    light: Option<u32>,
    /// The emitter's solid-angle density of `wi` (times the number of
    /// rays drawn), for the power heuristic against the distribution rays;
    /// `None` for a light no distribution ray can meet.
    pdf: Option<f32>,
    /// What the radiance is divided by: 1 for a light (its sample's
    /// radiance is already the estimate), the density for the background.
    divisor: f32,
}

impl ShadowRay {
    /// The diffuse and the specular term, f L |cos θ| V / divisor each,
    /// of the emitter's `radiance` (asked for only where the ray gets
    /// through) at `si`, weighed against `rays` distribution rays by the
    /// power heuristic where there are any; `None` where the emitter is
    /// below the surface (and no rough interface transmits from there) or
    /// the ray is blocked.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn light(
        &self,
        scene: &Scene,
        si: &SurfaceInteraction,
        sh: &Shading,
        branch: &Branch,
        rays: u32,
        radiance: impl FnOnce() -> SampledSpectrum,
        wl: &SampledWavelengths,
        sampler: &mut Sampler,
    ) -> Option<(SampledSpectrum, SampledSpectrum)> {
        let wi = self.wi;
        let cos_theta = wi.dot(si.n);
        let above = cos_theta > 0.0 && wi.dot(si.n_geom) > 0.0;
        if !above && !si.transmits_from(wi) {
            return None;
        }
        let media = si.media_towards(wi, branch.media);
        let v = shadow::transmittance(
            scene,
            si.p,
            si.n_geom,
            wi,
            self.distance,
            self.light,
            &media,
            wl,
            sampler,
        );
        if v.is_black() {
            return None;
        }
        let (f_d, f_s) = si.mat.f(sh, wi, wl);
        let mut li = radiance() * v * (cos_theta.abs() / self.divisor);
        if let (Some(q), true) = (self.pdf, rays > 0) {
            let weights = si.mat.lobe_weights(sh, wl);
            li *= power_heuristic(q, rays as f32 * si.mat.pdf(sh, wi, weights, wl));
        }
        Some((f_d * li, f_s * li))
    }
}

/// The light a rough surface at `si` reflects or transmits from the rest
/// of the scene: `rays` directions drawn from its BSDF at `sh`, each
/// traced as a branch of weight f·|cos θ|/pdf / rays (times the scene's
/// `kr`), which weighs a sphere light it meets against the shadow rays by
/// the power heuristic. Kept out of [`shade`] so that its stack frame stays
/// small.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn distribution_rays(
    scene: &Scene,
    si: &SurfaceInteraction,
    sh: &Shading,
    branch: &Branch,
    throughput: SampledSpectrum,
    rays: u32,
    wl: &SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    let scale = scene.settings.whitted.kr / rays as f32;
    let mut l = SampledSpectrum::ZERO;
    for _ in 0..rays {
        let Some(s) = si
            .mat
            .sample_f(sh, wl, sampler.next_1d(), sampler.next_2d())
        else {
            continue;
        };
        if !si.keeps(s.wi) {
            continue;
        }
        let weight = s.weight(si.n) * scale;
        let child = Branch {
            ray: si.spawn(s.wi),
            depth: branch.depth + 1,
            throughput: throughput * weight,
            media: si.media_towards(s.wi, branch.media),
            lane: branch.lane,
            path: None,
            glossy: true,
            mis: Some(Mis {
                bsdf: rays as f32 * s.pdf,
                origin: si.p,
                env_rays: env_rays(scene, branch),
            }),
        };
        l += weight * trace_or_terminate(scene, &child, wl, sampler);
    }
    l
}

/// Traces `branch` unless it is too deep, carries too little, or the
/// sample has spent its [`RAY_BUDGET`]; then returns the termination
/// radiance in its direction.
#[inline(always)]
fn trace_or_terminate(
    scene: &Scene,
    branch: &Branch,
    wl: &SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    let s = &scene.settings;
    if branch.depth > s.max_depth
        || branch.throughput.max_value() < s.whitted.min_throughput
        || !sampler.within_budget(RAY_BUDGET)
    {
        return match &s.whitted.termination {
            Some(spectrum) => spectrum.sample(wl),
            None => scene.background.eval(branch.ray.dir, wl),
        };
    }
    radiance(scene, branch, wl, sampler)
}
