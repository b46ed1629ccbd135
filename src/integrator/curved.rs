//! Rays through a scene's `[atmosphere]`: outside objects the ray follows
//! the ray equation ([`crate::optics::gradient`]) as a chain of short
//! straight chords, and each chord is intersected with the scene's BVH, so
//! objects in the air are met where the curved ray meets them. Inside an
//! object (a glass, a medium) rays stay straight.
//!
//! Where the index is the same at every wavelength the chords are shared by
//! the ray's four wavelengths; air's own profile is dispersive, and the
//! Whitted tree then follows each wavelength alone ([`super::whitted`]
//! splits the ray as at a dispersive refraction). Along the way the ray
//! loses light to the profile's extinction (Rayleigh scattering), and over
//! a planet it ends where it meets the surface. Shadow rays stay straight
//! (at the bending of a mirage, a few milliradians, a shadow's edge moves
//! by millimetres per metre) and are dimmed by the same extinction along
//! their straight path ([`shadow_transmittance`]).

use crate::geometry::{Hit, Ray};
use crate::optics::air::rayleigh_cross_section_m2;
use crate::optics::gradient::{Atmosphere, RayState, Stratification};
use crate::scene::Scene;
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::{DVec3, Vec3};

/// Where a curved ray ends.
pub struct CurvedPath {
    /// The straight piece (chord) that met the hit, whose direction is the
    /// ray's direction there; or, with no hit, the straight ray it leaves
    /// on, whose direction is the one to look up the background in.
    pub ray: Ray,
    /// What it met, if anything.
    pub hit: Option<Hit>,
    /// Whether it ended on the planet's surface instead.
    pub ground: bool,
    /// ∫ extinction ds along the curved part, at the ray's wavelength.
    pub optical_depth: f64,
}

/// The most height a step of [`chord_integral`] spans, m: the density
/// changes by e^(±1/8.4) ≈ 13 % over it (the scale height near the ground
/// is 8.4 km), where Simpson's rule is exact to (1/8.4)⁴/180 ≈ 10⁻⁶.
const DENSITY_STEP_M: f64 = 1000.0;

/// ∫ f(height) ds along the straight chord from `a` to `b` by the
/// composite Simpson rule, in steps that span at most [`DENSITY_STEP_M`] of
/// height (an adaptive step of the ray equation can climb tens of
/// kilometres where the ray barely bends). The chord spans the difference
/// of its ends' heights and, over a planet, up to its sagitta L²/8r more
/// (it dips below the ends where it passes the point nearest the centre).
fn chord_integral(shape: &Stratification, a: DVec3, b: DVec3, f: impl Fn(f64) -> f64) -> f64 {
    let length = (b - a).length();
    let (ha, hb) = (shape.height(a), shape.height(b));
    let sagitta = match *shape {
        Stratification::Flat => 0.0,
        Stratification::Spherical { radius, .. } => length * length / (8.0 * radius),
    };
    let half_steps = (((hb - ha).abs() + sagitta) / DENSITY_STEP_M).ceil() as usize;
    let n = 2 * half_steps.clamp(1, 512);
    let step = 1.0 / n as f64;
    let mut sum = f(ha) + f(hb);
    for i in 1..n {
        let weight = if i % 2 == 1 { 4.0 } else { 2.0 };
        sum += weight * f(shape.height(a + (b - a) * (i as f64 * step)));
    }
    sum * step / 3.0 * length
}

