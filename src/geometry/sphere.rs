//! Spheres, and ellipsoids as spheres under a non-uniform transform.
//!
//! The shape is stored as the unit sphere with an object-to-world map
//! `M = xf · T(center) · S(radius)`. A world ray is taken to object space
//! without renormalising its direction, so `t` is the same in both spaces
//! (pbrt-v4 §6.1.3); the normal at object point `p` is `p` itself, carried to
//! world space by `(M⁻¹)ᵀ`, which is what makes ellipsoid normals correct.
//!
//! The quadratic `a t² + 2 b' t + c = 0` (with `a = d·d`, `b' = o·d`,
//! `c = o·o − 1`) is solved in the form of Haines, Günther & Akenine-Möller,
//! "Precision Improvements for Ray/Sphere Intersection", Ray Tracing Gems
//! ch. 7, 2019 (also pbrt-v4 §6.8.4): the discriminant is computed as
//! `b'² − a c = a (1 − |o − (b'/a) d|²)`, which avoids cancellation for far
//! and small spheres, and the roots as `q / a` and `c / q` with
//! `q = −(b' + sign(b') √disc)`, which avoids cancellation between `−b'` and
//! `√disc`.

use std::f32::consts::{PI, TAU};

use glam::{Vec2, Vec3};

use super::{Aabb, GeometryError, Hit, Ray, Transform};

/// A sphere of `radius` metres about `center`, placed in the world by a
/// transform (a non-uniform scale makes it an ellipsoid).
#[derive(Debug, Clone, PartialEq)]
pub struct Sphere {
    center: Vec3,
    radius: f32,
    /// Unit sphere → world.
    unit_to_world: Transform,
    /// Whether hits compute `uv` (an `atan2` and an `acos`); without it
    /// [`Hit::uv`] is zero.
    uv: bool,
}

impl Sphere {
    /// A sphere with `center` (metres) and `radius` (metres, > 0) in object
    /// space, mapped to world space by `xf`.
    ///
    /// Errors: [`GeometryError::InvalidSphereRadius`] for a radius that is not
    /// finite and positive; the errors of [`Transform::from_affine`] if
    /// combining with `xf` is not finite and invertible.
    pub fn new(center: Vec3, radius: f32, xf: &Transform) -> Result<Sphere, GeometryError> {
        if !(radius.is_finite() && radius > 0.0) {
            return Err(GeometryError::InvalidSphereRadius { radius });
        }
        let local = Transform::from_scale_rotate_translate(Vec3::splat(radius), None, center)?;
        Ok(Sphere {
            center,
            radius,
            unit_to_world: local.then(xf)?,
            uv: true,
        })
    }

    /// The same sphere, its hits without texture coordinates (`uv` zero):
    /// for surfaces whose material does not vary over them.
    pub fn without_uv(self) -> Sphere {
        Sphere { uv: false, ..self }
    }

    /// Centre in object space, metres.
    pub fn center(&self) -> Vec3 {
        self.center
    }

    /// Radius in object space, metres.
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// The map from the unit sphere at the origin to world space.
    pub fn unit_to_world(&self) -> &Transform {
        &self.unit_to_world
    }

