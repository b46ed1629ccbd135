//! The path tracer (`integrator = "path"`) against closed forms: white
//! furnaces (a closed energy balance) and the irradiance of a spherical
//! light.

mod common;

use glam::{DVec3, Vec3};
use newton::integrator::render;
use newton::scene::Scene;

/// A furnace: the object `object` (a TOML shape and material) alone in a
/// uniform background of radiance 0.5, seen by a 24×24 camera that also sees
/// the background around it.
fn furnace(materials: &str, object: &str, spp: u32) -> Scene {
    common::scene(&format!(
        r#"
        [render]
        width = 24
        height = 24
        spp = {spp}
        max_depth = 64
        integrator = "path"
        [camera]
        type = "perspective"
        position = [0, 0, 4]
        look_at = [0, 0, 0]
        fov_deg = 35
        [background]
        spectrum = 0.5
        {materials}
        [[objects]]
        {object}
        "#
    ))
}

/// A Lambertian sphere of albedo 1 in the furnace, at 64 spp.
fn white_furnace() -> Scene {
    furnace(
        "[materials.white]\ntype = \"diffuse\"\nreflectance = 1.0",
        "shape = { type = \"sphere\", center = [0, 0, 0], radius = 1 }\nmaterial = \"white\"",
        64,
    )
}

/// Checks that the furnace's mean XYZ `mean` is the background's 0.5 in
/// each component, to 0.005 (the mean over 576 pixels × 64 samples has a
/// standard error under 0.2 %); `what` names the case.
fn assert_white(mean: DVec3, what: &str) {
    assert!(
        (mean - DVec3::splat(0.5)).abs().max_element() < 0.005,
        "{what}: {mean}"
    );
}

/// Mean XYZ over the pixels and the largest per-pixel deviation from `y`.
fn stats(scene: &Scene) -> (DVec3, f64) {
    let (film, st) = render(scene, &|_| {}).unwrap();
    assert_eq!(st.non_finite, 0);
    let xyz = film.to_xyz();
    let mean = xyz.iter().sum::<DVec3>() / xyz.len() as f64;
    let worst = xyz.iter().map(|c| (c.y - 0.5).abs()).fold(0.0, f64::max);
    (mean, worst)
}

#[test]
fn a_white_lambertian_sphere_in_a_furnace_vanishes() {
    // Albedo 1: every path ends in the background with its full weight, so
    // every pixel's expected radiance is the background's (0.5: XYZ = 0.5
    // each, as for any constant spectrum in newton's normalisation). The
    // mean over 576 pixels × 64 samples has a standard error under 0.2 %.
    let (mean, worst) = stats(&white_furnace());
    assert_white(mean, "white");
    assert!(worst < 0.1, "a pixel is {worst} from 0.5");
    // A Phong surface that is 60 % Lambertian and 40 % mirror also has
    // albedo 1: the path picks the lobe or the mirror ray in proportion to
    // their weights and divides by that probability
    let scene = furnace(
        "[materials.mixed]\ntype = \"phong\"\ndiffuse = 1.0\nkd = 0.6\nkr = 0.4\nmirror = 1.0",
        "shape = { type = \"sphere\", center = [0, 0, 0], radius = 1 }\nmaterial = \"mixed\"",
        64,
    );
    let (mean, _) = stats(&scene);
    assert_white(mean, "mixed");
}

#[test]
fn a_grey_lambertian_sphere_reflects_its_albedo_of_the_furnace() {
    // Albedo 0.8: a convex object never sees itself, so its radiance is
    // 0.8 × 0.5 = 0.4 everywhere on it, from next-event estimation and the
    // lobe samples combined by MIS; the pixels around show 0.5
    let scene = furnace(
        "[materials.grey]\ntype = \"diffuse\"\nreflectance = 0.8",
        "shape = { type = \"sphere\", center = [0, 0, 0], radius = 1 }\nmaterial = \"grey\"",
        64,
    );
    let (film, _) = render(&scene, &|_| {}).unwrap();
    let xyz = film.to_xyz();
    let (w, h) = (scene.settings.width, scene.settings.height);
    let (mut on, mut n_on, mut off, mut n_off) = (0.0, 0, 0.0, 0);
    for y in 0..h {
        for x in 0..w {
            // Only pixels whose filter footprint (two pixels around them
            // cover the default Gaussian's radius) is wholly on or off it
            let corners = [(-2.0, -2.0), (3.0, -2.0), (-2.0, 3.0), (3.0, 3.0)].map(|(dx, dy)| {
                let r = scene
                    .camera
                    .generate_ray(x as f32 + dx, y as f32 + dy, w, h);
                let b = r.origin.dot(r.dir);
                b * b - (r.origin.length_squared() - 1.0) > 0.0
            });
            let v = xyz[(y * w + x) as usize].y;
            if corners.iter().all(|&c| c) {
                on += v;
                n_on += 1;
            } else if corners.iter().all(|&c| !c) {
                off += v;
                n_off += 1;
            }
        }
    }
    let (on, off) = (on / n_on as f64, off / n_off as f64);
    assert!(n_on > 60 && n_off > 60, "{n_on} {n_off}");
    assert!((on - 0.4).abs() < 0.006, "on the sphere {on}");
    // (the four-wavelength estimate of a constant spectrum is itself noisy)
    assert!((off - 0.5).abs() < 0.003, "background {off}");
}

