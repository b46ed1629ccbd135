//! Tests of the ray equation's integrators against closed forms and invariants.

use super::*;

/// A hot road: n² grows with height (the air is coolest on top), so a
/// ray launched slightly downwards turns up again: the inferior mirage.
/// n ≈ 1.000 27 at ground level, dn/dy ≈ 1.5e-5 m⁻¹ over the hot layer
/// (a few kelvin per metre; Edlén's dn/dT ≈ −1e-6 K⁻¹).
fn road() -> (IndexProfile, f64, f64) {
    let n0: f64 = 1.000_27;
    let k = 2.0 * n0 * 1.5e-5;
    (IndexProfile::LinearSquared { n0, y0: 0.0, k }, n0, k)
}

fn launch(elevation_deg: f64) -> RayState {
    let e = elevation_deg.to_radians();
    RayState {
        p: DVec3::new(0.0, 1.5, 0.0),
        dir: DVec3::new(e.cos(), e.sin(), 0.0),
    }
}

#[test]
fn an_adaptive_ray_follows_the_exact_parabola() {
    // 1 km through the road's air at a tolerance of 1e-6 m per step: the
    // ray dips, turns at the parabola's vertex and climbs, on the closed
    // form to 1e-6 m at every step's end
    let (profile, _, k) = road();
    let start = launch(-0.25);
    let n_start = profile.n(start.p.y);
    let t = start.dir * n_start;
    // The vertex: dy/dτ = Ty + (k/2)τ = 0 at τ* = −2Ty/k, y* = y0 − Ty²/k
    let tau = -2.0 * t.y / k;
    let (x_vertex, y_vertex) = (t.x * tau, 1.5 - t.y * t.y / k);
    assert!(y_vertex > 0.0 && x_vertex < 1000.0);
    let (mut worst, mut turned_at) = (0.0f64, None);
    let (end, stats) = trace_adaptive(&profile, start, 1000.0, 1e-6, |from, to| {
        let exact = parabola_height(n_start, k, start, to.p.x);
        worst = worst.max((to.p.y - exact).abs());
        if from.dir.y < 0.0 && to.dir.y >= 0.0 {
            turned_at = Some((from.p.x, to.p.x));
        }
        true
    });
    assert!(worst < 1e-6, "{worst} m after {stats:?}");
    let (a, b) = turned_at.expect("the ray turns up");
    assert!(
        a <= x_vertex && x_vertex <= b,
        "vertex at {x_vertex} m, turned in [{a}, {b}]"
    );
    assert!(end.dir.y > 0.0 && end.p.y > 1.5);
}

#[test]
fn a_tolerance_below_rounding_still_ends_the_ray() {
    // 1e-30 m per step is far below what f64 positions resolve: the error
    // estimate stalls at the rounding of the position, where the controller
    // used to shrink the step to nothing (a ray of 10 km then never ended).
    // With the tolerance held at 64 ulps of |p|, the ray ends in a few
    // thousand steps, as at a tolerance of 1e-13 m (step ∝ tol^(1/5))
    let (profile, ..) = road();
    let (end, stats) = trace_adaptive(&profile, launch(0.5), 10_000.0, 1e-30, |_, _| true);
    assert!(stats.accepted + stats.rejected < 100_000, "{stats:?}");
    assert!(end.p.x > 9_000.0, "{:?}", end.p);
}

#[test]
fn the_adaptive_ray_converges_as_its_tolerance_shrinks() {
    // A thin layer of steep gradient (no closed form): n falls with
    // height by 1.9e-4 per metre at the ground, decaying over 1.5 m; a
    // ray launched 1° up from 1.5 m, its end point after 300 m of arc
    // against a run at 1e-12 m per step (measured: 5e-4, 1e-5, 2e-8,
    // 1e-9 m at the four tolerances)
    let profile = IndexProfile::Exponential {
        n_inf: 1.0,
        delta: 2.9e-4,
        y0: 0.0,
        scale_height: 1.5,
    };
    let start = launch(1.0);
    let end = |tol| trace_adaptive(&profile, start, 300.0, tol, |_, _| true).0.p;
    let reference = end(1e-12);
    let errors: Vec<f64> = [1e-2, 1e-4, 1e-6, 1e-8]
        .iter()
        .map(|&tol| (end(tol) - reference).length())
        .collect();
    for w in errors.windows(2) {
        assert!(w[1] < w[0], "{errors:?}");
    }
    assert!(errors[3] < 1e-6, "{errors:?}");
}