    /// The smaller root of the ray in `(t_min, t_max)`, with the object-space
    /// ray, if any.
    #[inline]
    fn solve(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<(f32, Ray)> {
        let r = self.unit_to_world.inv_ray(ray);
        let (o, d) = (r.origin, r.dir);
        let a = d.length_squared();
        if a == 0.0 || !a.is_finite() {
            return None;
        }
        let b_half = o.dot(d);
        let c = o.length_squared() - 1.0;
        // Discriminant / 4 without cancellation (Ray Tracing Gems eq. 7.5)
        let l = o - (b_half / a) * d;
        let disc = a * (1.0 - l.length_squared());
        if disc < 0.0 {
            return None;
        }
        let q = -(b_half + disc.sqrt().copysign(b_half));
        let t_q = q / a;
        let t_c = if q != 0.0 { c / q } else { t_q };
        let (t0, t1) = if t_q <= t_c { (t_q, t_c) } else { (t_c, t_q) };
        // Take the nearer root inside the interval
        if t0 > t_min && t0 < t_max {
            Some((t0, r))
        } else if t1 > t_min && t1 < t_max {
            Some((t1, r))
        } else {
            None
        }
    }

    /// The closest intersection with `t` in `(t_min, t_max)`. The normal is
    /// outward; `uv = (φ / 2π, θ / π)` with `φ = atan2(z, x)` in `[0, 2π)` and
    /// `θ` the angle from object-space +y.
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let (t, r) = self.solve(ray, t_min, t_max)?;
        // Re-project the object-space point onto the unit sphere
        let p_obj = r.at(t).normalize_or_zero();
        if p_obj == Vec3::ZERO {
            return None;
        }
        let n = self.unit_to_world.normal(p_obj);
        let uv = if self.uv {
            let phi = p_obj.z.atan2(p_obj.x);
            let phi = if phi < 0.0 { phi + TAU } else { phi };
            let theta = p_obj.y.clamp(-1.0, 1.0).acos();
            Vec2::new(phi / TAU, theta / PI)
        } else {
            Vec2::ZERO
        };
        // ∂p/∂φ ∝ (−z, 0, x) in object space
        let along_phi = Vec3::new(-p_obj.z, 0.0, p_obj.x);
        let along_phi = if along_phi.length_squared() > 1e-12 {
            along_phi
        } else {
            Vec3::X
        };
        let dpduv = if self.uv {
            self.dpduv(p_obj, along_phi)
        } else {
            [Vec3::ZERO; 2]
        };
        Some(Hit {
            t,
            p: self.unit_to_world.point(p_obj),
            n_geom: n,
            n_shading: n,
            uv,
            dpdu: self.unit_to_world.vector(along_phi).normalize_or(Vec3::X),
            dpduv,
            prim: 0,
        })
    }

    /// ∂p/∂u = 2π ∂p/∂φ and ∂p/∂v = π ∂p/∂θ in world space at the unit
    /// sphere's point `p_obj`, with ∂p/∂φ = `along_phi` and ∂p/∂θ =
    /// (y x/s, −s, y z/s), s = sin θ = √(x² + z²) (+x at the poles).
    fn dpduv(&self, p_obj: Vec3, along_phi: Vec3) -> [Vec3; 2] {
        let s = (p_obj.x * p_obj.x + p_obj.z * p_obj.z).sqrt();
        let along_theta = if s > 1e-6 {
            Vec3::new(p_obj.y * p_obj.x / s, -s, p_obj.y * p_obj.z / s)
        } else {
            Vec3::X
        };
        [
            self.unit_to_world.vector(TAU * along_phi),
            self.unit_to_world.vector(PI * along_theta),
        ]
    }

