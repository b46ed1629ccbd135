//! Environment maps through a render: a map that holds only a tiny sun
//! lights a scene as the directional light of the same irradiance does,
//! in both integrators; a constant map is the constant background; bad
//! maps are refused with the file named.

mod common;

use common::test_dir::TestDir;
use glam::DVec3;
use newton::integrator::caustics::{photon_pass, PhotonSource};
use newton::scene::parse_scene;
use std::f64::consts::PI;

/// The map's size: a texel spans 0.35°, a sun the size of a small lamp.
const W: usize = 1024;
const H: usize = 512;
/// The sun's texel: θ = π (j + ½)/H = 39.9° from the zenith.
const SUN: (usize, usize) = (300, 113);
/// The sun's irradiance on a surface facing it, in units of D65 (Y = 1).
const E: f64 = 2.0;

/// The unit direction towards the centre of texel (i, j) (the map's
/// convention: φ = 2π u from −z towards +x, θ = π v from +y).
fn texel_direction(i: usize, j: usize) -> DVec3 {
    let theta = PI * (j as f64 + 0.5) / H as f64;
    let phi = 2.0 * PI * (i as f64 + 0.5) / W as f64;
    DVec3::new(
        theta.sin() * phi.sin(),
        theta.cos(),
        -theta.sin() * phi.cos(),
    )
}

/// Writes the one-texel sun map into `dir`; returns the background that
/// holds it and the directional light of the same irradiance, as TOML.
fn sun_and_light(dir: &TestDir) -> (String, String) {
    let theta = PI * (SUN.1 as f64 + 0.5) / H as f64;
    let v = E * (W * H) as f64 / (2.0 * PI * PI * theta.sin());
    let sun = |x: usize, y: usize| {
        let c = if (x, y) == SUN { v as f32 } else { 0.0 };
        (c, c, c)
    };
    exr::prelude::write_rgb_file(dir.0.join("sun.exr"), W, H, sun).unwrap();
    let d = -texel_direction(SUN.0, SUN.1);
    let light = format!(
        "[[lights]]\ntype = \"directional\"\ndirection = [{}, {}, {}]\n\
         spectrum = {{ type = \"named\", name = \"D65\", scale = {E} }}\n",
        d.x, d.y, d.z
    );
    let map = "[background]\ntype = \"envmap\"\npath = \"sun.exr\"\n".to_string();
    (map, light)
}

/// A scene of a diffuse sphere on a diffuse floor, seen from above, under
/// `lighting` (TOML of a background or a light).
fn scene_toml(integrator: &str, lighting: &str) -> String {
    format!(
        r#"
[render]
width = 48
height = 32
spp = 256
integrator = "{integrator}"
max_depth = 3
[camera]
type = "perspective"
position = [0, 3, 3]
look_at = [0, 0, 0]
fov_deg = 50
[materials.grey]
type = "diffuse"
reflectance = 0.5
[[objects]]
shape = {{ type = "sphere", center = [0, 0.5, 0], radius = 0.5 }}
material = "grey"
[[objects]]
shape = {{ type = "plane", point = [0, 0, 0], normal = [0, 1, 0] }}
material = "grey"
{lighting}
"#
    )
}

/// The mean and its standard error (per channel) of each 8 × 8 block of a
/// 48 × 32 picture.
fn blocks(rgb: &[DVec3]) -> Vec<(DVec3, DVec3)> {
    (0..24)
        .map(|k| {
            let (bx, by) = (k % 6 * 8, k / 6 * 8);
            let px: Vec<DVec3> = (0..64)
                .map(|i| rgb[(by + i / 8) * 48 + bx + i % 8])
                .collect();
            let mean = px.iter().copied().sum::<DVec3>() / 64.0;
            let var = px.iter().map(|p| (*p - mean) * (*p - mean)).sum::<DVec3>() / 63.0;
            (mean, (var / 64.0).powf(0.5))
        })
        .collect()
}

