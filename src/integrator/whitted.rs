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
//! depth 0) or when its weight on the pixel falls below `min_throughput`; it
//! then returns the termination radiance: the background in its direction, or
//! the scene's constant `termination` spectrum.

use super::camera_path::PathNode;
use super::caustics::{CausticPass, CausticSink, GatherPoint};
use super::media::{crossing, medium_sigma_a, Crossing, MediumStack};
use crate::geometry::{offset_origin, Hit, Ray};
use crate::optics::gradient::Atmosphere;
use crate::optics::{beer_transmittance, reflect, refract};
use crate::scene::Dispersion;
use crate::scene::{Light, Scene, Surface};
use crate::spectrum::{SampledSpectrum, SampledWavelengths, N_WAVELENGTHS};
use glam::{Vec2, Vec3, Vec4};
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg32;

/// The most transparent interfaces a shadow ray crosses before it is taken as
/// blocked.
pub const MAX_SHADOW_CROSSINGS: usize = 32;

/// The random numbers and ray count of one pixel's samples, and, with
/// caustics on, the pass's photon map and where its photons' light goes.
pub struct Sampler<'a> {
    rng: Pcg32,
    /// Rays traced so far (camera, shadow, reflected and transmitted).
    pub rays: u64,
    /// The caustic pass the camera tree gathers from, and the sample's sink
    /// for photons added at their own wavelengths.
    pub caustics: Option<(&'a CausticPass, &'a mut CausticSink)>,
}

impl Sampler<'_> {
    /// A sequence seeded with `seed`.
    pub fn new(seed: u64) -> Self {
        Self::resume(Pcg32::seed_from_u64(seed))
    }

    /// The sequence `rng`, continued.
    pub fn resume(rng: Pcg32) -> Self {
        Self {
            rng,
            rays: 0,
            caustics: None,
        }
    }

    /// The random sequence, to be resumed later.
    pub fn into_rng(self) -> Pcg32 {
        self.rng
    }

    /// A uniform number in [0, 1).
    #[inline]
    pub fn next_1d(&mut self) -> f32 {
        self.rng.gen()
    }

    /// Two uniform numbers in [0, 1).
    #[inline]
    pub fn next_2d(&mut self) -> Vec2 {
        Vec2::new(self.rng.gen(), self.rng.gen())
    }
}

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
    /// camera rays.
    pub path: Option<&'a PathNode<'a>>,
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
        }
    }
}

