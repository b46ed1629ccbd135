//! The contract's sampling against its densities, and the rough metal's
//! BRDF against its definitions.

use super::*;
use crate::geometry::chi2::{critical, directions_chi2, Chi2};
use crate::material::{
    Coated, CoatedBase, CoatingLayer, Conductor, Dielectric, Diffuse, FresnelModel, Interface,
    Phong, SoapFilm, ThicknessField, TrowbridgeReitz,
};
use crate::optics::{fr_dielectric, Ior};
use crate::spectrum::metals::named_conductor;
use crate::spectrum::Spectrum;
use rand::{Rng, SeedableRng};
use std::f32::consts::TAU;

/// Pearson's χ² test of `material`'s sampled directions at `at` against
/// the pdf of `claimed` (the same material for the real test), over the
/// whole sphere about the normal, transmission included
/// ([`directions_chi2`]); every sample's reported pdf must be the
/// mixture's at the direction drawn.
fn chi2(material: &Material, claimed: &Material, at: Shading) -> Chi2 {
    let wl = SampledWavelengths::sample_visible(0.3);
    let weights = material.lobe_weights(&at, &wl);
    let draw = |rng: &mut rand_pcg::Pcg32| {
        let u = Vec2::new(rng.gen(), rng.gen());
        let s = material.sample_f(&at, &wl, rng.gen(), u)?;
        let p = material.pdf(&at, s.wi, weights, &wl);
        assert!((s.pdf - p).abs() <= 1e-4 * p.max(1.0), "{} vs {p}", s.pdf);
        Some(s.wi)
    };
    directions_chi2(300_000, draw, |w| claimed.pdf(&at, w, weights, &wl) as f64)
}

/// Asserts that `m`'s sampled directions at `at` pass [`chi2`] against its
/// own pdf, and that the pdf integrates to the fraction of samples drawn
/// (the rest fall below the surface; 0.005 is ten standard deviations of
/// that fraction and far above the quadrature's error).
fn assert_follows_its_pdf(name: &str, m: &Material, at: Shading) {
    let t = chi2(m, m, at);
    assert!(
        t.stat < critical(t.dof),
        "{name}: χ² {:.1} with {} dof (critical {:.1})",
        t.stat,
        t.dof,
        critical(t.dof)
    );
    assert!(
        (t.mass - t.drawn).abs() < 0.005,
        "{name}: pdf mass {} against {} drawn",
        t.mass,
        t.drawn
    );
}

fn phong(kd: f32, ks: f32, shininess: f32) -> Material {
    Material::Phong(Phong {
        diffuse: Spectrum::constant(0.6).unwrap().into(),
        specular: Spectrum::constant(0.9).unwrap().into(),
        mirror: Spectrum::constant(1.0).unwrap().into(),
        ka: 0.0,
        kd,
        ks,
        kr: 0.0,
        transmission: Spectrum::constant(1.0).unwrap().into(),
        kt: 0.0,
        ior: None,
        shininess,
    })
}

/// A rough metal of the tabulated metal `name` with GGX roughness α_x, α_y.
fn rough_metal(name: &str, alpha_x: f32, alpha_y: f32) -> Conductor {
    let (eta, k) = named_conductor(name).unwrap();
    Conductor {
        eta: eta.clone(),
        k: k.clone(),
        roughness: Some(TrowbridgeReitz::new(alpha_x, alpha_y).into()),
        multiple_scattering: false,
    }
}

fn dir(theta: f32, phi: f32) -> Vec3 {
    Vec3::new(
        theta.sin() * phi.cos(),
        theta.sin() * phi.sin(),
        theta.cos(),
    )
}

#[test]
fn sampled_directions_follow_the_pdf_chi_square() {
    let diffuse = Material::Diffuse(Diffuse::new(Spectrum::constant(0.5).unwrap()));
    let metal = |a: f32, b: f32| Material::Conductor(rough_metal("Cu", a, b));
    let cases = [
        ("diffuse", diffuse, Vec3::new(0.3, 0.1, 0.95)),
        (
            "phong 20",
            phong(0.0, 1.0, 20.0),
            Vec3::new(0.5, 0.0, 0.866),
        ),
        (
            "phong 200 grazing",
            phong(0.0, 1.0, 200.0),
            Vec3::new(0.94, 0.0, 0.34),
        ),
        (
            "phong mixture",
            phong(0.5, 0.5, 8.0),
            Vec3::new(-0.3, 0.4, 0.866),
        ),
        ("rough copper 0.1", metal(0.1, 0.1), dir(0.4, 0.3)),
        ("rough copper 0.3 grazing", metal(0.3, 0.3), dir(1.4, 1.0)),
        ("rough copper 0.8", metal(0.8, 0.8), dir(0.9, -2.0)),
        ("anisotropic copper", metal(0.1, 0.5), dir(0.7, 0.8)),
    ];
    for (name, m, wo) in cases {
        assert_follows_its_pdf(name, &m, Shading::about_z(wo.normalize()));
    }
}

