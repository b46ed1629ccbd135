use super::*;
use crate::spectrum::color::{delta_e_2000, xyz_to_lab};
use crate::spectrum::{xyz_of, Observer};

/// Mitsuba 3.9.1's `sunsky` emitter evaluated by
/// `validation/sky_model_mitsuba.py` (its docstring gives the conventions).
const MITSUBA: &str = include_str!("../../../tests/fixtures/sky_model_mitsuba.csv");

/// Mitsuba's default half-aperture of the sun, 0.5358° / 2
/// (`SUN_HALF_APERTURE`, include/mitsuba/render/sunsky.h), at which it gives
/// the model's solar radiance unscaled; the fixture's sun has it.
const MITSUBA_HALF_APERTURE_DEG: f64 = 0.5358 / 2.0;

/// One row of the fixture.
struct Row {
    kind: String,
    elevation_deg: f64,
    turbidity: f64,
    albedo: f64,
    dir: DVec3,
    lambda_nm: f64,
    values: Vec<f64>,
}

fn mitsuba_rows(kind: &str) -> Vec<Row> {
    let parse = |s: &str| s.parse::<f64>().unwrap();
    MITSUBA
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            Row {
                kind: f[0].to_string(),
                elevation_deg: parse(f[1]),
                turbidity: parse(f[2]),
                albedo: parse(f[3]),
                dir: DVec3::new(parse(f[4]), parse(f[5]), parse(f[6])),
                lambda_nm: parse(f[7]),
                values: f[8..].iter().map(|s| parse(s)).collect(),
            }
        })
        .filter(|r| r.kind == kind)
        .collect()
}

fn model(r: &Row) -> SkyModel {
    SkyModel::new(r.elevation_deg.to_radians(), r.turbidity, r.albedo).unwrap()
}

/// newton's sky and sun for a row, with Mitsuba's solar disc.
fn model_with_mitsubas_disc(r: &Row) -> SkyModel {
    model(r)
        .with_sun_radius(MITSUBA_HALF_APERTURE_DEG.to_radians())
        .unwrap()
}

/// The model's solar radiance on that disc: newton's, without the scale that
/// keeps the real Sun's irradiance.
fn unscaled_sun(sky: &SkyModel, dir: DVec3, lambda_nm: f64) -> f64 {
    sky.sun_radiance(dir, lambda_nm) / sky.sun_scale
}

/// The largest relative difference |a − b| / |b| over pairs whose reference
/// b is above `floor` (Mitsuba's float32 results below it carry no digits
/// worth comparing).
fn max_relative(pairs: impl Iterator<Item = (f64, f64)>, floor: f64) -> f64 {
    pairs
        .filter(|&(_, b)| b.abs() > floor)
        .map(|(a, b)| (a - b).abs() / b.abs())
        .fold(0.0, f64::max)
}

#[test]
fn sky_radiance_matches_mitsuba() {
    // Mitsuba computes in float32 from the same data (its own conversion of
    // the authors' header), so the two agree to float32's precision, a few
    // units in 10⁷, over the sky's exponentials (measured 4.9·10⁻⁶): 2·10⁻⁵
    // leaves room for that and would catch any misread coefficient, band or
    // interpolation.
    let rows = mitsuba_rows("sky");
    assert_eq!(rows.len(), 4 * 3 * 2 * 6 * 8);
    let rel = max_relative(
        rows.iter()
            .map(|r| (model(r).sky_radiance(r.dir, r.lambda_nm), r.values[0])),
        1e-9,
    );
    eprintln!("sky radiance vs Mitsuba: max relative difference {rel:.2e}");
    assert!(rel < 2e-5, "{rel}");
}

