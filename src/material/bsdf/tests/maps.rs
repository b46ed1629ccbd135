//! Scalar maps on the rough and thin-film materials: a map of one value is
//! that value's material bit for bit, a varying map keeps each hit's BSDF
//! consistent (sampling against the pdf, reciprocity), and a thickness map
//! gives each texel's film.

use super::*;
use crate::material::{
    Coat, Layered, LayeredBase, Roughness, ScalarTexture, UvTransform, Wrap, DEFAULT_MAX_DEPTH,
};
use std::sync::Arc;

/// A 2 × 2 map of `texels` (row-major from the top), repeating.
fn map(texels: [f32; 4]) -> Arc<ScalarTexture> {
    let t = ScalarTexture::new(2, 2, texels.to_vec(), Wrap::Repeat, UvTransform::IDENTITY);
    Arc::new(t.unwrap())
}

/// Four wavelengths across the visible, each with pdf 1.
fn spread() -> SampledWavelengths {
    SampledWavelengths {
        lambda: glam::Vec4::new(420.0, 510.0, 600.0, 690.0),
        pdf: glam::Vec4::ONE,
    }
}

fn titanium() -> Conductor {
    let (eta, k) = named_conductor("Ti").unwrap();
    Conductor {
        eta: eta.clone(),
        k: k.clone(),
        roughness: None,
        multiple_scattering: false,
    }
}

fn glass(roughness: Option<Roughness>, multiple_scattering: bool) -> Dielectric {
    Dielectric {
        ior: Ior::constant(1.5).unwrap().into(),
        sigma_a_per_m: Spectrum::constant(0.0).unwrap(),
        fresnel: FresnelModel::Exact,
        roughness,
        multiple_scattering,
    }
}

fn oxide(thickness: ThicknessField) -> CoatingLayer {
    CoatingLayer {
        ior: Ior::constant(2.4).unwrap().into(),
        k: Spectrum::constant(0.0).unwrap(),
        thickness,
    }
}

fn soap(thickness: ThicknessField, roughness: Option<Roughness>) -> SoapFilm {
    SoapFilm {
        ior: Ior::constant(1.33).unwrap().into(),
        k: Spectrum::constant(0.0).unwrap(),
        thickness,
        lossless: true,
        roughness,
    }
}

/// Every rough material, with roughness `r` (its Turquin compensation on
/// where it has one).
fn rough_materials(r: Roughness) -> Vec<(&'static str, Material)> {
    let film = || ThicknessField::constant(120.0).unwrap();
    vec![
        (
            "conductor",
            Material::Conductor(Conductor {
                roughness: Some(r.clone()),
                multiple_scattering: true,
                ..titanium()
            }),
        ),
        (
            "dielectric",
            Material::Dielectric(glass(Some(r.clone()), true)),
        ),
        (
            "coated",
            Material::Coated(Coated {
                base: CoatedBase::Conductor(titanium()),
                layers: vec![oxide(film())],
                roughness: Some(r.clone()),
                multiple_scattering: true,
            }),
        ),
        (
            "soap film",
            Material::SoapFilm(Box::new(soap(film(), Some(r.clone())))),
        ),
        (
            "layered",
            Material::Layered(Box::new(Layered {
                coat: Coat::Dielectric(glass(Some(r), false)),
                base: LayeredBase::Diffuse(Diffuse::new(Spectrum::constant(0.5).unwrap())),
                thickness_m: 0.0,
                samples: 1,
                max_depth: DEFAULT_MAX_DEPTH,
            })),
        ),
    ]
}

/// The shading point about +z seen from `wo`, at the surface coordinates
/// `uv`, across an interface of relative index `eta`.
fn at_uv(wo: Vec3, uv: Vec2, eta: f32) -> Shading {
    Shading {
        tex: TexCoord::at(uv),
        eta: SampledSpectrum::splat(eta),
        ..Shading::about_z(wo)
    }
}