#[test]
fn lossless_glass_in_a_furnace_vanishes_with_and_without_dispersion() {
    // Every path through a lossless dielectric (Fresnel choice between the
    // mirror and the refracted ray, total internal reflection inside) ends
    // in the background with weight 1: the sphere disappears. With N-SF11's
    // dispersion the hero-only refraction must keep the colour white too.
    for ior in ["1.5", "{ type = \"sellmeier\", preset = \"N-SF11\" }"] {
        let scene = furnace(
            &format!("[materials.glass]\ntype = \"dielectric\"\nior = {ior}"),
            "shape = { type = \"sphere\", center = [0, 0, 0], radius = 1 }\nmaterial = \"glass\"",
            64,
        );
        let (mean, _) = stats(&scene);
        // The dispersive case keeps one wavelength of four inside the glass:
        // more colour noise, still under 1 % on the mean
        assert!(
            (mean - DVec3::splat(0.5)).abs().max_element() < 0.01,
            "ior {ior}: {mean}"
        );
    }
}

/// A Lambertian floor (ρ = 0.5) at y = 0 under sphere lights (centre,
/// radius, radiance) and a uniform sky of radiance `sky`, rendered at depth
/// 2 (direct light only) with the `[render.path]` table `path`; returns the
/// rendered and the closed-form sums of ȳ over the pixels that see the floor.
///
/// A sphere wholly above the horizon fills the solid angle of a cap whose
/// projected solid angle is π (r/d)² cos θ at distance d and zenith angle θ
/// of its centre, so with the sky behind it the irradiance is
/// E = π L_sky + Σ π (L − L_sky)(r/d)² cos θ and the floor's radiance
/// ρ E / π (Lambert; pbrt-v4 §4.3). Light sampling and the lobe samples that
/// hit a light or escape are combined by MIS, so both strategies are tested.
fn lit_floor(lights: &[([f32; 3], f32, f32)], sky: f32, path: &str, spp: u32) -> (f64, f64) {
    let lights_toml: String = lights
        .iter()
        .map(|(c, r, l)| {
            format!(
                "[[lights]]\ntype = \"sphere\"\ncenter = [{}, {}, {}]\nradius = {r}\nspectrum = {l}\n",
                c[0], c[1], c[2]
            )
        })
        .collect();
    let scene = common::scene(&format!(
        r#"
        [render]
        width = 32
        height = 24
        spp = {spp}
        max_depth = 2
        integrator = "path"
        path = {path}
        [camera]
        type = "perspective"
        position = [3, 1.2, 0]
        look_at = [0, 0, 0]
        fov_deg = 30
        [background]
        spectrum = {sky}
        [materials.floor]
        type = "diffuse"
        reflectance = 0.5
        {lights_toml}
        [[objects]]
        shape = {{ type = "plane", point = [0, 0, 0], normal = [0, 1, 0] }}
        material = "floor"
        "#,
    ));
    let (film, _) = render(&scene, &|_| {}).unwrap();
    let xyz = film.to_xyz();
    let (w, h) = (scene.settings.width, scene.settings.height);
    let (mut got, mut want) = (0.0, 0.0);
    for y in 0..h {
        for x in 0..w {
            let r = scene
                .camera
                .generate_ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
            if r.dir.y >= -1e-3 {
                continue;
            }
            // Expected at the pixel centre's floor point; the floor's
            // radiance varies slowly across a pixel
            let t = -r.origin.y / r.dir.y;
            let p = r.origin + t * r.dir;
            let mut e = sky as f64;
            for (c, radius, l) in lights {
                let to_c = Vec3::from_array(*c) - p;
                let d2 = to_c.length_squared() as f64;
                let cos = (to_c.y as f64) / d2.sqrt();
                e += (*l - sky) as f64 * (*radius as f64).powi(2) / d2 * cos;
            }
            want += 0.5 * e;
            got += xyz[(y * w + x) as usize].y;
        }
    }
    (got, want)
}

