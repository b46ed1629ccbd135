//! Spherical lens elements: a solid bounded by two spherical (or flat)
//! surfaces and a cylindrical edge.
//!
//! In object space the optical axis is +z and the element is centred on the
//! origin: the front surface has its vertex at `z = −t/2`, the back surface
//! at `z = +t/2`, and the edge is the cylinder `x² + y² = a²` of the
//! semi-diameter `a = D/2`. Radii of curvature follow the sign convention of
//! lens design (Hecht, *Optics*, 5th ed., §6.2; Zemax and pbrt-v4's realistic
//! camera likewise): `R > 0` when the centre of curvature lies on the +z side
//! of the vertex, so an equiconvex lens has `R₁ > 0`, `R₂ < 0`, and `R = ∞`
//! is a flat surface. A surface of curvature `c = 1/R` and vertex `z_v` is
//! the point set `z = z_v + s(r)` with the sag
//!
//! `s(r) = c r² / (1 + √(1 − c² r²))`,
//!
//! the cancellation-free form of `R − sign(R) √(R² − r²)`, which is also
//! exact for `c = 0`. The solid is `{ r ≤ a, z_v1 + s₁(r) ≤ z ≤ z_v2 + s₂(r) }`.
//!
//! A ray meets each sphere in up to two points; a root belongs to the lens
//! when it lies within the aperture (`r ≤ a`) and on the cap next to the
//! vertex (not the far side of the sphere). The edge cylinder counts between
//! the two surfaces' sags at `r = a`. As for [`super::Sphere`], the world ray
//! is taken to object space without renormalising, so `t` is the same in both
//! spaces and any affine placement works.

use std::f32::consts::TAU;

use glam::{Vec2, Vec3};

use super::{Aabb, GeometryError, Hit, Ray, Transform};

/// One of the two refracting surfaces, in object space.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Surface {
    /// z of the vertex (on the axis), m.
    vertex_z: f32,
    /// Curvature `1/R`, m⁻¹; 0 for a flat surface.
    curvature: f32,
}

impl Surface {
    /// The sag `s(r²)` at squared radius `r2` (m²): the surface's z offset
    /// from its vertex, m.
    #[inline]
    fn sag(&self, r2: f32) -> f32 {
        let c = self.curvature;
        c * r2 / (1.0 + (1.0 - c * c * r2).max(0.0).sqrt())
    }

    /// The unnormalised normal at `p` pointing towards −z (away from the
    /// solid for a front surface): `c·(p − centre)` with the centre at
    /// `z_v + 1/c`, which is `(0, 0, −1)` for a flat surface.
    #[inline]
    fn normal_towards_minus_z(&self, p: Vec3) -> Vec3 {
        let c = self.curvature;
        Vec3::new(c * p.x, c * p.y, c * (p.z - self.vertex_z) - 1.0)
    }

    /// The ray parameters where the object-space ray meets the surface's
    /// sphere (or plane) on the cap next to the vertex and within the
    /// semi-diameter `a` (squared: `a2`), nearest first; `INFINITY` marks no
    /// root.
    #[inline]
    fn roots(&self, r: &Ray, a2: f32) -> [f32; 2] {
        let inside = |t: f32| {
            let p = r.at(t);
            let r2 = p.x * p.x + p.y * p.y;
            // On the vertex's cap: within the aperture and, for a curved
            // surface, on the vertex side of the centre (c·(z − z_c) < 0 ⇔
            // c (z − z_v) < 1)
            r2 <= a2 && self.curvature * (p.z - self.vertex_z) < 1.0
        };
        let mut out = [f32::INFINITY; 2];
        let c = self.curvature;
        if c == 0.0 {
            if r.dir.z != 0.0 {
                let t = (self.vertex_z - r.origin.z) / r.dir.z;
                if inside(t) {
                    out[0] = t;
                }
            }
            return out;
        }
        // |o + t d − centre|² = R², solved as in sphere.rs (Haines et al.,
        // Ray Tracing Gems ch. 7): a t² + 2 b' t + cc = 0
        let radius = 1.0 / c;
        let o = r.origin - Vec3::new(0.0, 0.0, self.vertex_z + radius);
        let d = r.dir;
        let a = d.length_squared();
        let b_half = o.dot(d);
        let cc = o.length_squared() - radius * radius;
        let l = o - (b_half / a) * d;
        let disc = a * (radius * radius - l.length_squared());
        if disc < 0.0 || a == 0.0 {
            return out;
        }
        let q = -(b_half + disc.sqrt().copysign(b_half));
        let t_q = q / a;
        let t_c = if q != 0.0 { cc / q } else { t_q };
        let (t0, t1) = if t_q <= t_c { (t_q, t_c) } else { (t_c, t_q) };
        let mut k = 0;
        for t in [t0, t1] {
            if inside(t) {
                out[k] = t;
                k += 1;
            }
        }
        out
    }
}

