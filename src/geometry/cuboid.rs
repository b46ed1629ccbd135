//! Boxes: axis-aligned in object space, placed by any transform.
//!
//! The world ray is taken to object space (direction not renormalised, so `t`
//! is shared) and clipped against the three slabs (Kay & Kajiya, "Ray Tracing
//! Complex Scenes", SIGGRAPH 1986; pbrt-v4 §6.1.2), remembering which slab
//! gave the entry and the exit so that the face, and with it the normal, is
//! exact rather than guessed from the hit point. The object-space face normal
//! `±e_i` is carried to world space by `(M⁻¹)ᵀ`.

use glam::{Vec2, Vec3};

use super::{Aabb, GeometryError, Hit, Ray, Transform};

/// A box with object-space corners `min` and `max` (metres), mapped to the
/// world by a transform. Called `Cuboid` so as not to shadow `std`'s `Box`;
/// the [`super::Primitive`] variant is `Box`.
#[derive(Debug, Clone, PartialEq)]
pub struct Cuboid {
    min: Vec3,
    max: Vec3,
    xf: Transform,
}

/// Which face a ray crosses: the axis and the sign of the outward normal.
#[derive(Clone, Copy)]
struct Face {
    axis: usize,
    sign: f32,
}

impl Cuboid {
    /// A box with object-space corners `min < max` (metres, every axis),
    /// mapped to the world by `xf`.
    ///
    /// Errors: [`GeometryError::InvalidBox`] if a corner is not finite or
    /// `min ≥ max` on some axis.
    pub fn new(min: Vec3, max: Vec3, xf: &Transform) -> Result<Cuboid, GeometryError> {
        if !(min.is_finite() && max.is_finite() && min.cmplt(max).all()) {
            return Err(GeometryError::InvalidBox { min, max });
        }
        Ok(Cuboid { min, max, xf: *xf })
    }

    /// Object-space minimum corner, metres.
    pub fn min(&self) -> Vec3 {
        self.min
    }

    /// Object-space maximum corner, metres.
    pub fn max(&self) -> Vec3 {
        self.max
    }

    /// The object-to-world transform.
    pub fn transform(&self) -> &Transform {
        &self.xf
    }

    /// The nearest boundary crossing in `(t_min, t_max)` with its face and the
    /// object-space ray.
    #[inline]
    fn solve(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<(f32, Face, Ray)> {
        let r = self.xf.inv_ray(ray);
        let mut t_enter = f32::NEG_INFINITY;
        let mut t_exit = f32::INFINITY;
        let mut enter = Face { axis: 0, sign: 0.0 };
        let mut exit = enter;
        for axis in 0..3 {
            let (o, d) = (r.origin[axis], r.dir[axis]);
            // A ray parallel to this slab is inside it for all t or never
            if d == 0.0 {
                if o < self.min[axis] || o > self.max[axis] {
                    return None;
                }
                continue;
            }
            let inv = 1.0 / d;
            let t_lo = (self.min[axis] - o) * inv;
            let t_hi = (self.max[axis] - o) * inv;
            // Moving towards +axis enters through the min face (normal −e_i)
            let (t_near, t_far, sign) = if d > 0.0 {
                (t_lo, t_hi, -1.0)
            } else {
                (t_hi, t_lo, 1.0)
            };
            if t_near > t_enter {
                t_enter = t_near;
                enter = Face { axis, sign };
            }
            if t_far < t_exit {
                t_exit = t_far;
                exit = Face { axis, sign: -sign };
            }
        }
        if t_enter > t_exit {
            return None;
        }
        // Outside: the entry counts; inside (entry behind t_min): the exit
        if t_enter > t_min && t_enter < t_max {
            Some((t_enter, enter, r))
        } else if t_exit > t_min && t_exit < t_max {
            Some((t_exit, exit, r))
        } else {
            None
        }
    }

    /// The closest intersection with `t` in `(t_min, t_max)`. The normal is
    /// outward; `uv` are the hit face's other two object-space axes (in the
    /// cyclic order after the face axis: y, z for an x face) scaled to
    /// `[0, 1]`.
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let (t, face, r) = self.solve(ray, t_min, t_max)?;
        // Put the point exactly on the face's plane
        let mut p_obj = r.at(t).clamp(self.min, self.max);
        p_obj[face.axis] = if face.sign > 0.0 {
            self.max[face.axis]
        } else {
            self.min[face.axis]
        };
        let mut n_obj = Vec3::ZERO;
        n_obj[face.axis] = face.sign;
        let n = self.xf.normal(n_obj);
        let (a1, a2) = ((face.axis + 1) % 3, (face.axis + 2) % 3);
        let extent = self.max - self.min;
        let uv = Vec2::new(
            (p_obj[a1] - self.min[a1]) / extent[a1],
            (p_obj[a2] - self.min[a2]) / extent[a2],
        );
        let (mut u_axis, mut v_axis) = (Vec3::ZERO, Vec3::ZERO);
        u_axis[a1] = 1.0;
        v_axis[a2] = extent[a2];
        Some(Hit {
            t,
            p: self.xf.point(p_obj),
            n_geom: n,
            n_shading: n,
            uv,
            dpdu: self.xf.vector(u_axis).normalize_or(Vec3::X),
            dpduv: [self.xf.vector(u_axis * extent[a1]), self.xf.vector(v_axis)],
            prim: 0,
        })
    }

