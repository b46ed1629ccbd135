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
//! by millimetres per metre).

use crate::geometry::{Hit, Ray};
use crate::optics::gradient::{Atmosphere, RayState, Stratification};
use crate::scene::Scene;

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

/// Follows `ray` at wavelength `lambda_nm` through `atmosphere`.
pub fn intersect(scene: &Scene, atmosphere: &Atmosphere, ray: &Ray, lambda_nm: f64) -> CurvedPath {
    let start = RayState {
        p: ray.origin.as_dvec3(),
        dir: ray.dir.as_dvec3(),
    };
    let planet = matches!(atmosphere.shape, Stratification::Spherical { .. });
    let extinct = atmosphere.profile.extinction_per_m(0.0, lambda_nm) > 0.0;
    let mut found = None;
    let mut ground = None;
    let mut optical_depth = 0.0;
    let end = atmosphere.trace(start, lambda_nm, |from: &RayState, to: &RayState| {
        let d = to.p - from.p;
        let length = d.length();
        if length == 0.0 {
            return true;
        }
        if extinct {
            // The midpoint rule per chord: chords are short against the
            // kilometres over which the density changes
            let mid = atmosphere.shape.height(0.5 * (from.p + to.p));
            optical_depth += atmosphere.profile.extinction_per_m(mid, lambda_nm) * length;
        }
        let chord = Ray::new(from.p.as_vec3(), (d / length).as_vec3());
        if let Some(hit) = scene.accel.intersect(&chord, 0.0, length as f32) {
            found = Some((chord, hit));
            return false;
        }
        if planet && atmosphere.shape.height(to.p) <= 0.0 {
            ground = Some(chord);
            return false;
        }
        true
    });
    if let Some((chord, hit)) = found {
        return CurvedPath {
            ray: chord,
            hit: Some(hit),
            ground: false,
            optical_depth,
        };
    }
    if let Some(chord) = ground {
        return CurvedPath {
            ray: chord,
            hit: None,
            ground: true,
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
