//! The texels of a spectral image texture: a reflectance spectrum per
//! texel, sampled at the file's own wavelengths.
//!
//! Every texel holds one value per wavelength of the file, as IEEE 754 half
//! floats (2 bytes each, so 2 · bands bytes per texel: 162 bytes for 81
//! bands of 5 nm), texel after texel, each texel's spectrum contiguous so
//! that a lookup reads one run of memory per texel. A half float keeps 11
//! significant bits: a reflectance in [0, 1] is held to within 2⁻¹² ≈
//! 2.4 · 10⁻⁴, far below what a colour difference can show (one ΔE₀₀ unit
//! is about 10⁻² in reflectance).
//!
//! Between the file's wavelengths the spectrum is linear; below the first
//! and above the last it holds the end values, so that a capture over
//! 400–700 nm does not turn black at 720 nm (a tabulated spectrum in a
//! scene file is zero outside its range instead, docs/design.md §2).

use super::TextureError;
use glam::Vec4;
use half::f16;

/// Reflectance spectra, one per texel, on a common set of wavelengths.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectralTexels {
    /// The wavelengths, nm, strictly increasing.
    wavelengths_nm: Vec<f32>,
    /// Texel `k`'s value at wavelength `b` is `values[k · bands + b]`.
    values: Vec<f16>,
}

/// Where the ray's four wavelengths fall among a texture's: for each, the
/// wavelengths below and above it and the weight of the one above.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandWeights {
    lo: [usize; 4],
    hi: [usize; 4],
    t: Vec4,
}

impl SpectralTexels {
    /// Texels from the file's bands: `bands[b][k]` is texel `k`'s value at
    /// `wavelengths_nm[b]`. Every band must hold `texels` values, the
    /// wavelengths must be finite and strictly increasing, and every value
    /// a reflectance, finite and in [0, 1].
    pub fn new(
        wavelengths_nm: &[f32],
        bands: &[&[f32]],
        texels: usize,
    ) -> Result<Self, TextureError> {
        if wavelengths_nm.is_empty() || bands.len() != wavelengths_nm.len() {
            return Err(TextureError::Bands {
                wavelengths: wavelengths_nm.len(),
                bands: bands.len(),
            });
        }
        let increasing = wavelengths_nm.windows(2).all(|w| w[0] < w[1]);
        if !(increasing && wavelengths_nm.iter().all(|l| l.is_finite())) {
            return Err(TextureError::Wavelengths);
        }
        if let Some(b) = bands.iter().position(|b| b.len() != texels) {
            return Err(TextureError::Size {
                expected: texels,
                found: bands[b].len(),
            });
        }
        let n = wavelengths_nm.len();
        let mut values = vec![f16::ZERO; texels * n];
        for (b, band) in bands.iter().enumerate() {
            for (k, &v) in band.iter().enumerate() {
                if !(0.0..=1.0).contains(&v) {
                    return Err(TextureError::Value {
                        texel: k,
                        band: b,
                        value: v,
                    });
                }
                values[k * n + b] = f16::from_f32(v);
            }
        }
        Ok(Self {
            wavelengths_nm: wavelengths_nm.to_vec(),
            values,
        })
    }

    /// The number of wavelengths per texel.
    pub fn bands(&self) -> usize {
        self.wavelengths_nm.len()
    }

    /// Where `lambda_nm` falls among the texture's wavelengths (the ends
    /// held beyond them); computed once per lookup, shared by its texels.
    #[inline]
    pub fn weights(&self, lambda_nm: Vec4) -> BandWeights {
        let grid = &self.wavelengths_nm;
        let last = grid.len() - 1;
        let mut w = BandWeights {
            lo: [0; 4],
            hi: [0; 4],
            t: Vec4::ZERO,
        };
        for k in 0..4 {
            let l = lambda_nm[k];
            // The count of wavelengths at or below λ
            let above = grid.partition_point(|&g| g <= l);
            let (lo, hi) = match above {
                0 => (0, 0),
                a if a > last => (last, last),
                a => (a - 1, a),
            };
            w.lo[k] = lo;
            w.hi[k] = hi;
            if hi > lo {
                w.t[k] = (l - grid[lo]) / (grid[hi] - grid[lo]);
            }
        }
        w
    }

    /// Texel `k`'s reflectance at the four wavelengths of `w`.
    #[inline]
    pub fn eval(&self, k: usize, w: &BandWeights) -> Vec4 {
        let spectrum = &self.values[k * self.bands()..(k + 1) * self.bands()];
        let at = |lane: usize| {
            let (a, b) = (spectrum[w.lo[lane]].to_f32(), spectrum[w.hi[lane]].to_f32());
            a + (b - a) * w.t[lane]
        };
        Vec4::new(at(0), at(1), at(2), at(3))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One texel reflecting 0.2 at 400 nm, 0.8 at 500 nm and 0.5 at 700 nm.
    fn one() -> SpectralTexels {
        let bands: [&[f32]; 3] = [&[0.2], &[0.8], &[0.5]];
        SpectralTexels::new(&[400.0, 500.0, 700.0], &bands, 1).unwrap()
    }

    #[test]
    fn linear_between_wavelengths_and_held_beyond_them() {
        // 450 nm is halfway from 0.2 to 0.8; 600 nm halfway from 0.8 to
        // 0.5; 360 nm and 830 nm hold the ends. Half floats: 2.4e-4
        let t = one();
        let r = t.eval(0, &t.weights(Vec4::new(450.0, 600.0, 360.0, 830.0)));
        let expected = Vec4::new(0.5, 0.65, 0.2, 0.5);
        assert!((r - expected).abs().max_element() < 2.5e-4, "{r}");
        // At the file's wavelengths, the file's values
        let r = t.eval(0, &t.weights(Vec4::new(400.0, 500.0, 700.0, 500.0)));
        assert!((r - Vec4::new(0.2, 0.8, 0.5, 0.8)).abs().max_element() < 2.5e-4);
    }

    #[test]
    fn one_wavelength_is_a_constant() {
        let t = SpectralTexels::new(&[550.0], &[&[0.25]], 1).unwrap();
        let r = t.eval(0, &t.weights(Vec4::new(380.0, 550.0, 551.0, 780.0)));
        assert_eq!(r, Vec4::splat(0.25));
    }

    #[test]
    fn bad_texels_are_refused_by_name() {
        let ok: &[f32] = &[0.5, 0.5];
        let e = |w: &[f32], b: &[&[f32]]| SpectralTexels::new(w, b, 2).unwrap_err();
        assert_eq!(e(&[500.0, 500.0], &[ok, ok]), TextureError::Wavelengths);
        assert_eq!(e(&[f32::NAN, 500.0], &[ok, ok]), TextureError::Wavelengths);
        assert_eq!(
            e(&[500.0, 600.0], &[ok, &[0.5]]),
            TextureError::Size {
                expected: 2,
                found: 1
            }
        );
        assert!(matches!(e(&[500.0], &[ok, ok]), TextureError::Bands { .. }));
        for bad in [-0.01, 1.01, f32::NAN, f32::INFINITY] {
            assert!(matches!(
                e(&[500.0, 600.0], &[ok, &[0.5, bad]]),
                TextureError::Value {
                    texel: 1,
                    band: 1,
                    ..
                }
            ));
        }
    }
}
