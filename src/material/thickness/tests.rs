//! Tests of [`super`] (thickness.rs).

use super::super::noise::{PerlinNoise, NOISE_BOUND, NOISE_LIPSCHITZ};
use super::*;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// f32 arithmetic on values up to ~1500 nm: a few ulps.
const TOL_NM: f32 = 1e-3;

fn close(a: f32, b: f32) -> bool {
    (a - b).abs() <= TOL_NM
}

#[test]
fn constant_is_the_same_everywhere() {
    let f = ThicknessField::constant(420.0).unwrap();
    for p in [Vec3::ZERO, Vec3::new(1e3, -2.0, 5.0), Vec3::splat(-7.5)] {
        assert_eq!(f.thickness_nm(p, Vec2::ZERO), 420.0);
    }
    assert_eq!(
        ThicknessField::constant(0.0)
            .unwrap()
            .thickness_nm(Vec3::ONE, Vec2::ZERO),
        0.0
    );
}

#[test]
fn wedge_hits_its_ends_and_is_linear_between() {
    // The thin-film wedge scene: 0 to 1500 nm across 2 m along x.
    let a = Vec3::new(-1.0, 0.3, 0.0);
    let b = Vec3::new(1.0, 0.3, 0.0);
    let by_points = ThicknessField::linear_between(0.0, 1500.0, a, b).unwrap();
    let by_axis = ThicknessField::linear(0.0, 1500.0, a, Vec3::X * 5.0, 2.0).unwrap();
    for f in [&by_points, &by_axis] {
        assert!(close(f.thickness_nm(a, Vec2::ZERO), 0.0));
        assert!(close(f.thickness_nm(b, Vec2::ZERO), 1500.0));
        for i in 0..=20 {
            let t = i as f32 / 20.0;
            // Offsets across the axis do not matter (planes of constant d).
            let p = a.lerp(b, t) + Vec3::new(0.0, 0.7, -0.4);
            assert!(close(f.thickness_nm(p, Vec2::ZERO), 1500.0 * t), "t = {t}");
        }
        // Clamped beyond the ends.
        assert!(close(f.thickness_nm(a - Vec3::X * 3.0, Vec2::ZERO), 0.0));
        assert!(close(f.thickness_nm(b + Vec3::X * 3.0, Vec2::ZERO), 1500.0));
    }
    // A decreasing wedge along a diagonal.
    let (p0, p1) = (Vec3::new(0.0, 1.0, 2.0), Vec3::new(3.0, -1.0, 0.5));
    let f = ThicknessField::linear_between(900.0, 100.0, p0, p1).unwrap();
    assert!(close(f.thickness_nm(p0.lerp(p1, 0.25), Vec2::ZERO), 700.0));
}

#[test]
fn drainage_follows_the_power_law() {
    let (top, bottom, y_top, y_bottom) = (20.0, 980.0, 0.6, -0.4);
    for exponent in [DRAINAGE_EXPONENT, 1.0, 2.5] {
        let f = ThicknessField::drainage(top, bottom, exponent, y_top, y_bottom).unwrap();
        let at = |y: f32| f.thickness_nm(Vec3::new(0.3, y, -0.2), Vec2::ZERO);
        assert!(close(at(y_top), top));
        assert!(close(at(y_bottom), bottom));
        // Midpoint: s = 1/2.
        let mid = top + (bottom - top) * 0.5f32.powf(exponent);
        assert!(
            close(at(0.1), mid),
            "exponent {exponent}: {} vs {mid}",
            at(0.1)
        );
        // s = 0.81 for the √ profile gives 0.9 of the way.
        let y = y_top - 0.81 * (y_top - y_bottom);
        assert!(close(at(y), top + (bottom - top) * 0.81f32.powf(exponent)));
        // Constant above the top and below the bottom.
        assert!(close(at(5.0), top));
        assert!(close(at(-5.0), bottom));
    }
    // Thinnest at the top and thickening downwards.
    let f = ThicknessField::drainage(top, bottom, 0.5, y_top, y_bottom).unwrap();
    let ys: Vec<f32> = (0..=50).map(|i| y_top - i as f32 * 0.02).collect();
    assert!(ys
        .windows(2)
        .all(|w| f.thickness_nm(Vec3::Y * w[1], Vec2::ZERO)
            > f.thickness_nm(Vec3::Y * w[0], Vec2::ZERO)));
}