#[test]
fn sun_radiance_matches_mitsubas_complex_sun() {
    // Mitsuba's `complex_sun`: the 2013 solar radiance function and limb
    // darkening at the viewed point. At the disc's centre the two agree to
    // float32's precision (measured 2.9·10⁻⁶; 10⁻⁵ allowed). Towards the limb
    // Mitsuba's float32 directions, rounded by ~6·10⁻⁸ rad, put 1.3·10⁻⁵ of
    // error into γ/ρ; at 0.9 ρ, cos²ψ = 1 − (γ/ρ)² = 0.19 takes it as
    // 1.1·10⁻⁴ of itself, and the limb darkening, steepest at 320 nm,
    // somewhat more (measured 1.8·10⁻⁵ at 0.5 ρ, 1.5·10⁻⁴ at 0.9 ρ; 2·10⁻⁴
    // allowed), still far below a misread coefficient.
    let rows = mitsuba_rows("sun");
    assert_eq!(rows.len(), 4 * 3 * 2 * 4 * 8);
    let mut worst = [0.0f64; 2];
    for r in rows.iter().filter(|r| r.values[0] > 1e-3) {
        let sky = model_with_mitsubas_disc(r);
        let rel = (unscaled_sun(&sky, r.dir, r.lambda_nm) - r.values[0]).abs() / r.values[0];
        let centre = r.dir.dot(sky.sun_direction()) > 1.0 - 1e-12;
        worst[usize::from(!centre)] = worst[usize::from(!centre)].max(rel);
    }
    eprintln!(
        "sun radiance vs Mitsuba (complex_sun): max relative difference {:.2e} at the centre, {:.2e} off it",
        worst[0], worst[1]
    );
    assert!(worst[0] < 1e-5 && worst[1] < 2e-4, "{worst:?}");
}

#[test]
fn disc_mean_matches_mitsubas_uniform_sun() {
    // Mitsuba's default sun is a uniform disc: the disc's irradiance, which
    // Mitsuba tabulates per band every 3° of elevation from 2°, over its
    // solid angle. newton's mean over the disc of the limb-darkened sun gives
    // it at the bands' wavelengths to 0.08–0.24 % (measured; 0.3 % allowed):
    // what remains is Mitsuba's integration and its table's 3° steps.
    // Between the bands the two differ by design: Mitsuba interpolates the
    // irradiance linearly in wavelength, while the limb-darkened radiance is
    // the product of two linear interpolations, the solar function's and the
    // limb darkening's (measured −2.6 % at 340 nm with the sun 5° high, where
    // the solar function rises steeply; 3 % allowed).
    let mut worst = [0.0f64; 2];
    for r in mitsuba_rows("sun_mean")
        .iter()
        .filter(|r| r.values[0] > 1e-3)
    {
        let sky = model_with_mitsubas_disc(r);
        let mean = sky.disc_mean(|d| unscaled_sun(&sky, d, r.lambda_nm));
        let between = usize::from(!data::BANDS_NM.contains(&r.lambda_nm));
        worst[between] = worst[between].max((mean - r.values[0]).abs() / r.values[0]);
    }
    eprintln!(
        "disc-mean sun vs Mitsuba (uniform sun): max relative difference {:.2e} at the bands, {:.2e} between",
        worst[0], worst[1]
    );
    assert!(worst[0] < 3e-3 && worst[1] < 3e-2, "{worst:?}");
}

#[test]
fn sky_colour_matches_mitsuba() {
    // XYZ of the sky over 360–830 nm (CIE 1931, newton's normalisation), both
    // from colour-science's tables; L*a*b* against a D65 white of the
    // Mitsuba colour's luminance, so that ΔE₀₀ weighs the difference against
    // the colour's own brightness. The radiances agree to 5·10⁻⁶, and ΔE₀₀
    // comes out below 10⁻⁴ (measured 7·10⁻⁵); 10⁻³ allowed, a hundredth of
    // what an eye could see.
    let d65 = crate::spectrum::Spectrum::named_illuminant("D65")
        .unwrap()
        .to_xyz(Observer::Cie1931);
    let mut worst: f64 = 0.0;
    for r in mitsuba_rows("xyz") {
        let sky = model(&r);
        let ours = xyz_of(|l| sky.sky_radiance(r.dir, l as f64), Observer::Cie1931);
        let theirs = DVec3::new(r.values[0], r.values[1], r.values[2]);
        let white = d65 * (theirs.y / d65.y);
        worst = worst.max(delta_e_2000(
            xyz_to_lab(ours, white),
            xyz_to_lab(theirs, white),
        ));
    }
    eprintln!("sky colour vs Mitsuba: max ΔE00 {worst:.2e}");
    assert!(worst < 1e-3, "{worst}");
}

