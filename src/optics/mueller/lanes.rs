//! Stokes vectors and Mueller matrices at a ray's four wavelengths, f32, one
//! `glam::Vec4` per component (the layout is explained in the
//! [module docs](super)).

use super::{Mueller, Stokes};
use glam::Vec4;
use std::ops::Mul;

/// A Stokes vector at a ray's four wavelengths: `0[k]` holds S_k at the four
/// wavelengths, so `0[0]` is the intensity spectrum (the unpolarised mode's
/// `SampledSpectrum`). One frame for all four.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Stokes4(pub [Vec4; 4]);

impl Stokes4 {
    /// Unpolarised light of intensity `s0` per wavelength.
    #[inline]
    pub fn unpolarised(s0: Vec4) -> Self {
        Self([s0, Vec4::ZERO, Vec4::ZERO, Vec4::ZERO])
    }

    /// S0 per wavelength.
    #[inline]
    pub fn intensity(&self) -> Vec4 {
        self.0[0]
    }

    /// Four f64 Stokes vectors, one per wavelength, rounded to f32.
    pub fn from_lanes(lanes: [Stokes; 4]) -> Self {
        Self(std::array::from_fn(|k| {
            Vec4::from_array(lanes.map(|s| s.0[k] as f32))
        }))
    }

    /// The Stokes vector at wavelength `i` (0–3), in f64.
    pub fn lane(&self, i: usize) -> Stokes {
        Stokes(self.0.map(|v| f64::from(v[i])))
    }
}

/// A Mueller matrix at a ray's four wavelengths: `0[row][column]` holds that
/// entry at the four wavelengths. One pair of frames for all four.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mueller4(pub [[Vec4; 4]; 4]);

impl Mueller4 {
    /// The same matrix at every wavelength (rotators, ideal elements),
    /// rounded to f32.
    pub fn splat(m: &Mueller) -> Self {
        Self(m.0.map(|row| row.map(|x| Vec4::splat(x as f32))))
    }

    /// Four f64 matrices, one per wavelength, rounded to f32.
    pub fn from_lanes(lanes: [Mueller; 4]) -> Self {
        Self(std::array::from_fn(|i| {
            std::array::from_fn(|j| Vec4::from_array(lanes.map(|m| m.0[i][j] as f32)))
        }))
    }

    /// The matrix at wavelength `i` (0–3), in f64.
    pub fn lane(&self, i: usize) -> Mueller {
        Mueller(self.0.map(|row| row.map(|v| f64::from(v[i]))))
    }
}

/// M S per wavelength: 16 four-wide multiply-adds.
impl Mul<Stokes4> for Mueller4 {
    type Output = Stokes4;
    fn mul(self, s: Stokes4) -> Stokes4 {
        Stokes4(std::array::from_fn(|i| {
            let r = &self.0[i];
            r[0] * s.0[0] + r[1] * s.0[1] + r[2] * s.0[2] + r[3] * s.0[3]
        }))
    }
}

/// M N per wavelength: N applied first, then M.
impl Mul for Mueller4 {
    type Output = Self;
    fn mul(self, n: Self) -> Self {
        Self(std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..4).map(|k| self.0[i][k] * n.0[k][j]).sum())
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::super::{dielectric_reflection, linear_polariser, rotated_element, rotator};
    use super::*;

    // The 4-wide products are the f64 ones lane by lane, to f32 rounding:
    // entries ≤ 1 and Stokes components ≤ 2, three matrix products and one
    // matrix-vector product of 4-term sums, about ten roundings of at most
    // 1.2e-7 each, so 1e-6; each entry rounded once to f32 is within
    // ε/2 = 6e-8 of its f64 value.
    #[test]
    fn four_wide_agrees_with_f64_lane_by_lane() {
        let cos_i = 0.6;
        let lanes = [1.33, 1.5, 1.9, 1.0 / 1.5].map(|eta| dielectric_reflection(cos_i, eta));
        let m = Mueller4::from_lanes(lanes);
        let r = Mueller4::splat(&rotator(0.3));
        let p = Mueller4::splat(&rotated_element(0.7, &linear_polariser()));
        let s = [
            Stokes::new(1.0, 0.2, -0.5, 0.3),
            Stokes::unpolarised(0.5),
            Stokes::linear(2.0, 0.4),
            Stokes::right_circular(1.0),
        ];
        let out = (p * m * r) * Stokes4::from_lanes(s);
        for i in 0..4 {
            let want = rotated_element(0.7, &linear_polariser()) * lanes[i] * rotator(0.3) * s[i];
            let got = out.lane(i);
            for k in 0..4 {
                assert!(
                    (got.0[k] - want.0[k]).abs() < 1e-6,
                    "lane {i}: {got:?} vs {want:?}"
                );
            }
            assert!(m.lane(i).max_abs_diff(&lanes[i]) < 6e-8);
        }
        let white = Stokes4::unpolarised(Vec4::ONE);
        assert_eq!(white.intensity(), Vec4::ONE);
        assert_eq!(white.lane(2), Stokes::unpolarised(1.0));
    }
}
