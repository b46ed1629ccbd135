//! Triangles, with optional per-vertex shading normals.
//!
//! Vertices are stored in world space (the transform is applied once when the
//! triangle is built). The front face is the side from which `v0 → v1 → v2`
//! runs counter-clockwise; the geometric normal is
//! `normalize((v1 − v0) × (v2 − v0))`, the right-hand rule, as in OBJ files.
//!
//! Intersection uses the watertight test of Woop, Benthin & Wald,
//! "Watertight Ray/Triangle Intersection", JCGT 2(1), 2013 (pbrt-v4 §6.5.3):
//! the vertices are moved into a frame where the ray is the +z axis (translate
//! to the origin, permute so the largest direction component is z, shear), and
//! the three 2D edge functions decide inside/outside. Because each edge
//! function depends only on its own edge, two triangles sharing an edge agree
//! about it exactly, so no ray passes between them; an edge function that
//! comes out exactly 0 is recomputed in `f64`, as the paper does. Unlike
//! Möller & Trumbore (1997) no ε is involved.

use glam::{Vec2, Vec3};

use super::{Aabb, GeometryError, Hit, Ray, Transform};

/// A world-space triangle, optionally with unit vertex normals for shading.
#[derive(Debug, Clone, PartialEq)]
pub struct Triangle {
    p: [Vec3; 3],
    n_geom: Vec3,
    normals: Option<[Vec3; 3]>,
    /// Texture coordinates of the three vertices, from a mesh file.
    uvs: Option<[Vec2; 3]>,
}

impl Triangle {
    /// A triangle with object-space vertices `positions` (metres) and
    /// optional vertex normals, mapped to the world by `xf`.
    ///
    /// Vertex normals are transformed as normals and normalised; if any of
    /// them is zero or not finite, the triangle gets no shading normals (it
    /// shades with its geometric normal).
    ///
    /// Errors: [`GeometryError::DegenerateTriangle`] if the world-space
    /// vertices are not finite or span no area.
    pub fn new(
        positions: [Vec3; 3],
        normals: Option<[Vec3; 3]>,
        xf: &Transform,
    ) -> Result<Triangle, GeometryError> {
        let p = positions.map(|q| xf.point(q));
        Triangle::from_world(p, normals.map(|ns| ns.map(|n| xf.normal(n))))
    }

    /// A triangle from world-space vertices and (optional) world-space vertex
    /// normals, otherwise as [`Triangle::new`].
    pub fn from_world(p: [Vec3; 3], normals: Option<[Vec3; 3]>) -> Result<Triangle, GeometryError> {
        let degenerate = GeometryError::DegenerateTriangle {
            p0: p[0],
            p1: p[1],
            p2: p[2],
        };
        if !p.iter().all(|q| q.is_finite()) {
            return Err(degenerate);
        }
        let cross = (p[1] - p[0]).cross(p[2] - p[0]);
        let len = cross.length();
        if !(len > 0.0 && len.is_finite()) {
            return Err(degenerate);
        }
        let normals = normals
            .map(|ns| ns.map(|n| n.normalize_or_zero()))
            .filter(|ns| ns.iter().all(|n| n.is_finite() && *n != Vec3::ZERO));
        Ok(Triangle {
            p,
            n_geom: cross / len,
            normals,
            uvs: None,
        })
    }

    /// The same triangle with texture coordinates at its vertices, which its
    /// hits interpolate into [`Hit::uv`]; non-finite ones are dropped (the
    /// hits then report barycentrics).
    pub fn with_uvs(self, uvs: [Vec2; 3]) -> Triangle {
        Triangle {
            uvs: uvs.iter().all(|t| t.is_finite()).then_some(uvs),
            ..self
        }
    }

    /// World-space vertices `[v0, v1, v2]`, metres.
    pub fn vertices(&self) -> [Vec3; 3] {
        self.p
    }

    /// Unit front-face normal (counter-clockwise winding).
    pub fn normal(&self) -> Vec3 {
        self.n_geom
    }

    /// Unit world-space vertex normals, if the triangle has them.
    pub fn shading_normals(&self) -> Option<[Vec3; 3]> {
        self.normals
    }

    /// Woop et al. 2013: the hit `t` in `(t_min, t_max)` and barycentrics
    /// `[b0, b1, b2]` (weights of `v0`, `v1`, `v2`).
    #[inline]
    fn solve(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<(f32, [f32; 3])> {
        watertight(&WatertightRay::new(ray), &self.p, t_min, t_max)
    }

    /// The intersection with `t` in `(t_min, t_max)`, from either side. The
    /// geometric normal is the front-face normal whichever side is hit;
    /// `uv` is the vertices' texture coordinates interpolated, or without
    /// them `(b1, b2)`, the barycentric weights of `v1` and `v2`.
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let (t, b) = self.solve(ray, t_min, t_max)?;
        Some(self.hit_at(t, b))
    }

