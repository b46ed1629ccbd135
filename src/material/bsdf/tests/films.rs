//! Thin films on rough surfaces: coated stacks and rough soap films
//! against their densities, the flat films they tend to as α → 0,
//! reciprocity and energy.

use super::*;

/// `layers` (index, thickness in nm) on `base`, with GGX roughness α (0:
/// smooth).
fn coated(base: CoatedBase, layers: &[(f32, f32)], alpha: f32) -> Coated {
    Coated {
        base,
        layers: layers
            .iter()
            .map(|&(n, d)| CoatingLayer {
                ior: Ior::constant(n).unwrap().into(),
                k: Spectrum::constant(0.0).unwrap(),
                thickness: ThicknessField::constant(d).unwrap(),
            })
            .collect(),
        roughness: (alpha > 0.0).then(|| TrowbridgeReitz::new(alpha, alpha).into()),
        multiple_scattering: false,
    }
}

fn glass_base() -> CoatedBase {
    CoatedBase::Dielectric(Dielectric {
        ior: Ior::constant(1.5).unwrap().into(),
        sigma_a_per_m: Spectrum::constant(0.0).unwrap(),
        fresnel: FresnelModel::Exact,
        roughness: None,
        multiple_scattering: false,
    })
}

fn titanium_base() -> CoatedBase {
    let (eta, k) = named_conductor("Ti").unwrap();
    CoatedBase::Conductor(Conductor::smooth(eta.clone(), k.clone()))
}

/// Four wavelengths across the visible, each with pdf 1.
fn spread() -> SampledWavelengths {
    SampledWavelengths {
        lambda: glam::Vec4::new(420.0, 510.0, 600.0, 690.0),
        pdf: glam::Vec4::ONE,
    }
}

#[test]
fn rough_films_follow_their_pdf_chi_square() {
    // A 300 nm TiO2-like layer (n = 2.4) on glass reflects and transmits in
    // colours that differ per wavelength; the reflection-or-refraction
    // choice uses the mean R and T over the ray's wavelengths, which the
    // pdf must repeat. On titanium nothing is transmitted.
    let film = [(2.4, 300.0)];
    let cases = [
        (
            "film on glass 0.2",
            Material::Coated(coated(glass_base(), &film, 0.2)),
            across(dir(0.7, 0.4), 1.5),
        ),
        (
            "film on glass 0.2 inside",
            Material::Coated(coated(glass_base(), &film, 0.2)),
            Shading {
                from_outside: false,
                ..across(dir(0.5, 2.0), 1.0 / 1.5)
            },
        ),
        (
            "oxide on titanium 0.3",
            Material::Coated(coated(titanium_base(), &[(2.2, 120.0)], 0.3)),
            Shading::about_z(dir(1.0, 0.2)),
        ),
    ];
    for (name, m, at) in cases {
        assert_follows_its_pdf(name, &m, at);
    }
}

#[test]
fn a_nearly_smooth_rough_film_splits_as_the_smooth_stack() {
    // As α → 0 the reflected and transmitted parts of the directional
    // albedo, per wavelength, tend to the smooth stack's R(θo, λ) and
    // T(θo, λ) (the transfer-matrix values the smooth coated material
    // uses, themselves checked against tmm in tests/thin_film.rs). α =
    // 0.005 spreads the microfacet angles by ~0.3°, which moves a 300 nm
    // film's R by under 1e-3 here; 10⁵ samples give a Monte Carlo error
    // under 1.5e-3; bound 4e-3. Two films on glass (outside and inside)
    // and an anodised titanium.
    let wl = spread();
    let mut rng = rand_pcg::Pcg32::seed_from_u64(29);
    let cases = [
        (glass_base(), vec![(2.4, 300.0)], 0.4f32, 1.5f32, true),
        (
            glass_base(),
            vec![(1.38, 100.0), (2.1, 60.0)],
            1.1,
            1.5,
            true,
        ),
        (glass_base(), vec![(2.4, 300.0)], 0.3, 1.0 / 1.5, false),
        (titanium_base(), vec![(2.2, 120.0)], 0.6, 1.0, true),
    ];
    for (base, layers, theta, eta, outside) in cases {
        let rough = coated(base.clone(), &layers, 0.005);
        let smooth = coated(base, &layers, 0.0);
        let at = Shading {
            from_outside: outside,
            ..across(dir(theta, 0.5), eta)
        };
        let m = Material::Coated(rough);
        let n = 100_000;
        let (mut r, mut t) = (SampledSpectrum::ZERO, SampledSpectrum::ZERO);
        for _ in 0..n {
            let u = Vec2::new(rng.gen(), rng.gen());
            if let Some(s) = m.sample_f(&at, &wl, rng.gen(), u) {
                let w = s.weight(Vec3::Z) * (1.0 / n as f32);
                if s.flags.contains(BsdfFlags::TRANSMISSION) {
                    t += w;
                } else {
                    r += w;
                }
            }
        }
        let interface = Interface {
            cos_theta_i: theta.cos(),
            n_incident: SampledSpectrum::ONE,
            n_transmitted: SampledSpectrum::splat(eta),
            from_outside: outside,
            tir: (1.0 - theta.cos().powi(2)) > eta * eta,
            p_object: Vec3::ZERO,
            tex: TexCoord::default(),
        };
        let expected = smooth.split(&interface, &wl);
        for i in 0..4 {
            let (rr, tt) = (r.0[i], t.0[i]);
            let (er, et) = (expected.reflect.0[i], expected.transmit.0[i]);
            assert!(
                (rr - er).abs() < 4e-3 && (tt - et).abs() < 4e-3,
                "{layers:?} θ {theta} at {} nm: R {rr} T {tt} against {er} {et}",
                wl.lambda[i]
            );
        }
    }
}

