//! Light near a Schwarzschild black hole: null geodesics, integrated in
//! their orbital plane.
//!
//! A light ray around a non-rotating mass M stays in the plane through the
//! centre that contains it. With u = 1/r and φ the angle in that plane it
//! obeys the Binet equation for null geodesics (Hartle, *Gravity*, 2003,
//! §9.3, eq. 9.64 with (dr/dφ) written for u; Misner, Thorne & Wheeler
//! §25.6):
//!
//! d²u/dφ² + u = 3GM/c² · u² = (3/2) r_s u²,   r_s = 2GM/c²,
//!
//! with the first integral (du/dφ)² = 1/b² − u² + r_s u³ (b the impact
//! parameter). Lengths here are in any unit, the same for r_s, b and r.
//! The equation is integrated by the classical fourth-order Runge–Kutta
//! method in φ with a fixed step; the ray ends when u returns to 0 (it has
//! escaped to infinity) or reaches 1/r_s (it has crossed the horizon).
//!
//! Reference values the tests hold it to: the weak-field deflection
//! α = 2 r_s/b (= 4GM/(c² b), Einstein 1916) and its second-order term
//! (15π/16)(r_s/b)² (Keeton & Petters, Phys. Rev. D 72, 104006 (2005),
//! eq. 29 with their m = r_s/2: α = 4m/b + 15π m²/(4 b²) + 128 m³/(3 b³));
//! the strong-deflection limit α ≈ −ln(b/b_c − 1) + const (Bozza, Phys.
//! Rev. D 66, 103001 (2002), whose coefficient is 1 for Schwarzschild); the photon
//! sphere r = 3r_s/2 and the critical impact parameter b_c = (3√3/2) r_s
//! (Hartle §9.3); a static emitter's redshift factor √(1 − r_s/r) (Hartle
//! §9.2, eq. 9.19).

use std::f64::consts::PI;

/// Step in φ of the integration, radians: 10⁻⁴ keeps RK4's global error
/// near 10⁻¹⁴ over a few turns for these smooth orbits.
const D_PHI: f64 = 1e-4;

/// Most turns a ray may make before it is taken as captured: a ray at
/// b = b_c(1 + δ) winds about ln(1/δ) radians, so 50 turns (314 rad) would
/// need δ below e⁻³¹⁴, beyond f64.
const MAX_TURNS: f64 = 50.0;

/// How a ray's orbit ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Orbit {
    /// It reached infinity at polar angle `phi` (radians from where it
    /// started), having come as close as `r_min`.
    Escaped {
        /// The polar angle at infinity, radians.
        phi: f64,
        /// Closest approach to the centre.
        r_min: f64,
    },
    /// It crossed the event horizon r = r_s at polar angle `phi`.
    Captured {
        /// The polar angle at the horizon, radians.
        phi: f64,
    },
}

/// The critical impact parameter b_c = (3√3/2) r_s: rays with b < b_c fall
/// in, rays with b > b_c escape, rays with b = b_c circle the photon sphere.
pub fn critical_impact_parameter(r_s: f64) -> f64 {
    1.5 * 3f64.sqrt() * r_s
}

/// The frequency ratio ν_received/ν_emitted at infinity of light from an
/// emitter at rest at radius `r`: √(1 − r_s/r) (gravitational redshift).
pub fn static_redshift(r: f64, r_s: f64) -> f64 {
    (1.0 - r_s / r).max(0.0).sqrt()
}

/// d/dφ of (u, du/dφ).
#[inline]
fn binet(r_s: f64, u: f64, w: f64) -> (f64, f64) {
    (w, 1.5 * r_s * u * u - u)
}

/// One classical Runge–Kutta step of `h` radians from (u, du/dφ) = (`u`, `w`).
#[inline]
fn rk4_step(r_s: f64, u: f64, w: f64, h: f64) -> (f64, f64) {
    let (k1u, k1w) = binet(r_s, u, w);
    let (k2u, k2w) = binet(r_s, u + 0.5 * h * k1u, w + 0.5 * h * k1w);
    let (k3u, k3w) = binet(r_s, u + 0.5 * h * k2u, w + 0.5 * h * k2w);
    let (k4u, k4w) = binet(r_s, u + h * k3u, w + h * k3w);
    (
        u + h / 6.0 * (k1u + 2.0 * k2u + 2.0 * k3u + k4u),
        w + h / 6.0 * (k1w + 2.0 * k2w + 2.0 * k3w + k4w),
    )
}

/// Follows the orbit that starts at radius `r0` (u = 1/r0, or u = 0 for a
/// ray from infinity: `r0 = f64::INFINITY`) with du/dφ = `w0`, with φ
/// increasing, until it escapes or is captured.
pub fn follow(r_s: f64, r0: f64, w0: f64) -> Orbit {
    let (mut u, mut w, mut phi) = (1.0 / r0, w0, 0.0);
    let mut u_max = u;
    let h = D_PHI;
    while phi < MAX_TURNS * 2.0 * PI {
        let (u_next, w_next) = rk4_step(r_s, u, w, h);
        if u_next <= 0.0 && phi > 0.0 {
            // Escaped within this step: where u crosses 0, from the cubic
            // Hermite interpolant of (u, du/dφ) at the step's ends
            let f = hermite_root(u, w * h, u_next, w_next * h);
            return Orbit::Escaped {
                phi: phi + f * h,
                r_min: 1.0 / u_max,
            };
        }
        if u_next * r_s >= 1.0 {
            return Orbit::Captured { phi: phi + h };
        }
        (u, w, phi) = (u_next, w_next, phi + h);
        u_max = u_max.max(u);
    }
    Orbit::Captured { phi }
}