#[test]
fn a_tiny_sun_in_a_map_lights_as_the_directional_light() {
    // One texel of radiance V: bilinear interpolation spreads it over the
    // texels around, whose integral over the sphere is V · 2π² sin θ /(W H)
    // (to (π/H)² ≈ 4e-5 for the sin θ across them); V is chosen so that is
    // E. Each 8 × 8 block of the two pictures (lit floor, sphere, shadow)
    // agrees within 4 standard errors of the difference plus 0.5 %: the
    // map's samples are noisier than the light's, since the radiance is
    // bilinear across the texels the piecewise-constant density draws
    // evenly. Measured at 256 samples: the whole pictures 0.07 % apart
    // (path) and 0.03 % (ray tree), the worst block 2.2 % and 1.2 %; a light
    // 1 % too bright fails the ray tree's blocks and comes within 0.2 % of
    // the path tracer's bound
    let dir = TestDir::new("envmap-sun");
    let (map, light) = sun_and_light(&dir);
    for integrator in ["path", "whitted"] {
        let render = |lighting: &str| {
            let text = scene_toml(integrator, lighting);
            let scene = parse_scene(&text, "sun.toml", &dir.0).unwrap_or_else(|e| panic!("{e}"));
            blocks(&common::render_rgb(&scene))
        };
        let (a, b) = (render(&map), render(&light));
        let mut worst = 0.0f64;
        for (k, ((a, sa), (b, sb))) in a.iter().zip(&b).enumerate() {
            let se = (*sa * *sa + *sb * *sb).powf(0.5);
            let bound = 4.0 * se + 0.005 * *b;
            worst = worst.max(((*a - *b).abs() / *b).max_element());
            assert!(
                (*a - *b).abs().cmplt(bound).all(),
                "{integrator} block {k}: map {a:.4} light {b:.4} (SE {se:.4})"
            );
        }
        // Over the whole picture, the means within 4 standard errors and
        // 0.3 % (the sin θ across the sun, the light's colour fit: 1e-4)
        let whole = |b: &[(DVec3, DVec3)]| {
            let mean = b.iter().map(|x| x.0).sum::<DVec3>() / 24.0;
            let se = b.iter().map(|x| x.1 * x.1).sum::<DVec3>().powf(0.5) / 24.0;
            (mean, se)
        };
        let ((ma, sa), (mb, sb)) = (whole(&a), whole(&b));
        let bound = 4.0 * (sa * sa + sb * sb).powf(0.5) + 0.003 * mb;
        assert!(
            (ma - mb).abs().cmplt(bound).all(),
            "{integrator}: map {ma:.5} light {mb:.5}"
        );
        eprintln!(
            "{integrator}: whole picture off by {:.2} %, worst block {:.2} %",
            100.0 * ((ma - mb) / mb).abs().max_element(),
            100.0 * worst
        );
    }
}

#[test]
fn the_suns_photons_focus_through_glass_as_the_directional_lights() {
    // A glass ball over the floor: the map's photons start from its
    // importance-sampled directions, the light's from its own. The photons
    // stored in the ball's caustic on the floor (within 0.6 m of where the
    // sun's ray through the ball's centre meets it) carry the same
    // power and land about the same place. Bounds: 3 % on the power
    // (measured below 1 %: the caustic holds about 30 000 photons of each
    // source, the map's of uneven power, for a standard error of about
    // 0.8 %), 1 cm on the power-weighted centre (measured 1 to 3 mm). A map
    // read mirrored or turned moves the caustic by metres
    let dir = TestDir::new("envmap-caustic");
    let (map, light) = sun_and_light(&dir);
    let glass = r#"
[render.caustics]
enabled = true
photons = 1000000
[materials.glass]
type = "dielectric"
ior = 1.5
[[objects]]
shape = { type = "sphere", center = [-0.3, 0.7, 1.2], radius = 0.3 }
material = "glass"
"#;
    let stored = |lighting: &str| {
        let text = scene_toml("whitted", &format!("{lighting}{glass}"));
        let scene = parse_scene(&text, "c.toml", &dir.0).unwrap_or_else(|e| panic!("{e}"));
        let source = PhotonSource::new(&scene);
        let axis = DVec3::new(-1.02, 0.0, 1.0);
        let photons: Vec<_> = photon_pass(&scene, &source, 0, Vec::new())
            .into_iter()
            .filter(|p| (p.p.as_dvec3() - axis).length() < 0.6)
            .collect();
        let power: f64 = photons.iter().map(|p| p.power as f64).sum();
        let centre = photons
            .iter()
            .map(|p| p.p.as_dvec3() * p.power as f64)
            .sum::<DVec3>()
            / power;
        (power, centre)
    };
    let ((pa, ca), (pb, cb)) = (stored(&map), stored(&light));
    eprintln!(
        "photon power {pa:.4} against {pb:.4} ({:.2} %), centres {:.2} mm apart",
        100.0 * (pa / pb - 1.0),
        1000.0 * (ca - cb).length()
    );
    assert!(
        pb > 0.0 && (pa / pb - 1.0).abs() < 0.03,
        "{pa} against {pb}"
    );
    assert!((ca - cb).length() < 0.01, "{ca} against {cb}");
}