#[test]
fn dn_dy_is_the_derivative_of_n() {
    let profiles = [
        IndexProfile::Linear {
            n0: 1.0003,
            y0: 1.0,
            gradient: -4e-6,
        },
        IndexProfile::LinearSquared {
            n0: 1.0003,
            y0: 0.0,
            k: 3e-5,
        },
        IndexProfile::Exponential {
            n_inf: 1.0,
            delta: 2.9e-4,
            y0: 0.0,
            scale_height: 8000.0,
        },
        IndexProfile::Inversion {
            n_below: 1.00029,
            n_above: 1.00028,
            height: 30.0,
            width: 3.0,
        },
    ];
    for p in &profiles {
        for y in [0.0, 1.0, 25.0, 30.0, 33.0, 500.0] {
            let h = 1e-3;
            let numeric = (p.n(y + h) - p.n(y - h)) / (2.0 * h);
            assert!(
                (p.dn_dy(y) - numeric).abs() < 1e-12,
                "{p:?} at {y}: {}",
                p.dn_dy(y)
            );
        }
    }
}

#[test]
fn a_tabulated_profile_is_linear_between_its_points() {
    let table = IndexProfile::Tabulated {
        heights: vec![0.0, 10.0, 30.0],
        values: vec![1.0003, 1.0002, 1.0001],
    };
    assert!((table.n(5.0) - 1.00025).abs() < 1e-15);
    assert!((table.n(20.0) - 1.00015).abs() < 1e-15);
    // Constant beyond the ends, where n is flat
    assert_eq!((table.n(-3.0), table.n(99.0)), (1.0003, 1.0001));
    assert_eq!((table.dn_dy(-3.0), table.dn_dy(99.0)), (0.0, 0.0));
    assert!((table.dn_dy(25.0) + 5e-6).abs() < 1e-18);
    // A table of a linear profile traces the linear profile's ray
    let linear = IndexProfile::Linear {
        n0: 1.0003,
        y0: 0.0,
        gradient: -1e-5,
    };
    let sampled = IndexProfile::Tabulated {
        heights: vec![-100.0, 0.0, 100.0],
        values: vec![linear.n(-100.0), linear.n(0.0), linear.n(100.0)],
    };
    let start = launch(0.3);
    let a = trace_adaptive(&linear, start, 3000.0, 1e-9, |_, _| true).0;
    let b = trace_adaptive(&sampled, start, 3000.0, 1e-9, |_, _| true).0;
    assert!((a.p - b.p).length() < 1e-6, "{:?} {:?}", a.p, b.p);
}

#[test]
fn an_inversion_layer_ducts_rays_under_its_critical_angle() {
    // Cold air below 30 m, warmer above (Δn = 1e-5, about 11 K): a ray
    // from 2 m climbing at less than θ_c, cos θ_c = n_above/n(2 m),
    // turns under the layer and comes back down; a steeper one escapes
    let profile = IndexProfile::Inversion {
        n_below: 1.000_29,
        n_above: 1.000_28,
        height: 30.0,
        width: 3.0,
    };
    let critical = (1.000_28 / profile.n(2.0)).acos().to_degrees();
    for (factor, ducted) in [(0.9, true), (0.98, true), (1.02, false), (1.2, false)] {
        let mut start = launch(critical * factor);
        start.p.y = 2.0;
        let (end, _) = trace_adaptive(&profile, start, 40_000.0, 1e-6, |_, to| to.p.y > 0.0);
        if ducted {
            assert!(end.p.y <= 0.0 && end.dir.y < 0.0, "{factor}: {end:?}");
        } else {
            assert!(end.p.y > 40.0 && end.dir.y > 0.0, "{factor}: {end:?}");
        }
    }
}

