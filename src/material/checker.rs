//! A checkerboard pattern for the diffuse colour of `diffuse` and `phong`
//! surfaces: squares of side `size` in the surface's (u, v) coordinates
//! alternate between the material's own colour and `reflectance` (pbrt-v4's
//! `CheckerboardTexture`, §10.5.1, without its antialiasing).
//!
//! (u, v) are metres along the plane for planes, the face coordinates in [0, 1]
//! for boxes, (φ/2π, θ/π) for spheres, and for triangles the mesh's texture
//! coordinates where the mesh has them (OBJ `vt`, PLY `u`/`v`, inline `uvs`),
//! else the barycentrics.
//!
//! | key           | type     | default | unit                        |
//! |---------------|----------|---------|-----------------------------|
//! | `size`        | number   | 1.0     | side of a square, in (u, v) units, > 0 |
//! | `reflectance` | spectrum | 0.1     | colour of the odd squares, [0, 1] |
//!
//! ```toml
//! [materials.floor]
//! type = "diffuse"
//! reflectance = 0.8
//! checker = { size = 0.5, reflectance = 0.1 }
//! ```

use crate::spectrum::Spectrum;
use glam::Vec2;

/// Alternating squares of side `size` in (u, v).
#[derive(Clone, Debug, PartialEq)]
pub struct Checker {
    /// Side of a square in (u, v) units.
    pub size: f32,
    /// Colour of the odd squares.
    pub reflectance: Spectrum,
}

impl Checker {
    /// True on the squares where ⌊u/size⌋ + ⌊v/size⌋ is odd.
    #[inline]
    pub fn is_odd(&self, uv: Vec2) -> bool {
        let cell = uv / self.size;
        floor_i64(cell.x).wrapping_add(floor_i64(cell.y)) & 1 == 1
    }
}

/// ⌊x⌋ as an integer (saturating at the ends of `i64`, 0 for NaN), without
/// libm: `f32::floor` is a `floorf` call on x86-64 without SSE4.1, and the
/// checker is looked up several times per path vertex.
#[inline]
fn floor_i64(x: f32) -> i64 {
    let t = x as i64;
    // Truncation rounds negative non-integers up: one less for those
    t.saturating_sub(((t as f32) > x) as i64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn squares_alternate_across_the_origin() {
        let c = Checker {
            size: 0.5,
            reflectance: Spectrum::constant(0.1).unwrap(),
        };
        assert!(!c.is_odd(Vec2::new(0.1, 0.1)));
        assert!(c.is_odd(Vec2::new(0.6, 0.1)));
        assert!(c.is_odd(Vec2::new(-0.1, 0.1)));
        assert!(!c.is_odd(Vec2::new(-0.1, -0.1)));
        assert!(!c.is_odd(Vec2::new(1.1, 0.1)));
    }

    #[test]
    fn floor_agrees_with_f32_floor() {
        for x in [
            0.0,
            -0.0,
            0.5,
            -0.5,
            1.0,
            -1.0,
            2.999_999_8,
            -2.999_999_8,
            1e7 + 0.5,
            -1e7 - 0.5,
            3e9,
            -3e9,
            1e30,
            -1e30,
        ] {
            assert_eq!(floor_i64(x), x.floor() as i64, "{x}");
        }
        assert_eq!(floor_i64(f32::INFINITY), i64::MAX);
        assert_eq!(floor_i64(f32::NEG_INFINITY), i64::MIN);
        assert_eq!(floor_i64(f32::NAN), 0);
    }
}