/// The side a ray arriving from `wo` (unit, towards where it came from) meets
/// a surface at `hit` on: true if it is the side the geometric normal points
/// to, then the geometric and shading normals turned towards `wo` (the
/// shading normal falls back to the geometric one where it faces away).
#[inline]
pub fn facing(hit: &Hit, wo: Vec3) -> (bool, Vec3, Vec3) {
    let entering = hit.n_geom.dot(wo) > 0.0;
    let flip = if entering { 1.0 } else { -1.0 };
    let n_geom = hit.n_geom * flip;
    let mut n = hit.n_shading * flip;
    if n.dot(wo) <= 0.0 {
        n = n_geom;
    }
    (entering, n_geom, n)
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
    /// The refraction of `wo` about `n` with η = `eta_it` per wavelength;
    /// `interface` is false for a thin transmitting sheet (straight on along
    /// `dir`), and `lane` the single wavelength the branch carries, if any.
    fn new(
        wo: Vec3,
        n: Vec3,
        dir: Vec3,
        eta_it: SampledSpectrum,
        interface: bool,
        lane: Option<u8>,
    ) -> Self {
        if !interface {
            return Refraction::Shared(Some(dir));
        }
        if let Some(i) = lane {
            return Refraction::Shared(refract(wo, n, eta_it.0[i as usize]));
        }
        let eta = eta_it.0;
        if eta == Vec4::splat(eta.x) {
            return Refraction::Shared(refract(wo, n, eta.x));
        }
        Refraction::PerWavelength(std::array::from_fn(|i| refract(wo, n, eta[i])))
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
    let mut l = SampledSpectrum::ZERO;
    for (i, mask) in single_wavelength_branches(scene.settings.whitted.dispersion) {
        let child = Branch {
            throughput: branch.throughput * mask,
            lane: Some(i as u8),
            ..*branch
        };
        l += mask * radiance(scene, &child, wl, sampler);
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
        // Leaving the scene inside an absorbing medium, nothing arrives.
        let sigma = medium_sigma_a(scene, branch.media.top(), wl);
        return scene.background.eval(ray.dir, wl) * beer_transmittance(sigma, f32::INFINITY);
    };
    let (material, object) = match scene.surfaces[hit.prim as usize] {
        Surface::Emitter(l) => {
            let sigma = medium_sigma_a(scene, branch.media.top(), wl);
            return scene.lights[l as usize].emitted(wl) * beer_transmittance(sigma, hit.t);
        }
        Surface::Object { material, object } => (material, object),
    };
    let mat = &scene.materials[material as usize];
    let w = &scene.settings.whitted;
    let eps = scene.settings.eps_scale;

    // Turn the normals to the side the ray arrived from.
    let wo = -ray.dir;
    let (entering, n_geom, n) = facing(&hit, wo);

    // The medium this segment crossed, and the interface to the next one (a
    // surface without a medium behind it is a thin sheet).
    let interface = mat.has_medium();
    let cross = if interface {
        crossing(scene, &branch.media, object, material, entering, wl)
    } else {
        Crossing::sheet(scene, &branch.media, wl)
    };
    let segment = beer_transmittance(medium_sigma_a(scene, cross.before, wl), hit.t);
    let throughput = branch.throughput * segment;

    let mut l = SampledSpectrum::ZERO;

    // Diffuse and specular terms, one shadow ray per light.
    let mut all_blocked = true;
    if mat.has_direct() {
        let mut diffuse = SampledSpectrum::ZERO;
        let mut specular = SampledSpectrum::ZERO;
        for (index, light) in scene.lights.iter().enumerate() {
            if light.is_ambient() {
                continue;
            }
            let Some(s) = light.sample_li(hit.p, sampler.next_2d(), wl) else {
                continue;
            };
            let cos_theta = s.wi.dot(n);
            if cos_theta <= 0.0 || s.wi.dot(n_geom) <= 0.0 {
                continue;
            }
            let v = visibility(
                scene,
                &hit,
                n_geom,
                s.wi,
                s.distance,
                index as u32,
                branch,
                wl,
                sampler,
            );
            if v.is_black() {
                continue;
            }
            all_blocked = false;
            let (f_d, f_s) = mat.direct(wo, s.wi, n, hit.uv, wl);
            let li = s.li * v * cos_theta;
            diffuse += f_d * li;
            specular += f_s * li;
        }
        l += diffuse * w.kd + specular * w.ks;

        // Caustics: the light that photons brought here through specular
        // surfaces
        if let Some((pass, sink)) = sampler.caustics.as_mut() {
            let g = GatherPoint {
                hit: &hit,
                material: mat,
                wo,
                n,
                n_geom,
                kd: w.kd,
                ks: w.ks,
            };
            match branch.lane {
                None => pass.gather_into(scene, &g, branch.path, cross.before, hit.t, sink),
                Some(i) => l += pass.gather_lane(&g, wl, i as usize),
            }
        }
    }

    // The ambient term, where no light reaches the point.
    if all_blocked || w.ambient_always {
        let ka = mat.ambient(hit.uv, wl);
        if !ka.is_black() {
            l += ka * scene.ambient_radiance(wl) * w.ka;
        }
    }

    // Reflected and transmitted rays.
    let refraction = Refraction::new(wo, n, ray.dir, cross.eta_it(), interface, branch.lane);
    let at = cross.interface(
        scene,
        object,
        hit.p,
        wo.dot(n),
        entering,
        refraction.total_internal_reflection(),
    );
    let split = mat.split(&at, wl);
    // The record of this hit for the children (see `camera_path`), kept
    // only where a caustic gather may replay it: with caustics on, for
    // branches that carry all their wavelengths
    let keep_record = sampler.caustics.is_some() && branch.lane.is_none();
    let node = |reflect: bool, scale: f32| PathNode {
        parent: branch.path,
        medium: cross.before,
        distance: hit.t,
        material,
        cos_theta_i: at.cos_theta_i,
        from_outside: at.from_outside,
        tir: at.tir,
        p_object: at.p_object,
        incident: cross.incident,
        transmitted: cross.transmitted,
        reflect,
        scale,
    };
    if !split.reflect.is_black() {
        // The reflected branch keeps the wavelengths its parent carries.
        let wr = reflect(wo, n);
        let record = keep_record.then(|| node(true, w.kr));
        let child = Branch {
            ray: Ray::new(offset_origin(hit.p, n_geom, wr, eps), wr),
            depth: branch.depth + 1,
            throughput: throughput * split.reflect * w.kr,
            media: branch.media,
            lane: branch.lane,
            path: record.as_ref(),
        };
        l += split.reflect * w.kr * trace_or_terminate(scene, &child, wl, sampler);
    }
    if !split.transmit.is_black() {
        let media = cross.after;
        let record = keep_record.then(|| node(false, w.kt));
        let mut transmit = |dir: Vec3, weight: SampledSpectrum, lane: Option<u8>| {
            let child = Branch {
                ray: Ray::new(offset_origin(hit.p, n_geom, dir, eps), dir),
                depth: branch.depth + 1,
                throughput: throughput * weight,
                media,
                lane,
                path: record.as_ref(),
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

/// Traces `branch` unless it is too deep or carries too little; then returns
/// the termination radiance in its direction.
fn trace_or_terminate(
    scene: &Scene,
    branch: &Branch,
    wl: &SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    let s = &scene.settings;
    if branch.depth > s.max_depth || branch.throughput.max_value() < s.whitted.min_throughput {
        return match &s.whitted.termination {
            Some(spectrum) => spectrum.sample(wl),
            None => scene.background.eval(branch.ray.dir, wl),
        };
    }
    radiance(scene, branch, wl, sampler)
}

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

/// The shadow-ray visibility V of light `light` from the hit: 1 if the ray
/// reaches the sampled point `distance` away in direction `wi`, 0 behind an
/// opaque object, and the transmittance of the transparent objects in between
/// otherwise (interface transmittance times Beer–Lambert, unbent).
///
/// The ray looks as far as [`shadow_reach`] says; a ray towards a sphere
/// light that meets nothing (a grazing one that rounding makes miss) reaches
/// it.
#[allow(clippy::too_many_arguments)]
fn visibility(
    scene: &Scene,
    hit: &Hit,
    n_geom: Vec3,
    wi: Vec3,
    distance: f32,
    light: u32,
    branch: &Branch,
    wl: &SampledWavelengths,
    sampler: &mut Sampler,
) -> SampledSpectrum {
    let eps = scene.settings.eps_scale;
    let is_sphere = matches!(scene.lights[light as usize], Light::Sphere { .. });
    let target = hit.p + wi * distance;
    let mut origin = offset_origin(hit.p, n_geom, wi, eps);
    let mut media = branch.media;
    // Through an air atmosphere the light is dimmed on its way
    let mut v = match &scene.atmosphere {
        Some(air) if media.top().is_none() => {
            super::curved::shadow_transmittance(air, hit.p, wi, distance, wl)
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
            Surface::Emitter(l) if l == light => {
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
        // An interface into (or out of) a medium, or a thin transmitting sheet
        let entering = h.n_geom.dot(wi) < 0.0;
        let c = if mat.has_medium() {
            crossing(scene, &media, object, material, entering, wl)
        } else {
            Crossing::sheet(scene, &media, wl)
        };
        v *= beer_transmittance(medium_sigma_a(scene, c.before, wl), h.t);
        let at = c.interface(scene, object, h.p, h.n_geom.dot(wi).abs(), entering, false);
        v *= mat.shadow_transmittance(&at, wl);
        media = c.after;
        if v.is_black() {
            return v;
        }
        origin = offset_origin(h.p, h.n_geom, wi, eps);
    }
    SampledSpectrum::ZERO
}
