//! Normal and bump maps: a picture that tilts the shading normal, so that a
//! flat surface shades as if it had the relief the picture describes.
//!
//! Either map is a key of any material (`normal_map` or `bump_map`, one of
//! them; `docs/scene-format.md`):
//!
//! - A **normal map** holds a unit normal per texel in the surface's tangent
//!   space, its components x, y, z ∈ [−1, 1] stored as (R, G, B) = (x, y,
//!   z)/2 + ½ (a flat texel is (0.5, 0.5, 1)). x points along ∂p/∂u, z along
//!   the shading normal, y along the bitangent, which points towards
//!   increasing v (the picture's top, as glTF 2.0's, Blender's and most
//!   painting tools' "OpenGL" maps do; a "DirectX" map's green is
//!   inverted). The bitangent is n × s, turned over where the shape's
//!   (u, v) is left-handed (glTF's tangent `w`, MikkTSpace). The texels are
//!   interpolated bilinearly and normalised, as pbrt-v4's `NormalMap` and
//!   Mitsuba 3's `normalmap` do (neither filters them over a footprint: a
//!   mean of normals is not a normal).
//! - A **bump map** is a height field h(u, v) in metres over the surface.
//!   The tangents become ∂p/∂u′ = s_u + n ∂h/∂u and ∂p/∂v′ = s_v + n ∂h/∂v
//!   (s_u, s_v the tangents ∂p/∂u, ∂p/∂v made orthogonal to n), and the
//!   normal their cross product (Blinn 1978, without the term of the
//!   normal's own change, which a small h makes negligible; Mitsuba 3's
//!   `bumpmap` computes the same). ∂h/∂u, ∂h/∂v are the derivatives of the
//!   bilinear interpolation ([`ScalarTexture::sample_with_gradient`]).
//!
//! **Leaks and black faces.** A shading normal that differs from the
//! geometric one makes two kinds of artefact (Veach 1997 §5.3; Schüssler et
//! al. 2017 §2). Where the viewer is above the surface but below the tilted
//! normal, a BSDF in the shading frame sees light arriving from behind and
//! returns nothing: black patches on faces seen at grazing angles. And a
//! direction sampled above the tilted normal can lie below the surface
//! itself, so that light passes through an opaque surface. newton handles
//! the first by adapting the normal to the view (Keller et al. 2017, "The
//! Iray light transport simulation and rendering system", §A.3, as Cycles
//! does): where the mirror direction of `wo` about the tilted normal falls
//! below the surface, or within a margin above it, the normal is turned
//! towards the geometric one, in the plane they span, until the mirror
//! direction lies at the margin ([`adapt_to_view`]); then `wo` is always
//! above the shading normal and the mirror direction above the surface.
//! The second by the integrators: a sampled direction is followed only
//! where the shading and the geometric normal agree on its side
//! (`SurfaceInteraction::keeps`), as Mitsuba 3's `normalmap` and pbrt-v3
//! do; light from below the surface never reaches a reflection. The energy
//! of the lobe that lies below the surface is lost, not leaked: a white
//! surface's albedo stays ≤ 1 (tested). Schüssler et al.'s microfacet-based
//! normal mapping would keep that energy too, at the price of a random walk
//! per evaluation.

use super::scalar_map::ScalarTexture;
use crate::geometry::Frame;
use glam::{Vec2, Vec3};
use std::sync::Arc;

/// What tilts a material's shading normal.
#[derive(Clone, Debug, PartialEq)]
pub enum NormalMap {
    /// Tangent-space normals: the x, y and z components, each in [−1, 1].
    Normals(Arc<[ScalarTexture; 3]>),
    /// A height field over the surface, m.
    Bump(Arc<ScalarTexture>),
}

impl NormalMap {
    /// The tilted unit normal on the side of `n` (the shape's unit shading
    /// normal, on its front), at the hit's surface coordinates `uv`, with
    /// `dpdu` the unit tangent and `dpduv` ∂p/∂u, ∂p/∂v with their lengths
    /// (`geometry::Hit`). Where the shape has no usable tangents (zero
    /// ∂p/∂v) the map's tilt cannot be placed and `n` is returned.
    pub fn normal(&self, n: Vec3, dpdu: Vec3, dpduv: [Vec3; 2], uv: Vec2) -> Vec3 {
        match self {
            NormalMap::Normals(xyz) => tangent_normal(xyz, n, dpdu, dpduv[1], uv),
            NormalMap::Bump(height) => bumped_normal(height, n, dpduv, uv),
        }
    }
}

