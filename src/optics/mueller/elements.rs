//! Ideal polarising elements, each in a frame whose basis vector x is the
//! element's axis; [`rotated_element`] turns one about the beam (conventions
//! in the [module docs](super)).

use super::{rotator, Mueller};

/// An ideal linear polariser passing light polarised along x (Collett,
/// *Polarized Light*, ch. 5; Chipman, Lam & Young, ch. 6):
/// ½ [[1, 1, 0, 0], [1, 1, 0, 0], [0; 4], [0; 4]]. It passes half of
/// unpolarised light, and (Malus 1809) cos²θ of linear light at θ to its axis.
pub fn linear_polariser() -> Mueller {
    diattenuator(1.0, 0.0)
}

/// A linear diattenuator: intensity transmittances `t_x` along x and `t_y`
/// along y (both ≥ 0, dimensionless), with no retardance (Chipman, Lam &
/// Young, ch. 6: the Mueller matrix of the Jones matrix diag(√t_x, √t_y)):
///
/// ```text
///     ⎡ t_x+t_y  t_x−t_y     0         0      ⎤
/// ½ · ⎢ t_x−t_y  t_x+t_y     0         0      ⎥
///     ⎢    0        0    2√(t_x t_y)   0      ⎥
///     ⎣    0        0        0     2√(t_x t_y)⎦
/// ```
///
/// `diattenuator(1, 0)` is the ideal polariser, `diattenuator(t, t)` a
/// neutral absorber t·I.
pub fn diattenuator(t_x: f64, t_y: f64) -> Mueller {
    let (a, b, c) = (0.5 * (t_x + t_y), 0.5 * (t_x - t_y), (t_x * t_y).sqrt());
    Mueller([
        [a, b, 0.0, 0.0],
        [b, a, 0.0, 0.0],
        [0.0, 0.0, c, 0.0],
        [0.0, 0.0, 0.0, c],
    ])
}

/// A linear retarder with its **fast axis along x**: the y component is
/// delayed by `phase_rad` (δ, radians) relative to x, the Jones matrix
/// diag(1, e^{iδ}) for fields varying as e^{i(kz − ωt)}. Lossless:
///
/// ```text
/// ⎡ 1 0    0      0   ⎤
/// ⎢ 0 1    0      0   ⎥      δ = π/2: quarter-wave plate
/// ⎢ 0 0  cos δ  sin δ ⎥      δ = π:   half-wave plate
/// ⎣ 0 0 −sin δ  cos δ ⎦
/// ```
///
/// (Goldstein, *Polarized Light*, 3rd ed., eq. 6.43; Mitsuba 3's
/// `linear_retarder`). A quarter-wave plate turns +45° light left-handed
/// (S3 = −1) and −45° light right-handed; at 45° to horizontal light it
/// makes it right-handed circular.
pub fn linear_retarder(phase_rad: f64) -> Mueller {
    let (s, c) = phase_rad.sin_cos();
    Mueller([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, c, s],
        [0.0, 0.0, -s, c],
    ])
}

/// The element `m` turned by `theta_rad` counter-clockwise about the beam (as
/// the viewer facing the beam sees it): R(−θ) M R(θ), with [`rotator`]
/// (Collett ch. 5; Mitsuba 3's `rotated_element`). A polariser's axis goes from
/// x to angle θ.
pub fn rotated_element(theta_rad: f64, m: &Mueller) -> Mueller {
    let r = rotator(theta_rad);
    r.transpose() * *m * r
}

/// An ideal depolariser of transmittance `value`: every state leaves
/// unpolarised with S0' = `value` · S0 (Chipman, Lam & Young, ch. 6; Mitsuba 3's
/// `depolarizer`). The limit of a diffuse (Lambertian) surface.
pub fn depolariser(value: f64) -> Mueller {
    let mut m = Mueller::ZERO;
    m.0[0][0] = value;
    m
}