#[test]
fn zero_amplitude_swirl_changes_nothing() {
    let swirl = Swirl::new(0.0, 0.1, 3, SWIRL_OCTAVES, SWIRL_WARP).unwrap();
    let base = ThicknessField::drainage(50.0, 800.0, 0.5, 1.0, -1.0).unwrap();
    let f = base.clone().with_swirl(swirl);
    let mut rng = Pcg64::seed_from_u64(1);
    for _ in 0..1000 {
        let p = Vec3::new(rng.gen(), rng.gen_range(-1.0..1.0), rng.gen());
        assert_eq!(
            f.thickness_nm(p, Vec2::ZERO),
            base.thickness_nm(p, Vec2::ZERO)
        );
    }
}

#[test]
fn swirl_is_bounded_deterministic_and_seeded() {
    let amplitude = 150.0;
    let base = ThicknessField::constant(600.0).unwrap();
    let make = |seed| {
        let swirl = Swirl::new(amplitude, 0.2, seed, SWIRL_OCTAVES, SWIRL_WARP).unwrap();
        base.clone().with_swirl(swirl)
    };
    let (a, b, c) = (make(7), make(7), make(8));
    let mut rng = Pcg64::seed_from_u64(2);
    let (mut min, mut max, mut differ) = (f32::MAX, f32::MIN, 0);
    for _ in 0..20_000 {
        let p = Vec3::new(rng.gen(), rng.gen(), rng.gen()) * 4.0 - Vec3::splat(2.0);
        let d = a.thickness_nm(p, Vec2::ZERO);
        assert_eq!(d, b.thickness_nm(p, Vec2::ZERO));
        differ += (d != c.thickness_nm(p, Vec2::ZERO)) as u32;
        // fbm stays within NOISE_BOUND, so the offset within amplitude·bound.
        assert!(
            (d - 600.0).abs() <= amplitude * NOISE_BOUND + TOL_NM,
            "d = {d}"
        );
        min = min.min(d);
        max = max.max(d);
    }
    assert!(
        differ > 19_900,
        "seeds 7 and 8 agree at {} points",
        20_000 - differ
    );
    // The swirl really varies the film: a spread of at least the amplitude.
    assert!(max - min > amplitude, "range {min}..{max}");
}

#[test]
fn swirl_is_the_warped_fbm() {
    // d − base = amplitude · fbm(q + warp · fbm3(q)), q = p / scale.
    let (amplitude, scale, octaves) = (80.0, 0.3, 5);
    for warp in [0.0, 0.5, SWIRL_WARP] {
        let swirl = Swirl::new(amplitude, scale, 9, octaves, warp).unwrap();
        let noise = PerlinNoise::new(9);
        let f = ThicknessField::constant(1000.0).unwrap().with_swirl(swirl);
        for p in [Vec3::new(0.1, 0.2, 0.3), Vec3::new(-1.7, 0.4, 2.2)] {
            let q = p / scale;
            let warped = q + warp * noise.fbm3(q, octaves.min(WARP_OCTAVES));
            let expected = 1000.0 + amplitude * noise.fbm(warped, octaves);
            assert!(
                close(f.thickness_nm(p, Vec2::ZERO), expected),
                "warp {warp} at {p}"
            );
        }
    }
}

#[test]
fn swirl_is_continuous() {
    // Lipschitz bound of the warped fBm in nm per m: with l = octaves ×
    // NOISE_LIPSCHITZ for one fBm (each octave adds GAIN·LACUNARITY = 1
    // times the noise's slope), amplitude / scale × l × (1 + warp·√3·l)
    // for the warped one, far above the field's true slope; a seam in the
    // noise would still jump by tens of nm over the 1 µm step.
    let swirl = Swirl::new(100.0, 0.25, 5, 3, 1.0).unwrap();
    let f = ThicknessField::constant(500.0).unwrap().with_swirl(swirl);
    let l = NOISE_LIPSCHITZ * 3.0;
    let lipschitz = 100.0 / 0.25 * l * (1.0 + 1.0 * 3f32.sqrt() * l);
    let step = 1e-6;
    let mut rng = Pcg64::seed_from_u64(3);
    for _ in 0..5_000 {
        let p = Vec3::new(rng.gen(), rng.gen(), rng.gen());
        let change =
            (f.thickness_nm(p + Vec3::X * step, Vec2::ZERO) - f.thickness_nm(p, Vec2::ZERO)).abs();
        // Plus f32 rounding of a ~500 nm value.
        assert!(change <= lipschitz * step + 2e-4, "jump {change} nm at {p}");
    }
}

