//! The weight of a camera branch at a wavelength it does not carry.
//!
//! A photon of wavelength λ_p adds to the pixel its radiance times the
//! throughput of the camera branch that gathers it, at λ_p (docs/design.md §2: the
//! photon's wavelength is not rounded to the camera's). The branch's own
//! throughput is known at its four wavelengths only, so every branch keeps a
//! record of how it got where it is: one [`PathNode`] per hit above it, linked
//! from child to parent on the call stack (no allocation). Replaying the
//! record at λ_p re-evaluates each Beer–Lambert segment and each Fresnel (or
//! thin-film, or reflectance) weight with λ_p's indices.
//!
//! The replay is exact for branches whose directions do not depend on the
//! wavelength, i.e. every branch that has not been split by a dispersive
//! refraction (`Branch::lane` is `None`); a split branch gathers at its own
//! wavelength instead (see `caustics`).

use super::media::{medium_ior, medium_sigma_a, Medium};
use crate::material::{Interface, TexCoord};
use crate::scene::Scene;
use crate::spectrum::SampledWavelengths;
use glam::Vec3;

/// One hit of a camera branch and the way its child left it.
#[derive(Clone, Copy, Debug)]
pub struct PathNode<'a> {
    /// The hit before this one, if any.
    pub parent: Option<&'a PathNode<'a>>,
    /// The medium of the segment that reached the hit (`None`: vacuum).
    pub medium: Option<Medium>,
    /// Length of that segment, m.
    pub distance: f32,
    /// The material of the hit (index into [`Scene::materials`]).
    pub material: u32,
    /// The interface seen by the ray: angle, side, object-frame point.
    pub cos_theta_i: f32,
    /// True when the ray arrived on the side the normal points to.
    pub from_outside: bool,
    /// True under total internal reflection.
    pub tir: bool,
    /// The hit point in the object's frame, m.
    pub p_object: Vec3,
    /// The hit's surface coordinates and their footprint.
    pub tex: TexCoord,
    /// The medium whose index is on the side the ray arrived from.
    pub incident: Option<Medium>,
    /// The medium whose index is on the far side.
    pub transmitted: Option<Medium>,
    /// True for the mirror ray, false for the transmitted one.
    pub reflect: bool,
    /// The global scale on the weight (`kr` or `kt`).
    pub scale: f32,
}

/// The throughput of the branch whose last hit is `node`, at `wl` (a
/// [`SampledWavelengths::single`] set), times the Beer–Lambert transmittance
/// of its final segment through `medium` over `distance` (to the hit that
/// gathers). Lane 0 of every factor is used.
pub fn throughput_at(
    scene: &Scene,
    node: Option<&PathNode>,
    medium: Option<Medium>,
    distance: f32,
    wl: &SampledWavelengths,
) -> f32 {
    let mut t = segment(scene, medium, distance, wl);
    let mut next = node;
    while let Some(n) = next {
        if t == 0.0 {
            return 0.0;
        }
        let at = Interface {
            cos_theta_i: n.cos_theta_i,
            n_incident: medium_ior(scene, n.incident, wl),
            n_transmitted: medium_ior(scene, n.transmitted, wl),
            from_outside: n.from_outside,
            tir: n.tir,
            p_object: n.p_object,
            tex: n.tex,
        };
        let split = scene.materials[n.material as usize].split(&at, wl);
        let w = if n.reflect {
            split.reflect
        } else {
            split.transmit
        };
        t *= w.0.x * n.scale * segment(scene, n.medium, n.distance, wl);
        next = n.parent;
    }
    t
}

/// exp(−σ_a(λ) d) through `medium`, lane 0; 1 in vacuum.
#[inline]
fn segment(scene: &Scene, medium: Option<Medium>, distance: f32, wl: &SampledWavelengths) -> f32 {
    if medium.is_none() {
        return 1.0;
    }
    let sigma = medium_sigma_a(scene, medium, wl).0.x;
    if sigma == 0.0 {
        1.0
    } else {
        (-sigma * distance).exp()
    }
}