#[test]
fn a_constant_map_renders_as_the_constant_background() {
    // A furnace of radiance 0.8 D65: a map of grey texels 0.8 and the
    // constant background give the same picture, within the noise of the
    // two estimates (4 standard errors of the difference of the means)
    let dir = TestDir::new("envmap-constant");
    exr::prelude::write_rgb_file(dir.0.join("grey.exr"), 16, 8, |_, _| (0.8f32, 0.8, 0.8)).unwrap();
    let constant = "[background]\ntype = \"constant\"\n\
                    spectrum = { type = \"named\", name = \"D65\", scale = 0.8 }\n";
    let map = "[background]\ntype = \"envmap\"\npath = \"grey.exr\"\n";
    let render = |lighting: &str| {
        let scene = parse_scene(&scene_toml("path", lighting), "c.toml", &dir.0)
            .unwrap_or_else(|e| panic!("{e}"));
        common::render_rgb(&scene)
    };
    let (a, b) = (render(map), render(constant));
    let n = a.len() as f64;
    let mean = |p: &[DVec3]| p.iter().copied().sum::<DVec3>() / n;
    let var = |p: &[DVec3], m: DVec3| p.iter().map(|x| (*x - m) * (*x - m)).sum::<DVec3>() / n;
    let (ma, mb) = (mean(&a), mean(&b));
    let se = ((var(&a, ma) + var(&b, mb)) / n).powf(0.5);
    for c in 0..3 {
        assert!(
            (ma[c] - mb[c]).abs() < 4.0 * se[c] + 1e-6,
            "map {ma:.5} background {mb:.5} (SE {se:.6})"
        );
    }
}

