//! A Schwarzschild black hole with a thin accretion disk, as a camera sees
//! it: rays from the camera follow null geodesics ([`super::schwarzschild`])
//! in the plane through the hole's centre that holds them, and end in the
//! horizon, on the disk, or at infinity in a bent direction.
//!
//! The camera is a static observer (at rest at its radius r0 > r_s); the
//! directions it sends rays in are angles in its own frame, turned into an
//! orbit's impact parameter by [`super::schwarzschild::from_static_observer`].
//!
//! The disk is geometrically thin and optically thick, in the plane through
//! the centre normal to `axis`, from `inner` (at least the innermost stable
//! circular orbit, 3 r_s) to `outer`; its gas moves on circular geodesic
//! orbits counter-clockwise about `axis` and radiates as a blackbody of
//! temperature T(r) = T_in (r/r_in)^(−q) (the power law of a thin disk far
//! from its inner edge has q = 3/4: Shakura & Sunyaev, A&A 24, 337 (1973);
//! the Novikov–Thorne profile, which falls to zero at the inner edge, is not
//! modelled). With g = ν_obs/ν_emit the radiance per wavelength the camera
//! sees is L_obs(λ) = g⁵ L_emit(gλ) (I_ν/ν³ is invariant along a ray:
//! Misner, Thorne & Wheeler §22.6), and g⁵ B(gλ, T) = B(λ, gT): a
//! blackbody seen through the shift is a blackbody at gT.

use super::schwarzschild::{
    from_static_observer, march, orbiting_emitter_redshift, MarchEnd, OrbitPoint,
};
use crate::spectrum::{planck, SampledSpectrum, SampledWavelengths};
use glam::{DVec3, Vec4};
use std::f64::consts::PI;

/// A thin accretion disk.
#[derive(Clone, Debug, PartialEq)]
pub struct Disk {
    /// Inner radius, scene units (≥ 3 r_s).
    pub inner: f64,
    /// Outer radius, scene units.
    pub outer: f64,
    /// Unit normal of the disk's plane; the gas orbits counter-clockwise
    /// about it.
    pub axis: DVec3,
    /// Temperature at the inner edge, K.
    pub temperature_k: f64,
    /// q in T(r) = T_in (r/r_in)^(−q).
    pub exponent: f64,
    /// Factor that turns Planck's law at T_in into the radiance the scene
    /// asks for at the inner edge: `luminance` / Y(B(·, T_in)).
    pub scale: f64,
}

impl Disk {
    /// The gas temperature at radius `r`, K.
    pub fn temperature(&self, r: f64) -> f64 {
        self.temperature_k * (r / self.inner).powf(-self.exponent)
    }

    /// The spectral radiance seen at `wl` from the disk at radius `r`
    /// through a frequency shift `g` = ν_obs/ν_emit: g⁵ L_emit(gλ), with
    /// L_emit = scale · B(λ, T(r)).
    pub fn radiance(&self, r: f64, g: f64, wl: &SampledWavelengths) -> SampledSpectrum {
        let t = self.temperature(r);
        let g5 = g.powi(5);
        let lambda: [f32; 4] = wl.lambda.into();
        let l = lambda.map(|l| (self.scale * g5 * planck(g * l as f64, t)) as f32);
        SampledSpectrum(Vec4::from_array(l))
    }
}

/// A black hole in the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct BlackHole {
    /// Centre, scene units.
    pub center: DVec3,
    /// Schwarzschild radius r_s = 2GM/c², scene units.
    pub r_s: f64,
    /// The accretion disk, if any.
    pub disk: Option<Disk>,
    /// Whether the disk's light is shifted in frequency (gravitational and
    /// Doppler shift, with the beaming g⁵); `false` shows its rest-frame
    /// colours, for comparison.
    pub shifts: bool,
}

/// Where a ray from the camera ends.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Lensed {
    /// In the horizon: nothing arrives from there.
    Captured,
    /// At infinity, arriving from the opposite of this unit direction (the
    /// direction to look the background up in).
    Escaped(DVec3),
    /// On the disk at radius `r`, its light shifted by `g` = ν_obs/ν_emit.
    Disk {
        /// Radius of the disk point, scene units.
        r: f64,
        /// Frequency ratio, camera over gas (1 with shifts off).
        g: f64,
    },
}