#[cfg(test)]
mod tests {
    use super::super::Stokes;
    use super::*;
    use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, FRAC_PI_8, PI};

    /// f64 products of a few sines and cosines of values ≤ 1: ~1e-16 each.
    const TOL: f64 = 1e-15;

    fn close(a: Stokes, b: Stokes) -> bool {
        (0..4).all(|k| (a.0[k] - b.0[k]).abs() < TOL)
    }

    // An ideal polariser passes half of unpolarised light, all of it polarised
    // along its axis (Hecht, Optics, 5th ed., §8.2).
    #[test]
    fn a_polariser_passes_half_of_unpolarised_light() {
        for theta in [0.0, 0.4, FRAC_PI_2] {
            let out = rotated_element(theta, &linear_polariser()) * Stokes::unpolarised(1.0);
            assert!(close(out, Stokes::linear(0.5, theta)), "{theta}: {out:?}");
            assert!((out.degree_of_polarisation() - 1.0).abs() < TOL);
        }
    }

    // Malus's law (Malus 1809; Hecht §8.2): behind a first polariser, a second
    // one at θ to it passes I/I0 = cos²θ.
    #[test]
    fn malus_law_through_two_polarisers() {
        let first = linear_polariser();
        for theta_deg in [0.0f64, 15.0, 30.0, 45.0, 60.0, 75.0, 90.0, 120.0] {
            let theta = theta_deg.to_radians();
            let second = rotated_element(theta, &linear_polariser());
            let i0 = (first * Stokes::unpolarised(1.0)).intensity();
            let i = (second * first * Stokes::unpolarised(1.0)).intensity();
            assert!(
                (i / i0 - theta.cos().powi(2)).abs() < TOL,
                "{theta_deg}°: {}",
                i / i0
            );
        }
    }

    // Diattenuators: the ideal polariser, a neutral absorber, and Malus's law
    // for a partial polariser: linear light at θ passes t_x cos²θ + t_y sin²θ.
    #[test]
    fn diattenuator_limits() {
        assert_eq!(diattenuator(0.3, 0.3), Mueller::IDENTITY.scale(0.3));
        let d = diattenuator(0.9, 0.1);
        for theta in [0.0f64, 0.5, 1.3] {
            let i = (d * Stokes::linear(1.0, theta)).intensity();
            let want = 0.9 * theta.cos().powi(2) + 0.1 * theta.sin().powi(2);
            assert!((i - want).abs() < TOL);
        }
    }

    // A quarter-wave plate with its fast axis at 45° turns horizontal light
    // into right-handed circular (S3 = +S0), vertical light into left-handed;
    // through a horizontal fast axis +45° light turns left-handed, as
    // Mitsuba 3's linear_retarder does (Goldstein eq. 6.43). Physically: the
    // slow component (at 135°) lags by a quarter period, so the field goes
    // from 45° to −45°, clockwise as the viewer facing the beam sees it.
    #[test]
    fn quarter_wave_plate_at_45_degrees_makes_linear_light_circular() {
        let qwp = rotated_element(FRAC_PI_4, &linear_retarder(FRAC_PI_2));
        assert!(close(
            qwp * Stokes::linear(1.0, 0.0),
            Stokes::right_circular(1.0)
        ));
        let left = Stokes::new(1.0, 0.0, 0.0, -1.0);
        assert!(close(qwp * Stokes::linear(1.0, FRAC_PI_2), left));
        let horizontal_fast = linear_retarder(FRAC_PI_2);
        assert!(close(
            horizontal_fast * Stokes::linear(1.0, FRAC_PI_4),
            left
        ));
        // Twice a quarter wave is a half wave; a retarder keeps the intensity
        assert!((qwp * qwp).max_abs_diff(&rotated_element(FRAC_PI_4, &linear_retarder(PI))) < TOL);
    }

    // A half-wave plate with its fast axis at θ mirrors linear polarisation
    // about its axis, α → 2θ − α (Hecht §8.7.1): at 22.5° it turns
    // horizontal light to 45°, and 45° light to horizontal.
    #[test]
    fn half_wave_plate_at_22_5_degrees_turns_linear_light_by_45_degrees() {
        let hwp = rotated_element(FRAC_PI_8, &linear_retarder(PI));
        assert!(close(
            hwp * Stokes::linear(1.0, 0.0),
            Stokes::linear(1.0, FRAC_PI_4)
        ));
        assert!(close(
            hwp * Stokes::linear(1.0, FRAC_PI_4),
            Stokes::linear(1.0, 0.0)
        ));
        for alpha in [0.2f64, -0.7, 1.4] {
            let out = hwp * Stokes::linear(1.0, alpha);
            assert!(
                close(out, Stokes::linear(1.0, 2.0 * FRAC_PI_8 - alpha)),
                "{alpha}"
            );
        }
        // Circular light comes out with the other handedness
        let out = hwp * Stokes::right_circular(1.0);
        assert!(close(out, Stokes::new(1.0, 0.0, 0.0, -1.0)));
    }

    // Mitsuba 3's test01: a depolariser of 0.8 takes (1, .5, .5, .5) to
    // (.8, 0, 0, 0).
    #[test]
    fn depolariser_leaves_unpolarised_light() {
        let out = depolariser(0.8) * Stokes::new(1.0, 0.5, 0.5, 0.5);
        assert_eq!(out, Stokes::unpolarised(0.8));
    }
}
