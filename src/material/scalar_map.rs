//! Scalar maps: one number per texel of a picture, over a surface's (u, v),
//! for the parameters a picture can paint: a microfacet roughness α and a
//! thin film's thickness in nm (`material::thickness`).
//!
//! A map's texels hold the parameter itself, in its own unit: the scene
//! builder maps each texel's value v ∈ [0, 1] (or an OpenEXR's value as
//! it is) linearly to `black + (white − black)·v` once, when the scene is
//! built, and checks the result's range there. A lookup then interpolates
//! bilinearly between texel centres; interpolating the mapped values is
//! interpolating the texels and mapping the result, as the map is linear.
//! The interpolation is written t₀ + (t₁ − t₀)·f, so a map whose texels
//! are all equal gives that value exactly, bit for bit.
//!
//! Texture coordinates, their transform and the wrap are those of the
//! colour textures (`material::texture`): the picture covers [0, 1]² of
//! (u′, v′), its first row at v′ = 1.
//!
//! A roughness map makes a surface rough everywhere: where it gives α
//! below [`SMOOTH_ALPHA`] the surface takes that α, the narrowest lobe
//! newton samples, not a delta reflection (a material's delta components
//! are fixed for the whole surface, `material::bsdf`). α is isotropic.

use super::microfacet::{TrowbridgeReitz, SMOOTH_ALPHA};
use super::texture::{UvTransform, Wrap};
use glam::Vec2;
use std::sync::Arc;

/// A picture of one number per texel, row-major from the top, in the unit
/// of the parameter it drives.
#[derive(Clone, Debug, PartialEq)]
pub struct ScalarTexture {
    width: usize,
    height: usize,
    texels: Vec<f32>,
    /// Beyond [0, 1]².
    pub wrap: Wrap,
    /// From the shape's coordinates to the texture's.
    pub transform: UvTransform,
}

impl ScalarTexture {
    /// A map of `width` × `height` texels, row-major from the top; `None` if
    /// the sizes do not match, one is 0, or a texel is not finite.
    pub fn new(
        width: usize,
        height: usize,
        texels: Vec<f32>,
        wrap: Wrap,
        transform: UvTransform,
    ) -> Option<Self> {
        let sized = width > 0 && height > 0 && texels.len() == width.checked_mul(height)?;
        (sized && texels.iter().all(|t| t.is_finite())).then_some(Self {
            width,
            height,
            texels,
            wrap,
            transform,
        })
    }

    /// The smallest and the largest texel.
    pub fn range(&self) -> (f32, f32) {
        let min = self.texels.iter().copied().fold(f32::INFINITY, f32::min);
        let max = self
            .texels
            .iter()
            .copied()
            .fold(f32::NEG_INFINITY, f32::max);
        (min, max)
    }

    /// The value at the shape's `uv`, bilinear between texel centres.
    #[inline]
    pub fn sample(&self, uv: Vec2) -> f32 {
        let ([t00, t10, t01, t11], f) = self.corners(uv);
        let top = lerp(t00, t10, f.x);
        let bottom = lerp(t01, t11, f.x);
        lerp(top, bottom, f.y)
    }

    /// The value at `uv` and its gradient (∂/∂u, ∂/∂v, per unit of the
    /// shape's u and v): the derivatives of the bilinear interpolation
    /// itself, constant along each texel's rows and columns, through the
    /// texture's transform (x = u′W − ½ across, y = (1 − v′)H − ½ down).
    /// What a bump map's slope is (Mitsuba 3's `eval_1_grad` of a bilinear
    /// bitmap is the same).
    #[inline]
    pub fn sample_with_gradient(&self, uv: Vec2) -> (f32, Vec2) {
        let ([t00, t10, t01, t11], f) = self.corners(uv);
        let value = lerp(lerp(t00, t10, f.x), lerp(t01, t11, f.x), f.y);
        // ∂/∂x and ∂/∂y in texels, x across and y down
        let d_dx = lerp(t10 - t00, t11 - t01, f.y);
        let d_dy = lerp(t01 - t00, t11 - t10, f.x);
        let along = |duv: Vec2| {
            let dst = self.transform.apply_vector(duv);
            d_dx * dst.x * self.width as f32 - d_dy * dst.y * self.height as f32
        };
        (value, Vec2::new(along(Vec2::X), along(Vec2::Y)))
    }

