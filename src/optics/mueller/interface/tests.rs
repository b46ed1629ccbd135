//! Tests of [`super`] (interface.rs) and of the sign conventions shared by the
//! whole module, against the Jones calculus and closed forms.

use super::super::{linear_polariser, linear_retarder, rotated_element, rotator, Stokes};
use super::*;
use crate::optics::fresnel::{fr_conductor, fr_conductor_sp, fr_dielectric_sp};
use crate::optics::thin_film::{multilayer, Layer};

/// f64 evaluations of closed forms of O(1) values (a complex square root and
/// two divisions): a few units of 1e-16; 1e-14 leaves a margin.
const TOL: f64 = 1e-14;

fn cos_deg(theta_deg: f64) -> f64 {
    theta_deg.to_radians().cos()
}

fn c(re: f64, im: f64) -> Complex64 {
    Complex64::new(re, im)
}

type Jones = [[Complex64; 2]; 2];

/// The Stokes vector of the field amplitudes (E_x, E_y), by its definition
/// (module docs; Born & Wolf §1.4.2): S2 + iS3 = 2 E_x E_y*.
fn stokes_of(e: [Complex64; 2]) -> Stokes {
    let (x, y) = (e[0].norm_sqr(), e[1].norm_sqr());
    let cross = (e[0] * e[1].conj()).scale(2.0);
    Stokes::new(x + y, x - y, cross.re, cross.im)
}

fn apply(j: &Jones, e: [Complex64; 2]) -> [Complex64; 2] {
    [
        j[0][0] * e[0] + j[0][1] * e[1],
        j[1][0] * e[0] + j[1][1] * e[1],
    ]
}

fn product(a: &Jones, b: &Jones) -> Jones {
    std::array::from_fn(|i| std::array::from_fn(|k| a[i][0] * b[0][k] + a[i][1] * b[1][k]))
}

/// The field components in a basis turned by θ counter-clockwise about the
/// beam: E'_x = E·x' = cos θ E_x + sin θ E_y, E'_y = E·y' = −sin θ E_x + cos θ E_y.
fn basis_turn(theta: f64) -> Jones {
    let (s, co) = theta.sin_cos();
    [[c(co, 0.0), c(s, 0.0)], [c(-s, 0.0), c(co, 0.0)]]
}

/// M reproduces the Jones matrix J: stokes(J E) = M stokes(E) for fields of
/// every polarisation state (a Mueller matrix is fixed by its action on the
/// four states below and their combinations).
fn assert_represents(m: &Mueller, j: &Jones, what: &str) {
    let fields = [
        [c(1.0, 0.0), c(0.0, 0.0)],
        [c(0.0, 0.0), c(1.0, 0.0)],
        [c(0.6, 0.0), c(0.8, 0.0)],
        [c(0.6, 0.0), c(0.0, -0.8)],
        [c(0.3, -0.4), c(-0.7, 0.2)],
        [c(-0.1, 0.9), c(0.5, 0.5)],
    ];
    for e in fields {
        let want = stokes_of(apply(j, e));
        let got = *m * stokes_of(e);
        for k in 0..4 {
            assert!(
                (got.0[k] - want.0[k]).abs() < TOL,
                "{what}, {e:?}: {got:?} vs {want:?}"
            );
        }
    }
}