#[test]
fn rough_film_reflection_is_reciprocal() {
    // The stack's reflectance at the half vector is the same seen from wo
    // or wi (the layers' R is reciprocal), so f(wo, wi) = f(wi, wo).
    let wl = spread();
    let m = Material::Coated(coated(titanium_base(), &[(2.2, 120.0)], 0.25));
    let mut rng = rand_pcg::Pcg32::seed_from_u64(31);
    assert_reciprocal(&m, &wl, &mut rng, 500, (1e-4, 1e-7));
}

/// A lossless soap film (n 1.33) of `d_nm` nm with GGX roughness α.
fn rough_soap_film(d_nm: f32, alpha: f32) -> SoapFilm {
    SoapFilm {
        ior: Ior::constant(1.33).unwrap().into(),
        k: Spectrum::constant(0.0).unwrap(),
        thickness: ThicknessField::constant(d_nm).unwrap(),
        lossless: true,
        roughness: (alpha > 0.0).then(|| TrowbridgeReitz::new(alpha, alpha).into()),
    }
}

/// The interface a film in air meets at incidence `theta`.
fn film_interface(theta: f32) -> Interface {
    Interface {
        cos_theta_i: theta.cos(),
        n_incident: SampledSpectrum::ONE,
        n_transmitted: SampledSpectrum::ONE,
        from_outside: true,
        tir: false,
        p_object: Vec3::ZERO,
        tex: TexCoord::default(),
    }
}

#[test]
fn rough_soap_films_follow_their_pdf_chi_square() {
    // The reflection lobe alone is sampled (the straight-on ray is a
    // delta); its directions must follow its pdf, as the other lobes'
    for (alpha, theta) in [(0.15, 0.4), (0.5, 1.2)] {
        let m = Material::SoapFilm(Box::new(rough_soap_film(350.0, alpha)));
        assert_follows_its_pdf(&format!("α {alpha}"), &m, Shading::about_z(dir(theta, 0.3)));
    }
}

#[test]
fn a_nearly_smooth_rough_soap_film_splits_as_the_flat_film() {
    // As α → 0 the lobe's albedo tends to the flat film's R(θo, λ) and the
    // straight-on weight to its T(θo, λ), per wavelength (the flat film's
    // values are the Airy sum checked against tmm in tests/thin_film.rs).
    // α = 0.005 tilts the microfacets by ~0.3°, which moves a 350 nm
    // film's R by under 1e-3; 10⁵ samples of an R under 0.16 have a
    // Monte Carlo error under 5e-4: bound 2e-3
    let wl = spread();
    let mut rng = rand_pcg::Pcg32::seed_from_u64(37);
    for theta in [0.2f32, 0.9, 1.3] {
        let rough = Material::SoapFilm(Box::new(rough_soap_film(350.0, 0.005)));
        let smooth = rough_soap_film(350.0, 0.0);
        let at = Shading::about_z(dir(theta, 0.5));
        let n = 100_000;
        let mut r = SampledSpectrum::ZERO;
        for _ in 0..n {
            let u = Vec2::new(rng.gen(), rng.gen());
            if let Some(s) = rough.sample_f(&at, &wl, rng.gen(), u) {
                assert!(!s.flags.contains(BsdfFlags::TRANSMISSION));
                r += s.weight(Vec3::Z) * (1.0 / n as f32);
            }
        }
        let t = rough.split(&film_interface(theta), &wl);
        let expected = smooth.split(&film_interface(theta), &wl);
        assert!(t.reflect.is_black(), "a rough film's reflection is a lobe");
        for i in 0..4 {
            let (rr, tt) = (r.0[i], t.transmit.0[i]);
            let (er, et) = (expected.reflect.0[i], expected.transmit.0[i]);
            assert!(
                (rr - er).abs() < 2e-3 && (tt - et).abs() < 2e-3,
                "θ {theta} at {} nm: R {rr} T {tt} against {er} {et}",
                wl.lambda[i]
            );
        }
    }
}