#[test]
fn a_sphere_light_gives_its_closed_form_irradiance() {
    // A sphere light of radiance 1 and radius 0.5 centred 2 m above the
    // origin, black sky. Over ~600 floor pixels × 64 samples the sum's
    // standard error is well under 0.5 %; the pixel-centre approximation
    // adds < 0.1 %. With a black sky the light is the only emitter, so the
    // uniform light sampler must give the same estimate.
    for path in ["{}", "{ light_sampler = \"uniform\" }"] {
        let (got, want) = lit_floor(&[([0.0, 2.0, 0.0], 0.5, 1.0)], 0.0, path, 64);
        assert!(
            (got / want - 1.0).abs() < 0.01,
            "{path}: {got} against {want}"
        );
    }
}

#[test]
fn two_sphere_lights_and_a_sky_give_their_closed_form_with_every_light_sampler() {
    // Three emitters: next-event estimation either samples all of them at
    // every vertex, or picks one with probability 1/3 (Mitsuba 3's choice)
    // or in proportion to its power and divides by it, its MIS weight
    // against the lobe samples taking that probability into its density.
    // Each must give the closed form. The lights are large, so that the
    // lobe samples find them often and a density without the 1/3 biases
    // the estimate (by −4 % for the lights' and −9 % for the sky's,
    // measured); their discs never overlap as seen from the floor in view.
    // Measured over 8 seeds at 256 spp: the pixel-centre approximation
    // reads 0.15 % low, and the sums of the uniform and power samplers
    // scatter by 0.1–0.2 % (rms) about it; the worst of the 24 was 0.41 %
    // off. 0.8 % is twice that, and below the +1.0 to +1.4 % that the power
    // sampler reads when the lights' MIS density takes 1/3 for their
    // probability (measured).
    let lights = [([0.0, 2.0, 0.0], 0.8, 1.0), ([1.5, 1.8, -1.0], 0.5, 2.0)];
    for sampler in ["all", "uniform", "power"] {
        let path = format!("{{ light_sampler = \"{sampler}\" }}");
        let (got, want) = lit_floor(&lights, 0.1, &path, 256);
        assert!(
            (got / want - 1.0).abs() < 0.008,
            "{path}: {got} against {want}"
        );
    }
}

#[test]
fn a_sun_disc_lights_the_floor_by_its_closed_form() {
    // A floor (ρ = 0.5) under a black sky with the real Sun's disc (radius
    // 0.26645°) at 40° elevation, radiance 10⁴: the disc's projected solid
    // angle is π sin²ρ cos θ, so the floor's radiance is ρ L sin²ρ cos θ
    // everywhere. Uniform shadow-ray directions meet the disc once in 2·10⁵
    // tries, so only shadow rays aimed at the disc find it; with them, half
    // the samples carry its light. Measured over 8 seeds: 0.5 % rms, the
    // worst 1.2 % off; with uniform shadow rays alone, −100 % to +32 %.
    let elevation = 40f64.to_radians();
    let scene = common::scene(&format!(
        r#"
        [render]
        width = 32
        height = 24
        spp = 64
        max_depth = 2
        integrator = "path"
        [camera]
        type = "perspective"
        position = [3, 1.2, 0]
        look_at = [0, 0, 0]
        fov_deg = 30
        [background]
        type = "sky"
        sun = {{ direction = [0, {}, {}], spectrum = 1e4 }}
        [materials.floor]
        type = "diffuse"
        reflectance = 0.5
        [[objects]]
        shape = {{ type = "plane", point = [0, 0, 0], normal = [0, 1, 0] }}
        material = "floor"
        "#,
        elevation.sin(),
        elevation.cos()
    ));
    let (film, _) = render(&scene, &|_| {}).unwrap();
    let xyz = film.to_xyz();
    let (w, h) = (scene.settings.width, scene.settings.height);
    let rho = 0.26645f64.to_radians();
    let want = 0.5 * 1e4 * rho.sin().powi(2) * elevation.sin();
    let (mut got, mut n) = (0.0, 0);
    for y in 0..h {
        for x in 0..w {
            let r = scene
                .camera
                .generate_ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
            // Pixels whose filter footprint is wholly on the floor
            if r.dir.y < -0.05 {
                got += xyz[(y * w + x) as usize].y;
                n += 1;
            }
        }
    }
    let got = got / n as f64;
    assert!(n > 300, "{n}");
    assert!((got / want - 1.0).abs() < 0.02, "{got} against {want}");
}