// The module's Mueller matrices are the Jones calculus written for Stokes
// vectors (Chipman, Lam & Young, ch. 6): a diagonal Jones matrix; the retarder
// diag(1, e^{iδ}) (the y component delayed: fast axis x); the polariser
// diag(1, 0); the rotator, a change of basis; an element turned by θ,
// J(θ) = T(θ)⁻¹ J T(θ) with T the change of basis.
#[test]
fn mueller_matrices_follow_the_jones_calculus() {
    let (a_x, a_y) = (c(-0.3, 0.5), c(0.8, -0.1));
    let zero = c(0.0, 0.0);
    let diag = |x: Complex64, y: Complex64| [[x, zero], [zero, y]];
    assert_represents(&from_jones_diagonal(a_x, a_y), &diag(a_x, a_y), "diagonal");
    let delta = 0.9;
    let retarder = diag(c(1.0, 0.0), Complex64::cis(delta));
    assert_represents(&linear_retarder(delta), &retarder, "retarder");
    assert_represents(&linear_polariser(), &diag(c(1.0, 0.0), zero), "polariser");
    for theta in [0.35, -1.1, 2.0] {
        assert_represents(&rotator(theta), &basis_turn(theta), "rotator");
        let turned = product(&basis_turn(-theta), &product(&retarder, &basis_turn(theta)));
        let m = rotated_element(theta, &linear_retarder(delta));
        assert_represents(&m, &turned, "turned retarder");
    }
}

// S3 > 0 is right-handed: the real field Re(E e^{−iωt}) turns clockwise as the
// viewer facing the beam (x right, y up) sees it, i.e. E × dE/dt points away
// from that viewer, along −forward (Born & Wolf §1.4.2, Hecht §8.1.2).
#[test]
fn positive_s3_turns_clockwise_facing_the_beam() {
    for e in [[c(1.0, 0.0), c(0.0, -1.0)], [c(0.6, 0.2), c(0.1, -0.7)]] {
        let field = |wt: f64| {
            let phase = Complex64::cis(-wt);
            [(e[0] * phase).re, (e[1] * phase).re]
        };
        let (e0, e1) = (field(0.0), field(1e-3));
        let turn_about_forward = e0[0] * e1[1] - e0[1] * e1[0];
        assert!(stokes_of(e).0[3] > 0.0 && turn_about_forward < 0.0, "{e:?}");
    }
}

// Brewster's angle reflects pure s: for n = 1.5 the top-left 2 × 2 block is
// R_s / 2 = ½ ((n² − 1)/(n² + 1))² = 25/338 = 0.0739645 in every entry and
// the rest 0, from either side (Mitsuba 3's test_mueller.py, test05, states
// 0.0739645; Hecht §4.6.3). At θB, r_p vanishes to f64 rounding (~1e-17).
#[test]
fn brewster_reflection_is_pure_s() {
    let block = 25.0f64 / 338.0;
    assert!((block - 0.0739645).abs() < 5e-8);
    for eta in [1.5f64, 1.0 / 1.5] {
        let m = dielectric_reflection(eta.atan().cos(), eta);
        for i in 0..4 {
            for j in 0..4 {
                let want = if i < 2 && j < 2 { block } else { 0.0 };
                assert!((m.0[i][j] - want).abs() < TOL, "η {eta}: {m:?}");
            }
        }
    }
}

// The p amplitude changes sign across Brewster's angle (Born & Wolf §1.5.2:
// r_p = tan(θi − θt) / tan(θi + θt), positive below θB for η > 1, where
// θi + θt < 90°), while r_s stays negative; so M₂₂ = Re(r_s r_p*) goes from
// negative to positive (Mitsuba 3's test05, 0.01 rad either side).
#[test]
fn p_amplitude_changes_sign_across_brewster() {
    for eta in [1.5, 1.0 / 1.5] {
        let theta_b = f64::atan(eta);
        let below = dielectric_response((theta_b - 0.01).cos(), eta);
        let above = dielectric_response((theta_b + 0.01).cos(), eta);
        assert_eq!(below.r_p.re > 0.0, eta > 1.0, "η {eta}");
        assert!(below.r_p.re * above.r_p.re < 0.0, "η {eta}");
        assert!(below.r_s.re * above.r_s.re > 0.0 && below.r_p.im == 0.0);
        let (m_below, m_above) = (reflection(&below), reflection(&above));
        assert!(m_below.0[2][2] < 0.0 && m_below.0[3][3] < 0.0);
        assert!(m_above.0[2][2] > 0.0 && m_above.0[3][3] > 0.0);
        assert!(m_below.0[0][0] > 0.0 && m_above.0[1][1] > 0.0);
    }
}

