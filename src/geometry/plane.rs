//! Infinite planes.
//!
//! A plane `{x : (x − p₀)·n = 0}` has no finite bounds, so it cannot be put in
//! a BVH: [`super::Accel`] keeps planes in a separate list that every ray tests
//! linearly (scenes have a handful of them at most: floors, walls). The front
//! face is the side `n` points to.
//!
//! Intersection: `t = (p₀ − o)·n / (d·n)`; a ray parallel to the plane
//! (`d·n = 0`) misses it, even when it lies in the plane.

use glam::{Vec2, Vec3};

use super::{Frame, GeometryError, Hit, Ray, Transform};

/// An infinite plane through `point` with unit front-face normal `normal`, in
/// world space.
#[derive(Debug, Clone, PartialEq)]
pub struct Plane {
    point: Vec3,
    frame: Frame,
}

impl Plane {
    /// The plane through `point` (metres) with normal `normal` (any non-zero
    /// length; it is normalised) in object space, mapped to the world by `xf`
    /// (the point as a point, the normal as a normal).
    ///
    /// Errors: [`GeometryError::InvalidPlane`] if `point` is not finite or
    /// `normal` is zero or not finite.
    pub fn new(point: Vec3, normal: Vec3, xf: &Transform) -> Result<Plane, GeometryError> {
        let invalid = GeometryError::InvalidPlane { point, normal };
        let unit = normal.normalize_or_zero();
        if !point.is_finite() || !normal.is_finite() || unit == Vec3::ZERO {
            return Err(invalid);
        }
        let p = xf.point(point);
        let n = xf.normal(unit);
        if !p.is_finite() || n == Vec3::ZERO {
            return Err(invalid);
        }
        Ok(Plane {
            point: p,
            frame: Frame::from_normal(n),
        })
    }

    /// The world-space point the plane was built through, metres.
    pub fn point(&self) -> Vec3 {
        self.point
    }

    /// Unit world-space front-face normal.
    pub fn normal(&self) -> Vec3 {
        self.frame.n
    }

    /// The ray parameter where it meets the plane, if it lies in
    /// `(t_min, t_max)`; none for a ray parallel to the plane.
    #[inline]
    fn hit_t(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<f32> {
        let denom = ray.dir.dot(self.frame.n);
        if denom == 0.0 {
            return None;
        }
        let t = (self.point - ray.origin).dot(self.frame.n) / denom;
        (t > t_min && t < t_max).then_some(t)
    }

    /// Whether the ray meets the plane with `t` in `(t_min, t_max)`: the
    /// test of [`Plane::intersect`], without the hit point and `uv`.
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.hit_t(ray, t_min, t_max).is_some()
    }

