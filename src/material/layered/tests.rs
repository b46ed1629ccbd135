//! The layered walk against the closed form of a smooth coat on a
//! Lambertian base, and a lossless stack in a white furnace.

use super::*;
use crate::optics::{fr_dielectric, Ior};
use crate::spectrum::Spectrum;
use rand::SeedableRng;

/// A coat of index 1.5 and roughness `alpha` (0: smooth), lossless, over a
/// Lambertian base of reflectance `rho`.
fn plastic(alpha: f32, rho: f32) -> Layered {
    plastic_compensated(alpha, rho, false)
}

/// The same, its coat's energy compensated by `multiple_scattering`.
fn plastic_compensated(alpha: f32, rho: f32, multiple_scattering: bool) -> Layered {
    Layered {
        coat: Coat::Dielectric(Dielectric {
            ior: Ior::constant(1.5).unwrap().into(),
            sigma_a_per_m: Spectrum::constant(0.0).unwrap(),
            fresnel: super::super::FresnelModel::Exact,
            roughness: (alpha > 0.0).then(|| TrowbridgeReitz::new(alpha, alpha).into()),
            multiple_scattering,
        }),
        base: LayeredBase::Diffuse(Diffuse::new(Spectrum::constant(rho).unwrap())),
        thickness_m: 0.0,
        samples: 1,
        max_depth: DEFAULT_MAX_DEPTH,
    }
}

/// The shading point in vacuum on a surface of normal +z, seen from θo.
fn shading(theta: f32) -> Shading {
    Shading::about_z(Vec3::new(theta.sin(), 0.0, theta.cos()))
}

/// The hemispherical reflectance of the coat's inside for diffuse light,
/// F_i = ∫ R(θ, 1/1.5) 2 cos θ sin θ dθ (total internal reflection
/// beyond 41.8°), by the midpoint rule on 20 000 steps in cos² θ.
fn internal_diffuse_reflectance() -> f64 {
    let n = 20_000;
    (0..n)
        .map(|i| {
            let c2 = (i as f64 + 0.5) / n as f64;
            fr_dielectric(c2.sqrt() as f32, 1.0 / 1.5) as f64
        })
        .sum::<f64>()
        / n as f64
}

/// The mean of the lobe's sampling weight f cos/pdf from θo over `n`
/// samples: its directional albedo.
fn sampled_albedo(m: &Layered, theta: f32, n: usize) -> f64 {
    let (at, wl) = (shading(theta), SampledWavelengths::sample_visible(0.3));
    let mut rng = Pcg32::seed_from_u64(5);
    let mut sum = 0.0;
    for _ in 0..n {
        let u = Vec2::new(rng.gen(), rng.gen());
        if let Some(s) = m.sample_f(&at, &wl, rng.gen(), u) {
            sum += (s.f.0.x * s.wi.z / s.pdf) as f64;
        }
    }
    sum / n as f64
}

/// ∫ f cos θi dωi from θo by cosine-weighted directions (`n`): the albedo
/// of the estimated f.
fn evaluated_albedo(m: &Layered, theta: f32, n: usize) -> f64 {
    let (at, wl) = (shading(theta), SampledWavelengths::sample_visible(0.3));
    let mut rng = Pcg32::seed_from_u64(9);
    let mut sum = 0.0;
    for _ in 0..n {
        let wi = cosine_hemisphere(Vec2::new(rng.gen(), rng.gen()));
        sum += (m.f(&at, wi, &wl).0.x * PI) as f64;
    }
    sum / n as f64
}