/// The error that building `text` in `dir` ends in.
fn error(text: &str, dir: &TestDir) -> String {
    match parse_scene(text, "bad.toml", &dir.0) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_maps_are_refused_naming_the_file() {
    let dir = TestDir::new("envmap-errors");
    dir.write("fake.exr", "not an exr").write("sky.png", "png?");
    let cases = [
        ("missing.exr", "no such picture file"),
        ("fake.exr", "not an OpenEXR"),
        ("sky.png", "valid: .exr"),
    ];
    for (file, why) in cases {
        let text = scene_toml(
            "path",
            &format!("[background]\ntype = \"envmap\"\npath = \"{file}\"\n"),
        );
        let e = error(&text, &dir);
        assert!(e.contains(file) && e.contains(why), "{e}");
        assert!(e.contains("background.path"), "{e}");
    }
    let text = scene_toml("path", "[background]\ntype = \"envmap\"\n");
    let e = error(&text, &dir);
    assert!(e.contains("needs the path"), "{e}");
    let text = scene_toml(
        "path",
        "[background]\ntype = \"envmap\"\npath = \"x.exr\"\nzenith = 1\n",
    );
    let e = error(&text, &dir);
    assert!(e.contains("valid: path, scale, rotate"), "{e}");
    let sky = |keys: &str| {
        scene_toml(
            "path",
            &format!("[background]\ntype = \"sky_model\"\n{keys}"),
        )
    };
    for (keys, key, why) in [
        (
            "turbidity = 2\n",
            "background.sun_elevation_deg",
            "needs the sun's elevation",
        ),
        (
            "sun_elevation_deg = 95\n",
            "background.sun_elevation_deg",
            "from 0 to 90",
        ),
        (
            "sun_elevation_deg = 30\nturbidity = 30\n",
            "background.turbidity",
            "must be from 1 to 10 (the Hošek–Wilkie model's range), got 30",
        ),
        (
            "sun_elevation_deg = 30\nground_albedo = 2\n",
            "background.ground_albedo",
            "must be from 0 to 1 (the Hošek–Wilkie model's range), got 2",
        ),
        (
            "sun_elevation_deg = 30\nsun_radius_deg = 0\n",
            "background.sun_radius_deg",
            "(0°, 90°)",
        ),
        (
            "sun_elevation_deg = 30\npath = \"x.exr\"\n",
            "background.path",
            "valid: sun_elevation_deg",
        ),
    ] {
        let e = error(&sky(keys), &dir);
        assert!(e.contains(key) && e.contains(why), "{keys}: {e}");
    }
}

#[test]
fn photons_of_a_map_and_of_the_sky_carry_their_power() {
    // A photon's power is the emitted power over the densities of its
    // wavelength and ray, so their mean is the source's power, π R² ∫∫ L:
    // for the sun map and for a hazy sky model (its sun and sky drawn
    // apart, its wavelengths following a guide spectrum), within 1 % (the
    // standard error of 400 000 photons' mean is about 0.3 % for the sky,
    // whose photon powers vary most)
    let dir = TestDir::new("envmap-photon-power");
    let (map, _) = sun_and_light(&dir);
    let sky = "[background]\ntype = \"sky_model\"\nsun_elevation_deg = 30\nturbidity = 5\n";
    for lighting in [map.as_str(), sky] {
        let text = scene_toml("whitted", lighting);
        let scene = parse_scene(&text, "p.toml", &dir.0).unwrap_or_else(|e| panic!("{e}"));
        let source = PhotonSource::new(&scene);
        let n = 400_000;
        let mut rng = rand_pcg::Pcg32::new(7, 11);
        let mut sum = 0.0f64;
        for _ in 0..n {
            let mut u = || rand::Rng::gen::<f32>(&mut rng);
            let (a, b, c, d, e, f) = (u(), u(), u(), u(), u(), u());
            let launch = source.sample(&scene, a, b, glam::Vec2::new(c, d), glam::Vec2::new(e, f));
            sum += launch.map_or(0.0, |l| l.power as f64);
        }
        let mean = sum / n as f64;
        eprintln!("photon power {mean:.4e} against {:.4e}", source.power());
        assert!(
            (mean / source.power() - 1.0).abs() < 0.01,
            "{lighting}: {mean} against {}",
            source.power()
        );
    }
}

/// The mean Y of the central 8 × 8 pixels of a 32 × 32 render of a unit
/// sphere of `material` at 4 m, under `background` (TOML), by the ray tree.
fn furnace_centre(material: &str, background: &str, whitted: &str, dir: &TestDir) -> f64 {
    let text = format!(
        r#"
[render]
width = 32
height = 32
spp = 256
integrator = "whitted"
max_depth = 4
[render.whitted]
min_throughput = 0.0
{whitted}
[camera]
type = "perspective"
position = [0, 0, 4]
look_at = [0, 0, 0]
fov_deg = 35
{background}
[materials.m]
{material}
[[objects]]
shape = {{ type = "sphere", center = [0, 0, 0], radius = 1 }}
material = "m"
"#
    );
    let scene = parse_scene(&text, "f.toml", &dir.0).unwrap_or_else(|e| panic!("{e}"));
    let xyz = common::render_xyz(&scene);
    (12..20)
        .flat_map(|y| (12..20).map(move |x| (x, y)))
        .map(|(x, y)| xyz[y * 32 + x].y)
        .sum::<f64>()
        / 64.0
}

#[test]
fn the_ray_tree_is_lit_by_a_map_through_its_shadow_rays_and_weighs_them_against_glossy_rays() {
    // A convex sphere in a furnace of radiance 0.5 D65 (Y = 0.5) sees only
    // the background. Diffuse, ρ = 0.6: the shadow rays to the map give
    // ρ L = 0.3 exactly in the mean (the classic background lights nothing
    // in the tree). Rough copper: with the map, its shadow rays and its
    // distribution rays weighed by the power heuristic give what the
    // distribution rays alone give under the constant background, and what
    // they give alone with `env_samples = 0`; a weight counted twice or
    // dropped is off by tens of per cent. Bound 1.5 %: 64 pixels × 256
    // samples, a standard error near 0.3 %
    let dir = TestDir::new("envmap-whitted-furnace");
    exr::prelude::write_rgb_file(dir.0.join("half.exr"), 8, 4, |_, _| (0.5f32, 0.5, 0.5)).unwrap();
    let map = "[background]\ntype = \"envmap\"\npath = \"half.exr\"\n";
    let constant = "[background]\nspectrum = { type = \"named\", name = \"D65\", scale = 0.5 }\n";
    let diffuse = "type = \"diffuse\"\nreflectance = 0.6\n";
    let y = furnace_centre(diffuse, map, "", &dir);
    assert!((y / 0.3 - 1.0).abs() < 0.015, "diffuse under the map: {y}");
    let copper = "type = \"conductor\"\nmetal = \"Cu\"\nroughness = 0.3\n";
    let reference = furnace_centre(copper, constant, "", &dir);
    let mis = furnace_centre(copper, map, "", &dir);
    let alone = furnace_centre(copper, map, "env_samples = 0", &dir);
    eprintln!("copper: constant {reference:.5}, map with MIS {mis:.5}, map without shadow rays {alone:.5}");
    for (what, y) in [("with MIS", mis), ("distribution rays alone", alone)] {
        assert!(
            (y / reference - 1.0).abs() < 0.015,
            "{what}: {y} against {reference}"
        );
    }
}