#[test]
fn a_wrong_pdf_fails_the_test() {
    // Directions drawn from one lobe but predicted with a slightly
    // different one are rejected: the test can fail
    let pairs = [
        (phong(0.0, 1.0, 20.0), phong(0.0, 1.0, 24.0)),
        (
            Material::Conductor(rough_metal("Cu", 0.3, 0.3)),
            Material::Conductor(rough_metal("Cu", 0.33, 0.33)),
        ),
    ];
    for (drawn, claimed) in pairs {
        let t = chi2(
            &drawn,
            &claimed,
            Shading::about_z(Vec3::new(0.5, 0.0, 0.866)),
        );
        assert!(
            t.stat > critical(t.dof),
            "χ² {:.1} with {} dof",
            t.stat,
            t.dof
        );
    }
}

/// Asserts f(wo, wi) = f(wi, wo) for `m` at `pairs` random pairs of
/// directions above the surface, drawn from `rng`, to `relative` of the
/// larger value plus `absolute`.
fn assert_reciprocal(
    m: &Material,
    wl: &SampledWavelengths,
    rng: &mut rand_pcg::Pcg32,
    pairs: usize,
    tolerance: (f32, f32),
) {
    let (relative, absolute) = tolerance;
    for _ in 0..pairs {
        let a = dir(rng.gen::<f32>() * 1.5, rng.gen::<f32>() * TAU);
        let b = dir(rng.gen::<f32>() * 1.5, rng.gen::<f32>() * TAU);
        let fab = m.f(&Shading::about_z(a), b, wl).1;
        let fba = m.f(&Shading::about_z(b), a, wl).1;
        for i in 0..4 {
            let (x, y) = (fab.0[i], fba.0[i]);
            assert!(
                (x - y).abs() <= relative * x.max(y) + absolute,
                "{x} vs {y} at {a}, {b}"
            );
        }
    }
}

#[test]
fn rough_reflection_is_reciprocal() {
    // f(wo, wi) = f(wi, wo) (Helmholtz; Veach 1997 §5.2): D, G2 and the
    // Fresnel term at the half vector are all symmetric. f32: 1e-5 relative.
    let wl = SampledWavelengths::sample_visible(0.7);
    let m = Material::Conductor(rough_metal("Au", 0.2, 0.45));
    let mut rng = rand_pcg::Pcg32::seed_from_u64(5);
    assert_reciprocal(&m, &wl, &mut rng, 1000, (1e-5, 0.0));
}

#[test]
fn sampling_weight_is_fresnel_times_g2_over_g1() {
    // With visible-normal sampling f cos θi / pdf = F(wo·m) G2 / G1(wo)
    // (Heitz 2018 §2, eq. 19 with the reflection Jacobian), whatever D is.
    // f32: 1e-4 relative.
    let wl = SampledWavelengths::sample_visible(0.1);
    let c = rough_metal("Cu", 0.35, 0.35);
    let d = TrowbridgeReitz::new(0.35, 0.35);
    let m = Material::Conductor(c.clone());
    let wo = dir(1.1, 0.4);
    let at = Shading::about_z(wo);
    let mut rng = rand_pcg::Pcg32::seed_from_u64(9);
    for _ in 0..1000 {
        let Some(s) = m.sample_f(&at, &wl, 0.5, Vec2::new(rng.gen(), rng.gen())) else {
            continue;
        };
        let wm = (wo + s.wi).normalize();
        let fresnel = c.reflectance(wo.dot(wm), SampledSpectrum::ONE, &wl);
        let expected = fresnel * (d.g2(wo, s.wi) / d.g1(wo));
        let got = s.weight(Vec3::Z);
        for i in 0..4 {
            let (x, y) = (got.0[i], expected.0[i]);
            assert!((x - y).abs() <= 1e-4 * y, "{x} vs {y}");
        }
    }
}