#[test]
fn thickness_is_never_negative() {
    // A 5 nm film with a 400 nm swirl goes below zero in places.
    let swirl = Swirl::new(400.0, 0.1, 1, SWIRL_OCTAVES, SWIRL_WARP).unwrap();
    let f = ThicknessField::constant(5.0).unwrap().with_swirl(swirl);
    let mut rng = Pcg64::seed_from_u64(4);
    let mut zeros = 0;
    for _ in 0..10_000 {
        let d = f.thickness_nm(Vec3::new(rng.gen(), rng.gen(), rng.gen()), Vec2::ZERO);
        assert!(d >= 0.0);
        zeros += (d == 0.0) as u32;
    }
    assert!(zeros > 100, "the clamp was reached at only {zeros} points");
    // A NaN point (a caller's bug) still gives a finite thickness ≥ 0.
    let drainage = ThicknessField::drainage(5.0, 50.0, 0.5, 1.0, 0.0).unwrap();
    for field in [&f, &drainage] {
        let d = field.thickness_nm(Vec3::NAN, Vec2::ZERO);
        assert!(d.is_finite() && d >= 0.0, "d = {d}");
    }
}

#[test]
fn black_film_replaces_thin_film_with_a_sharp_border() {
    let black = BlackFilm::default();
    assert_eq!(black.threshold_nm(), 30.0);
    assert_eq!(black.thickness_nm(), 10.0);
    // A wedge from 0 to 100 nm over 1 m: the border at 0.3 m.
    let f = ThicknessField::linear(0.0, 100.0, Vec3::ZERO, Vec3::X, 1.0)
        .unwrap()
        .with_black_film(black);
    assert_eq!(f.thickness_nm(Vec3::ZERO, Vec2::ZERO), 10.0);
    assert_eq!(f.thickness_nm(Vec3::X * 0.1, Vec2::ZERO), 10.0);
    assert_eq!(f.thickness_nm(Vec3::X * 0.2999, Vec2::ZERO), 10.0);
    // No ramp: just past the border it is the film itself.
    assert!(close(f.thickness_nm(Vec3::X * 0.3001, Vec2::ZERO), 30.01));
    assert!(close(f.thickness_nm(Vec3::X * 0.5, Vec2::ZERO), 50.0));
    // At exactly the threshold the film is not black.
    let at = ThicknessField::constant(30.0)
        .unwrap()
        .with_black_film(black);
    assert_eq!(at.thickness_nm(Vec3::ZERO, Vec2::ZERO), 30.0);
    // Applied after the swirl: every result is black or ≥ threshold.
    let swirl = Swirl::new(60.0, 0.1, 2, SWIRL_OCTAVES, SWIRL_WARP).unwrap();
    let swirled = ThicknessField::constant(40.0)
        .unwrap()
        .with_swirl(swirl)
        .with_black_film(black);
    let mut rng = Pcg64::seed_from_u64(5);
    let mut blacks = 0;
    for _ in 0..5_000 {
        let d = swirled.thickness_nm(Vec3::new(rng.gen(), rng.gen(), rng.gen()), Vec2::ZERO);
        assert!(d == 10.0 || d >= 30.0, "d = {d}");
        blacks += (d == 10.0) as u32;
    }
    assert!(blacks > 50, "only {blacks} black points");
}