impl BlackHole {
    /// Follows the ray that a static observer at `origin` (outside the
    /// horizon) sends in the unit direction `dir`.
    pub fn trace(&self, origin: DVec3, dir: DVec3) -> Lensed {
        let offset = origin - self.center;
        let r0 = offset.length();
        if r0 <= self.r_s {
            // Inside the horizon (an orthographic view plane can reach it):
            // no static observer, and no light gets out
            return Lensed::Captured;
        }
        let e1 = offset / r0;
        // Split the direction into radial and tangential parts: the
        // tangential one fixes the orbital plane (e1, e2)
        let cos_alpha = dir.dot(e1).clamp(-1.0, 1.0);
        let tangential = dir - cos_alpha * e1;
        let sin_alpha = tangential.length();
        if sin_alpha < 1e-12 {
            // A radial ray: straight in (through the disk's hole, on its
            // axis or in its plane, a set of measure zero) or straight out
            return if cos_alpha < 0.0 {
                Lensed::Captured
            } else {
                Lensed::Escaped(dir)
            };
        }
        let e2 = tangential / sin_alpha;
        let (b, start) = from_static_observer(self.r_s, r0, cos_alpha, sin_alpha);
        let escaped = |phi: f64| Lensed::Escaped(phi.cos() * e1 + phi.sin() * e2);
        let Some(disk) = &self.disk else {
            return match march(self.r_s, start, |_, _| true) {
                MarchEnd::Escaped(phi) => escaped(phi),
                _ => Lensed::Captured,
            };
        };
        let nodes = DiskNodes::new(disk, e1, e2);
        let mut disk_hit = None;
        let end = march(self.r_s, start, |from, to| {
            disk_hit = nodes.crossing(disk, from, to);
            disk_hit.is_none()
        });
        match (end, disk_hit) {
            (MarchEnd::Escaped(phi), _) => escaped(phi),
            (MarchEnd::Stopped, Some(r)) => {
                let g = if self.shifts {
                    // The traced ray's angular momentum is b (e1 × e2); the
                    // light's runs the other way
                    let l_z = -b * e1.cross(e2).dot(disk.axis);
                    // The camera is static at r0: it sees light blueshifted
                    // by 1/√(1 − r_s/r0) relative to infinity
                    orbiting_emitter_redshift(r, self.r_s, l_z) / (1.0 - self.r_s / r0).sqrt()
                } else {
                    1.0
                };
                Lensed::Disk { r, g }
            }
            _ => Lensed::Captured,
        }
    }
}

/// Where an orbital plane (e1, e2) cuts the disk's plane: the orbit's
/// height above the disk is ∝ cos φ (e1·a) + sin φ (e2·a) = A cos(φ − φ_a),
/// whatever u is, so the ray crosses the disk's plane at the nodes
/// φ = φ_a + π/2 + kπ, and only the radius there needs interpolating.
struct DiskNodes {
    /// φ_a + π/2, radians.
    first: f64,
    /// False when the orbital plane is the disk's plane (seen edge-on).
    crosses: bool,
}

impl DiskNodes {
    fn new(disk: &Disk, e1: DVec3, e2: DVec3) -> Self {
        let (c, s) = (e1.dot(disk.axis), e2.dot(disk.axis));
        Self {
            first: s.atan2(c) + 0.5 * PI,
            crosses: c.hypot(s) > 1e-12,
        }
    }

