//! The primitive enum and the surface interaction it reports.
//!
//! Shapes are an enum, not trait objects (docs/design.md §8), and know nothing of
//! materials (STYLE.md: rpt's `object.rs` pairs a shape with a material one
//! layer up). A primitive's index in the list given to [`super::Accel`] is
//! what the scene maps to a material.

use glam::{Vec2, Vec3};

use super::{Aabb, Cuboid, Instance, Lens, Plane, Ray, Sphere, Triangle};

/// The direction of the ray that decides whether a point is inside a closed
/// mesh (an odd number of crossings: the Jordan curve theorem), unlikely
/// to graze an edge of an axis-aligned mesh (not normalised).
pub const INSIDE_PROBE: Vec3 = Vec3::new(0.577_2, 0.577_5, 0.577_7);

/// A ray–surface intersection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Ray parameter of the hit, in `(t_min, t_max)`; metres for a unit `dir`.
    pub t: f32,
    /// Hit point in world space, metres, on the surface (re-projected where
    /// the shape allows, pbrt-v4 §6.8.5).
    pub p: Vec3,
    /// Unit geometric normal in world space: outward for closed shapes
    /// (sphere, box, lens), the front-face normal for triangles (counter-clockwise
    /// winding `v0 → v1 → v2`) and planes. It does not depend on the side the
    /// ray came from; compare it with the ray direction for that.
    pub n_geom: Vec3,
    /// Unit shading normal: the interpolated vertex normal for a triangle
    /// with vertex normals (turned into the hemisphere of `n_geom` if needed),
    /// otherwise `n_geom`.
    pub n_shading: Vec3,
    /// Surface coordinates, per shape:
    ///
    /// | shape      | `uv`                                                 |
    /// |------------|------------------------------------------------------|
    /// | sphere     | `(φ / 2π, θ / π)` in object space, θ from +y         |
    /// | box        | the hit face's other two object axes, in `[0, 1]`    |
    /// | lens       | `(φ / 2π, r / a)` about the object z axis            |
    /// | triangle   | the vertices' texture coordinates, interpolated; without them the barycentrics `(b1, b2)`, the weights of `v1` and `v2` |
    /// | plane      | coordinates in its tangent frame, metres             |
    pub uv: Vec2,
    /// Unit tangent ∂p/∂u in world space (not necessarily orthogonal to
    /// the shading normal), along which anisotropic roughness's α_u is
    /// measured, per shape:
    ///
    /// | shape      | `dpdu`                                               |
    /// |------------|------------------------------------------------------|
    /// | sphere     | along increasing φ, about object-space +y (+x at the poles) |
    /// | box        | the hit face's first `uv` axis                       |
    /// | lens       | along increasing φ about the object z axis (+x on the axis) |
    /// | triangle   | ∂p/∂u of its texture coordinates (the edge v0 → v1 without them, or where they are degenerate) |
    /// | plane      | its tangent frame's first axis (`uv`'s u)            |
    pub dpdu: Vec3,
    /// ∂p/∂u and ∂p/∂v in world space with their lengths (metres per unit
    /// of `u` and of `v`), what texture filtering measures a pixel's
    /// footprint in `uv` by (pbrt-v4 §10.1.1), per shape:
    ///
    /// | shape      | `dpduv`                                              |
    /// |------------|------------------------------------------------------|
    /// | sphere     | 2π ∂p/∂φ and π ∂p/∂θ (∂p/∂θ along +x at the poles); zero on a sphere built without `uv` |
    /// | box        | the hit face's two `uv` axes times the box's extents |
    /// | lens       | zero: a lens's texture lookups are not filtered     |
    /// | triangle   | from its texture coordinates (pbrt-v4 §6.5.3), or the edges v0 → v1 and v0 → v2 without them; zero where they are degenerate |
    /// | plane      | its tangent frame's two axes                         |
    pub dpduv: [Vec3; 2],
    /// Index of the primitive in the list given to [`super::Accel::new`].
    /// Shape-level `intersect` methods leave it at 0; the accelerator sets it.
    pub prim: u32,
}

impl Hit {
    /// A secondary ray from this hit in direction `dir`, its origin moved off
    /// the surface along `n_geom` to the side `dir` leaves towards
    /// ([`Ray::spawn`]).
    #[inline]
    pub fn spawn_ray(&self, dir: Vec3) -> Ray {
        Ray::spawn(self.p, self.n_geom, dir)
    }
}