#[test]
fn a_roughness_map_of_one_value_is_that_roughness_bit_for_bit() {
    // α = 0.3 as a constant and as a map whose texels are all 0.3: the map
    // interpolates t₀ + (t₁ − t₀)·f, exactly t₀, so f, the pdf, the lobe
    // weights and sample_f agree to the bit at any uv, the Turquin
    // compensation's table lookups included
    let constant = rough_materials(TrowbridgeReitz::new(0.3, 0.3).into());
    let mapped = rough_materials(Roughness::Map(map([0.3; 4])));
    let wl = spread();
    let mut rng = rand_pcg::Pcg32::seed_from_u64(41);
    for ((name, a), (_, b)) in constant.iter().zip(&mapped) {
        for _ in 0..200 {
            let wo = dir(rng.gen::<f32>() * 1.5, rng.gen::<f32>() * TAU);
            let wi = dir(rng.gen::<f32>() * 3.0, rng.gen::<f32>() * TAU);
            let uv = Vec2::new(rng.gen::<f32>() * 3.0 - 1.0, rng.gen());
            let at = at_uv(wo, uv, 1.5);
            let weights = a.lobe_weights(&at, &wl);
            assert_eq!(weights, b.lobe_weights(&at, &wl), "{name}");
            assert_eq!(a.f(&at, wi, &wl), b.f(&at, wi, &wl), "{name}");
            assert_eq!(a.pdf(&at, wi, weights, &wl), b.pdf(&at, wi, weights, &wl));
            let u = Vec2::new(rng.gen(), rng.gen());
            let uc = rng.gen();
            let (sa, sb) = (a.sample_f(&at, &wl, uc, u), b.sample_f(&at, &wl, uc, u));
            assert_eq!(
                sa.map(|s| (s.wi, s.f, s.pdf)),
                sb.map(|s| (s.wi, s.f, s.pdf))
            );
            let split = |m: &Material| {
                let i = Interface {
                    cos_theta_i: wo.z,
                    n_incident: SampledSpectrum::ONE,
                    n_transmitted: SampledSpectrum::splat(1.5),
                    from_outside: true,
                    tir: false,
                    p_object: Vec3::ZERO,
                    tex: TexCoord::at(uv),
                };
                m.split(&i, &wl)
            };
            assert_eq!(split(a), split(b), "{name}");
        }
    }
}

#[test]
fn a_varying_roughness_map_follows_its_pdf_at_every_hit() {
    // Between texels of α 0.05, 0.6, 0.2 and 0.9 the map gives each hit its
    // own α; sampling and the pdf there must agree (χ², as for constant
    // roughness), and they do only if both ask the map at the hit's uv
    let r = Roughness::Map(map([0.05, 0.6, 0.2, 0.9]));
    for (name, m) in rough_materials(r) {
        if name == "layered" {
            continue; // its pdf is a stochastic estimate (layered/tests.rs)
        }
        for uv in [Vec2::new(0.3, 0.6), Vec2::new(0.71, 0.12)] {
            let at = at_uv(
                dir(0.8, 0.5),
                uv,
                if name == "dielectric" { 1.5 } else { 1.0 },
            );
            assert_follows_its_pdf(&format!("{name} at {uv}"), &m, at);
        }
    }
}

#[test]
fn a_varying_roughness_map_is_reciprocal() {
    // f(wo, wi) = f(wi, wo) at one hit (Helmholtz), which holds only if
    // both evaluations take the same α from the map: a metal and a film on
    // one, uncompensated (Turquin's factor is not reciprocal). f32: 1e-4
    let r = Roughness::Map(map([0.05, 0.6, 0.2, 0.9]));
    let metal = Material::Conductor(Conductor {
        roughness: Some(r.clone()),
        ..titanium()
    });
    let filmed = Material::Coated(Coated {
        base: CoatedBase::Conductor(titanium()),
        layers: vec![oxide(ThicknessField::constant(120.0).unwrap())],
        roughness: Some(r),
        multiple_scattering: false,
    });
    let wl = spread();
    let mut rng = rand_pcg::Pcg32::seed_from_u64(43);
    for m in [metal, filmed] {
        for _ in 0..500 {
            let a = dir(rng.gen::<f32>() * 1.5, rng.gen::<f32>() * TAU);
            let b = dir(rng.gen::<f32>() * 1.5, rng.gen::<f32>() * TAU);
            let uv = Vec2::new(rng.gen(), rng.gen());
            let fab = m.f(&at_uv(a, uv, 1.0), b, &wl).1;
            let fba = m.f(&at_uv(b, uv, 1.0), a, &wl).1;
            for i in 0..4 {
                let (x, y) = (fab.0[i], fba.0[i]);
                assert!(
                    (x - y).abs() <= 1e-4 * x.max(y) + 1e-7,
                    "{x} vs {y} at {uv}"
                );
            }
        }
    }
}