#[test]
fn a_nearly_smooth_metal_reflects_as_the_smooth_one() {
    // As α → 0 the directional albedo ∫ f cos θi dωi tends to the smooth
    // metal's Fresnel reflectance R(θo): the lobe narrows onto the mirror
    // direction, where m = n and G2 → 1. At α = 0.005, the microfacet
    // angles spread by about α and G2 differs from 1 by O(α² tan² θ), both
    // far below the 2e-3 allowed, which is the Monte Carlo estimate's
    // error (10⁵ samples) with room; checked at four angles of incidence
    // for copper and gold.
    let wl = SampledWavelengths::sample_visible(0.45);
    let mut rng = rand_pcg::Pcg32::seed_from_u64(11);
    for name in ["Cu", "Au"] {
        let rough = rough_metal(name, 0.005, 0.005);
        let m = Material::Conductor(rough.clone());
        for theta in [0.0f32, 0.5, 1.0, 1.3] {
            let wo = dir(theta, 0.2);
            let at = Shading::about_z(wo);
            let n = 100_000;
            let mut albedo = SampledSpectrum::ZERO;
            for _ in 0..n {
                let u = Vec2::new(rng.gen(), rng.gen());
                if let Some(s) = m.sample_f(&at, &wl, 0.5, u) {
                    albedo += s.weight(Vec3::Z) * (1.0 / n as f32);
                }
            }
            let smooth = rough.reflectance(wo.z, SampledSpectrum::ONE, &wl);
            for i in 0..4 {
                let (x, y) = (albedo.0[i], smooth.0[i]);
                assert!((x - y).abs() < 2e-3, "{name} θ {theta}: {x} vs {y}");
            }
        }
    }
}

#[test]
fn the_sampled_and_the_integrated_albedo_agree() {
    // The directional albedo estimated from the sampling weights equals
    // ∫ f cos θi dωi by quadrature of `f` (400 × 1600 midpoint cells in
    // cos θi and φ), for copper at one wavelength; it is below 1. 2e-3 is
    // ten times the Monte Carlo error of 2·10⁵ samples.
    let wl = SampledWavelengths::sample_visible(0.6);
    let mut rng = rand_pcg::Pcg32::seed_from_u64(13);
    for alpha in [0.2f32, 0.6, 1.0] {
        let m = Material::Conductor(rough_metal("Cu", alpha, alpha));
        let wo = dir(0.8, 0.0);
        let at = Shading::about_z(wo);
        let n = 200_000;
        let mut sampled = 0.0f64;
        for _ in 0..n {
            if let Some(s) = m.sample_f(&at, &wl, 0.5, Vec2::new(rng.gen(), rng.gen())) {
                sampled += s.weight(Vec3::Z).0.x as f64 / n as f64;
            }
        }
        let cells = 400;
        let mut integrated = 0.0f64;
        for i in 0..cells {
            let ct = (i as f64 + 0.5) / cells as f64;
            let st = (1.0 - ct * ct).sqrt();
            for j in 0..4 * cells {
                let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / (4 * cells) as f64;
                let wi = Vec3::new((st * phi.cos()) as f32, (st * phi.sin()) as f32, ct as f32);
                integrated += m.f(&at, wi, &wl).1 .0.x as f64 * ct;
            }
        }
        integrated *= (1.0 / cells as f64) * (2.0 * std::f64::consts::PI / (4 * cells) as f64);
        assert!(
            (sampled - integrated).abs() < 2e-3 && integrated < 1.0,
            "α {alpha}: sampled {sampled} against integrated {integrated}"
        );
    }
}

/// Rough glass of index 1.5 (constant) and GGX roughness α.
fn rough_glass(alpha: f32) -> Material {
    Material::Dielectric(Dielectric {
        ior: Ior::constant(1.5).unwrap().into(),
        sigma_a_per_m: Spectrum::constant(0.0).unwrap(),
        fresnel: FresnelModel::Exact,
        roughness: Some(TrowbridgeReitz::new(alpha, alpha).into()),
        multiple_scattering: false,
    })
}

/// The shading point at `wo` on a surface of normal +z with relative
/// index `eta` beyond it.
fn across(wo: Vec3, eta: f32) -> Shading {
    Shading {
        eta: SampledSpectrum::splat(eta),
        ..Shading::about_z(wo)
    }
}