    /// The hit at ray parameter `t` with barycentrics `b`, as found by
    /// [`watertight`] (see [`Triangle::intersect`]).
    pub fn hit_at(&self, t: f32, b: [f32; 3]) -> Hit {
        let p = b[0] * self.p[0] + b[1] * self.p[1] + b[2] * self.p[2];
        // Interpolate the vertex normals, on the front-face side
        let n_shading = match self.normals {
            Some(ns) => {
                let n = (b[0] * ns[0] + b[1] * ns[1] + b[2] * ns[2]).normalize_or_zero();
                if n == Vec3::ZERO {
                    self.n_geom
                } else if n.dot(self.n_geom) < 0.0 {
                    -n
                } else {
                    n
                }
            }
            None => self.n_geom,
        };
        Hit {
            t,
            p,
            n_geom: self.n_geom,
            n_shading,
            uv: match self.uvs {
                Some(t) => b[0] * t[0] + b[1] * t[1] + b[2] * t[2],
                None => Vec2::new(b[1], b[2]),
            },
            dpdu: self.dpdu(),
            dpduv: self.dpduv(),
            prim: 0,
        }
    }

    /// ∂p/∂u and ∂p/∂v with their lengths: from the texture coordinates
    /// (pbrt-v4 §6.5.3: [Δu₁ Δv₁; Δu₂ Δv₂] (∂p/∂u, ∂p/∂v)ᵀ = (Δp₁, Δp₂)ᵀ),
    /// the edges v0 → v1 and v0 → v2 without them (`uv` is then
    /// (b1, b2)), zero where the coordinates are degenerate.
    fn dpduv(&self) -> [Vec3; 2] {
        let (dp1, dp2) = (self.p[1] - self.p[0], self.p[2] - self.p[0]);
        let Some(t) = self.uvs else {
            return [dp1, dp2];
        };
        let (d1, d2) = (t[1] - t[0], t[2] - t[0]);
        let det = d1.x * d2.y - d1.y * d2.x;
        if det.abs() < 1e-12 {
            return [Vec3::ZERO; 2];
        }
        [
            (d2.y * dp1 - d1.y * dp2) / det,
            (d1.x * dp2 - d2.x * dp1) / det,
        ]
    }

    /// The unit tangent ∂p/∂u: from the texture coordinates' derivatives
    /// (pbrt-v4 §6.5.3), or the edge v0 → v1 (∂p/∂b1) without them or where
    /// they are degenerate.
    fn dpdu(&self) -> Vec3 {
        let (dp1, dp2) = (self.p[1] - self.p[0], self.p[2] - self.p[0]);
        let edge = dp1.normalize_or(Vec3::X);
        let Some(t) = self.uvs else {
            return edge;
        };
        let (d1, d2) = (t[1] - t[0], t[2] - t[0]);
        let det = d1.x * d2.y - d1.y * d2.x;
        if det.abs() < 1e-12 {
            return edge;
        }
        ((d2.y * dp1 - d1.y * dp2) / det).normalize_or(edge)
    }

    /// Whether the ray meets the triangle with `t` in `(t_min, t_max)`.
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.solve(ray, t_min, t_max).is_some()
    }

    /// World bounds of the three vertices.
    pub fn bounds(&self) -> Aabb {
        Aabb::new(self.p[0], self.p[1]).union_point(self.p[2])
    }
}

/// A ray prepared for [`watertight`] (Woop et al. 2013 §3): the axes
/// permuted so that its largest direction component is z, and the shear that
/// maps its direction onto +z. It depends on the ray alone, so the
/// accelerator computes it once per ray, not once per triangle.
#[derive(Debug, Clone, Copy)]
pub struct WatertightRay {
    origin: Vec3,
    /// The permutation: world axes that become x, y and z.
    k: [usize; 3],
    /// Shear `(−d_x / d_z, −d_y / d_z, 1 / d_z)` of the permuted direction;
    /// `None` where `d_z` is 0 (a zero or NaN direction), which meets nothing.
    shear: Option<Vec3>,
}

