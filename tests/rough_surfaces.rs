//! Rough surfaces through the integrators: a rough metal in a furnace
//! reflects its directional albedo, and rough dispersive glass keeps its
//! energy, the same through the path tracer and through the Whitted tree's
//! distribution rays.

mod common;

use glam::Vec3;
use newton::geometry::Frame;
use newton::material::{Material, Shading, TexCoord};
use newton::scene::Scene;
use newton::spectrum::{SampledSpectrum, SampledWavelengths};

/// A sphere of a grey rough metal (η = 0.2, k = 3 at every wavelength, GGX
/// α = 0.5) in a uniform background of radiance 0.5, 32×32 pixels with a
/// box filter of one pixel, 1024 spp, rendered by `integrator`.
fn furnace(integrator: &str) -> Scene {
    common::scene(&format!(
        r#"
        [render]
        width = 32
        height = 32
        spp = 1024
        max_depth = 8
        integrator = "{integrator}"
        filter = {{ type = "box", radius_px = 0.5 }}
        [camera]
        type = "perspective"
        position = [0, 0, 4]
        look_at = [0, 0, 0]
        fov_deg = 35
        [background]
        spectrum = 0.5
        [materials.metal]
        type = "conductor"
        eta = 0.2
        k = 3.0
        roughness = 0.5
        [[objects]]
        shape = {{ type = "sphere", center = [0, 0, 0], radius = 1 }}
        material = "metal"
        "#
    ))
}

/// The metal's directional albedo E(θo) = ∫ f cos θi dωi at normal
/// incidence, by the midpoint rule on 400 × 1600 cells in (cos θi, φ)
/// (the lobe at α = 0.5 is wide: the rule converges to 1e-5).
fn albedo_at_normal_incidence(scene: &Scene) -> f64 {
    let m: &Material = &scene.materials[0];
    let wl = SampledWavelengths::sample_visible(0.5);
    let at = Shading {
        wo: Vec3::Z,
        frame: Frame::from_normal(Vec3::Z),
        tex: TexCoord::default(),
        n_incident: SampledSpectrum::ONE,
        eta: SampledSpectrum::ONE,
        from_outside: true,
        p_object: Vec3::ZERO,
    };
    let cells = 400;
    let mut sum = 0.0;
    for i in 0..cells {
        let ct = (i as f64 + 0.5) / cells as f64;
        let st = (1.0 - ct * ct).sqrt();
        for j in 0..4 * cells {
            let phi = 2.0 * std::f64::consts::PI * (j as f64 + 0.5) / (4 * cells) as f64;
            let wi = Vec3::new((st * phi.cos()) as f32, (st * phi.sin()) as f32, ct as f32);
            sum += m.f(&at, wi, &wl).1 .0.x as f64 * ct;
        }
    }
    sum * (1.0 / cells as f64) * (2.0 * std::f64::consts::PI / (4 * cells) as f64)
}

/// The mean Y of the 4×4 pixels at the image's centre, where the camera
/// sees the sphere within 7° of normal incidence.
fn centre(scene: &Scene) -> f64 {
    let xyz = common::render_xyz(scene);
    let w = scene.settings.width as usize;
    let mut sum = 0.0;
    for y in 14..18 {
        for x in 14..18 {
            sum += xyz[y * w + x].y;
        }
    }
    sum / 16.0
}

#[test]
fn a_rough_metal_in_a_furnace_reflects_its_albedo_in_both_integrators() {
    // A convex object never sees itself, so the radiance it sends back
    // along wo is E(θo) times the background's 0.5, however the
    // integrator samples it: the path tracer by its lobe (and MIS against
    // the background's light samples), the Whitted tree by
    // `glossy_samples` distribution rays. Near normal incidence E varies
    // as cos of the small angle (dE/dθ = 0 at θ = 0): within 7° it changes
    // by under 0.3 %. The 16 pixels × 1024 samples have a standard error
    // near 0.2 %; 1 % allows both with room, and a wrong weight (a missing
    // G1, a pdf without the 1/(4 wo·m) Jacobian) is off by far more.
    let expected = 0.5 * albedo_at_normal_incidence(&furnace("path"));
    assert!(expected > 0.3 && expected < 0.5, "{expected}");
    for integrator in ["path", "whitted"] {
        let y = centre(&furnace(integrator));
        assert!(
            (y - expected).abs() < 0.01 * expected,
            "{integrator}: centre {y} against 0.5 E(0) = {expected}"
        );
    }
}