#[test]
fn a_smooth_coat_on_a_lambertian_base_matches_the_closed_form() {
    // Light that enters (T(θo)) is scattered by the base (ρ) and leaves
    // with the inside's diffuse transmittance 1 − F_i, or returns to the
    // base: T(θo) ρ (1 − F_i) / (1 − ρ F_i) (the classic plastic model, as
    // in Mitsuba 3's `plastic` with its `nonlinear` internal scattering;
    // Weidlich & Wilkie 2007). Independent of the walk: Fresnel's R and a
    // quadrature. 200 000 samples give a standard error under 0.3 %; 1 %
    // leaves room, and a missing 1/η² on the adjoint refraction (2.25×) or
    // a walk that stops early (each return to the base carries ρ F_i ≈ 0.3
    // of the light) misses by far more.
    let f_i = internal_diffuse_reflectance();
    assert!((f_i - 0.596).abs() < 0.01, "F_i = {f_i}");
    let rho = 0.5;
    let m = plastic(0.0, rho);
    for theta_deg in [0.0f32, 45.0, 70.0] {
        let theta = theta_deg.to_radians();
        let t = 1.0 - fr_dielectric(theta.cos(), 1.5) as f64;
        let rho = rho as f64;
        let expected = t * rho * (1.0 - f_i) / (1.0 - rho * f_i);
        for (name, got) in [
            ("sampled", sampled_albedo(&m, theta, 200_000)),
            ("evaluated", evaluated_albedo(&m, theta, 200_000)),
        ] {
            assert!(
                (got - expected).abs() < 0.01 * expected,
                "θo {theta_deg}°, {name}: {got} against {expected}"
            );
        }
    }
}

#[test]
fn a_lossless_coat_on_a_white_base_keeps_the_light() {
    // The furnace: nothing absorbs, so the coat's reflection and
    // the lobe add to 1 at every θo. A rough coat loses light between its
    // microfacets at every crossing and every internal reflection (single
    // scattering, as in pbrt-v4's `coateddiffuse`): here it needs its
    // `multiple_scattering` compensation, which the bare coat's tables
    // make exact but for their 0.5 %. 1.5 % (the bound) allows
    // that and the standard error (under 0.3 %); without compensation the
    // rough coat keeps 70 % at normal incidence.
    for (alpha, compensated) in [(0.0, false), (0.3, true), (1.0, true)] {
        let m = plastic_compensated(alpha, 1.0, compensated);
        for theta_deg in [0.0f32, 60.0] {
            let theta = theta_deg.to_radians();
            let mirror = if alpha == 0.0 {
                fr_dielectric(theta.cos(), 1.5) as f64
            } else {
                0.0
            };
            let total = mirror + sampled_albedo(&m, theta, 200_000);
            assert!(
                (total - 1.0).abs() < 0.015,
                "α {alpha}, θo {theta_deg}°: {total}"
            );
        }
    }
    let single = sampled_albedo(&plastic(0.3, 1.0), 0.0, 200_000);
    assert!((0.6..0.8).contains(&single), "{single}");
}

/// Bins over the hemisphere for the direction-by-direction test: in cos θi
/// and in φ.
const BINS_COS: usize = 6;
const BINS_PHI: usize = 8;

/// What the walk's samples put into each bin (the mean of f cos/pdf over
/// `n` samples that fall in it), with the standard error of each.
fn sampled_by_bin(m: &Layered, at: &Shading, n: usize) -> Vec<(f64, f64)> {
    let wl = SampledWavelengths::sample_visible(0.3);
    let mut rng = Pcg32::seed_from_u64(13);
    let (mut sum, mut sum2) = (
        vec![0f64; BINS_COS * BINS_PHI],
        vec![0f64; BINS_COS * BINS_PHI],
    );
    for _ in 0..n {
        let u = Vec2::new(rng.gen(), rng.gen());
        let Some(s) = m.sample_f(at, &wl, rng.gen(), u) else {
            continue;
        };
        if s.wi.z <= 0.0 {
            continue;
        }
        let phi = s.wi.y.atan2(s.wi.x).rem_euclid(2.0 * PI);
        let i = ((s.wi.z * BINS_COS as f32) as usize).min(BINS_COS - 1);
        let j = ((phi / (2.0 * PI) * BINS_PHI as f32) as usize).min(BINS_PHI - 1);
        let w = (s.f.0.x * s.wi.z / s.pdf) as f64;
        sum[i * BINS_PHI + j] += w;
        sum2[i * BINS_PHI + j] += w * w;
    }
    let n = n as f64;
    sum.iter()
        .zip(&sum2)
        .map(|(&s, &s2)| (s / n, ((s2 / n - (s / n).powi(2)).max(0.0) / n).sqrt()))
        .collect()
}