#[test]
fn invalid_parameters_name_their_key() {
    let key = |r: Result<ThicknessField, ThicknessError>| r.unwrap_err().key;
    assert_eq!(key(ThicknessField::constant(-1.0)), "thickness_nm");
    assert_eq!(key(ThicknessField::constant(f32::NAN)), "thickness_nm");
    assert_eq!(key(ThicknessField::constant(f32::INFINITY)), "thickness_nm");
    let (o, x) = (Vec3::ZERO, Vec3::X);
    assert_eq!(key(ThicknessField::linear(-5.0, 1.0, o, x, 1.0)), "from_nm");
    assert_eq!(
        key(ThicknessField::linear(0.0, f32::NAN, o, x, 1.0)),
        "to_nm"
    );
    assert_eq!(
        key(ThicknessField::linear(0.0, 1.0, Vec3::NAN, x, 1.0)),
        "origin"
    );
    assert_eq!(
        key(ThicknessField::linear(0.0, 1.0, o, Vec3::ZERO, 1.0)),
        "direction"
    );
    assert_eq!(key(ThicknessField::linear(0.0, 1.0, o, x, 0.0)), "length_m");
    assert_eq!(
        key(ThicknessField::linear(0.0, 1.0, o, x, -2.0)),
        "length_m"
    );
    assert_eq!(
        key(ThicknessField::linear_between(0.0, 1.0, x, x)),
        "to_point"
    );
    let inf = Vec3::new(f32::INFINITY, 0.0, 0.0);
    assert_eq!(
        key(ThicknessField::linear_between(0.0, 1.0, inf, x)),
        "from_point"
    );
    assert_eq!(
        key(ThicknessField::drainage(-1.0, 9.0, 0.5, 1.0, 0.0)),
        "top_nm"
    );
    assert_eq!(
        key(ThicknessField::drainage(1.0, -9.0, 0.5, 1.0, 0.0)),
        "bottom_nm"
    );
    assert_eq!(
        key(ThicknessField::drainage(1.0, 9.0, 0.0, 1.0, 0.0)),
        "exponent"
    );
    assert_eq!(
        key(ThicknessField::drainage(1.0, 9.0, 0.5, 0.0, 0.0)),
        "y_top_m"
    );
    assert_eq!(
        key(ThicknessField::drainage(1.0, 9.0, 0.5, -1.0, 0.0)),
        "y_top_m"
    );
    assert_eq!(
        key(ThicknessField::drainage(1.0, 9.0, 0.5, 1.0, f32::NAN)),
        "y_bottom_m"
    );

    let swirl_key = |r: Result<Swirl, ThicknessError>| r.unwrap_err().key;
    assert_eq!(
        swirl_key(Swirl::new(-1.0, 0.1, 0, 4, 1.0)),
        "swirl.amplitude_nm"
    );
    assert_eq!(swirl_key(Swirl::new(10.0, 0.0, 0, 4, 1.0)), "swirl.scale_m");
    assert_eq!(
        swirl_key(Swirl::new(10.0, f32::NAN, 0, 4, 1.0)),
        "swirl.scale_m"
    );
    assert_eq!(swirl_key(Swirl::new(10.0, 0.1, 0, 0, 1.0)), "swirl.octaves");
    assert_eq!(
        swirl_key(Swirl::new(10.0, 0.1, 0, 11, 1.0)),
        "swirl.octaves"
    );
    assert_eq!(swirl_key(Swirl::new(10.0, 0.1, 0, 4, -1.0)), "swirl.warp");

    let black_key = |r: Result<BlackFilm, ThicknessError>| r.unwrap_err().key;
    assert_eq!(
        black_key(BlackFilm::new(-1.0, 0.0)),
        "black_film.threshold_nm"
    );
    assert_eq!(
        black_key(BlackFilm::new(30.0, f32::NAN)),
        "black_film.thickness_nm"
    );
    assert_eq!(
        black_key(BlackFilm::new(30.0, 40.0)),
        "black_film.thickness_nm"
    );

    // The message names the key, the valid range and the value.
    let e = ThicknessField::linear(0.0, 1.0, o, x, 0.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "length_m must be a finite length > 0 m, got 0"
    );
    let e = ThicknessField::drainage(1.0, 9.0, 0.5, -1.0, 0.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "y_top_m must be above y_bottom_m (0 m), got -1"
    );
}

#[test]
fn shared_between_threads() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<ThicknessField>();
}