#[test]
fn rough_dispersive_glass_keeps_its_energy_in_both_integrators() {
    // Lossless N-BK7 (Sellmeier, its index differs between the ray's
    // wavelengths) with α = 0.1 in the furnace: the Whitted tree splits each
    // ray into single-wavelength branches at the rough surface, the path
    // tracer keeps the hero; either way the sphere must look like the
    // background, but for the light single scattering loses between the
    // microfacets: about 1 % per crossing at α = 0.1 and more for the
    // internal reflections at grazing angles, 5.3 % in all as measured, so
    // the sphere must show 90–100.4 % of the background's 0.5 (the upper
    // bound: no light is made). The two integrators estimate the same
    // integral, so they agree to their noise (each mean's standard error is
    // under 0.3 %): 1 %; a wrong weight on the split branches (4 where 1
    // belongs, or the reverse) is off by far more.
    let glass = |integrator: &str| {
        let material = "type = \"dielectric\"\n\
                        ior = { type = \"named\", name = \"N-BK7\" }\n\
                        roughness = 0.1";
        furnace_sphere(integrator, material, 0.5, 32)
    };
    let (path, whitted) = (glass("path"), glass("whitted"));
    for (name, y) in [("path", path), ("whitted", whitted)] {
        assert!((0.45..=0.502).contains(&y), "{name}: {y}");
    }
    assert!(
        (path - whitted).abs() < 0.01 * path,
        "path {path}, whitted {whitted}"
    );
}

/// The mean Y over the unit sphere of `material` (a TOML table body) in a
/// furnace of radiance 1, by `integrator`, paths up to 64 segments.
fn white_furnace(integrator: &str, material: &str) -> f64 {
    furnace_sphere(integrator, material, 1.0, 64)
}

/// The mean Y over the unit sphere of `material` (a TOML table body) in a
/// uniform background of radiance `background`, by `integrator` with
/// `max_depth`: 32 × 32 pixels at 256 spp, the Whitted tree with one
/// distribution ray per rough surface and no contribution cut-off.
fn furnace_sphere(integrator: &str, material: &str, background: f64, max_depth: u32) -> f64 {
    let toml = format!(
        r#"
        [render]
        width = 32
        height = 32
        spp = 256
        max_depth = {max_depth}
        integrator = "{integrator}"
        filter = {{ type = "box", radius_px = 0.5 }}
        [render.whitted]
        min_throughput = 0.0
        glossy_samples = 1
        [camera]
        type = "perspective"
        position = [0, 0, 4]
        look_at = [0, 0, 0]
        fov_deg = 35
        [background]
        spectrum = {background:?}
        [materials.m]
        {material}
        [[objects]]
        shape = {{ type = "sphere", center = [0, 0, 0], radius = 1 }}
        material = "m"
        "#
    );
    common::mean_y_on_unit_sphere(&common::scene(&toml))
}

