//! Beer–Lambert absorption along a straight path through a homogeneous medium.

use crate::spectrum::SampledSpectrum;
use glam::Vec4;

/// The fraction of radiance that survives a distance `distance_m` (metres)
/// through a homogeneous medium with absorption coefficient `sigma_a_per_m`
/// (1/m), per wavelength: the Beer–Lambert law
///
/// T(λ) = exp(−σ_a(λ) d)
///
/// (pbrt-v4 §11.2, transmittance in a homogeneous medium, Beer's law). Both
/// inputs are meant to be ≥ 0; the result is in [0, 1]. A lane with σ_a = 0, or a
/// path of length 0, transmits fully even when the other factor is infinite
/// (0 · ∞ taken as 0), so a ray leaving a clear medium for infinity keeps T = 1,
/// while any absorption over an infinite path gives T = 0.
#[inline]
pub fn beer_transmittance(sigma_a_per_m: SampledSpectrum, distance_m: f32) -> SampledSpectrum {
    // Optical depth τ = σ_a d, with 0 · ∞ = 0: no medium or no path, no loss
    let sigma = sigma_a_per_m.0;
    if distance_m == 0.0 || sigma == Vec4::ZERO {
        return SampledSpectrum::ONE;
    }
    let tau = Vec4::select(sigma.cmpeq(Vec4::ZERO), Vec4::ZERO, sigma * distance_m);
    SampledSpectrum(-tau).exp()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spectrum(v: [f32; 4]) -> SampledSpectrum {
        SampledSpectrum(Vec4::from_array(v))
    }

    // T = exp(−σ_a d) (Beer–Lambert law; pbrt-v4 §11.2). For d = 1 cm and
    // σ_a = 0, 1, 10, 100 /m: τ = 0, 0.01, 0.1, 1, so T = 1, e^−0.01 = 0.990049834,
    // e^−0.1 = 0.904837418, e^−1 = 0.367879441 (Python math.exp). Tolerance 2e-7
    // relative: σ_a d rounded once, then f32 exp within an ulp or so (ε = 1.2e-7).
    #[test]
    fn transmittance_is_exp_of_minus_optical_depth() {
        let t = beer_transmittance(spectrum([0.0, 1.0, 10.0, 100.0]), 0.01).0;
        let expected = [1.0, 0.990049834, 0.904837418, 0.367879441];
        for lane in 0..4 {
            let rel = (f64::from(t[lane]) - expected[lane]).abs() / expected[lane];
            assert!(rel < 2e-7, "lane {lane}: {} vs {}", t[lane], expected[lane]);
        }
        // The half-value thickness: σ_a d = ln 2 halves the radiance.
        let half = beer_transmittance(SampledSpectrum::splat(std::f32::consts::LN_2), 1.0);
        assert!((half.0 - Vec4::splat(0.5)).abs().max_element() < 1e-7);
    }

    // Limits: no path or no absorber transmits everything, also against ∞ on the
    // other side; any absorber over an infinite path transmits nothing.
    #[test]
    fn zero_distance_or_zero_absorption_transmits_fully() {
        let sigma = spectrum([0.0, 1.0, 1e3, f32::INFINITY]);
        assert_eq!(beer_transmittance(sigma, 0.0), SampledSpectrum::ONE);
        let t = beer_transmittance(sigma, f32::INFINITY).0;
        assert_eq!(t.to_array(), [1.0, 0.0, 0.0, 0.0]);
        let clear = beer_transmittance(SampledSpectrum::ZERO, f32::INFINITY);
        assert_eq!(clear, SampledSpectrum::ONE);
    }

    // Beer's law is multiplicative along a path: T(d₁ + d₂) = T(d₁) T(d₂), since
    // exp(−σ(d₁ + d₂)) = exp(−σd₁) exp(−σd₂). Tolerance 1e-6 relative: three
    // rounded exponentials and a product.
    #[test]
    fn transmittance_is_multiplicative_along_a_path() {
        let sigma = spectrum([0.5, 3.0, 20.0, 150.0]);
        for (d1, d2) in [(0.01f32, 0.02f32), (0.1, 0.25), (0.003, 0.004)] {
            let whole = beer_transmittance(sigma, d1 + d2).0;
            let parts = (beer_transmittance(sigma, d1) * beer_transmittance(sigma, d2)).0;
            let rel = ((whole - parts) / whole).abs().max_element();
            assert!(rel < 1e-6, "{d1} + {d2}: {whole} vs {parts}");
        }
    }
}