#[test]
fn rough_refraction_follows_its_pdf_chi_square() {
    // Reflection and transmission drawn together, from outside glass
    // (η = 1.5) and from inside it (η = 1/1.5, where beyond the critical
    // angle most microfacets reflect everything)
    let cases = [
        (
            "glass 0.15 outside",
            rough_glass(0.15),
            across(dir(0.6, 0.3), 1.5),
        ),
        (
            "glass 0.5 outside grazing",
            rough_glass(0.5),
            across(dir(1.35, 1.0), 1.5),
        ),
        (
            "glass 0.3 inside",
            rough_glass(0.3),
            across(dir(0.5, -0.7), 1.0 / 1.5),
        ),
        (
            "glass 0.3 inside beyond critical",
            rough_glass(0.3),
            across(dir(0.9, 2.0), 1.0 / 1.5),
        ),
    ];
    for (name, m, at) in cases {
        assert_follows_its_pdf(name, &m, at);
    }
    // and a slightly wrong roughness is rejected
    let wrong = chi2(
        &rough_glass(0.3),
        &rough_glass(0.33),
        across(dir(0.6, 0.3), 1.5),
    );
    assert!(wrong.stat > critical(wrong.dof), "χ² {:.1}", wrong.stat);
}

#[test]
fn rough_transmission_keeps_generalised_reciprocity() {
    // Veach 1997 §5.2 (eq. 5.14): f(wo → wi) / n_i² = f(wi → wo) / n_o²,
    // with n_i the index on wi's side, for the BSDF of radiance; newton's
    // leaves out radiance's 1/η² at a refraction (docs/design.md §3), which
    // turns the relation into f(wo, wi) / n(wi's side)² = f(wi, wo) /
    // n(wo's side)², here with air (1) above and glass (1.5) below. The
    // reverse evaluation looks from below: its frame's normal is −z and its
    // η is 1/1.5. f32: 1e-3 relative, and 1e-5 sr⁻¹ absolute for the tails
    // (f ~ 10⁻⁶ of its peak), where a microfacet sees the light near the
    // critical angle and T, which grows as the square root of the distance
    // from it, turns rounding in the cosine into errors of several per cent.
    let m = rough_glass(0.4);
    let down = Frame::from_normal(-Vec3::Z);
    let wl = SampledWavelengths::sample_visible(0.2);
    let mut rng = rand_pcg::Pcg32::seed_from_u64(21);
    let mut checked = 0;
    for _ in 0..2000 {
        let wo = dir(rng.gen::<f32>() * 1.5, rng.gen::<f32>() * TAU);
        let wi = -dir(rng.gen::<f32>() * 1.5, rng.gen::<f32>() * TAU);
        let forward = m.f(&across(wo, 1.5), wi, &wl).1 .0.x;
        let back_at = Shading {
            frame: down,
            ..across(wi, 1.0 / 1.5)
        };
        let backward = m.f(&back_at, wo, &wl).1 .0.x;
        let (a, b) = (forward / (1.5 * 1.5), backward / 1.0);
        assert!(
            (a - b).abs() <= 1e-3 * a.max(b) + 1e-5,
            "{a} vs {b} at {wo}, {wi}"
        );
        checked += (a > 0.0) as usize;
    }
    assert!(checked > 400, "only {checked} pairs transmit");
}

#[test]
fn nearly_smooth_rough_glass_splits_as_the_smooth_interface() {
    // As α → 0 the reflected and the transmitted part of the directional
    // albedo tend to the smooth interface's Fresnel R(θo) and T = 1 − R,
    // from outside and from inside (where beyond the critical angle R = 1).
    // α = 0.005 spreads the microfacet angles by ~0.3°, which moves R by
    // under 1e-3; 10⁵ samples: the Monte Carlo error is below 1.5e-3, the
    // bound 3e-3.
    let m = rough_glass(0.005);
    let wl = SampledWavelengths::sample_visible(0.9);
    let mut rng = rand_pcg::Pcg32::seed_from_u64(23);
    for (theta, eta) in [
        (0.2f32, 1.5f32),
        (1.2, 1.5),
        (0.4, 1.0 / 1.5),
        (0.9, 1.0 / 1.5),
    ] {
        let at = across(dir(theta, 0.5), eta);
        let n = 100_000;
        let (mut r, mut t) = (0.0f64, 0.0f64);
        for _ in 0..n {
            let u = Vec2::new(rng.gen(), rng.gen());
            if let Some(s) = m.sample_f(&at, &wl, rng.gen(), u) {
                let w = s.weight(Vec3::Z).0.x as f64 / n as f64;
                if s.flags.contains(BsdfFlags::TRANSMISSION) {
                    t += w;
                } else {
                    r += w;
                }
            }
        }
        let smooth = fr_dielectric(theta.cos(), eta) as f64;
        assert!(
            (r - smooth).abs() < 3e-3 && (t - (1.0 - smooth)).abs() < 3e-3,
            "θ {theta}, η {eta}: R {r} T {t} against {smooth}"
        );
    }
}

mod films;
mod maps;