    /// The four texels around `uv` (top left, top right, bottom left,
    /// bottom right) and the point's fractions between them across and down.
    #[inline]
    fn corners(&self, uv: Vec2) -> ([f32; 4], Vec2) {
        let st = self.transform.apply(uv);
        // Texel centres at (i + ½)/W across and (j + ½)/H down from the top
        let x = st.x * self.width as f32 - 0.5;
        let y = (1.0 - st.y) * self.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (i0, j0) = (x0 as i64, y0 as i64);
        let (i1, j1) = (i0.saturating_add(1), j0.saturating_add(1));
        let texels = [
            self.texel(i0, j0),
            self.texel(i1, j0),
            self.texel(i0, j1),
            self.texel(i1, j1),
        ];
        (texels, Vec2::new(x - x0, y - y0))
    }

    /// Texel (i, j), wrapped or clamped.
    #[inline]
    fn texel(&self, i: i64, j: i64) -> f32 {
        let index = |i: i64, n: usize| match self.wrap {
            Wrap::Repeat => i.rem_euclid(n as i64) as usize,
            Wrap::Clamp => i.clamp(0, n as i64 - 1) as usize,
        };
        self.texels[index(j, self.height) * self.width + index(i, self.width)]
    }
}

/// t₀ + (t₁ − t₀)·f: exactly t₀ where t₁ = t₀.
#[inline]
fn lerp(t0: f32, t1: f32, f: f32) -> f32 {
    t0 + (t1 - t0) * f
}

/// A rough surface's GGX roughness: one distribution everywhere, or an
/// isotropic α painted by a map.
#[derive(Clone, Debug, PartialEq)]
pub enum Roughness {
    /// The same α_x, α_y everywhere.
    Constant(TrowbridgeReitz),
    /// α at each (u, v), dimensionless, in [0, 1].
    Map(Arc<ScalarTexture>),
}

impl From<TrowbridgeReitz> for Roughness {
    fn from(d: TrowbridgeReitz) -> Self {
        Roughness::Constant(d)
    }
}

impl Roughness {
    /// The microfacet distribution at the shape's `uv`: f, the pdf and
    /// sampling all ask here with the hit's `uv`, so they see the same α.
    #[inline]
    pub fn at(&self, uv: Vec2) -> TrowbridgeReitz {
        match self {
            Roughness::Constant(d) => *d,
            Roughness::Map(map) => {
                let alpha = map.sample(uv).max(SMOOTH_ALPHA);
                TrowbridgeReitz::new(alpha, alpha)
            }
        }
    }

    /// True if α differs along the tangent and the bitangent (a map's α is
    /// isotropic).
    pub fn is_anisotropic(&self) -> bool {
        matches!(self, Roughness::Constant(d) if d.alpha_x != d.alpha_y)
    }

    /// True if α varies with the surface coordinates.
    pub fn uses_uv(&self) -> bool {
        matches!(self, Roughness::Map(_))
    }
}