/// Follows `ray` at wavelength `lambda_nm` through `atmosphere`.
pub fn intersect(scene: &Scene, atmosphere: &Atmosphere, ray: &Ray, lambda_nm: f64) -> CurvedPath {
    let start = RayState {
        p: ray.origin.as_dvec3(),
        dir: ray.dir.as_dvec3(),
    };
    let planet = matches!(atmosphere.shape, Stratification::Spherical { .. });
    // The chord that ended the curve, and what it met (none: the ground)
    let rayleigh = atmosphere
        .profile
        .scattering_column()
        .map(|column| (rayleigh_cross_section_m2(lambda_nm), column));
    let mut found: Option<(Ray, Option<Hit>)> = None;
    let mut optical_depth = 0.0;
    let end = atmosphere.trace(start, lambda_nm, |from: &RayState, to: &RayState| {
        let d = to.p - from.p;
        let length = d.length();
        if length == 0.0 {
            return true;
        }
        let chord = Ray::new(from.p.as_vec3(), (d / length).as_vec3());
        let hit = scene.accel.intersect(&chord, 0.0, length as f32);
        // The light is dimmed along the chord up to the hit, if any
        if let Some((sigma, column)) = rayleigh {
            let end = hit.map_or(to.p, |h| from.p + d * (h.t as f64 / length));
            optical_depth += sigma
                * chord_integral(&atmosphere.shape, from.p, end, |h| {
                    column.number_density_per_m3(h)
                });
        }
        if hit.is_some() || (planet && atmosphere.shape.height(to.p) <= 0.0) {
            found = Some((chord, hit));
            return false;
        }
        true
    });
    if let Some((chord, hit)) = found {
        return CurvedPath {
            ray: chord,
            ground: hit.is_none(),
            hit,
            optical_depth,
        };
    }
    // Past the atmosphere's top or its length: straight on
    let straight = Ray::new(end.p.as_vec3(), end.dir.as_vec3());
    CurvedPath {
        ray: straight,
        hit: scene.accel.intersect(&straight, 0.0, f32::INFINITY),
        ground: false,
        optical_depth,
    }
}

/// The transmittance of the air along a shadow ray from `p` in the unit
/// direction `wi` to a light `distance` away (∞ for a distant light): the
/// Rayleigh extinction exp(−σ(λ) ∫ N ds) per wavelength, along the straight
/// segment to the light or to where it leaves the air's top (the stretch
/// through the scene's objects counts as air, a few metres against
/// kilometres); 0 where the segment passes through the planet (its light
/// has set). 1 for profiles without extinction.
#[inline(never)]
pub fn shadow_transmittance(
    atmosphere: &Atmosphere,
    p: Vec3,
    wi: Vec3,
    distance: f32,
    wl: &SampledWavelengths,
) -> SampledSpectrum {
    let Some(column) = atmosphere.profile.scattering_column() else {
        return SampledSpectrum::ONE;
    };
    let (a, dir) = (p.as_dvec3(), wi.as_dvec3().normalize());
    let top = atmosphere.top;
    // How far the segment runs through the air
    let through_air = match atmosphere.shape {
        Stratification::Flat if dir.y > 0.0 => ((top - a.y) / dir.y).max(0.0),
        Stratification::Flat => f64::INFINITY,
        Stratification::Spherical { center, radius } => {
            // Blocked by the planet if the line meets its sphere ahead
            let o = a - center;
            let b = o.dot(dir);
            let nearest = o - b * dir;
            if b < 0.0 && nearest.length_squared() < radius * radius {
                let along = -b - (radius * radius - nearest.length_squared()).sqrt();
                if along > 0.0 && along < distance as f64 {
                    return SampledSpectrum::ZERO;
                }
            }
            // Out through the sphere of radius R + top
            let outer = radius + top;
            let c = o.length_squared() - outer * outer;
            (-b + (b * b - c).max(0.0).sqrt()).max(0.0)
        }
    };
    let length = through_air.min(distance as f64).min(atmosphere.max_length);
    if length <= 0.0 {
        return SampledSpectrum::ONE;
    }
    let column_density = chord_integral(&atmosphere.shape, a, a + dir * length, |h| {
        column.number_density_per_m3(h)
    });
    let lambda: [f32; 4] = wl.lambda.into();
    SampledSpectrum(glam::Vec4::from_array(lambda.map(|l| {
        (-rayleigh_cross_section_m2(l as f64) * column_density).exp() as f32
    })))
}