// Normal incidence: R = 0.04 for n = 1.5 and r_p = −r_s, so M = 0.04 ·
// diag(1, 1, −1, −1) (the handedness flips, +45° becomes −45° in the
// reflected frame); grazing: r_s = r_p = −1, M = I (Mitsuba 3's test05).
#[test]
fn normal_and_grazing_reflection() {
    let flip = Mueller([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, -1.0, 0.0],
        [0.0, 0.0, 0.0, -1.0],
    ]);
    for eta in [1.5, 1.0 / 1.5] {
        let m = dielectric_reflection(1.0, eta);
        assert!(m.max_abs_diff(&flip.scale(0.04)) < TOL, "{m:?}");
        assert_eq!(dielectric_reflection(0.0, eta), Mueller::IDENTITY);
        // The same interface seen from the other side of the normal
        let back = dielectric_reflection(-cos_deg(30.0), 1.0 / eta);
        assert!(back.max_abs_diff(&dielectric_reflection(cos_deg(30.0), eta)) < TOL);
    }
    // A metal too: at normal incidence r_p = −r_s for any complex index
    let m = conductor_reflection(1.0, 0.43, 2.455);
    let r = fr_conductor(1.0, 0.43, 2.455) as f64;
    assert!(m.max_abs_diff(&flip.scale(r)) < 1e-6, "{m:?}");
}

/// B&W §1.5.4: tan(δ/2) = cos θ √(sin²θ − η²) / sin²θ for η = n₂/n₁ < 1.
fn tir_retardance(theta: f64, eta: f64) -> f64 {
    let s2 = theta.sin().powi(2);
    2.0 * (theta.cos() * (s2 - eta * eta).sqrt() / s2).atan()
}

// Total internal reflection is a pure retarder: the identity on (S0, S1),
// and a rotation by δ = arg r_s − arg r_p in (S2, S3), δ = atan2(M₃₂, M₂₂)
// against Born & Wolf §1.5.4's closed form (positive on the decaying branch,
// the same matrix as Mitsuba 3's), glass (1.5) to air and water (1.333) to air.
#[test]
fn total_internal_reflection_retardance() {
    for (eta, thetas) in [
        (1.0 / 1.5, [42.0, 45.0, 51.0, 60.0, 75.0, 89.0]),
        (1.0 / 1.333, [49.0, 55.0, 60.0, 70.0, 80.0, 88.0]),
    ] {
        for theta_deg in thetas {
            let theta = f64::to_radians(theta_deg);
            let m = dielectric_reflection(theta.cos(), eta);
            let delta = m.0[3][2].atan2(m.0[2][2]);
            let want = tir_retardance(theta, eta);
            assert!(
                (delta - want).abs() < TOL,
                "{eta} {theta_deg}°: δ {delta} vs {want}"
            );
            // A retarder with its fast axis along p: s lags by δ
            assert!(
                m.max_abs_diff(&linear_retarder(-delta)) < TOL,
                "{theta_deg}°: {m:?}"
            );
        }
    }
}