#[test]
fn out_of_range_parameters_are_errors_naming_the_range() {
    let err = |e: f64, t: f64, a: f64| SkyModel::new(e.to_radians(), t, a).unwrap_err();
    assert!(
        err(91.0, 3.0, 0.3).contains("0°–90°"),
        "{}",
        err(91.0, 3.0, 0.3)
    );
    assert!(err(-1.0, 3.0, 0.3).contains("sun elevation"));
    assert!(err(30.0, 0.5, 0.3).contains("turbidity 0.5 is outside"));
    assert!(err(30.0, 11.0, 0.3).contains("1–10"));
    assert!(err(30.0, 3.0, 1.5).contains("ground albedo 1.5"));
    assert!(err(f64::NAN, 3.0, 0.3).contains("sun elevation"));
    assert!(err(30.0, f64::NAN, 0.3).contains("turbidity"));
    let sky = SkyModel::new(0.5, 3.0, 0.3).unwrap();
    assert!(sky.clone().with_sun_azimuth(f64::INFINITY).is_err());
    assert!(sky.clone().with_sun_radius(0.0).is_err());
    assert!(sky.with_sun_radius(90f64.to_radians()).is_err());
    // The ends of every range are valid
    for (e, t, a) in [(0.0, 1.0, 0.0), (90.0, 10.0, 1.0)] {
        assert!(SkyModel::new(f64::to_radians(e), t, a).is_ok());
    }
}

#[test]
fn nothing_below_the_horizon_or_outside_the_bands() {
    let sky = SkyModel::new(0.0, 4.0, 0.5).unwrap();
    let below = DVec3::new(1.0, -1e-6, 0.0).normalize();
    assert_eq!(sky.sky_radiance(below, 550.0), 0.0);
    // The sun on the horizon: the lower half of its disc is below it
    assert_eq!(sky.sun_radiance(below, 550.0), 0.0);
    assert!(sky.sun_radiance(DVec3::new(1.0, 1e-4, 0.0).normalize(), 550.0) > 0.0);
    for lambda in [319.9, 720.1, f64::NAN] {
        assert_eq!(sky.sky_radiance(DVec3::Y, lambda), 0.0);
    }
    assert!(sky.sky_radiance(DVec3::Y, 720.0) > 0.0);
    // No direction at all is no light, not a panic
    assert_eq!(sky.sky_radiance(DVec3::ZERO, 550.0), 0.0);
    let wl = SampledWavelengths::sample_visible(0.5);
    assert!(sky.eval(Vec3::splat(f32::NAN), &wl).is_black());
}

#[test]
fn the_sun_is_a_limb_darkened_disc_of_its_radius() {
    let sky = SkyModel::new(40f64.to_radians(), 3.0, 0.2).unwrap();
    let rho = sky.sun_radius_rad();
    let up = sun_direction(40f64.to_radians() + FRAC_PI_2, 0.0);
    let at = |g: f64| sky.sun_direction() * g.cos() + up * g.sin();
    let arcsec = 1f64.to_radians() / 3600.0;
    assert!(sky.sun_radiance(at(rho - 0.1 * arcsec), 550.0) > 0.0);
    assert_eq!(sky.sun_radiance(at(rho + 0.1 * arcsec), 550.0), 0.0);
    // The data's limb darkening is 1 at the centre (its coefficients sum to 1
    // within 2·10⁻³ in every band: 0.99826 at 360 nm, the others within
    // 1.1·10⁻⁴) and falls towards the limb
    for ld in data::LIMB_DARKENING {
        assert!((ld.iter().sum::<f64>() - 1.0).abs() < 2e-3, "{ld:?}");
    }
    let centre = sky.sun_radiance(at(0.0), 550.0);
    assert!(sky.sun_radiance(at(0.5 * rho), 550.0) < centre);
    assert!(sky.sun_radiance(at(0.95 * rho), 550.0) < 0.6 * centre);
}

#[test]
fn a_larger_disc_keeps_the_irradiance() {
    // Ω · mean radiance is the irradiance; the mean of the limb darkening in
    // cos ψ does not depend on the radius, and the solar function varies over
    // a wider disc only through the elevation (0.5 % over 2° at 60°)
    let sky = SkyModel::new(60f64.to_radians(), 2.0, 0.0).unwrap();
    let big = sky.clone().with_sun_radius(1f64.to_radians()).unwrap();
    let irradiance = |s: &SkyModel| s.sun_solid_angle() * s.disc_mean(|d| s.sun_radiance(d, 500.0));
    let (a, b) = (irradiance(&sky), irradiance(&big));
    assert!((a - b).abs() < 5e-3 * a, "{a} {b}");
}