    /// The disk radius where the step from `from` to `to` crosses the disk,
    /// if it does (a step is shorter than π: one node at most).
    fn crossing(&self, disk: &Disk, from: &OrbitPoint, to: &OrbitPoint) -> Option<f64> {
        if !self.crosses {
            return None;
        }
        // The first node after from.phi
        let k = ((from.phi - self.first) / PI).floor() + 1.0;
        let node = self.first + k * PI;
        if node > to.phi {
            return None;
        }
        let u = from.u_at(to, node);
        if u <= 0.0 {
            return None;
        }
        let r = 1.0 / u;
        (disk.inner..=disk.outer).contains(&r).then_some(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::optics::schwarzschild::critical_impact_parameter;

    fn hole(disk: Option<Disk>) -> BlackHole {
        BlackHole {
            center: DVec3::ZERO,
            r_s: 1.0,
            disk,
            shifts: true,
        }
    }

    fn disk() -> Disk {
        Disk {
            inner: 3.0,
            outer: 20.0,
            axis: DVec3::Y,
            temperature_k: 8000.0,
            exponent: 0.75,
            scale: 1.0,
        }
    }

    #[test]
    fn a_shifted_blackbody_is_a_blackbody_at_g_times_t() {
        // g⁵ B(gλ, T) = B(λ, gT): Planck's law is a function of λT times
        // λ⁻⁵ (Wien's displacement law follows from it)
        let d = disk();
        let wl = SampledWavelengths::sample_visible(0.3);
        let r = 5.0;
        for g in [0.6, 1.0, 1.4] {
            let shifted = d.radiance(r, g, &wl);
            let lambda: [f32; 4] = wl.lambda.into();
            for (i, &l) in lambda.iter().enumerate() {
                let expected = planck(l as f64, g * d.temperature(r));
                let got = shifted.0[i] as f64;
                assert!(
                    (got / expected - 1.0).abs() < 1e-5,
                    "g = {g}, λ = {l}: {got} {expected}"
                );
            }
        }
    }

    #[test]
    fn far_rays_are_bent_by_einsteins_angle() {
        // A camera 10⁶ r_s out, a ray passing at b = 1000 r_s: it leaves
        // turned towards the hole by 2 r_s/b within 1 % (the bound;
        // the bending before the camera, ~r_s/r0, is 0.05 % of it)
        let bh = hole(None);
        let origin = DVec3::new(0.0, 0.0, 1e6);
        let b = 1000.0;
        let dir = DVec3::new(b, 0.0, -1e6).normalize();
        let Lensed::Escaped(out) = bh.trace(origin, dir) else {
            panic!();
        };
        // The straight line's direction at infinity is -z; bent, it turns
        // from +x towards -x
        let alpha = (-out.x).atan2(-out.z) + dir.x.atan2(-dir.z);
        assert!((alpha / (2.0 / b) - 1.0).abs() < 0.01, "{alpha}");
    }

    #[test]
    fn the_shadow_edge_is_at_the_critical_impact_parameter() {
        // From far away, rays aimed inside b_c are captured, outside escape
        let bh = hole(None);
        let r0 = 1e4;
        let origin = DVec3::new(0.0, 0.0, r0);
        let b_c = critical_impact_parameter(1.0);
        for (b, captured) in [(b_c * 0.999, true), (b_c * 1.001, false)] {
            let sin_a = b / r0 * (1.0 - 1.0 / r0).sqrt();
            let dir = DVec3::new(sin_a, 0.0, -(1.0 - sin_a * sin_a).sqrt());
            assert_eq!(
                bh.trace(origin, dir) == Lensed::Captured,
                captured,
                "b = {b}"
            );
        }
    }

    #[test]
    fn the_disk_is_met_where_a_straight_ray_would_meet_it_far_out() {
        // Looking straight down at a wide disk from above: the ray crosses
        // the plane close to where the straight line does (bent inwards by
        // about r·(deflection so far), under 1 % of r at r = 150 r_s)
        let mut d = disk();
        d.outer = 1000.0;
        let bh = hole(Some(d));
        let origin = DVec3::new(150.0, 400.0, 0.0);
        match bh.trace(origin, -DVec3::Y) {
            Lensed::Disk { r, g } => {
                assert!((r / 150.0 - 1.0).abs() < 0.01, "{r}");
                // Seen from the axis direction, l_z = 0: g is the orbiting
                // gas's √(1 − 3r_s/2r) over the camera's own √(1 − r_s/r0)
                let expected = (1.0 - 1.5 / r).sqrt() / (1.0 - 1.0 / origin.length()).sqrt();
                assert!((g / expected - 1.0).abs() < 1e-9, "{g} {expected}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_ray_from_inside_the_horizon_sees_nothing() {
        let bh = hole(Some(disk()));
        assert_eq!(
            bh.trace(DVec3::new(0.5, 0.0, 0.0), DVec3::X),
            Lensed::Captured
        );
        assert_eq!(bh.trace(DVec3::ZERO, DVec3::Z), Lensed::Captured);
    }

    #[test]
    fn the_approaching_side_is_blueshifted() {
        // Edge-on from far away: counter-clockwise about +y, the gas on −x
        // moves along +z, towards the camera on +z: g > 1 there, g < 1 on
        // +x, and turning the shifts off gives g = 1
        let mut bh = hole(Some(disk()));
        let origin = DVec3::new(0.0, 0.5, 1000.0);
        let towards = |x: f64| (DVec3::new(x, 0.0, 0.0) - origin).normalize();
        let g_at = |bh: &BlackHole, x: f64| match bh.trace(origin, towards(x)) {
            Lensed::Disk { g, .. } => g,
            other => panic!("{other:?}"),
        };
        assert!(g_at(&bh, -8.0) > 1.1, "{}", g_at(&bh, -8.0));
        assert!(g_at(&bh, 8.0) < 0.9, "{}", g_at(&bh, 8.0));
        bh.shifts = false;
        assert_eq!(g_at(&bh, -8.0), 1.0);
    }
}