/// The normal map's normal at `uv` in the frame of `n`: x along `dpdu` made
/// orthogonal to `n`, y along n × x, turned towards `dpdv`.
fn tangent_normal(xyz: &[ScalarTexture; 3], n: Vec3, dpdu: Vec3, dpdv: Vec3, uv: Vec2) -> Vec3 {
    let along = dpdu - n * n.dot(dpdu);
    if dpdv.length_squared() == 0.0 || along.length_squared() < 1e-12 {
        return n;
    }
    let frame = Frame::from_normal_tangent(n, along);
    // The bitangent points towards increasing v whatever the shape's
    // handedness
    let t = if frame.t.dot(dpdv) < 0.0 {
        -frame.t
    } else {
        frame.t
    };
    let [x, y, z] = [0, 1, 2].map(|k| xyz[k].sample(uv));
    (x * frame.s + y * t + z * n).normalize_or(n)
}

/// The bump map's normal at `uv`: the cross product of the tangents tilted
/// by the height's slope, on the side of `n`.
fn bumped_normal(height: &ScalarTexture, n: Vec3, [dpdu, dpdv]: [Vec3; 2], uv: Vec2) -> Vec3 {
    // The tangents in the shading plane
    let su = dpdu - n * n.dot(dpdu);
    let sv = dpdv - n * n.dot(dpdv);
    let flat = su.cross(sv);
    let side = flat.dot(n);
    if side == 0.0 || !side.is_finite() {
        return n;
    }
    let (_, grad) = height.sample_with_gradient(uv);
    let bumped = (su + n * grad.x).cross(sv + n * grad.y);
    (bumped * side.signum()).normalize_or(n)
}

/// How far above the surface the mirror direction of the adapted normal
/// lies at least, as cos θ: min(0.9 cos θ_o, 0.01), a reflection at least
/// as shallow as the incoming ray where that is steeper than 0.01 (Cycles'
/// `ensure_valid_specular_reflection` chose these numbers).
fn margin(cos_o: f32) -> f32 {
    (0.9 * cos_o).min(0.01)
}