    /// Whether the ray meets the sphere with `t` in `(t_min, t_max)`.
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.solve(ray, t_min, t_max).is_some()
    }

    /// Tight world bounds: the image of the unit sphere under `p ↦ A p + c`
    /// extends `√(Σⱼ A_ij²)` (the norm of row `i`) either side of `c` along
    /// world axis `i`.
    pub fn bounds(&self) -> Aabb {
        let m = self.unit_to_world.matrix();
        let a = m.matrix3.transpose();
        let half = Vec3::new(
            Vec3::from(a.x_axis).length(),
            Vec3::from(a.y_axis).length(),
            Vec3::from(a.z_axis).length(),
        );
        let c = Vec3::from(m.translation);
        Aabb {
            min: c - half,
            max: c + half,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f32 = f32::INFINITY;

    #[test]
    fn hit_from_outside() {
        let s = Sphere::new(Vec3::new(0.0, 1.0, 0.0), 2.0, &Transform::IDENTITY).unwrap();
        let ray = Ray::new(Vec3::new(0.0, 1.0, 10.0), -Vec3::Z);
        let hit = s.intersect(&ray, 0.0, INF).unwrap();
        // Enters at z = 2: t = 8, normal +z
        assert!((hit.t - 8.0).abs() < 1e-5);
        assert!((hit.p - Vec3::new(0.0, 1.0, 2.0)).length() < 1e-5);
        assert!((hit.n_geom - Vec3::Z).length() < 1e-6);
        // Off to the side by more than the radius: miss
        let miss = Ray::new(Vec3::new(2.01, 1.0, 10.0), -Vec3::Z);
        assert!(s.intersect(&miss, 0.0, INF).is_none());
        // Behind the ray: miss
        let away = Ray::new(Vec3::new(0.0, 1.0, 10.0), Vec3::Z);
        assert!(s.intersect(&away, 0.0, INF).is_none());
    }

    #[test]
    fn hit_from_inside_has_outward_normal() {
        let s = Sphere::new(Vec3::ZERO, 1.5, &Transform::IDENTITY).unwrap();
        let d = Vec3::new(1.0, 1.0, 0.0).normalize();
        let hit = s.intersect(&Ray::new(Vec3::ZERO, d), 0.0, INF).unwrap();
        assert!((hit.t - 1.5).abs() < 1e-6);
        // Outward, i.e. along the ray
        assert!((hit.n_geom - d).length() < 1e-6);
    }

    #[test]
    fn uv_follows_the_stated_convention() {
        let s = Sphere::new(Vec3::ZERO, 1.0, &Transform::IDENTITY).unwrap();
        // Hit at +z: φ = π/2, θ = π/2
        let hit = s
            .intersect(&Ray::new(Vec3::new(0.0, 0.0, 3.0), -Vec3::Z), 0.0, INF)
            .unwrap();
        assert!((hit.uv - Vec2::new(0.25, 0.5)).length() < 1e-6);
        // Hit at the north pole: θ = 0
        let hit = s
            .intersect(&Ray::new(Vec3::new(0.0, 3.0, 0.0), -Vec3::Y), 0.0, INF)
            .unwrap();
        assert!(hit.uv.y.abs() < 1e-3);
    }

    #[test]
    fn far_small_sphere_is_hit_accurately() {
        // A 1 mm sphere 1 km away: the naive b² − 4ac loses all digits here
        let s = Sphere::new(Vec3::new(0.0, 0.0, -1000.0), 1e-3, &Transform::IDENTITY).unwrap();
        let ray = Ray::new(Vec3::ZERO, -Vec3::Z);
        let hit = s.intersect(&ray, 0.0, INF).unwrap();
        // Tolerance: a few ulps of 1000 (6e-5 each)
        assert!((hit.t - 999.999).abs() < 3e-4, "t = {}", hit.t);
    }

    #[test]
    fn ellipsoid_normal_matches_the_analytic_gradient() {
        // Ellipsoid x²/a² + y²/b² + z²/c² = 1 from a unit sphere scaled by
        // (a, b, c), then rotated and moved; the normal is ∝ the gradient
        // (x/a², y/b², z/c²) in the ellipsoid's frame
        let (a, b, c) = (3.0, 1.0, 0.5);
        let place = Transform::from_scale_rotate_translate(
            Vec3::ONE,
            Some((Vec3::new(1.0, 1.0, 0.0), 30.0)),
            Vec3::new(1.0, 2.0, 3.0),
        )
        .unwrap();
        let xf = Transform::scale(Vec3::new(a, b, c))
            .unwrap()
            .then(&place)
            .unwrap();
        let s = Sphere::new(Vec3::ZERO, 1.0, &xf).unwrap();
        let target_local = Vec3::new(1.0, 0.5, 0.2).normalize() * Vec3::new(a, b, c);
        let origin = place.point(target_local * 4.0);
        let ray = Ray::new(origin, (place.point(Vec3::ZERO) - origin).normalize());
        let hit = s.intersect(&ray, 0.0, INF).unwrap();
        // The point lies on the ellipsoid
        let q = place.inv_point(hit.p);
        let implicit = (q / Vec3::new(a, b, c)).length_squared();
        assert!((implicit - 1.0).abs() < 1e-5, "implicit = {implicit}");
        // And the normal is the world image of the gradient
        let grad = q / Vec3::new(a * a, b * b, c * c);
        let expected = place.vector(grad).normalize();
        assert!((hit.n_geom - expected).length() < 1e-5);
        // Outward: points away from the centre
        assert!(hit.n_geom.dot(hit.p - place.point(Vec3::ZERO)) > 0.0);
    }

    #[test]
    fn bounds_are_tight_for_an_ellipsoid() {
        let xf = Transform::scale(Vec3::new(2.0, 1.0, 0.5)).unwrap();
        let s = Sphere::new(Vec3::new(1.0, 0.0, 0.0), 1.0, &xf).unwrap();
        let b = s.bounds();
        assert!((b.min - Vec3::new(0.0, -1.0, -0.5)).length() < 1e-6);
        assert!((b.max - Vec3::new(4.0, 1.0, 0.5)).length() < 1e-6);
    }

    #[test]
    fn invalid_radius_is_an_error() {
        for r in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            assert!(Sphere::new(Vec3::ZERO, r, &Transform::IDENTITY).is_err());
        }
    }
}
