//! Instances: one shape, built once into its own BVH, placed many times.
//!
//! The two-level scheme of pbrt-v4 (`TransformedPrimitive` over a shared
//! BVH, §7.1.2) and Mitsuba 3 (`shapegroup` and `instance`): the scene's BVH
//! holds [`Instance`] primitives, each a transform and a shared pointer to
//! the shape's own [`Accel`] in its object space. A ray is carried into
//! object space by the inverse transform, without renormalising its
//! direction, so that `t` names the same point in both spaces
//! ([`Transform::inv_ray`]); the hit comes back by the transform (points)
//! and its inverse transpose (normals). A million-triangle mesh placed a
//! hundred times costs one BVH, not a hundred.

use std::sync::Arc;

use glam::Vec3;

use super::{Aabb, Accel, Hit, Ray, Transform};

/// A shared shape under an object-to-world transform.
#[derive(Debug, Clone)]
pub struct Instance {
    /// The shape's primitives and BVH, in its own object space.
    shape: Arc<Accel>,
    /// Object → world.
    to_world: Transform,
    /// World bounds of the transformed shape.
    bounds: Aabb,
}

/// Instances are equal if they place the same shared shape the same way.
impl PartialEq for Instance {
    fn eq(&self, other: &Instance) -> bool {
        Arc::ptr_eq(&self.shape, &other.shape) && self.to_world == other.to_world
    }
}

impl Instance {
    /// `shape` placed by `to_world`. `shape` must hold bounded primitives
    /// only (no planes): an instance is a bounded primitive of the scene's
    /// BVH.
    pub fn new(shape: Arc<Accel>, to_world: Transform) -> Instance {
        let bounds = to_world.aabb(&shape.bounds());
        Instance {
            shape,
            to_world,
            bounds,
        }
    }

    /// The shared shape.
    pub fn shape(&self) -> &Arc<Accel> {
        &self.shape
    }