/// The shading normal `n` (unit, on the side of `wo`) adapted to the view
/// `wo` (unit, above the geometric normal `n_geom`): `n` itself where the
/// mirror direction 2(wo·n)n − wo lies at least [`margin`] above the
/// surface; else the unit normal in the plane of `n` and `n_geom`, between
/// them, nearest `n` whose mirror direction lies at the margin (Keller et
/// al. 2017 §A.3).
///
/// With n = x̂ sin φ + ĝ cos φ (x̂ the unit tangent n leans along, ĝ =
/// n_geom) and wo's components o_x, o_z, the mirror direction's height is
/// 2(o_x sin φ + o_z cos φ) cos φ − o_z; setting it to the margin m and
/// squaring gives, for c² = cos² φ, 4a c⁴ − 2b c² + (m + o_z)² = 0 with a
/// = o_x² + o_z², b = 2(a + o_z m). Of its roots, the one that solves the
/// unsquared equation and lies between `n` and `n_geom` is kept, the one
/// nearer `n` where both do.
pub fn adapt_to_view(n: Vec3, n_geom: Vec3, wo: Vec3) -> Vec3 {
    let o_z = wo.dot(n_geom);
    let m = margin(o_z);
    // The height above the surface of the mirror direction of wo about n
    let height = |n: Vec3| 2.0 * wo.dot(n) * n.dot(n_geom) - o_z;
    if height(n) >= m {
        return n;
    }
    let Some(x) = (n - n_geom * n.dot(n_geom)).try_normalize() else {
        return n_geom;
    };
    let o_x = wo.dot(x);
    let a = o_x * o_x + o_z * o_z;
    let b = 2.0 * (a + o_z * m);
    let c = (m + o_z) * (m + o_z);
    let root = (b * b - 4.0 * a * c).max(0.0).sqrt();
    // cos² φ of each root, the larger tilt (smaller cos φ) first
    let normal_of = |cos2: f32| {
        let cos = cos2.clamp(0.0, 1.0).sqrt();
        x * (1.0 - cos * cos).max(0.0).sqrt() + n_geom * cos
    };
    let cos_n = n.dot(n_geom);
    [(b - root) / (4.0 * a), (b + root) / (4.0 * a)]
        .into_iter()
        .map(normal_of)
        .find(|&c| c.dot(n_geom) >= cos_n - 1e-6 && (height(c) - m).abs() <= 1e-3)
        .unwrap_or(n_geom)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{UvTransform, Wrap};

    fn constant_map(value: f32) -> ScalarTexture {
        ScalarTexture::new(1, 1, vec![value], Wrap::Repeat, UvTransform::IDENTITY).unwrap()
    }

    fn normals(x: f32, y: f32, z: f32) -> NormalMap {
        NormalMap::Normals(Arc::new([x, y, z].map(constant_map)))
    }

    /// The height of the mirror direction of `wo` about `n` above the
    /// surface of normal z.
    fn reflected_height(n: Vec3, wo: Vec3) -> f32 {
        2.0 * wo.dot(n) * n.z - wo.z
    }

    #[test]
    fn a_flat_normal_map_gives_the_shading_normal_itself() {
        let n = Vec3::new(0.3, 0.1, 0.9).normalize();
        let dpduv = [Vec3::X * 2.0, Vec3::Y * 3.0];
        let tilted = normals(0.0, 0.0, 1.0).normal(n, Vec3::X, dpduv, Vec2::ZERO);
        assert!((tilted - n).length() < 1e-6, "{tilted}");
    }

    #[test]
    fn red_tilts_towards_u_and_green_towards_v_whatever_the_handedness() {
        // 30° towards +x in tangent space: (sin 30°, 0, cos 30°)
        let (s, c) = 30f32.to_radians().sin_cos();
        let along_u = normals(s, 0.0, c);
        let along_v = normals(0.0, s, c);
        for dpdv in [Vec3::Y, -Vec3::Y] {
            let dpduv = [Vec3::X, dpdv];
            let nu = along_u.normal(Vec3::Z, Vec3::X, dpduv, Vec2::ZERO);
            assert!((nu - Vec3::new(s, 0.0, c)).length() < 1e-6, "{nu}");
            let nv = along_v.normal(Vec3::Z, Vec3::X, dpduv, Vec2::ZERO);
            assert!((nv - Vec3::new(0.0, s, c) * Vec3::new(1.0, dpdv.y, 1.0)).length() < 1e-6);
        }
    }

    #[test]
    fn a_ramp_of_heights_tilts_the_normal_by_its_slope() {
        // h = 0.2 u over a plane with ∂p/∂u = 2x̂ m: the surface rises 0.1 m
        // per metre along x, so its normal is (−0.1, 0, 1)/√1.01
        let ramp =
            ScalarTexture::new(2, 1, vec![0.05, 0.15], Wrap::Clamp, UvTransform::IDENTITY).unwrap();
        let bump = NormalMap::Bump(Arc::new(ramp));
        let dpduv = [Vec3::X * 2.0, Vec3::Y];
        let n = bump.normal(Vec3::Z, Vec3::X, dpduv, Vec2::new(0.5, 0.5));
        let expected = Vec3::new(-0.1, 0.0, 1.0).normalize();
        assert!((n - expected).length() < 1e-6, "{n}");
        // The same ramp seen from a left-handed parametrisation
        let flipped = bump.normal(Vec3::Z, Vec3::X, [dpduv[0], -Vec3::Y], Vec2::new(0.5, 0.5));
        assert!((flipped - expected).length() < 1e-6, "{flipped}");
    }

    #[test]
    fn the_adapted_normal_reflects_the_view_to_the_margin_and_leans_least() {
        // Over a grid of views and tilts, the adapted normal leaves the
        // mirror direction at the margin (1e-4: f32 round-off of the
        // quartic's roots) and is the least bent of the normals in the
        // plane that do so (a search in steps of 1e-4 rad).
        let g = Vec3::Z;
        for tilt_deg in [10.0f32, 35.0, 60.0, 85.0] {
            for view_deg in [-88.0f32, -70.0, -30.0, 0.0, 40.0, 75.0, 89.0] {
                let (st, ct) = tilt_deg.to_radians().sin_cos();
                let n = Vec3::new(st, 0.0, ct);
                let (sv, cv) = view_deg.to_radians().sin_cos();
                let wo = Vec3::new(sv, 0.0, cv);
                let adapted = adapt_to_view(n, g, wo);
                let m = margin(wo.z);
                if reflected_height(n, wo) >= m {
                    assert_eq!(adapted, n);
                    continue;
                }
                let h = reflected_height(adapted, wo);
                assert!(
                    (h - m).abs() < 1e-4,
                    "tilt {tilt_deg} view {view_deg}: {h} vs {m}"
                );
                assert!(adapted.z >= n.z && adapted.x >= 0.0);
                assert!(wo.dot(adapted) > 0.0);
                let least = (0..=(tilt_deg.to_radians() / 1e-4) as i32)
                    .map(|k| tilt_deg.to_radians() - k as f32 * 1e-4)
                    .find(|phi| reflected_height(Vec3::new(phi.sin(), 0.0, phi.cos()), wo) >= m)
                    .unwrap();
                let phi = adapted.x.atan2(adapted.z);
                assert!(
                    (phi - least).abs() < 2e-3,
                    "{tilt_deg} {view_deg}: {phi} vs {least}"
                );
            }
        }
    }
}