    /// The intersection with `t` in `(t_min, t_max)`. `uv` are the
    /// coordinates of the hit point, in metres from [`Plane::point`], along
    /// the tangents of [`Frame::from_normal`] of the normal.
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let n = self.frame.n;
        let t = self.hit_t(ray, t_min, t_max)?;
        // Project the point onto the plane to remove rounding off it
        let rel = ray.at(t) - self.point;
        let rel = rel - rel.dot(n) * n;
        Some(Hit {
            t,
            p: self.point + rel,
            n_geom: n,
            n_shading: n,
            uv: Vec2::new(rel.dot(self.frame.s), rel.dot(self.frame.t)),
            dpdu: self.frame.s,
            dpduv: [self.frame.s, self.frame.t],
            prim: 0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f32 = f32::INFINITY;

    #[test]
    fn hits_from_both_sides_with_the_front_normal() {
        let pl = Plane::new(
            Vec3::new(0.0, -1.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
            &Transform::IDENTITY,
        )
        .unwrap();
        let down = Ray::new(Vec3::new(3.0, 4.0, -2.0), Vec3::new(0.6, -0.8, 0.0));
        let hit = pl.intersect(&down, 0.0, INF).unwrap();
        // 5 m drop at 0.8 m per m of travel
        assert!((hit.t - 6.25).abs() < 1e-5);
        assert!((hit.p - Vec3::new(6.75, -1.0, -2.0)).length() < 1e-5);
        assert_eq!(hit.n_geom, Vec3::Y);
        let up = Ray::new(Vec3::new(0.0, -3.0, 0.0), Vec3::Y);
        assert_eq!(pl.intersect(&up, 0.0, INF).unwrap().n_geom, Vec3::Y);
    }

    #[test]
    fn parallel_rays_miss() {
        let pl = Plane::new(Vec3::ZERO, Vec3::Y, &Transform::IDENTITY).unwrap();
        // Above the plane, and in it
        for y in [1.0, 0.0] {
            let ray = Ray::new(Vec3::new(0.0, y, 0.0), Vec3::new(1.0, 0.0, 1.0).normalize());
            assert!(pl.intersect(&ray, 0.0, INF).is_none());
        }
        // Pointing away
        assert!(pl
            .intersect(&Ray::new(Vec3::Y, Vec3::Y), 0.0, INF)
            .is_none());
    }

    #[test]
    fn occluded_agrees_with_intersect() {
        let pl = Plane::new(
            Vec3::new(0.2, -1.0, 0.5),
            Vec3::new(0.3, 1.0, -0.2),
            &Transform::IDENTITY,
        )
        .unwrap();
        let mut state = 12345u32;
        let mut next = || {
            state = state.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
            (state >> 8) as f32 / (1u32 << 24) as f32 * 2.0 - 1.0
        };
        for _ in 0..10_000 {
            let o = Vec3::new(next(), next(), next()) * 3.0;
            let d = Vec3::new(next(), next(), next()) + Vec3::splat(1e-3);
            let ray = Ray::new(o, d.normalize());
            let t_max = 4.0 * (next() + 1.0);
            assert_eq!(
                pl.occluded(&ray, 0.0, t_max),
                pl.intersect(&ray, 0.0, t_max).is_some()
            );
        }
        // Parallel to the plane: never
        assert!(!pl.occluded(&Ray::new(Vec3::ZERO, Vec3::new(1.0, -0.3, 0.0)), 0.0, INF));
    }

    #[test]
    fn uv_are_metres_in_the_tangent_frame() {
        let pl = Plane::new(Vec3::ZERO, Vec3::Z, &Transform::IDENTITY).unwrap();
        let hit = pl
            .intersect(&Ray::new(Vec3::new(0.3, -0.4, 1.0), -Vec3::Z), 0.0, INF)
            .unwrap();
        assert!((hit.uv.length() - 0.5).abs() < 1e-6);
    }

    #[test]
    fn transform_moves_point_and_normal() {
        // Rotating a floor 90° about +x turns its normal +y into +z (the
        // right-hand rule), making it a wall 5 m down −z
        let xf = Transform::from_scale_rotate_translate(
            Vec3::ONE,
            Some((Vec3::X, 90.0)),
            Vec3::new(0.0, 0.0, -5.0),
        )
        .unwrap();
        let pl = Plane::new(Vec3::ZERO, Vec3::Y, &xf).unwrap();
        assert!((pl.normal() - Vec3::Z).length() < 1e-6);
        let hit = pl
            .intersect(&Ray::new(Vec3::ZERO, -Vec3::Z), 0.0, INF)
            .unwrap();
        assert!((hit.t - 5.0).abs() < 1e-5);
    }

    #[test]
    fn invalid_planes_are_errors() {
        let id = Transform::IDENTITY;
        assert!(Plane::new(Vec3::ZERO, Vec3::ZERO, &id).is_err());
        assert!(Plane::new(Vec3::NAN, Vec3::Y, &id).is_err());
        assert!(Plane::new(Vec3::ZERO, Vec3::new(0.0, f32::INFINITY, 0.0), &id).is_err());
    }
}