/// The root in [0, 1] of the cubic Hermite interpolant with values `y0`,
/// `y1` and slopes (per unit of the parameter) `m0`, `m1`, for y0 > 0 ≥ y1:
/// bisection, 50 halvings.
fn hermite_root(y0: f64, m0: f64, y1: f64, m1: f64) -> f64 {
    let at = |t: f64| {
        let (t2, t3) = (t * t, t * t * t);
        (2.0 * t3 - 3.0 * t2 + 1.0) * y0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * y1
            + (t3 - t2) * m1
    };
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..50 {
        let mid = 0.5 * (lo + hi);
        if at(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The orbit of a ray from infinity with impact parameter `b`: it starts at
/// u = 0 with du/dφ = 1/b.
pub fn from_infinity(r_s: f64, b: f64) -> Orbit {
    follow(r_s, f64::INFINITY, 1.0 / b)
}

/// The total deflection α of a ray from infinity with impact parameter `b`
/// (radians; a straight line turns through π, so α = φ_∞ − π), or `None`
/// if it falls in.
pub fn deflection(r_s: f64, b: f64) -> Option<f64> {
    match from_infinity(r_s, b) {
        Orbit::Escaped { phi, .. } => Some(phi - PI),
        Orbit::Captured { .. } => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weak_field_deflection_is_einsteins() {
        // b = 1000 r_s: α = 2 r_s/b within 1 % (the bound); and at
        // b = 1000, 300 and 100 r_s the series to second order is off by the
        // third-order term, (128/3)(m/b)³ = (16/3)(r_s/b)³, i.e. 2.7 (r_s/b)²
        // relative: under 4 (r_s/b)²
        let r_s = 1.0;
        let alpha = deflection(r_s, 1000.0).unwrap();
        assert!((alpha / 2e-3 - 1.0).abs() < 0.01, "{alpha}");
        for b in [1000.0, 300.0, 100.0] {
            let x = r_s / b;
            let alpha = deflection(r_s, b).unwrap();
            let second = 2.0 * x + 15.0 * PI / 16.0 * x * x;
            assert!(
                (alpha / second - 1.0).abs() < 4.0 * x * x,
                "b = {b}: {alpha} against {second}"
            );
            assert!(alpha > second, "the third-order term is positive");
        }
    }

    #[test]
    fn the_critical_impact_parameter_divides_capture_from_escape() {
        let r_s = 2.0;
        let b_c = critical_impact_parameter(r_s);
        assert!(matches!(
            from_infinity(r_s, b_c * (1.0 - 1e-6)),
            Orbit::Captured { .. }
        ));
        match from_infinity(r_s, b_c * (1.0 + 1e-6)) {
            // Just above b_c the ray skims the photon sphere, r = 1.5 r_s,
            // winding round it before it leaves
            Orbit::Escaped { phi, r_min } => {
                assert!((r_min / (1.5 * r_s) - 1.0).abs() < 2e-3, "{r_min}");
                assert!(phi > 3.0 * PI, "{phi}");
            }
            o => panic!("{o:?}"),
        }
        // Closer to b_c, more windings: φ grows like −ln(b/b_c − 1) (Bozza
        // 2002)
        let phi_at = |d: f64| match from_infinity(r_s, b_c * (1.0 + d)) {
            Orbit::Escaped { phi, .. } => phi,
            o => panic!("{o:?}"),
        };
        let (p4, p8) = (phi_at(1e-4), phi_at(1e-8));
        // Each factor e in δ adds one radian of winding (the photon sphere's
        // Lyapunov exponent is 1 per radian of φ): ln(1e4) = 9.2
        assert!(((p8 - p4) - 1e4f64.ln()).abs() < 0.05, "{p4} {p8}");
    }

    #[test]
    fn a_ray_on_the_photon_sphere_circles() {
        let r_s = 1.0;
        // Start on r = 1.5 r_s moving tangentially: u stays 1/(1.5 r_s) for
        // a turn (the orbit is unstable; RK4's error grows as e^φ from 1e-18)
        let (mut u, mut w) = (1.0 / (1.5 * r_s), 0.0);
        let h = D_PHI;
        let mut phi = 0.0;
        while phi < 2.0 * PI {
            (u, w) = rk4_step(r_s, u, w, h);
            phi += h;
        }
        assert!((u * 1.5 * r_s - 1.0).abs() < 1e-12, "{u}");
        // And a ray from infinity aimed at b < b_c falls in
        assert!(deflection(r_s, 2.0 * r_s).is_none());
    }

    #[test]
    fn the_first_integral_holds_along_the_orbit() {
        // (du/dφ)² + u² − r_s u³ = 1/b² everywhere: checked at the end of a
        // strongly bent orbit through the integrator's own steps
        let (r_s, b) = (1.0, 3.0);
        let (mut u, mut w) = (0.0, 1.0 / b);
        let h = D_PHI;
        for _ in 0..20_000 {
            (u, w) = rk4_step(r_s, u, w, h);
        }
        let e = w * w + u * u - r_s * u * u * u;
        assert!((e * b * b - 1.0).abs() < 1e-12, "{e}");
    }

    #[test]
    fn redshift_of_a_static_emitter() {
        // Far away it is the Newtonian 1 − GM/(c² r) = 1 − r_s/(2r)
        // (Pound & Rebka 1960 measured this limit); at the horizon it is 0;
        // at 4 r_s it is √(3/4)
        let r_s = 1.0;
        let r = 1e6;
        assert!((static_redshift(r, r_s) - (1.0 - 0.5 / r)).abs() < 1e-12);
        assert_eq!(static_redshift(r_s, r_s), 0.0);
        assert!((static_redshift(4.0, r_s) - 0.75f64.sqrt()).abs() < 1e-15);
    }
}