impl WatertightRay {
    /// The prepared form of `ray`.
    #[inline]
    pub fn new(ray: &Ray) -> WatertightRay {
        let d_abs = ray.dir.abs();
        let kz = if d_abs.x > d_abs.y && d_abs.x > d_abs.z {
            0
        } else if d_abs.y > d_abs.z {
            1
        } else {
            2
        };
        let k = [(kz + 1) % 3, (kz + 2) % 3, kz];
        let d = Vec3::new(ray.dir[k[0]], ray.dir[k[1]], ray.dir[k[2]]);
        WatertightRay {
            origin: ray.origin,
            k,
            shear: (d.z != 0.0).then(|| Vec3::new(-d.x / d.z, -d.y / d.z, 1.0 / d.z)),
        }
    }
}

/// Woop, Benthin & Wald 2013: where the prepared ray `w` meets the triangle
/// with world-space vertices `p`, as the hit `t` in `(t_min, t_max)` and the
/// barycentrics `[b0, b1, b2]` (weights of `p[0]`, `p[1]`, `p[2]`).
#[inline]
pub fn watertight(
    w: &WatertightRay,
    p: &[Vec3; 3],
    t_min: f32,
    t_max: f32,
) -> Option<(f32, [f32; 3])> {
    let s = w.shear?;
    let [kx, ky, kz] = w.k;
    // Translate to the ray origin, permute, and shear so that the ray is +z
    let q = p.map(|v| {
        let v = v - w.origin;
        let v = Vec3::new(v[kx], v[ky], v[kz]);
        Vec3::new(v.x + s.x * v.z, v.y + s.y * v.z, v.z * s.z)
    });
    // Edge functions; e_i is the signed area opposite vertex i
    let mut e = [
        q[1].x * q[2].y - q[1].y * q[2].x,
        q[2].x * q[0].y - q[2].y * q[0].x,
        q[0].x * q[1].y - q[0].y * q[1].x,
    ];
    // Fall back to double precision exactly on an edge (Woop et al. §3)
    if e.contains(&0.0) {
        let f = |a: usize, b: usize| {
            (q[a].x as f64 * q[b].y as f64 - q[a].y as f64 * q[b].x as f64) as f32
        };
        e = [f(1, 2), f(2, 0), f(0, 1)];
    }
    let any_neg = e.iter().any(|&x| x < 0.0);
    let any_pos = e.iter().any(|&x| x > 0.0);
    if any_neg && any_pos {
        return None;
    }
    let det = e[0] + e[1] + e[2];
    if det == 0.0 {
        return None;
    }
    // Interpolate the scaled depths: t = Σ e_i z_i / det
    let t = (e[0] * q[0].z + e[1] * q[1].z + e[2] * q[2].z) / det;
    if !(t > t_min && t < t_max) {
        return None;
    }
    Some((t, [e[0] / det, e[1] / det, e[2] / det]))
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f32 = f32::INFINITY;

    fn xy_triangle() -> Triangle {
        // Counter-clockwise seen from +z
        Triangle::new([Vec3::ZERO, Vec3::X, Vec3::Y], None, &Transform::IDENTITY).unwrap()
    }

    #[test]
    fn texture_coordinates_are_interpolated() {
        let t = [
            Vec2::new(0.5, 0.5),
            Vec2::new(2.5, 0.5),
            Vec2::new(0.5, -1.5),
        ];
        let tri = xy_triangle().with_uvs(t);
        let ray = Ray::new(Vec3::new(0.2, 0.3, 2.0), -Vec3::Z);
        let hit = tri.intersect(&ray, 0.0, INF).unwrap();
        // b = (0.5, 0.2, 0.3): 0.5 t0 + 0.2 t1 + 0.3 t2
        assert!(
            (hit.uv - Vec2::new(0.9, -0.1)).length() < 1e-6,
            "{}",
            hit.uv
        );
        // Non-finite coordinates are dropped: barycentrics again
        let plain = xy_triangle().with_uvs([Vec2::NAN, Vec2::ZERO, Vec2::ONE]);
        let hit = plain.intersect(&ray, 0.0, INF).unwrap();
        assert!((hit.uv - Vec2::new(0.2, 0.3)).length() < 1e-6);
    }

    #[test]
    fn barycentrics_and_normal() {
        let tri = xy_triangle();
        assert_eq!(tri.normal(), Vec3::Z);
        let ray = Ray::new(Vec3::new(0.2, 0.3, 2.0), -Vec3::Z);
        let hit = tri.intersect(&ray, 0.0, INF).unwrap();
        assert!((hit.t - 2.0).abs() < 1e-6);
        // p = b0 v0 + b1 v1 + b2 v2 with v1 = x, v2 = y: b1 = 0.2, b2 = 0.3
        assert!((hit.uv - Vec2::new(0.2, 0.3)).length() < 1e-6);
        assert!((hit.p - Vec3::new(0.2, 0.3, 0.0)).length() < 1e-6);
        assert_eq!(hit.n_geom, Vec3::Z);
        // From behind: same front-face normal
        let back = Ray::new(Vec3::new(0.2, 0.3, -2.0), Vec3::Z);
        assert_eq!(tri.intersect(&back, 0.0, INF).unwrap().n_geom, Vec3::Z);
    }

    #[test]
    fn rays_just_outside_the_edges_miss() {
        let tri = xy_triangle();
        let e = 1e-4;
        let outside = [
            Vec3::new(0.5, -e, 1.0),          // below edge v0 v1
            Vec3::new(-e, 0.5, 1.0),          // left of edge v2 v0
            Vec3::new(0.5 + e, 0.5 + e, 1.0), // beyond edge v1 v2
            Vec3::new(1.0 + e, 0.0, 1.0),     // past vertex v1
        ];
        for o in outside {
            assert!(
                tri.intersect(&Ray::new(o, -Vec3::Z), 0.0, INF).is_none(),
                "{o}"
            );
            let inside = o.lerp(Vec3::new(0.3, 0.3, 1.0), 0.01);
            assert!(
                tri.intersect(&Ray::new(inside, -Vec3::Z), 0.0, INF)
                    .is_some(),
                "{inside}"
            );
        }
        // Parallel to the plane: miss
        assert!(tri
            .intersect(&Ray::new(Vec3::new(-1.0, 0.2, 0.0), Vec3::X), 0.0, INF)
            .is_none());
    }

    #[test]
    fn shared_edges_are_watertight() {
        // Two triangles of a tilted quad share the diagonal v1 v2; rays aimed
        // exactly at points of the diagonal must hit at least one of them
        let xf = Transform::rotate(Vec3::new(1.0, 1.0, 0.3), 33.0).unwrap();
        let [a, b, c, d] = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)];
        let t1 = Triangle::new([a, b, c], None, &xf).unwrap();
        let t2 = Triangle::new([b, d, c], None, &xf).unwrap();
        let origin = Vec3::new(0.31, 0.17, 3.0);
        for i in 1..2000 {
            let s = i as f32 / 2000.0;
            let target = xf.point(b.lerp(c, s));
            let ray = Ray::new(origin, (target - origin).normalize());
            assert!(
                t1.occluded(&ray, 0.0, INF) || t2.occluded(&ray, 0.0, INF),
                "ray {i} leaked"
            );
        }
    }

    #[test]
    fn shading_normals_interpolate_on_the_front_side() {
        let ns = [Vec3::Z, Vec3::new(1.0, 0.0, 1.0), Vec3::new(0.0, 1.0, 1.0)];
        let tri = Triangle::new(
            [Vec3::ZERO, Vec3::X, Vec3::Y],
            Some(ns),
            &Transform::IDENTITY,
        )
        .unwrap();
        let hit = tri.intersect(&Ray::new(Vec3::new(0.5, 0.0, 1.0), -Vec3::Z), 0.0, INF);
        // Halfway along v0 v1: normalize(z + normalize(x + z))
        let expected = (Vec3::Z + Vec3::new(1.0, 0.0, 1.0).normalize()).normalize();
        let hit = hit.unwrap();
        assert!((hit.n_shading - expected).length() < 1e-5);
        // Normals pointing to the back are turned to the front
        let flipped = Triangle::new(
            [Vec3::ZERO, Vec3::X, Vec3::Y],
            Some([-Vec3::Z; 3]),
            &Transform::IDENTITY,
        )
        .unwrap();
        let hit = flipped.intersect(&Ray::new(Vec3::new(0.2, 0.2, 1.0), -Vec3::Z), 0.0, INF);
        assert_eq!(hit.unwrap().n_shading, Vec3::Z);
        // A zero vertex normal drops shading normals
        let bad = Triangle::new(
            [Vec3::ZERO, Vec3::X, Vec3::Y],
            Some([Vec3::ZERO; 3]),
            &Transform::IDENTITY,
        );
        assert!(bad.unwrap().shading_normals().is_none());
    }

    #[test]
    fn degenerate_triangles_are_errors() {
        let id = Transform::IDENTITY;
        assert!(Triangle::new([Vec3::ZERO, Vec3::X, 2.0 * Vec3::X], None, &id).is_err());
        assert!(Triangle::new([Vec3::ZERO, Vec3::ZERO, Vec3::Y], None, &id).is_err());
        assert!(Triangle::new([Vec3::ZERO, Vec3::X, Vec3::NAN], None, &id).is_err());
    }
}