/// Any shape newton can intersect, in world space.
#[derive(Debug, Clone, PartialEq)]
pub enum Primitive {
    /// A sphere, or an ellipsoid under a non-uniform scale.
    Sphere(Box<Sphere>),
    /// A box, axis-aligned in object space, under any transform.
    Box(Box<Cuboid>),
    /// A spherical lens element (two spherical or flat faces and an edge).
    Lens(Box<Lens>),
    /// A single triangle (meshes are lists of these).
    Triangle(Triangle),
    /// An infinite plane; unbounded, so [`super::Accel`] tests it outside the
    /// BVH.
    Plane(Plane),
    /// A shared shape with its own BVH, placed by a transform (two-level
    /// instancing).
    Instance(Box<Instance>),
}

impl Primitive {
    /// The closest intersection with `t` in the open interval
    /// `(t_min, t_max)`, if any. [`Hit::prim`] is left at 0.
    #[inline]
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        match self {
            Primitive::Sphere(s) => s.intersect(ray, t_min, t_max),
            Primitive::Box(b) => b.intersect(ray, t_min, t_max),
            Primitive::Lens(l) => l.intersect(ray, t_min, t_max),
            Primitive::Triangle(tri) => tri.intersect(ray, t_min, t_max),
            Primitive::Plane(pl) => pl.intersect(ray, t_min, t_max),
            Primitive::Instance(i) => i.intersect(ray, t_min, t_max),
        }
    }

    /// Whether any intersection has `t` in `(t_min, t_max)` (shadow rays);
    /// skips the normal and `uv` computations.
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        match self {
            Primitive::Sphere(s) => s.occluded(ray, t_min, t_max),
            Primitive::Box(b) => b.occluded(ray, t_min, t_max),
            Primitive::Lens(l) => l.occluded(ray, t_min, t_max),
            Primitive::Triangle(tri) => tri.occluded(ray, t_min, t_max),
            Primitive::Plane(pl) => pl.occluded(ray, t_min, t_max),
            Primitive::Instance(i) => i.occluded(ray, t_min, t_max),
        }
    }

    /// World-space bounds, or `None` for an unbounded plane.
    pub fn bounds(&self) -> Option<Aabb> {
        match self {
            Primitive::Sphere(s) => Some(s.bounds()),
            Primitive::Box(b) => Some(b.bounds()),
            Primitive::Lens(l) => Some(l.bounds()),
            Primitive::Triangle(tri) => Some(tri.bounds()),
            Primitive::Plane(_) => None,
            Primitive::Instance(i) => Some(i.bounds()),
        }
    }

    /// Whether the point `p` lies inside the primitive: inside a sphere, box or lens,
    /// or behind a plane's front face (the side its normal points away from).
    /// `None` for a triangle, whose inside is defined only by its mesh (count
    /// the mesh's crossings of a ray along [`INSIDE_PROBE`]); an instance
    /// answers for its whole shape.
    pub fn contains(&self, p: Vec3) -> Option<bool> {
        match self {
            Primitive::Sphere(s) => Some(s.unit_to_world().inv_point(p).length_squared() < 1.0),
            Primitive::Box(b) => {
                let q = b.transform().inv_point(p);
                Some(q.cmpge(b.min()).all() && q.cmple(b.max()).all())
            }
            Primitive::Lens(l) => Some(l.contains(p)),
            Primitive::Plane(pl) => Some((p - pl.point()).dot(pl.normal()) < 0.0),
            Primitive::Triangle(_) => None,
            Primitive::Instance(i) => Some(i.contains(p)),
        }
    }

    /// Whether the primitive has finite bounds (everything but planes).
    pub fn is_bounded(&self) -> bool {
        !matches!(self, Primitive::Plane(_))
    }
}

impl From<Sphere> for Primitive {
    fn from(s: Sphere) -> Primitive {
        Primitive::Sphere(Box::new(s))
    }
}

impl From<Cuboid> for Primitive {
    fn from(b: Cuboid) -> Primitive {
        Primitive::Box(Box::new(b))
    }
}

impl From<Lens> for Primitive {
    fn from(l: Lens) -> Primitive {
        Primitive::Lens(Box::new(l))
    }
}

impl From<Instance> for Primitive {
    fn from(i: Instance) -> Primitive {
        Primitive::Instance(Box::new(i))
    }
}

impl From<Triangle> for Primitive {
    fn from(t: Triangle) -> Primitive {
        Primitive::Triangle(t)
    }
}