#[test]
fn compensated_rough_surfaces_keep_the_furnaces_light() {
    // Turquin's (2019) compensation scales each lobe by what single
    // scattering loses from wo, so a lossless glass (n = 1.5) and a white
    // metal (η = 0.01, k = 1000: R > 0.9999 at every angle) of α = 1 keep
    // all of a white furnace's light, however often it bounces inside the
    // glass; so do both under a lossless 300 nm film, the metal because the
    // stack still reflects everything, the glass by the bare interface's
    // albedo (the film only moves light between R and T, measured 0.2–0.7 %
    // high). The issue's bound is 1.5 %; the tables are good to 1 %
    // (multiple_scattering/tests.rs) and the 600-odd pixels × 256 samples
    // have a standard error under 0.3 %. Without compensation the same
    // surfaces keep 34–39 % (the README's figure beside Mitsuba's).
    let glass = "type = \"dielectric\"\nior = 1.5\nroughness = 1.0\nmultiple_scattering = true";
    let metal =
        "type = \"conductor\"\neta = 0.01\nk = 1000.0\nroughness = 1.0\nmultiple_scattering = true";
    let film = |base: &str| {
        format!(
            "type = \"coated\"\nbase = {{ {base} }}\n\
             layers = [{{ ior = 1.4, thickness = 300.0 }}]\nroughness = 1.0\nmultiple_scattering = true"
        )
    };
    let filmed_metal = film("type = \"conductor\", eta = 0.01, k = 1000.0");
    let filmed_glass = film("type = \"dielectric\", ior = 1.5");
    let surfaces = [
        ("glass", glass),
        ("metal", metal),
        ("filmed metal", &filmed_metal),
        ("filmed glass", &filmed_glass),
    ];
    for integrator in ["path", "whitted"] {
        for (name, m) in surfaces {
            let y = white_furnace(integrator, m);
            eprintln!("{integrator} {name}: {y}");
            assert!((y - 1.0).abs() < 0.015, "{integrator}, {name}: {y}");
        }
    }
    for (name, m) in surfaces {
        let single = white_furnace("path", &m.replace("true", "false"));
        eprintln!("single scattering {name}: {single}");
        assert!(single < 0.9, "{name}: {single}");
    }
}

#[test]
fn layered_coats_keep_the_furnaces_light() {
    // A lossless coat (n = 1.5) over a white Lambertian base in a white
    // furnace: all the light leaves again, after any number of bounces
    // inside the coat (pbrt-v4's random walk, material/layered.rs). The
    // path tracer sees it through the walk's samples and its f for the
    // background's light samples; the Whitted tree gathers a rough coat's
    // lobe by distribution rays (a smooth coat's diffuse lobe is lit by
    // shadow rays only, the lecture's model, so it is not in the furnace).
    // The rough coat's loss between microfacets is compensated. Bounds as
    // for the compensated furnaces above: 1.5 %.
    let smooth = "type = \"layered\"\ncoat = { type = \"dielectric\", ior = 1.5 }\n\
                  base = { type = \"diffuse\", reflectance = 1.0 }";
    let rough = "type = \"layered\"\n\
                 coat = { type = \"dielectric\", ior = 1.5, roughness = 0.3, multiple_scattering = true }\n\
                 base = { type = \"diffuse\", reflectance = 1.0 }";
    for (integrator, name, m) in [
        ("path", "smooth coat", smooth),
        ("path", "rough coat", rough),
        ("whitted", "rough coat", rough),
    ] {
        let y = white_furnace(integrator, m);
        eprintln!("{integrator} {name}: {y}");
        assert!((y - 1.0).abs() < 0.015, "{integrator}, {name}: {y}");
    }
}

#[test]
fn a_rough_soap_bubble_keeps_what_its_lobe_does_not_lose() {
    // A lossless film (n = 1.33, 350 nm): what it transmits goes straight
    // on by a delta ray, what it reflects leaves by its lobe, so the
    // integrators must take both (had either been dropped or counted
    // twice, the bubble would read under 0.25 or over 1.05). Nearly smooth
    // (α = 0.02) it keeps the furnace's light as the flat film does, within
    // the 0.3 % standard error of the 600-odd pixels × 256 samples. At
    // α = 0.3 only the reflected part loses light, between microfacets and
    // beyond the horizon: measured 4.5 % in both integrators (the film
    // reflects 2–20 % at each face, most at grazing angles, where the lobe
    // loses most), so it keeps between 93 % and 100 %, the same in both
    // integrators to within their noise, 1 %.
    let film = |alpha: f32| {
        format!("type = \"soap_film\"\nior = 1.33\nthickness = 350.0\nroughness = {alpha}")
    };
    let smooth = white_furnace("path", &film(0.02));
    assert!((smooth - 1.0).abs() < 0.003, "α 0.02: {smooth}");
    let path = white_furnace("path", &film(0.3));
    let whitted = white_furnace("whitted", &film(0.3));
    eprintln!("rough soap film α 0.3: path {path}, whitted {whitted}");
    assert!(path > 0.93 && path < 1.003, "path: {path}");
    assert!(
        (path - whitted).abs() < 0.01,
        "path {path}, whitted {whitted}"
    );
}