    /// World-space bounds.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// The closest intersection with `t` in `(t_min, t_max)`, in world
    /// space; [`Hit::prim`] is left at 0 (the scene's index of the instance
    /// is what identifies the surface, not the triangle inside it).
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let local = self.to_world.inv_ray(ray);
        let hit = self.shape.intersect(&local, t_min, t_max)?;
        Some(Hit {
            t: hit.t,
            p: self.to_world.point(hit.p),
            n_geom: self.to_world.normal(hit.n_geom),
            n_shading: self.to_world.normal(hit.n_shading),
            uv: hit.uv,
            dpdu: self.to_world.vector(hit.dpdu).normalize_or(hit.dpdu),
            dpduv: hit.dpduv.map(|d| self.to_world.vector(d)),
            prim: 0,
        })
    }

    /// Whether the ray meets the shape with `t` in `(t_min, t_max)`.
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.shape
            .occluded(&self.to_world.inv_ray(ray), t_min, t_max)
    }

    /// Whether the world point `p` lies inside the shape: inside one of its
    /// solids, or behind an odd number of its triangles along a fixed ray
    /// (the test the scene applies to a mesh placed directly).
    pub fn contains(&self, p: Vec3) -> bool {
        let q = self.to_world.inv_point(p);
        let probe = Ray::new(q, self.to_world.inv_vector(super::INSIDE_PROBE));
        let mut crossings = 0u32;
        for prim in self.shape.primitives() {
            match prim.contains(q) {
                Some(true) => return true,
                Some(false) => {}
                None => crossings += prim.intersect(&probe, 0.0, f32::INFINITY).is_some() as u32,
            }
        }
        crossings % 2 == 1
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{mesh_triangles, Sphere};

    fn placement() -> Transform {
        Transform::from_scale_rotate_translate(
            Vec3::new(0.7, 1.3, 0.9),
            Some((Vec3::new(1.0, 2.0, -0.5), 37.0)),
            Vec3::new(0.4, -1.2, 2.5),
        )
        .unwrap()
    }

    /// A tetrahedron, counter-clockwise seen from outside.
    fn tetrahedron() -> (Vec<Vec3>, Vec<u32>) {
        let p = vec![
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, 0.0, 1.0),
        ];
        (p, vec![0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3])
    }

    fn rays(n: usize) -> impl Iterator<Item = Ray> {
        let mut state = 0x1234_5678u32;
        let mut next = move || {
            state = state.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
            (state >> 8) as f32 / (1u32 << 24) as f32 * 2.0 - 1.0
        };
        (0..n).map(move |_| {
            let target = Vec3::new(0.4, -1.0, 2.8) + Vec3::new(next(), next(), next());
            let origin = Vec3::new(next(), next(), next()) * 6.0;
            Ray::new(origin, (target - origin).normalize())
        })
    }

    #[test]
    fn an_instanced_mesh_is_hit_where_the_transformed_mesh_is() {
        // The same triangles placed directly (vertices transformed) and as an
        // instance (rays transformed): the hits agree to float rounding
        let xf = placement();
        let (p, idx) = tetrahedron();
        let direct = Accel::new(mesh_triangles(&p, &idx, None, &xf).unwrap());
        let shared = Arc::new(Accel::new(
            mesh_triangles(&p, &idx, None, &Transform::IDENTITY).unwrap(),
        ));
        let inst = Instance::new(shared, xf);
        let (mut hits, mut agree) = (0, 0);
        for ray in rays(20_000) {
            let a = direct.intersect(&ray, 0.0, f32::INFINITY);
            let b = inst.intersect(&ray, 0.0, f32::INFINITY);
            assert_eq!(inst.occluded(&ray, 0.0, f32::INFINITY), b.is_some());
            match (a, b) {
                (Some(a), Some(b)) => {
                    hits += 1;
                    // t to 1e-5 relative, normals to 1e-5
                    assert!((a.t - b.t).abs() <= 1e-5 * a.t.max(1.0), "{} {}", a.t, b.t);
                    assert!((a.p - b.p).length() < 1e-4);
                    assert!((a.n_geom - b.n_geom).length() < 1e-5);
                    agree += 1;
                }
                (None, None) => agree += 1,
                // A ray grazing an edge may hit in one space and miss in the
                // other: rounding, allowed rarely
                _ => {}
            }
        }
        assert!(hits > 2_000, "{hits}");
        assert!(agree >= 20_000 - 10, "{agree}");
    }

    #[test]
    fn an_instanced_sphere_matches_the_transformed_sphere() {
        let xf = placement();
        let direct = Sphere::new(Vec3::new(0.1, 0.2, 0.3), 0.8, &xf).unwrap();
        let local = Sphere::new(Vec3::new(0.1, 0.2, 0.3), 0.8, &Transform::IDENTITY).unwrap();
        let inst = Instance::new(Arc::new(Accel::new(vec![local.into()])), xf);
        let mut hits = 0;
        for ray in rays(5_000) {
            let a = direct.intersect(&ray, 0.0, f32::INFINITY);
            let b = inst.intersect(&ray, 0.0, f32::INFINITY);
            assert_eq!(a.is_some(), b.is_some());
            if let (Some(a), Some(b)) = (a, b) {
                hits += 1;
                assert!((a.t - b.t).abs() <= 1e-5 * a.t.max(1.0));
                // The normal comes from the hit point, which rounding moves
                // by ~1e-5 m on a sphere of radius ~0.7 m: 1e-4 is 6 mdeg
                assert!((a.n_geom - b.n_geom).length() < 1e-4, "{a:?} {b:?}");
            }
        }
        assert!(hits > 500, "{hits}");
        // The bounds hold the transformed centre
        let c = xf.point(Vec3::new(0.1, 0.2, 0.3));
        let b = inst.bounds();
        assert!(c.cmpge(b.min).all() && c.cmple(b.max).all());
    }

    #[test]
    fn points_inside_an_instanced_closed_mesh_are_found() {
        let xf = placement();
        let (p, idx) = tetrahedron();
        let shared = Arc::new(Accel::new(
            mesh_triangles(&p, &idx, None, &Transform::IDENTITY).unwrap(),
        ));
        let inst = Instance::new(shared, xf);
        assert!(inst.contains(xf.point(Vec3::splat(0.2))));
        assert!(!inst.contains(xf.point(Vec3::splat(0.5))));
        assert!(!inst.contains(xf.point(Vec3::new(-0.1, 0.2, 0.2))));
    }
}