// The retardance peaks at cos²θ = (1 − η²)/(1 + η²) with tan(δ_max/2) =
// (1 − η²)/(2η) (Born & Wolf §1.5.4; Mitsuba 3's test05): 45.24° at 51.67° for
// glass.
// Fresnel's rhomb: glass of n = 1.51 retards by 45° at 48°37′ and at 54°37′
// (Born & Wolf §1.5.4; 44.99° and 45.00° by the closed form), so two
// reflections make +45° light circular, S3 = 1 to 1e-6.
#[test]
fn maximal_retardance_and_the_fresnel_rhomb() {
    let eta = 1.0f64 / 1.5;
    let cos_max = ((1.0 - eta * eta) / (1.0 + eta * eta)).sqrt();
    let delta_max = 2.0 * ((1.0 - eta * eta) / (2.0 * eta)).atan();
    assert!((delta_max.to_degrees() - 45.2397).abs() < 1e-4);
    assert!((cos_max.acos().to_degrees() - 51.6712).abs() < 1e-4);
    let m = dielectric_reflection(cos_max, eta);
    assert!((m.0[3][2].atan2(m.0[2][2]) - delta_max).abs() < TOL);
    for off in [-0.01, 0.01] {
        let theta = cos_max.acos() + off;
        assert!(tir_retardance(theta, eta) < delta_max);
    }
    let rhomb = dielectric_reflection(cos_deg(54.6), 1.0 / 1.51);
    let out = rhomb * rhomb * Stokes::linear(1.0, std::f64::consts::FRAC_PI_4);
    assert!(
        (out.0[3] - 1.0).abs() < 1e-6 && (out.0[0] - 1.0).abs() < TOL,
        "{out:?}"
    );
}

// Transmission (Mitsuba 3's test06): 0.96 · I at normal incidence; glass to
// air at Brewster's angle T_s = 1 − 25/169, T_p = 1, so M₀₀ = 313/338,
// M₀₁ = −25/338, M₂₂ = M₃₃ = √(144/169) = 12/13 (Mitsuba's f32 reference
// 0.9260355, −0.07396451, 0.92307705, to 2e-7); nothing beyond the critical
// angle or at grazing incidence.
#[test]
fn transmission_matrices() {
    let t = dielectric_transmission(1.0, 1.0 / 1.5);
    assert!(
        t.max_abs_diff(&Mueller::IDENTITY.scale(0.96)) < TOL,
        "{t:?}"
    );
    let m = dielectric_transmission((1.0f64 / 1.5).atan().cos(), 1.0 / 1.5);
    let want = Mueller([
        [313.0 / 338.0, -25.0 / 338.0, 0.0, 0.0],
        [-25.0 / 338.0, 313.0 / 338.0, 0.0, 0.0],
        [0.0, 0.0, 12.0 / 13.0, 0.0],
        [0.0, 0.0, 0.0, 12.0 / 13.0],
    ]);
    assert!(m.max_abs_diff(&want) < TOL, "{m:?}");
    assert!((m.0[2][2] - 0.92307705).abs() < 2e-7);
    assert_eq!(
        dielectric_transmission(cos_deg(60.0), 1.0 / 1.5),
        Mueller::ZERO
    );
    assert_eq!(dielectric_transmission(0.0, 1.5), Mueller::ZERO);
}

// Energy: a lossless interface reflects or transmits every state, so the first
// rows of M_R and M_T add up to (1, 0, 0, 0) (R_s + T_s = R_p + T_p = 1, Born &
// Wolf §1.5.3), for unpolarised light (M₀₀) and for every other state;
// whole degrees from both sides, total internal reflection included.
#[test]
fn reflection_plus_transmission_is_one() {
    for eta in [1.5, 1.333, 2.4, 1.0 / 1.5, 1.0 / 1.333] {
        for i in 0..90 {
            let cos_i = cos_deg(f64::from(i));
            let sum = dielectric_reflection(cos_i, eta) + dielectric_transmission(cos_i, eta);
            let row = sum.0[0];
            assert!(
                (row[0] - 1.0).abs() < TOL && row[1].abs() < TOL,
                "{eta} {i}°: {row:?}"
            );
            assert_eq!((row[2], row[3]), (0.0, 0.0));
        }
    }
}