/// ∫ f cos θi dωi over each bin, from `per_bin` directions uniform in it
/// (uniform in cos θ and φ is uniform in solid angle), with its standard
/// error.
fn evaluated_by_bin(m: &Layered, at: &Shading, per_bin: usize) -> Vec<(f64, f64)> {
    let wl = SampledWavelengths::sample_visible(0.3);
    let mut rng = Pcg32::seed_from_u64(17);
    let area = (1.0 / BINS_COS as f64) * (2.0 * std::f64::consts::PI / BINS_PHI as f64);
    let mut out = Vec::with_capacity(BINS_COS * BINS_PHI);
    for i in 0..BINS_COS {
        for j in 0..BINS_PHI {
            let (mut s, mut s2) = (0.0, 0.0);
            for _ in 0..per_bin {
                let z = (i as f32 + rng.gen::<f32>()) / BINS_COS as f32;
                let phi = (j as f32 + rng.gen::<f32>()) / BINS_PHI as f32 * 2.0 * PI;
                let r = (1.0 - z * z).max(0.0).sqrt();
                let wi = Vec3::new(r * phi.cos(), r * phi.sin(), z);
                let v = (m.f(at, wi, &wl).0.x * z) as f64 * area;
                s += v;
                s2 += v * v;
            }
            let k = per_bin as f64;
            out.push((s / k, ((s2 / k - (s / k).powi(2)).max(0.0) / k).sqrt()));
        }
    }
    out
}

/// The largest |sampled − evaluated| over the bins in standard errors of
/// the difference (with 0.001 of the albedo added to the error, for the
/// bins both estimate at almost nothing).
fn largest_z(sampled: &[(f64, f64)], evaluated: &[(f64, f64)]) -> f64 {
    let albedo: f64 = evaluated.iter().map(|e| e.0).sum();
    let floor = 1e-3 * albedo / sampled.len() as f64;
    sampled
        .iter()
        .zip(evaluated)
        .map(|(s, e)| (s.0 - e.0).abs() / (s.1.hypot(e.1) + floor))
        .fold(0.0, f64::max)
}

#[test]
fn the_walks_samples_follow_its_f_direction_by_direction() {
    // The walk's pdf is itself an estimate (pbrt-v4's LayeredBxDF::PDF, a
    // mix with a uniform density), so a χ² test against it would test the
    // estimate; what must hold exactly is that the samples' weights f cos/pdf
    // put into every solid angle what ∫ f cos dω over it says, f being the
    // walk's other, independent estimate. 48 bins over the hemisphere from
    // θo = 40°; both sides are Monte Carlo, so each bin's difference is
    // measured in its own standard errors: 4.5 of them is exceeded by one
    // of 48 honest bins with probability 3 × 10⁻⁴. A coat of α 0.3 over a
    // grey Lambertian base and over a rough metal, and a compensated coat
    // of α 0.6 over a white base (Turquin's factor depends on the side and
    // direction it is seen from, so f must evaluate it as the walk meets
    // it); and a coat of α 0.3 judged against the evaluation of α 0.45 must
    // fail. Before the two fixes these guard (the exit's MIS weight taken
    // from the reverse transmission's density, and the light from wi passed
    // through the coat by the reverse refraction's compensated f), the
    // evaluated f was 7 % high over grey at α 0.3, and 3–23 % low when
    // compensated at α 0.3–1.
    let at = shading(40f32.to_radians());
    let metal = Layered {
        base: LayeredBase::Conductor(Conductor {
            eta: Spectrum::constant(0.2).unwrap(),
            k: Spectrum::constant(3.0).unwrap(),
            roughness: Some(TrowbridgeReitz::new(0.2, 0.2).into()),
            multiple_scattering: false,
        }),
        ..plastic(0.3, 0.5)
    };
    let compensated = plastic_compensated(0.6, 1.0, true);
    for (name, m) in [
        ("over diffuse", plastic(0.3, 0.5)),
        ("over metal", metal),
        ("compensated, over white", compensated),
    ] {
        let z = largest_z(
            &sampled_by_bin(&m, &at, 400_000),
            &evaluated_by_bin(&m, &at, 3000),
        );
        assert!(z < 4.5, "{name}: a bin {z:.2} standard errors off");
    }
    let wrong = largest_z(
        &sampled_by_bin(&plastic(0.3, 0.5), &at, 400_000),
        &evaluated_by_bin(&plastic(0.45, 0.5), &at, 3000),
    );
    assert!(
        wrong > 4.5,
        "α 0.45's f passes for α 0.3's samples: {wrong:.2}"
    );
}