/// The distribution of an optional roughness at `uv`; `None` for a smooth
/// surface.
#[inline]
pub fn microfacets_at(roughness: &Option<Roughness>, uv: Vec2) -> Option<TrowbridgeReitz> {
    roughness.as_ref().map(|r| r.at(uv))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn map(width: usize, height: usize, texels: Vec<f32>, wrap: Wrap) -> ScalarTexture {
        ScalarTexture::new(width, height, texels, wrap, UvTransform::IDENTITY).unwrap()
    }

    #[test]
    fn texel_centres_give_their_values_and_between_them_the_blend() {
        // Centres at u = 1/4 and 3/4 of a row of two: there the texels,
        // halfway their mean, a quarter of the way 3:1 (f32: 1e-6)
        let m = map(2, 1, vec![200.0, 800.0], Wrap::Clamp);
        for (u, expected) in [(0.25, 200.0), (0.75, 800.0), (0.5, 500.0), (0.375, 350.0)] {
            let v = m.sample(Vec2::new(u, 0.5));
            assert!((v - expected).abs() < 1e-6 * expected, "u {u}: {v}");
        }
        // The first row is the top: v = 3/4 of a column of two
        let column = map(1, 2, vec![0.9, 0.1], Wrap::Clamp);
        assert_eq!(column.sample(Vec2::new(0.5, 0.75)), 0.9);
        assert_eq!(column.sample(Vec2::new(0.5, 0.25)), 0.1);
    }

    #[test]
    fn equal_texels_give_their_value_exactly_everywhere() {
        // t₀ + (t₁ − t₀)·f is t₀ when t₁ = t₀, whatever f: no rounding
        let m = map(3, 2, vec![0.3; 6], Wrap::Repeat);
        for uv in [
            Vec2::new(0.1, 0.7),
            Vec2::new(-3.3, 0.01),
            Vec2::new(0.51, 9.2),
        ] {
            assert_eq!(m.sample(uv), 0.3);
        }
    }

    #[test]
    fn beyond_the_picture_it_repeats_or_clamps() {
        let repeat = map(2, 1, vec![0.2, 0.6], Wrap::Repeat);
        let clamp = map(2, 1, vec![0.2, 0.6], Wrap::Clamp);
        let at = |m: &ScalarTexture, u: f32| m.sample(Vec2::new(u, 0.5));
        assert!((at(&repeat, 1.25) - 0.2).abs() < 1e-6);
        assert!((at(&repeat, 1.0) - 0.4).abs() < 1e-6);
        assert!((at(&clamp, 7.5) - 0.6).abs() < 1e-6);
        assert!((at(&clamp, -3.0) - 0.2).abs() < 1e-6);
    }

    #[test]
    fn a_map_refuses_wrong_sizes_and_values_that_are_not_finite() {
        let id = UvTransform::IDENTITY;
        assert!(ScalarTexture::new(2, 2, vec![0.5; 3], Wrap::Clamp, id).is_none());
        assert!(ScalarTexture::new(0, 3, vec![0.5; 3], Wrap::Clamp, id).is_none());
        assert!(ScalarTexture::new(3, 1, vec![0.5, f32::NAN, 0.1], Wrap::Clamp, id).is_none());
        let m = map(3, 1, vec![0.5, -2.0, 7.0], Wrap::Clamp);
        assert_eq!(m.range(), (-2.0, 7.0));
    }

    #[test]
    fn the_gradient_is_the_slope_of_the_interpolation_through_the_transform() {
        // Central differences of `sample` over 1e-4 (inside one texel, where
        // the bilinear value is smooth) against the analytic gradient, with
        // a scale, a rotation and an offset; f32 differences of values ~1
        // over 2e-4 are good to ~1e-3 relative
        let transform = UvTransform {
            scale: Vec2::new(2.0, 0.5),
            rotate_rad: 0.6,
            offset: Vec2::new(0.1, -0.3),
        };
        let texels = vec![0.1, 0.7, 0.3, 0.9, 0.2, 0.5, 0.8, 0.4, 0.6];
        let m = ScalarTexture::new(3, 3, texels, Wrap::Repeat, transform).unwrap();
        for uv in [
            Vec2::new(0.13, 0.41),
            Vec2::new(0.77, 0.05),
            Vec2::new(0.4, 0.9),
        ] {
            let (value, grad) = m.sample_with_gradient(uv);
            assert_eq!(value, m.sample(uv));
            let h = 1e-4;
            let du = (m.sample(uv + Vec2::X * h) - m.sample(uv - Vec2::X * h)) / (2.0 * h);
            let dv = (m.sample(uv + Vec2::Y * h) - m.sample(uv - Vec2::Y * h)) / (2.0 * h);
            let tol = 2e-3 * grad.length().max(1.0);
            assert!(
                (grad - Vec2::new(du, dv)).length() < tol,
                "{uv}: {grad} vs {du}, {dv}"
            );
        }
    }

    #[test]
    fn a_roughness_map_is_isotropic_and_never_below_the_smooth_bound() {
        let m = Roughness::Map(Arc::new(map(2, 1, vec![0.0, 0.5], Wrap::Clamp)));
        let smooth = m.at(Vec2::new(0.25, 0.5));
        assert_eq!(
            (smooth.alpha_x, smooth.alpha_y),
            (SMOOTH_ALPHA, SMOOTH_ALPHA)
        );
        let rough = m.at(Vec2::new(0.75, 0.5));
        assert_eq!((rough.alpha_x, rough.alpha_y), (0.5, 0.5));
        assert!(!m.is_anisotropic() && m.uses_uv());
        let c = Roughness::from(TrowbridgeReitz::new(0.1, 0.4));
        assert!(c.is_anisotropic() && !c.uses_uv());
        assert_eq!(c.at(Vec2::new(0.3, 0.9)), TrowbridgeReitz::new(0.1, 0.4));
    }
}
