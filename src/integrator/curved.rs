//! Rays through a scene's `[atmosphere]`: outside objects the ray follows
//! the ray equation ([`crate::optics::gradient`]) as a chain of short
//! straight chords, and each chord is intersected with the scene's BVH, so
//! objects in the air are met where the curved ray meets them. Inside an
//! object (a glass, a medium) rays stay straight.
//!
//! The index here is the same at every wavelength: the chords are shared by
//! the ray's four wavelengths. Shadow rays stay straight (at the bending of
//! a mirage, a few milliradians, a shadow's edge moves by millimetres per
//! metre).

use crate::geometry::{Hit, Ray};
use crate::optics::gradient::{Atmosphere, RayState};
use crate::scene::Scene;

/// The first hit along `ray`'s curved path through `atmosphere`, with the
/// straight piece (chord) that met it, whose direction is the ray's
/// direction at the hit; or, if it meets nothing, `None` with the straight
/// ray it leaves on, whose direction is the one to look up the background
/// in.
pub fn intersect(scene: &Scene, atmosphere: &Atmosphere, ray: &Ray) -> (Ray, Option<Hit>) {
    let start = RayState {
        p: ray.origin.as_dvec3(),
        dir: ray.dir.as_dvec3(),
    };
    let mut found = None;
    let end = atmosphere.trace(start, |from, to| {
        let d = to.p - from.p;
        let length = d.length();
        if length == 0.0 {
            return true;
        }
        let chord = Ray::new(from.p.as_vec3(), (d / length).as_vec3());
        match scene.accel.intersect(&chord, 0.0, length as f32) {
            Some(hit) => {
                found = Some((chord, hit));
                false
            }
            None => true,
        }
    });
    if let Some((chord, hit)) = found {
        return (chord, Some(hit));
    }
    // Past the atmosphere's top or its length: straight on
    let straight = Ray::new(end.p.as_vec3(), end.dir.as_vec3());
    (
        straight,
        scene.accel.intersect(&straight, 0.0, f32::INFINITY),
    )
}