impl From<Plane> for Primitive {
    fn from(p: Plane) -> Primitive {
        Primitive::Plane(p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Transform;

    #[test]
    fn a_primitive_is_no_larger_than_a_triangle_and_its_tag() {
        // Meshes are lists of primitives: the large shapes are boxed so that
        // every triangle does not pay for a transform it does not have
        let tagged = std::mem::size_of::<Triangle>() + std::mem::align_of::<Primitive>();
        assert!(
            std::mem::size_of::<Primitive>() <= tagged,
            "{} > {tagged}",
            std::mem::size_of::<Primitive>()
        );
    }

    #[test]
    fn containment_of_closed_shapes_and_half_spaces() {
        let xf = Transform::from_scale_rotate_translate(
            Vec3::new(2.0, 1.0, 1.0),
            Some((Vec3::Y, 45.0)),
            Vec3::new(0.0, 3.0, 0.0),
        )
        .unwrap();
        let ellipsoid: Primitive = Sphere::new(Vec3::ZERO, 1.0, &xf).unwrap().into();
        assert_eq!(ellipsoid.contains(Vec3::new(0.0, 3.0, 0.0)), Some(true));
        // 1.9 along the long (x, rotated by 45° about y) axis is inside.
        let along = Vec3::new(1.0, 0.0, -1.0).normalize() * 1.9 + Vec3::new(0.0, 3.0, 0.0);
        assert_eq!(ellipsoid.contains(along), Some(true));
        assert_eq!(ellipsoid.contains(Vec3::new(0.0, 4.1, 0.0)), Some(false));
        let b: Primitive = Cuboid::new(Vec3::ZERO, Vec3::ONE, &Transform::IDENTITY)
            .unwrap()
            .into();
        assert_eq!(b.contains(Vec3::splat(0.5)), Some(true));
        assert_eq!(b.contains(Vec3::new(0.5, 1.5, 0.5)), Some(false));
        let water: Primitive = Plane::new(Vec3::ZERO, Vec3::Y, &Transform::IDENTITY)
            .unwrap()
            .into();
        assert_eq!(water.contains(-Vec3::Y), Some(true));
        assert_eq!(water.contains(Vec3::Y), Some(false));
        let t: Primitive =
            Triangle::new([Vec3::ZERO, Vec3::X, Vec3::Y], None, &Transform::IDENTITY)
                .unwrap()
                .into();
        assert_eq!(t.contains(Vec3::ZERO), None);
    }

    /// A placement that scales unevenly, turns and moves: the shapes' (u, v)
    /// derivatives must follow it.
    fn skewed() -> Transform {
        Transform::from_scale_rotate_translate(
            Vec3::new(1.0, 1.5, 0.8),
            Some((Vec3::new(1.0, 2.0, 0.5).normalize(), 30.0)),
            Vec3::new(0.1, -0.2, 0.0),
        )
        .unwrap()
    }

    /// Texture coordinates of a test triangle's corners, in no special order.
    const TRIANGLE_UVS: [Vec2; 3] = [
        Vec2::new(0.2, 0.1),
        Vec2::new(0.9, 0.3),
        Vec2::new(0.4, 0.8),
    ];

    /// Moving a hit point along `dpdu` changes `u` and not `v`, by the
    /// definition ∂p/∂u = p(u + δ, v) − p(u, v) over δ: a second ray aimed
    /// a millimetre along `dpdu` from the first hit must find the same `v`
    /// (within the millimetre's second-order curvature and f32 rounding)
    /// and a larger `u`.
    #[test]
    fn dpdu_moves_u_and_not_v_on_every_shape() {
        let (xf, uvs) = (skewed(), TRIANGLE_UVS);
        let prims: [Primitive; 5] = [
            Sphere::new(Vec3::ZERO, 1.0, &xf).unwrap().into(),
            Cuboid::new(Vec3::splat(-1.0), Vec3::ONE, &xf)
                .unwrap()
                .into(),
            Triangle::new([-Vec3::X - Vec3::Y, Vec3::X - Vec3::Y, Vec3::Y], None, &xf)
                .unwrap()
                .with_uvs(uvs)
                .into(),
            Plane::new(Vec3::ZERO, Vec3::Z, &xf).unwrap().into(),
            Lens::new(2.0, -3.0, 0.5, 1.5, &xf).unwrap().into(),
        ];
        let origin = Vec3::new(0.05, 0.1, 5.0);
        for prim in &prims {
            let aim = Vec3::new(0.13, 0.17, 0.0);
            let hit = prim
                .intersect(
                    &Ray::new(origin, (aim - origin).normalize()),
                    0.0,
                    f32::INFINITY,
                )
                .unwrap();
            assert!((hit.dpdu.length() - 1.0).abs() < 1e-5, "{prim:?}");
            let moved = hit.p + 1e-3 * hit.dpdu;
            let next = prim
                .intersect(
                    &Ray::new(origin, (moved - origin).normalize()),
                    0.0,
                    f32::INFINITY,
                )
                .unwrap();
            let (du, dv) = (next.uv.x - hit.uv.x, next.uv.y - hit.uv.y);
            assert!(du > 0.0, "{prim:?}: du = {du}");
            assert!(dv.abs() < 0.02 * du, "{prim:?}: du = {du}, dv = {dv}");
        }
    }

    /// ∂p/∂u and ∂p/∂v of `dpduv` are the derivatives with their lengths:
    /// a second ray aimed at p + δ(a ∂p/∂u + b ∂p/∂v) finds (u, v) moved
    /// by δ(a, b), to first order (δ = 10⁻³: within 3 % after the
    /// curvature's second-order term and f32 rounding of a 10⁻³ change).
    /// Every shape but the lens, whose lookups are not filtered.
    #[test]
    fn dpduv_are_the_derivatives_of_p_by_u_and_v() {
        let (xf, uvs) = (skewed(), TRIANGLE_UVS);
        let corners = [-Vec3::X - Vec3::Y, Vec3::X - Vec3::Y, Vec3::Y];
        let prims: [Primitive; 5] = [
            Sphere::new(Vec3::ZERO, 1.0, &xf).unwrap().into(),
            Cuboid::new(Vec3::new(-1.0, -0.5, -2.0), Vec3::ONE, &xf)
                .unwrap()
                .into(),
            Triangle::new(corners, None, &xf)
                .unwrap()
                .with_uvs(uvs)
                .into(),
            Triangle::new(corners, None, &xf).unwrap().into(),
            Plane::new(Vec3::ZERO, Vec3::Z, &xf).unwrap().into(),
        ];
        let origin = Vec3::new(0.05, 0.1, 5.0);
        let at = |prim: &Primitive, p: Vec3| {
            let ray = Ray::new(origin, (p - origin).normalize());
            prim.intersect(&ray, 0.0, f32::INFINITY).unwrap()
        };
        for prim in &prims {
            let hit = at(prim, Vec3::new(0.13, 0.17, 0.0));
            for (a, b) in [(1.0, 0.0), (0.0, 1.0), (0.6, -0.8)] {
                let step = 1e-3 * (a * hit.dpduv[0] + b * hit.dpduv[1]);
                let moved = at(prim, hit.p + step).uv - hit.uv;
                let want = 1e-3 * Vec2::new(a, b);
                assert!(
                    (moved - want).length() < 0.03e-3,
                    "{prim:?} along ({a}, {b}): {moved} against {want}"
                );
            }
        }
    }

    #[test]
    fn dispatch_reaches_every_shape() {
        let id = Transform::IDENTITY;
        let prims: [Primitive; 4] = [
            Sphere::new(Vec3::ZERO, 1.0, &id).unwrap().into(),
            Cuboid::new(Vec3::splat(-1.0), Vec3::ONE, &id)
                .unwrap()
                .into(),
            Triangle::new([-Vec3::X - Vec3::Y, Vec3::X - Vec3::Y, Vec3::Y], None, &id)
                .unwrap()
                .into(),
            Plane::new(Vec3::ZERO, Vec3::Z, &id).unwrap().into(),
        ];
        // A ray down −z from z = 5 meets each at z = 1 (sphere, box) or 0
        let ray = Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z);
        let expected_t = [4.0, 4.0, 5.0, 5.0];
        for (prim, t) in prims.iter().zip(expected_t) {
            let hit = prim.intersect(&ray, 0.0, f32::INFINITY).unwrap();
            assert!((hit.t - t).abs() < 1e-5, "{prim:?}: t = {}", hit.t);
            assert!((hit.n_geom - Vec3::Z).length() < 1e-5);
            assert!(prim.occluded(&ray, 0.0, f32::INFINITY));
            assert!(!prim.occluded(&ray, 0.0, t - 1e-3));
            assert_eq!(prim.bounds().is_some(), prim.is_bounded());
        }
        assert!(!prims[3].is_bounded());
    }

    #[test]
    fn spawn_ray_leaves_the_surface() {
        let s = Sphere::new(Vec3::ZERO, 1.0, &Transform::IDENTITY).unwrap();
        let ray = Ray::new(Vec3::new(0.0, 0.0, 5.0), -Vec3::Z);
        let hit = s.intersect(&ray, 0.0, f32::INFINITY).unwrap();
        // Reflected back out: no self-hit; refracted inwards: hits the far side
        let out = hit.spawn_ray(Vec3::Z);
        assert!(s.intersect(&out, 0.0, f32::INFINITY).is_none());
        let inside = hit.spawn_ray(-Vec3::Z);
        let far = s.intersect(&inside, 0.0, f32::INFINITY).unwrap();
        assert!((far.p.z + 1.0).abs() < 1e-5);
    }
}