/// A rough film's straight-on weight at incidence `theta`, averaged over
/// 2 000 hit points (each jitters its strata differently).
fn mean_transmittance(m: &Material, theta: f32, wl: &SampledWavelengths) -> SampledSpectrum {
    let hits = 2000;
    (0..hits)
        .map(|k| {
            let at = Interface {
                p_object: Vec3::new(k as f32 * 0.013, 0.5 - k as f32 * 0.007, 0.25),
                ..film_interface(theta)
            };
            m.split(&at, wl).transmit
        })
        .fold(SampledSpectrum::ZERO, |a, t| a + t)
        * (1.0 / hits as f32)
}

#[test]
fn a_rough_films_transmittance_is_its_mean_over_the_visible_normals() {
    // The straight-on weight is E_m[T(wo·m)] over the normals visible from
    // wo, estimated at each hit by 4 × 4 strata jittered by a hash of the
    // hit point: unbiased, so its mean over 2 000 hit points matches 2 × 10⁵
    // visible normals drawn at random. A 600 nm film's T swings by 0.1
    // within a few degrees, and one hit's estimate by up to 0.06 about the
    // mean: the mean of 2 000 has a standard error under 7e-4, the
    // reference's under 3e-4: bound 3e-3
    let wl = spread();
    let mut rng = rand_pcg::Pcg32::seed_from_u64(41);
    let smooth = rough_soap_film(600.0, 0.0);
    for (alpha, theta) in [(0.3f32, 0.5f32), (0.6, 1.2), (1.0, 0.9)] {
        let rough = Material::SoapFilm(Box::new(rough_soap_film(600.0, alpha)));
        let d = TrowbridgeReitz::new(alpha, alpha);
        let wo = Vec3::new(theta.sin(), 0.0, theta.cos());
        let n = 200_000;
        let mut mean = SampledSpectrum::ZERO;
        for _ in 0..n {
            let m = d.sample_visible(wo, Vec2::new(rng.gen(), rng.gen()));
            let at = Interface {
                cos_theta_i: wo.dot(m).max(0.0),
                ..film_interface(0.0)
            };
            mean += smooth.split(&at, &wl).transmit * (1.0 / n as f32);
        }
        let t = mean_transmittance(&rough, theta, &wl);
        for i in 0..4 {
            assert!(
                (t.0[i] - mean.0[i]).abs() < 3e-3,
                "α {alpha} θ {theta} at {} nm: {} against {}",
                wl.lambda[i],
                t.0[i],
                mean.0[i]
            );
        }
    }
}

#[test]
fn a_rough_films_reflection_is_reciprocal_and_keeps_energy() {
    // R at the half vector is the same from wo or wi, so f(wo, wi) =
    // f(wi, wo); and what the lobe reflects (∫ f cos by 10⁵ samples) plus
    // what goes straight on is at most 1 for a lossless film, short of it
    // by what masking and the horizon take from the reflected part. That
    // part is large where R grows with the microfacet's tilt (at 420 nm R
    // is 0.004 at 40° and 0.2 at 63°: the lobe keeps 0.017 of E[R] 0.043),
    // small where R is flat: at 600 nm (R 0.072–0.078 from 17° to 63°) at
    // least 80 % of 1 − T̄ is reflected at α 0.3 from 40°
    let wl = spread();
    let m = Material::SoapFilm(Box::new(rough_soap_film(350.0, 0.3)));
    let mut rng = rand_pcg::Pcg32::seed_from_u64(43);
    assert_reciprocal(&m, &wl, &mut rng, 500, (1e-4, 1e-7));
    let theta = 0.7;
    let at = Shading::about_z(dir(theta, 0.0));
    let n = 100_000;
    let mut r = SampledSpectrum::ZERO;
    for _ in 0..n {
        let u = Vec2::new(rng.gen(), rng.gen());
        if let Some(s) = m.sample_f(&at, &wl, rng.gen(), u) {
            r += s.weight(Vec3::Z) * (1.0 / n as f32);
        }
    }
    let t = mean_transmittance(&m, theta, &wl);
    for i in 0..4 {
        let (rr, tt) = (r.0[i], t.0[i]);
        assert!(
            rr + tt <= 1.0 + 1e-3,
            "at {} nm: R {rr} T {tt}",
            wl.lambda[i]
        );
    }
    let (rr, tt) = (r.0[2], t.0[2]);
    assert!(rr >= 0.8 * (1.0 - tt), "at 600 nm: R {rr} T {tt}");
}