    /// Whether the ray meets the box with `t` in `(t_min, t_max)`.
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.solve(ray, t_min, t_max).is_some()
    }

    /// World bounds of the transformed box.
    pub fn bounds(&self) -> Aabb {
        self.xf.aabb(&Aabb {
            min: self.min,
            max: self.max,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f32 = f32::INFINITY;

    fn unit_cube(xf: &Transform) -> Cuboid {
        Cuboid::new(Vec3::splat(-0.5), Vec3::splat(0.5), xf).unwrap()
    }

    #[test]
    fn every_face_has_its_outward_normal() {
        let b = unit_cube(&Transform::IDENTITY);
        for n in [Vec3::X, -Vec3::X, Vec3::Y, -Vec3::Y, Vec3::Z, -Vec3::Z] {
            // From outside, towards the centre, slightly off-axis
            let origin = 3.0 * n + Vec3::new(0.1, 0.2, 0.15) * (Vec3::ONE - n.abs());
            let hit = b.intersect(&Ray::new(origin, -n), 0.0, INF).unwrap();
            assert!((hit.t - 2.5).abs() < 1e-6);
            assert_eq!(hit.n_geom, n);
            assert!(hit.uv.cmpge(Vec2::ZERO).all() && hit.uv.cmple(Vec2::ONE).all());
            // From the centre, outwards: exit face, still outward
            let hit = b.intersect(&Ray::new(Vec3::ZERO, n), 0.0, INF).unwrap();
            assert!((hit.t - 0.5).abs() < 1e-6);
            assert_eq!(hit.n_geom, n);
        }
    }

    #[test]
    fn rotated_box_normals_rotate() {
        // 45° about y: the +x face now faces (1, 0, −1)/√2
        let xf = Transform::rotate(Vec3::Y, 45.0).unwrap();
        let b = unit_cube(&xf);
        let face_n = Vec3::new(1.0, 0.0, -1.0).normalize();
        let hit = b
            .intersect(&Ray::new(4.0 * face_n, -face_n), 0.0, INF)
            .unwrap();
        assert!((hit.t - 3.5).abs() < 1e-5);
        assert!((hit.n_geom - face_n).length() < 1e-6);
        // Along world x the ray meets the edge-on corner at x = √2/2
        let hit = b
            .intersect(&Ray::new(Vec3::new(5.0, 0.1, 0.01), -Vec3::X), 0.0, INF)
            .unwrap();
        assert!((hit.p.x - (std::f32::consts::FRAC_1_SQRT_2 - 0.01)).abs() < 1e-5);
    }

    #[test]
    fn scaled_box_normals_stay_unit_and_outward() {
        let xf = Transform::from_scale_rotate_translate(
            Vec3::new(4.0, 1.0, 0.25),
            Some((Vec3::new(1.0, 2.0, 3.0), 70.0)),
            Vec3::new(1.0, -2.0, 0.5),
        )
        .unwrap();
        let b = unit_cube(&xf);
        let centre = xf.point(Vec3::ZERO);
        let ray = Ray::new(
            centre + Vec3::new(5.0, 4.0, 3.0),
            -Vec3::new(5.0, 4.0, 3.0).normalize(),
        );
        let hit = b.intersect(&ray, 0.0, INF).unwrap();
        assert!((hit.n_geom.length() - 1.0).abs() < 1e-6);
        assert!(hit.n_geom.dot(ray.dir) < 0.0);
        // The point is on a face, and the normal is perpendicular to that
        // face's two edge directions in world space
        let q = xf.inv_point(hit.p);
        let k = (0..3).fold(0, |k, i| if q[i].abs() > q[k].abs() { i } else { k });
        assert!((q[k].abs() - 0.5).abs() < 1e-5);
        for i in [(k + 1) % 3, (k + 2) % 3] {
            let mut e = Vec3::ZERO;
            e[i] = 1.0;
            assert!(hit.n_geom.dot(xf.vector(e).normalize()).abs() < 1e-5);
        }
    }

    #[test]
    fn misses_and_parallel_rays() {
        let b = unit_cube(&Transform::IDENTITY);
        // Parallel to the x slabs but outside them
        assert!(b
            .intersect(&Ray::new(Vec3::new(0.7, 0.0, 3.0), -Vec3::Z), 0.0, INF)
            .is_none());
        // Passes beside the box
        let d = Vec3::new(1.0, 0.0, -1.0).normalize();
        assert!(b
            .intersect(&Ray::new(Vec3::new(-3.0, 0.0, 0.0), d), 0.0, INF)
            .is_none());
        // The box lies beyond t_max
        assert!(!b.occluded(&Ray::new(Vec3::new(0.0, 0.0, 3.0), -Vec3::Z), 0.0, 2.0));
    }

    #[test]
    fn invalid_corners_are_errors() {
        let id = Transform::IDENTITY;
        assert!(Cuboid::new(Vec3::ONE, Vec3::ZERO, &id).is_err());
        assert!(Cuboid::new(Vec3::ZERO, Vec3::new(1.0, 0.0, 1.0), &id).is_err());
        assert!(Cuboid::new(Vec3::ZERO, Vec3::new(1.0, f32::NAN, 1.0), &id).is_err());
    }
}