/// A thickness map of the four texels `nm`, nm.
fn thickness_map(nm: [f32; 4]) -> ThicknessField {
    let t = ScalarTexture::new(2, 2, nm.to_vec(), Wrap::Clamp, UvTransform::IDENTITY);
    ThicknessField::image(t.unwrap()).unwrap()
}

/// The flat interface from air at normal incidence, at `uv`.
fn normal_at(uv: Vec2, n_t: f32) -> Interface {
    Interface {
        cos_theta_i: 1.0,
        n_incident: SampledSpectrum::ONE,
        n_transmitted: SampledSpectrum::splat(n_t),
        from_outside: true,
        tir: false,
        p_object: Vec3::ZERO,
        tex: TexCoord::at(uv),
    }
}

#[test]
fn a_thickness_map_gives_each_texel_its_film() {
    // A soap film (n = 1.33 in air) at normal incidence reflects
    // R = 2r²(1 − cos δ) / (1 + r⁴ − 2r² cos δ), r = (1 − n)/(1 + n),
    // δ = 4π n d / λ (the Airy sum of Born & Wolf §7.6.1 for a symmetric
    // film; Hecht §9.7.1). At the centre of each texel of a map of 200,
    // 500, 800 and 350 nm the film has that texel's thickness: f32, 1e-5
    let m = soap(thickness_map([200.0, 500.0, 800.0, 350.0]), None);
    let wl = spread();
    let n = 1.33f32;
    let r2 = ((1.0 - n) / (1.0 + n)).powi(2);
    let centres = [(0.25, 0.75), (0.75, 0.75), (0.25, 0.25), (0.75, 0.25)];
    for ((u, v), d) in centres.into_iter().zip([200.0f32, 500.0, 800.0, 350.0]) {
        let s = m.split(&normal_at(Vec2::new(u, v), 1.0), &wl);
        for i in 0..4 {
            let delta = 4.0 * std::f32::consts::PI * n * d / wl.lambda[i];
            let airy = 2.0 * r2 * (1.0 - delta.cos()) / (1.0 + r2 * r2 - 2.0 * r2 * delta.cos());
            let got = s.reflect.0[i];
            assert!(
                (got - airy).abs() < 1e-5,
                "{d} nm at {}: {got} vs {airy}",
                wl.lambda[i]
            );
        }
    }
}

#[test]
fn a_thickness_maps_texel_is_the_constant_film_bit_for_bit() {
    // A coated oxide on titanium and a soap film: where the map's texels
    // around the hit are all 500 nm, R and T are those of a constant
    // 500 nm film, to the bit
    let mapped = thickness_map([500.0, 500.0, 500.0, 500.0]);
    let constant = ThicknessField::constant(500.0).unwrap();
    let coated = |t: ThicknessField| {
        Material::Coated(Coated {
            base: CoatedBase::Conductor(titanium()),
            layers: vec![oxide(t)],
            roughness: None,
            multiple_scattering: false,
        })
    };
    let film = |t| Material::SoapFilm(Box::new(soap(t, None)));
    let wl = spread();
    for (a, b) in [
        (coated(mapped.clone()), coated(constant.clone())),
        (film(mapped), film(constant)),
    ] {
        for uv in [
            Vec2::new(0.1, 0.9),
            Vec2::new(0.5, 0.5),
            Vec2::new(3.0, -2.0),
        ] {
            let at = normal_at(uv, 1.0);
            assert_eq!(a.split(&at, &wl), b.split(&at, &wl), "at {uv}");
        }
    }
}