/// Which face of the element a hit lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Face {
    Front,
    Back,
    Edge,
}

/// A lens element with spherical or flat faces, placed in the world by a
/// transform.
#[derive(Debug, Clone, PartialEq)]
pub struct Lens {
    front: Surface,
    back: Surface,
    /// Semi-diameter `a = D/2`, m.
    semi_diameter: f32,
    to_world: Transform,
}

impl Lens {
    /// A lens element with signed radii of curvature `front_radius` and
    /// `back_radius` (m; `±∞` for flat), centre thickness `thickness` (m, on
    /// the axis) and `diameter` (m), axis along object +z and centred on the
    /// origin, mapped to world space by `xf`.
    ///
    /// Errors ([`GeometryError::InvalidLens`]): a thickness or diameter that is
    /// not finite and positive; a curved surface with `|R| < D/2` (the sphere
    /// does not span the aperture) or `R = 0`; a negative edge thickness (the
    /// two faces cross inside the aperture).
    pub fn new(
        front_radius: f32,
        back_radius: f32,
        thickness: f32,
        diameter: f32,
        xf: &Transform,
    ) -> Result<Lens, GeometryError> {
        let invalid = |reason: String| GeometryError::InvalidLens { reason };
        if !(thickness.is_finite() && thickness > 0.0) {
            return Err(invalid(format!(
                "thickness must be finite and > 0 m, got {thickness}"
            )));
        }
        if !(diameter.is_finite() && diameter > 0.0) {
            return Err(invalid(format!(
                "diameter must be finite and > 0 m, got {diameter}"
            )));
        }
        let a = 0.5 * diameter;
        for (name, r) in [("front_radius", front_radius), ("back_radius", back_radius)] {
            if r.is_nan() || r == 0.0 {
                return Err(invalid(format!(
                    "{name} must be a radius of curvature with |R| ≥ diameter/2 = {a} m, or inf for a flat face; got {r}"
                )));
            }
            if r.is_finite() && r.abs() < a {
                return Err(invalid(format!(
                    "{name} = {r} m is smaller than the semi-diameter {a} m: the sphere does not span the aperture"
                )));
            }
        }
        let front = Surface {
            vertex_z: -0.5 * thickness,
            curvature: 1.0 / front_radius,
        };
        let back = Surface {
            vertex_z: 0.5 * thickness,
            curvature: 1.0 / back_radius,
        };
        let lens = Lens {
            front,
            back,
            semi_diameter: a,
            to_world: *xf,
        };
        // The gap between the faces changes monotonically with r (the sag's
        // slope grows with the curvature), so it is smallest on the axis or
        // at the edge
        let edge = lens.edge_thickness();
        if edge < 0.0 {
            return Err(invalid(format!(
                "the faces cross inside the aperture: edge thickness {edge} m < 0; make the lens at least {} m thick or its diameter smaller",
                thickness - edge
            )));
        }
        Ok(lens)
    }