// R_s = M₀₀ + M₀₁ and R_p = M₀₀ − M₀₁ are newton's f32 Fresnel reflectances
// (fr_dielectric_sp, fr_conductor_sp; an independent real- and complex-f32
// implementation, to their 1e-6 and 2e-6 accuracy), including total internal
// reflection; k = 0 is the dielectric.
#[test]
fn diagonal_is_the_scalar_fresnel_reflectance() {
    for eta in [1.5, 1.333, 1.0 / 1.5] {
        for i in 0..=90 {
            let cos_i = cos_deg(f64::from(i));
            let m = dielectric_reflection(cos_i, eta);
            let (r_s, r_p) = fr_dielectric_sp(cos_i as f32, eta as f32);
            assert!(
                (m.0[0][0] + m.0[0][1] - f64::from(r_s)).abs() < 1e-6,
                "{eta} {i}°"
            );
            assert!(
                (m.0[0][0] - m.0[0][1] - f64::from(r_p)).abs() < 1e-6,
                "{eta} {i}°"
            );
            if eta > 1.0 {
                let k0 = conductor_reflection(cos_i, eta, 0.0);
                assert!(k0.max_abs_diff(&m) < TOL, "{eta} {i}°");
            }
        }
    }
}

// Metals (Johnson & Christy 1972, spectra/metals/: gold at 548.6 nm, n + ik =
// 0.43 + 2.455i; copper at 659.5 nm, 0.22 + 3.747i) at 45°: linear light at
// +45° to the plane of incidence leaves elliptical, right-handed, with
// S3/S0 = 0.5024 (gold) and 0.3575 (copper) (float64 complex Fresnel,
// Born & Wolf §14.2, to the 4 digits given), fully polarised (a metal
// surface does not depolarise), and S0 is fr_conductor's unpolarised
// reflectance; R_s and R_p are fr_conductor_sp's (f32, 2e-6).
#[test]
fn metals_turn_linear_light_elliptical() {
    for (n, k, s3_over_s0) in [(0.43, 2.455, 0.5024), (0.22, 3.747, 0.3575)] {
        let cos_i = cos_deg(45.0);
        let m = conductor_reflection(cos_i, n, k);
        let out = m * Stokes::linear(1.0, std::f64::consts::FRAC_PI_4);
        let (r_s, r_p) = fr_conductor_sp(cos_i as f32, n as f32, k as f32);
        let r = fr_conductor(cos_i as f32, n as f32, k as f32);
        assert!(
            (out.0[0] - f64::from(r)).abs() < 2e-6,
            "{n}: {out:?} vs {r}"
        );
        assert!((m.0[0][0] + m.0[0][1] - f64::from(r_s)).abs() < 2e-6);
        assert!((m.0[0][0] - m.0[0][1] - f64::from(r_p)).abs() < 2e-6);
        assert!(
            (out.0[3] / out.0[0] - s3_over_s0).abs() < 5e-5,
            "{n}: {out:?}"
        );
        assert!((out.degree_of_polarisation() - 1.0).abs() < TOL);
    }
}

// A film of thickness 0 is the bare interface (thin_film's limit), and the
// film's matrices are those of its amplitudes: a 300 nm soap film at 550 nm,
// 30°, reflects and transmits all the light between them.
#[test]
fn films_reduce_to_the_interface_and_conserve_energy() {
    let cos_i = cos_deg(40.0);
    let none = multilayer(
        1.0,
        &[Layer::new(1.38, 0.0, 0.0)],
        c(1.5, 0.0),
        cos_i,
        550.0,
    );
    assert!(reflection(&none).max_abs_diff(&dielectric_reflection(cos_i, 1.5)) < TOL);
    assert!(transmission(&none).max_abs_diff(&dielectric_transmission(cos_i, 1.5)) < TOL);
    let soap = [Layer::new(1.33, 0.0, 300.0)];
    let film = multilayer(1.0, &soap, c(1.0, 0.0), cos_deg(30.0), 550.0);
    let sum = reflection(&film) + transmission(&film);
    assert!((sum.0[0][0] - 1.0).abs() < TOL && sum.0[0][1].abs() < TOL);
    assert!((reflection(&film).0[0][0] - film.reflectance()).abs() < TOL);
}