#[test]
fn snells_invariant_is_kept_in_a_stratified_medium() {
    // n cos(elevation) = n · dir_x is the same all along the ray, for
    // the integrated path and for the layered model
    let profile = IndexProfile::Linear {
        n0: 1.000_29,
        y0: 0.0,
        gradient: -4e-6,
    };
    let start = launch(3.0);
    let invariant = profile.n(start.p.y) * start.dir.x;
    let mut worst: f64 = 0.0;
    trace_adaptive(&profile, start, 2000.0, 1e-8, |_, to| {
        worst = worst.max((profile.n(to.p.y) * to.dir.x - invariant).abs());
        true
    });
    assert!(worst < 1e-12, "adaptive: {worst}");
    let mut worst_layered: f64 = 0.0;
    let layer = 0.5;
    trace_layered(&profile, start, 2000.0, layer, |from, _| {
        let k = (from.p.y / layer).floor();
        let n = profile.n((k + 0.5) * layer);
        // At the start the ray is inside its first layer with its own
        // direction; the invariant there uses that layer's index
        worst_layered = worst_layered.max((n * from.dir.x - invariant).abs());
        true
    });
    // The layered model uses each layer's mid-height index, so its
    // invariant is the first layer's: off by at most half a layer's
    // change in n (|g| · layer / 2 = 1e-6)
    assert!(worst_layered < 1.1e-6, "layered: {worst_layered}");
}

#[test]
fn thinner_layers_approach_the_exact_parabola() {
    // The layered model against the closed form (Born & Wolf §3.2.1 with
    // n² linear: a parabola) at 700 m, past the turning point
    let (profile, _, k) = road();
    let start = launch(-0.25);
    let x_end = 700.0;
    let exact = parabola_height(profile.n(start.p.y), k, start, x_end);
    let errors: Vec<f64> = [0.2, 0.02, 0.002]
        .iter()
        .map(|&layer| {
            let mut y_at = f64::NAN;
            trace_layered(&profile, start, 900.0, layer, |from, to| {
                if from.p.x <= x_end && to.p.x >= x_end {
                    let f = (x_end - from.p.x) / (to.p.x - from.p.x);
                    y_at = from.p.y + f * (to.p.y - from.p.y);
                }
                true
            });
            (y_at - exact).abs()
        })
        .collect();
    for w in errors.windows(2) {
        assert!(w[1] < w[0], "{errors:?}");
    }
    // The layered ray turns by total reflection at a boundary up to a
    // layer away from the smooth turning height, which converges slowly:
    // measured 0.61, 0.39 and 0.039 m for 0.2 m, 2 cm and 2 mm layers;
    // 0.1 m and a quarter of the coarsest error allowed
    assert!(errors[2] < 0.1, "{errors:?}");
    assert!(errors[2] < errors[0] / 4.0, "{errors:?}");
}

/// A planet of the IUGG mean Earth radius under the U.S. Standard
/// Atmosphere 1976, without Rayleigh extinction.
fn earth() -> (IndexProfile, Stratification) {
    let radius = 6_371_000.0;
    (
        IndexProfile::Air {
            column: Box::new(crate::optics::air::AirColumn::us_standard_1976()),
            rayleigh: false,
        },
        Stratification::Spherical {
            center: DVec3::new(0.0, -radius, 0.0),
            radius,
        },
    )
}

/// The total bending (radians) of a ray from sea level at apparent
/// elevation `elevation_deg` out through 100 km of air at `lambda_nm`,
/// and n |r × dir| at its start and end.
fn refraction(elevation_deg: f64, lambda_nm: f64) -> (f64, f64, f64) {
    let (profile, shape) = earth();
    let field = Field::new(&profile, shape, lambda_nm);
    let start = launch(elevation_deg);
    let start = RayState {
        p: DVec3::ZERO,
        dir: start.dir,
    };
    let (end, _) = trace_adaptive(&field, start, 3e6, 1e-9, |_, to| shape.height(to.p) < 1e5);
    let Stratification::Spherical { center, .. } = shape else {
        unreachable!()
    };
    let bouguer = |s: &RayState| field.n_grad(s.p).0 * (s.p - center).cross(s.dir).length();
    (
        start.dir.angle_between(end.dir),
        bouguer(&start),
        bouguer(&end),
    )
}