    /// Thickness at the rim, `t + s₂(a) − s₁(a)`, m.
    pub fn edge_thickness(&self) -> f32 {
        let a2 = self.semi_diameter * self.semi_diameter;
        self.back.vertex_z + self.back.sag(a2) - self.front.vertex_z - self.front.sag(a2)
    }

    /// The object-to-world map.
    pub fn transform(&self) -> &Transform {
        &self.to_world
    }

    /// The nearest hit in `(t_min, t_max)` with its face and the object-space
    /// ray.
    #[inline]
    fn solve(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<(f32, Face, Ray)> {
        let r = self.to_world.inv_ray(ray);
        if !r.dir.is_finite() || r.dir == Vec3::ZERO {
            return None;
        }
        let a2 = self.semi_diameter * self.semi_diameter;
        let mut best: Option<(f32, Face)> = None;
        let mut consider = |t: f32, face: Face| {
            if t > t_min && t < t_max && best.is_none_or(|(b, _)| t < b) {
                best = Some((t, face));
            }
        };
        for t in self.front.roots(&r, a2) {
            consider(t, Face::Front);
        }
        for t in self.back.roots(&r, a2) {
            consider(t, Face::Back);
        }
        // Edge: x² + y² = a² between the two sags at r = a
        let (z_lo, z_hi) = (
            self.front.vertex_z + self.front.sag(a2),
            self.back.vertex_z + self.back.sag(a2),
        );
        let (o, d) = (
            Vec2::new(r.origin.x, r.origin.y),
            Vec2::new(r.dir.x, r.dir.y),
        );
        let qa = d.length_squared();
        if qa > 0.0 {
            let b_half = o.dot(d);
            let l = o - (b_half / qa) * d;
            let disc = qa * (a2 - l.length_squared());
            if disc >= 0.0 {
                let q = -(b_half + disc.sqrt().copysign(b_half));
                let cc = o.length_squared() - a2;
                for t in [q / qa, if q != 0.0 { cc / q } else { q / qa }] {
                    let z = r.origin.z + t * r.dir.z;
                    if z >= z_lo && z <= z_hi {
                        consider(t, Face::Edge);
                    }
                }
            }
        }
        best.map(|(t, face)| (t, face, r))
    }

    /// The closest intersection with `t` in `(t_min, t_max)`. The normal is
    /// outward; `uv = (φ / 2π, r / a)` with `φ = atan2(y, x)` in `[0, 2π)`
    /// and `r` the distance from the axis, in object space.
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let (t, face, r) = self.solve(ray, t_min, t_max)?;
        let mut p = r.at(t);
        let a = self.semi_diameter;
        let n_obj = match face {
            Face::Front => self.front.normal_towards_minus_z(p),
            Face::Back => -self.back.normal_towards_minus_z(p),
            Face::Edge => {
                // Re-project onto the cylinder
                let radial = Vec2::new(p.x, p.y).normalize_or_zero();
                p = Vec3::new(radial.x * a, radial.y * a, p.z);
                Vec3::new(radial.x, radial.y, 0.0)
            }
        };
        let n = self.to_world.normal(n_obj);
        if n == Vec3::ZERO {
            return None;
        }
        let phi = p.y.atan2(p.x);
        let phi = if phi < 0.0 { phi + TAU } else { phi };
        let radius = (p.x * p.x + p.y * p.y).sqrt();
        let along_phi = if radius > 0.0 {
            Vec3::new(-p.y, p.x, 0.0)
        } else {
            Vec3::X
        };
        Some(Hit {
            t,
            p: self.to_world.point(p),
            n_geom: n,
            n_shading: n,
            uv: Vec2::new(phi / TAU, (radius / a).min(1.0)),
            dpdu: self.to_world.vector(along_phi).normalize_or(Vec3::X),
            dpduv: [Vec3::ZERO; 2],
            prim: 0,
        })
    }