#[test]
fn russian_roulette_from_the_first_vertex_leaves_the_furnace_white() {
    // Roulette from the first surface vertex on (rr_depth = 1) divides every
    // surviving path by its survival probability, so the albedo-1 sphere
    // still vanishes into the background; with the uniform light sampler
    // the background is the only emitter. The same standard error as the
    // furnace above.
    let mut scene = white_furnace();
    scene.settings.path.rr_depth = 1;
    scene.settings.path.light_sampler = newton::scene::LightSampler::Uniform;
    let (mean, _) = stats(&scene);
    assert_white(mean, "roulette from the first vertex");
}

#[test]
fn bad_path_settings_name_the_key_and_the_choices() {
    let parse = |path: &str| {
        newton::scene::parse_scene(
            &format!(
                "[render]\nintegrator = \"path\"\n[render.path]\n{path}\n[camera]\ntype = \"perspective\"\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov_deg = 30\n"
            ),
            "s.toml",
            std::path::Path::new("."),
        )
        .err()
        .map(|e| e.to_string())
    };
    let e = parse("light_sampler = \"bvh\"").unwrap();
    assert!(
        e.contains("s.toml:4:")
            && e.contains("light_sampler")
            && ["`all`", "`uniform`", "`power`"]
                .iter()
                .all(|c| e.contains(c)),
        "{e}"
    );
    let e = parse("rr_depth = 0").unwrap();
    assert!(
        e.contains("render.path.rr_depth") && e.contains("from 1 to 1024"),
        "{e}"
    );
    assert!(parse("rr_depth = 5\nlight_sampler = \"uniform\"").is_none());
}

#[test]
fn caustics_and_the_path_tracer_are_not_combined() {
    let e = newton::scene::parse_scene(
        "[render]\nintegrator = \"path\"\n[render.caustics]\nenabled = true\n[camera]\ntype = \"perspective\"\nposition = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov_deg = 30\n",
        "s.toml",
        std::path::Path::new("."),
    )
    .err()
    .unwrap()
    .to_string();
    assert!(
        e.contains("render.caustics.enabled") && e.contains("integrator"),
        "{e}"
    );
}

/// A diffuse floor (ρ = 0.5) under a point light of intensity D65 (Y = 1)
/// 1 m above it, both inside an index-matched absorbing box (n = 1, σ_a =
/// 0.5 /m) with the camera, which looks at the point below the light from
/// 2.01 m away, by `integrator` (direct light only).
fn absorbing_room(integrator: &str) -> Scene {
    common::scene(&format!(
        r#"
        [render]
        width = 16
        height = 16
        spp = 64
        max_depth = 2
        integrator = "{integrator}"
        [camera]
        type = "perspective"
        position = [0, 2, 0.2]
        look_at = [0, 0, 0]
        fov_deg = 1
        [materials.water]
        type = "dielectric"
        ior = 1.0
        sigma_a_per_m = 0.5
        [materials.floor]
        type = "diffuse"
        reflectance = 0.5
        [[objects]]
        shape = {{ type = "box", min = [-5, -1, -5], max = [5, 5, 5] }}
        material = "water"
        [[objects]]
        shape = {{ type = "plane", point = [0, 0, 0], normal = [0, 1, 0] }}
        material = "floor"
        [[lights]]
        type = "point"
        position = [0, 1, 0]
        spectrum = {{ type = "named", name = "D65" }}
        "#
    ))
}

#[test]
fn a_shadow_ray_inside_an_absorbing_medium_is_dimmed_by_beer_lambert() {
    // Where a pixel's ray meets the floor at q, L = ρ/π · I cos θ/d² ·
    // exp(−σ_a d) · exp(−σ_a t): d from q to the light (cos θ = 1/d, the
    // light 1 m up), t from the camera to q, Beer–Lambert on both segments;
    // averaged over the pixels' centres (the filter's spread within a pixel
    // changes the mean by ~1e-7 here, far below the noise)
    let sigma = 0.5f64;
    for integrator in ["path", "whitted"] {
        let scene = absorbing_room(integrator);
        let (w, h) = (scene.settings.width, scene.settings.height);
        let mut sum = 0.0;
        for i in 0..w * h {
            let r = scene
                .camera
                .generate_ray((i % w) as f32 + 0.5, (i / w) as f32 + 0.5, w, h);
            let (o, dir) = (r.origin.as_dvec3(), r.dir.as_dvec3());
            let t = -o.y / dir.y;
            let q = o + dir * t;
            let d = (DVec3::Y - q).length();
            sum += 0.5 / std::f64::consts::PI * (1.0 / d) / (d * d) * (-sigma * (d + t)).exp();
        }
        let expected = common::d65_rgb() * (sum / (w * h) as f64);
        common::assert_mean(&common::render_rgb(&scene), expected, integrator);
    }
}