#[test]
fn eval_is_sky_plus_sun_at_each_wavelength() {
    let sky = SkyModel::new(30f64.to_radians(), 5.0, 0.3)
        .unwrap()
        .with_sun_azimuth(1.0)
        .unwrap();
    let wl = SampledWavelengths::sample_visible(0.3);
    for dir in [sky.sun_direction(), DVec3::new(0.2, 0.7, -0.4).normalize()] {
        let l = sky.eval(dir.as_vec3(), &wl);
        for k in 0..N_WAVELENGTHS {
            let lambda = wl.lambda[k] as f64;
            let want = sky.sky_radiance(dir, lambda) + sky.sun_radiance(dir, lambda);
            assert!(
                (l.0[k] as f64 - want).abs() <= 1e-6 * want,
                "{} {want}",
                l.0[k]
            );
        }
    }
    assert!(sky.eval(-Vec3::Y, &wl).is_black());
}

#[test]
fn the_sky_is_positive_above_the_horizon() {
    // The model's fit could in principle dip below zero; over its whole
    // range of parameters and a grid of directions it does not
    for e in [0.0, 1.0, 10.0, 30.0, 60.0, 90.0] {
        for t in [1.0, 3.5, 10.0] {
            for a in [0.0, 1.0] {
                let sky = SkyModel::new(f64::to_radians(e), t, a).unwrap();
                let image = sky.sky_luminance_image(64, 32).unwrap();
                let (upper, lower) = image.split_at(image.len() / 2);
                assert!(upper.iter().all(|&y| y > 0.0), "e {e} t {t} a {a}");
                assert!(lower.iter().all(|&y| y == 0.0));
            }
        }
    }
}

#[test]
fn lat_long_map_conventions() {
    // v = 0 is the zenith, v = ½ the horizon; u = 0 looks along +x, u = ¼ +z
    assert!((lat_long_direction(0.3, 0.0) - DVec3::Y).length() < 1e-12);
    assert!((lat_long_direction(0.0, 0.5) - DVec3::X).length() < 1e-12);
    assert!((lat_long_direction(0.25, 0.5) - DVec3::Z).length() < 1e-12);
    // The sun at azimuth φ is where the map's u = φ / 2π points
    let sky = SkyModel::new(0.2, 3.0, 0.0)
        .unwrap()
        .with_sun_azimuth(2.0)
        .unwrap();
    let d = lat_long_direction(
        2.0 / (2.0 * std::f64::consts::PI),
        0.5 - 0.2 / std::f64::consts::PI,
    );
    assert!((d - sky.sun_direction()).length() < 1e-12);
}

#[test]
fn luminance_image_integrates_to_the_skys_illuminance() {
    // Σ Y ΔΩ cos θ over the map is the horizontal illuminance of the sky
    // (in newton's Y units); the model's band weights make Y exactly the
    // 1 nm sum of L ȳ / Σ ȳ, so a fine grid agrees with xyz_of at a pixel
    let sky = SkyModel::new(35f64.to_radians(), 3.0, 0.1).unwrap();
    let (w, h) = (64, 32);
    let image = sky.sky_luminance_image(w, h).unwrap();
    let (col, row) = (10, 7);
    let dir = lat_long_direction((col as f64 + 0.5) / w as f64, (row as f64 + 0.5) / h as f64);
    let y = xyz_of(|l| sky.sky_radiance(dir, l as f64), Observer::Cie1931).y;
    let pixel = image[row * w + col] as f64;
    assert!((pixel - y).abs() < 1e-6 * y, "{pixel} {y}");
    assert!(sky.sky_luminance_image(0, 8).is_err());
    assert!(sky.sky_luminance_image(usize::MAX, 2).is_err());
}

#[test]
fn radiant_integral_counts_sky_and_sun() {
    // The sun's share is Ω times its mean ∫L dλ, the sky's the map's sum:
    // under a clear sky (turbidity 2) with the sun 60° high, the sun's is
    // the larger
    let sky = SkyModel::new(60f64.to_radians(), 2.0, 0.0).unwrap();
    let total = sky.radiant_integral();
    let per_nm = |d: DVec3| {
        (360..=830)
            .map(|l| sky.sun_radiance(d, l as f64))
            .sum::<f64>()
    };
    let sun = sky.sun_solid_angle() * sky.disc_mean(per_nm);
    assert!(total > sun && sun > 0.5 * total, "{total} {sun}");
}

#[test]
fn the_bands_are_evenly_spaced() {
    // band_position assumes it
    for (b, nm) in data::BANDS_NM.iter().enumerate() {
        assert_eq!(
            *nm,
            data::BANDS_NM[0] + b as f64 * (data::BANDS_NM[1] - data::BANDS_NM[0])
        );
    }
}