    /// Whether the ray meets the lens with `t` in `(t_min, t_max)`.
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.solve(ray, t_min, t_max).is_some()
    }

    /// Whether the world point `p` lies inside the element.
    pub fn contains(&self, p: Vec3) -> bool {
        let q = self.to_world.inv_point(p);
        let r2 = q.x * q.x + q.y * q.y;
        r2 < self.semi_diameter * self.semi_diameter
            && q.z > self.front.vertex_z + self.front.sag(r2)
            && q.z < self.back.vertex_z + self.back.sag(r2)
    }

    /// World bounds: the transformed object-space box that holds the element
    /// (the faces bulge at most to their vertex or their rim).
    pub fn bounds(&self) -> Aabb {
        let a = self.semi_diameter;
        let a2 = a * a;
        let z_min = self
            .front
            .vertex_z
            .min(self.front.vertex_z + self.front.sag(a2));
        let z_max = self
            .back
            .vertex_z
            .max(self.back.vertex_z + self.back.sag(a2));
        self.to_world.aabb(&Aabb {
            min: Vec3::new(-a, -a, z_min),
            max: Vec3::new(a, a, z_max),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const INF: f32 = f32::INFINITY;

    /// An equiconvex lens R = ±0.1 m, 20 mm thick, 80 mm across.
    fn biconvex() -> Lens {
        Lens::new(0.1, -0.1, 0.02, 0.08, &Transform::IDENTITY).unwrap()
    }

    #[test]
    fn axial_ray_meets_both_vertices() {
        let lens = biconvex();
        let ray = Ray::new(Vec3::new(0.0, 0.0, -1.0), Vec3::Z);
        let front = lens.intersect(&ray, 0.0, INF).unwrap();
        assert!((front.t - 0.99).abs() < 1e-6, "t = {}", front.t);
        assert!((front.n_geom - -Vec3::Z).length() < 1e-6);
        let back = lens.intersect(&ray, front.t + 1e-4, INF).unwrap();
        assert!((back.t - 1.01).abs() < 1e-6, "t = {}", back.t);
        assert!((back.n_geom - Vec3::Z).length() < 1e-6);
    }

    #[test]
    fn off_axis_hit_lies_on_the_sphere_with_its_normal() {
        let lens = biconvex();
        // Parallel to the axis at height h = 30 mm: the front sphere has its
        // centre at z = −0.01 + 0.1 = 0.09, so z = 0.09 − √(0.1² − h²)
        let h = 0.03;
        let ray = Ray::new(Vec3::new(0.0, h, -1.0), Vec3::Z);
        let hit = lens.intersect(&ray, 0.0, INF).unwrap();
        let z = 0.09 - (0.01f32 - h * h).sqrt();
        assert!((hit.p.z - z).abs() < 1e-6, "z = {} vs {z}", hit.p.z);
        // Outward normal: from the centre of curvature through the point,
        // reversed (the centre lies inside the solid's side)
        let expected = (hit.p - Vec3::new(0.0, 0.0, 0.09)).normalize();
        assert!((hit.n_geom - expected).length() < 1e-5);
        assert!(hit.n_geom.z < 0.0);
    }

    #[test]
    fn rays_outside_the_aperture_miss_and_the_edge_is_hit() {
        let lens = biconvex();
        // Beyond the semi-diameter: miss, although the spheres extend further
        let ray = Ray::new(Vec3::new(0.0, 0.041, -1.0), Vec3::Z);
        assert!(lens.intersect(&ray, 0.0, INF).is_none());
        // Edge thickness: 0.02 − 2 (0.1 − √(0.01 − 0.0016)) ≈ 3.3 mm
        let edge = 0.02 - 2.0 * (0.1 - (0.01f32 - 0.0016).sqrt());
        assert!((lens.edge_thickness() - edge).abs() < 1e-6);
        // A sideways ray at z = 0 hits the cylinder with a radial normal
        let side = Ray::new(Vec3::new(1.0, 0.0, 0.0), -Vec3::X);
        let hit = lens.intersect(&side, 0.0, INF).unwrap();
        assert!((hit.t - 0.96).abs() < 1e-6);
        assert!((hit.n_geom - Vec3::X).length() < 1e-6);
    }

    #[test]
    fn ray_from_inside_leaves_through_the_back() {
        let lens = biconvex();
        let ray = Ray::new(Vec3::ZERO, Vec3::new(0.0, 0.2, 1.0).normalize());
        let hit = lens.intersect(&ray, 0.0, INF).unwrap();
        assert!(hit.n_geom.z > 0.0 && hit.n_geom.dot(ray.dir) > 0.0);
        assert!(lens.contains(Vec3::ZERO));
        assert!(!lens.contains(Vec3::new(0.0, 0.0, 0.011)));
        assert!(!lens.contains(Vec3::new(0.0, 0.05, 0.0)));
    }

    #[test]
    fn meniscus_and_flat_faces() {
        // Plano-concave: flat front, concave back (R₂ > 0 curves towards +z)
        let lens = Lens::new(INF, 0.2, 0.004, 0.08, &Transform::IDENTITY).unwrap();
        let ray = Ray::new(Vec3::new(0.0, 0.03, -1.0), Vec3::Z);
        let front = lens.intersect(&ray, 0.0, INF).unwrap();
        assert!((front.p.z + 0.002).abs() < 1e-6);
        assert!((front.n_geom + Vec3::Z).length() < 1e-6);
        let back = lens.intersect(&ray, front.t + 1e-4, INF).unwrap();
        // Back sag at h = 30 mm: 0.2 − √(0.04 − 0.0009)
        let sag = 0.2 - (0.04f32 - 0.0009).sqrt();
        assert!((back.p.z - (0.002 + sag)).abs() < 1e-6);
        // Thicker at the rim than on the axis
        assert!(lens.edge_thickness() > 0.004);
    }

    #[test]
    fn placed_lens_is_hit_where_its_transform_puts_it() {
        // Axis turned from +z to +x and moved to (1, 2, 3)
        let xf = Transform::from_scale_rotate_translate(
            Vec3::ONE,
            Some((Vec3::Y, 90.0)),
            Vec3::new(1.0, 2.0, 3.0),
        )
        .unwrap();
        let lens = Lens::new(0.1, -0.1, 0.02, 0.08, &xf).unwrap();
        let ray = Ray::new(Vec3::new(-1.0, 2.0, 3.0), Vec3::X);
        let hit = lens.intersect(&ray, 0.0, INF).unwrap();
        assert!((hit.p - Vec3::new(0.99, 2.0, 3.0)).length() < 1e-5);
        assert!((hit.n_geom + Vec3::X).length() < 1e-5);
        let b = lens.bounds();
        assert!((b.min - Vec3::new(0.99, 1.96, 2.96)).length() < 1e-5);
        assert!((b.max - Vec3::new(1.01, 2.04, 3.04)).length() < 1e-5);
        assert!(lens.contains(Vec3::new(1.0, 2.0, 3.0)));
    }

    #[test]
    fn invalid_lenses_are_errors() {
        let id = Transform::IDENTITY;
        // Radius smaller than the semi-diameter
        assert!(Lens::new(0.03, -0.1, 0.02, 0.08, &id).is_err());
        // Zero radius, zero thickness, NaN diameter
        assert!(Lens::new(0.0, -0.1, 0.02, 0.08, &id).is_err());
        assert!(Lens::new(0.1, -0.1, 0.0, 0.08, &id).is_err());
        assert!(Lens::new(0.1, -0.1, 0.02, f32::NAN, &id).is_err());
        // Too thin for its curvature: the faces cross (edge < 0)
        assert!(Lens::new(0.1, -0.1, 0.005, 0.08, &id).is_err());
    }
}