#[test]
fn a_spherical_atmosphere_keeps_bouguers_invariant() {
    // n r sin ψ is conserved in a spherically symmetric medium (Born &
    // Wolf §3.2.1, eq. 15): to 1e-8 relative (2.3e-9 seen) over the up to 1300 km of a
    // grazing ray through 100 km of air (T is not renormalised, and drifts
    // within the error control), and the bending is the exact refraction
    // integral R = ∫ tan ψ dn/n, tan ψ = r0 n0 sin z / √(n²r² − r0²n0²
    // sin²z) (Smart, Textbook on Spherical Astronomy, ch. III), summed
    // independently in 0.5 m layers, to 1e-5
    for elevation in [0.5, 5.0, 45.0] {
        let (bending, a, b) = refraction(elevation, 550.0);
        assert!((b / a - 1.0).abs() < 1e-8, "{elevation}°: {a} → {b}");
        let exact = refraction_integral(90.0 - elevation, 550.0);
        assert!(
            (bending / exact - 1.0).abs() < 1e-5,
            "{elevation}°: {bending} against {exact}"
        );
    }
}

/// The refraction integral for the [`earth`] column from sea level at
/// zenith distance `z_deg`, by the midpoint rule in 0.5 m of height up to
/// 100 km.
fn refraction_integral(z_deg: f64, lambda_nm: f64) -> f64 {
    let column = crate::optics::air::AirColumn::us_standard_1976();
    let r0 = 6_371_000.0;
    let k = r0 * (1.0 + column.refractivity(0.0, lambda_nm)) * z_deg.to_radians().sin();
    let dh = 0.5;
    (0..200_000)
        .map(|i| {
            let h = (i as f64 + 0.5) * dh;
            let n = 1.0 + column.refractivity(h, lambda_nm);
            let r = r0 + h;
            -column.d_refractivity_dh(h, lambda_nm) * k / (n * (n * n * r * r - k * k).sqrt()) * dh
        })
        .sum()
}

#[test]
fn astronomical_refraction_follows_oriani_and_disperses_with_air() {
    // Oriani's theorem (Smart, Textbook on Spherical Astronomy, 6th ed.,
    // ch. III): whatever the atmosphere's structure, R = A tan z − B tan³ z
    // with A = (n0 − 1)(1 − β), B = (n0 − 1)(β − (n0 − 1)/2), β = H/R⊕ and
    // H = R*T0/(M g0) the height of the homogeneous atmosphere; at z = 45°
    // the neglected terms are of order (n0 − 1)β², 2e-6 relative: 2e-4
    // allowed for the integrator and the hydrostatic column's gravity
    use crate::optics::air;
    let h = air::GAS_CONSTANT_J_MOL_K * air::STANDARD_TEMPERATURE_K
        / (air::MOLAR_MASS_KG_MOL * air::G0_M_S2);
    let beta = h / 6_371_000.0;
    for lambda in [450.0, 550.0, 650.0] {
        let n0 = air::standard_refractivity(lambda);
        let expected = n0 * (1.0 - beta) - n0 * (beta - n0 / 2.0);
        let (r, _, _) = refraction(45.0, lambda);
        assert!(
            (r / expected - 1.0).abs() < 2e-4,
            "{lambda} nm: {r} against {expected}"
        );
    }
    // Near the horizon Bennett's (1982, J. Navigation 35, 255) empirical
    // R = cot(h + 7.31/(h + 4.4)) arcmin (10 °C, 101.0 kPa), scaled to the
    // Standard's 15 °C and 101.325 kPa by (p/101.0)(283/288): at 5° 9.74′;
    // real lapse rates vary, so 3 %
    let bennett = |h: f64| {
        let arcmin = 1.0 / (h + 7.31 / (h + 4.4)).to_radians().tan();
        arcmin * (101.325 / 101.0) * (283.15 / 288.15)
    };
    let (r5, _, _) = refraction(5.0, 550.0);
    let r5_arcmin = r5.to_degrees() * 60.0;
    assert!(
        (r5_arcmin / bennett(5.0) - 1.0).abs() < 0.03,
        "{r5_arcmin}′ against {}′",
        bennett(5.0)
    );
}
