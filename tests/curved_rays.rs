//! Rays through an `[atmosphere]` curve: over a hot road, rays from the eye
//! that would meet the road at less than the critical grazing angle turn
//! back up and see the sky (the inferior mirage); steeper ones meet the
//! road. The critical angle follows from the invariant of a stratified
//! medium, n cos(elevation) = const along a ray (Born & Wolf, Principles
//! of Optics, §3.2.1): a ray from height h turns before the ground exactly
//! when n(h) cos θ > n(0).

use glam::Vec3;
use newton::geometry::Ray;
use newton::integrator::curved;
use newton::scene::parse_scene;
use std::path::Path;

const ROAD: &str = r#"
[camera]
type = "perspective"
position = [0.0, 1.5, 0.0]
look_at = [0.0, 1.5, -10.0]
fov_deg = 10.0
[atmosphere]
profile = { type = "exponential", n_inf = 1.00027, delta = -1.8e-5, scale_height_m = 0.4 }
tolerance_m = 1e-6
[materials.asphalt]
type = "diffuse"
reflectance = 0.1
[[objects]]
shape = { type = "plane", point = [0.0, 0.0, 0.0], normal = [0.0, 1.0, 0.0] }
material = "asphalt"
"#;

#[test]
fn rays_under_the_critical_angle_turn_before_the_road() {
    let scene = parse_scene(ROAD, "road.toml", Path::new(".")).unwrap();
    let air = scene.atmosphere.as_ref().unwrap();
    let (n_ground, n_eye) = (air.profile.n(0.0), air.profile.n(1.5));
    let critical = (n_ground / n_eye).acos();
    // About 0.34°: sqrt(2 · 1.8e-5 · (1 − e^(−1.5/0.4)))
    assert!(
        (critical.to_degrees() - 0.34).abs() < 0.01,
        "{}",
        critical.to_degrees()
    );
    for (factor, meets_road) in [(0.9, false), (0.99, false), (1.01, true), (1.1, true)] {
        let angle = critical * factor;
        let dir = Vec3::new(0.0, -(angle.sin() as f32), -(angle.cos() as f32));
        let ray = Ray::new(Vec3::new(0.0, 1.5, 0.0), dir);
        // The profile is the same at every wavelength: any will do
        let path = curved::intersect(&scene, air, &ray, 550.0);
        let (leaving, hit) = (path.ray, path.hit);
        assert_eq!(hit.is_some(), meets_road, "{factor} × the critical angle");
        if !meets_road {
            // It leaves upwards, towards the sky
            assert!(leaving.dir.y > 0.0);
        }
        // A straight ray would meet the road at 1.5 m / tan θ
        let straight = scene.accel.intersect(&ray, 0.0, f32::INFINITY).unwrap();
        assert!((straight.t as f64 - 1.5 / angle.sin()).abs() < 1.0);
        if let Some(h) = hit {
            // The curved ray meets it farther on (it bends up all the way)
            assert!(h.p.z < straight.p.z, "{} vs {}", h.p.z, straight.p.z);
        }
    }
}

#[test]
fn an_atmosphere_needs_the_whitted_tree() {
    let path = format!("[render]\nintegrator = \"path\"\n{ROAD}");
    let err = parse_scene(&path, "road.toml", Path::new("."))
        .err()
        .unwrap();
    let text = err.to_string();
    assert!(
        text.contains("atmosphere") && text.contains("whitted"),
        "{text}"
    );
}

/// scenes/green-flash.toml with the camera turned to `elevation_arcmin`
/// and `fov_deg` tall, `width` × `height` pixels at `spp`.
fn green_flash(elevation_arcmin: f64, fov_deg: f64, width: u32, height: u32, spp: u32) -> String {
    let text = include_str!("../scenes/green-flash.toml");
    let look_y = 10.0 + 10.0 * (elevation_arcmin / 60.0f64).to_radians().tan();
    text.replace(
        "look_at = [0.0, 9.988364, -10.0]",
        &format!("look_at = [0.0, {look_y}, -10.0]"),
    )
    .replace("fov_deg = 0.06667", &format!("fov_deg = {fov_deg}"))
    .replace(
        "width = 480\nheight = 240\nspp = 8",
        &format!("width = {width}\nheight = {height}\nspp = {spp}"),
    )
}

/// scenes/green-flash.toml's air, for rays traced one by one.
fn green_flash_air() -> newton::scene::Scene {
    parse_scene(
        &green_flash(-4.0, 0.06667, 4, 4, 1),
        "g.toml",
        Path::new("."),
    )
    .unwrap()
}

#[test]
fn air_bends_short_wavelengths_more_in_proportion_to_its_refractivity() {
    // Each wavelength follows its own ray. Low over the sea horizon (4′
    // below the horizontal from 10 m) the refraction, apparent minus true
    // elevation, is about 34′ (Bennett 1982: 34.0′ at the horizon for 15 °C
    // and 101.325 kPa; 2′ allowed, the observer being 10 m up); 5° up, it is
    // in the ratio of Ciddor's n − 1 at 450 and 650 nm: Oriani's theorem
    // (R = A tan z − B tan³ z, A ∝ n0 − 1, B ∝ (n0 − 1)(β − (n0 − 1)/2))
    // departs from it by (Δn/2) tan² z/(1 − β tan² z) = 3e-4 at z = 85°:
    // 1e-3 allowed. (At the horizon itself R grows faster than n0 − 1: its
    // dispersion is 9 % larger than the ratio.)
    use newton::optics::air::standard_refractivity;
    let scene = green_flash_air();
    let air = scene.atmosphere.as_ref().unwrap();
    let refraction = |elevation_arcmin: f64, lambda: f64| {
        let e = (elevation_arcmin / 60.0).to_radians();
        let ray = Ray::new(
            Vec3::new(0.0, 10.0, 0.0),
            Vec3::new(0.0, e.sin() as f32, -(e.cos() as f32)),
        );
        let path = curved::intersect(&scene, air, &ray, lambda);
        assert!(!path.ground && path.hit.is_none());
        e - (path.ray.dir.as_dvec3().normalize().y).asin()
    };
    let horizon = refraction(-4.0, 550.0).to_degrees() * 60.0;
    assert!((horizon - 34.0).abs() < 2.0, "{horizon}′");
    let ratio = refraction(300.0, 450.0) / refraction(300.0, 650.0);
    let expected = standard_refractivity(450.0) / standard_refractivity(650.0);
    assert!(
        (ratio / expected - 1.0).abs() < 1e-3,
        "{ratio} against {expected}"
    );
}

#[test]
fn the_setting_suns_upper_rim_is_green() {
    // A column of pixels across the sun's upper limb, 1″ each: from the
    // top, dark sky, then a band where green outshines red (the short
    // wavelengths' images stand highest; blue is scattered out), then the
    // reddened disc, red above green. Its thickness is about the spread
    // of the refraction between 520 and 620 nm, R Δ(n − 1)/(n − 1) = 34′
    // × 0.6 % ≈ 12″: 4–30″ allowed for the band edges' definition
    let toml = green_flash(-3.0, 1.0 / 60.0, 1, 60, 64);
    let scene = parse_scene(&toml, "g.toml", Path::new(".")).unwrap();
    let (film, _) = newton::integrator::render(&scene, &|_| {}).unwrap();
    let rgb = film.to_linear_srgb();
    let body = rgb[59];
    assert!(body[0] > 2.0 * body[1], "the disc is red: {body:?}");
    let luminance = |p: &[f32; 3]| 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    let green: Vec<usize> = (0..60)
        .filter(|&i| rgb[i][1] > rgb[i][0] && luminance(&rgb[i]) > 0.02 * luminance(&body))
        .collect();
    assert!(!green.is_empty(), "no green rim: {rgb:?}");
    let red_top = (0..60)
        .find(|&i| rgb[i][0] > rgb[i][1] && luminance(&rgb[i]) > 0.2 * luminance(&body))
        .unwrap();
    assert!(
        green.iter().all(|&i| i < red_top),
        "green {green:?} not above red from {red_top}"
    );
    let thickness = green.len();
    assert!((4..=30).contains(&thickness), "green band {thickness}″");
}

#[test]
fn a_hot_road_from_its_temperatures_bends_each_wavelength_at_its_own_critical_angle() {
    // The road's air given as temperatures (60 °C at the asphalt, 30 °C at
    // 0.5 m, 25 °C at 3 m) through Ciddor's air: the invariant n cos θ
    // gives a critical grazing angle per wavelength, cos θ_c = n(0)/n(h),
    // and rays from the eye turn before the road at 0.98 θ_c and meet it
    // at 1.02 θ_c (the ray equation holds the invariant to 1e-12; the
    // margin covers the chord that meets the road). Blue, with the larger
    // n − 1, has the larger critical angle.
    let toml = ROAD.replace(
        "profile = { type = \"exponential\", n_inf = 1.00027, delta = -1.8e-5, scale_height_m = 0.4 }",
        "profile = { type = \"air\", temperature = [[0.0, 333.15], [0.5, 303.15], [3.0, 298.15]], rayleigh = false }",
    );
    let scene = parse_scene(&toml, "road.toml", Path::new(".")).unwrap();
    let air = scene.atmosphere.as_ref().unwrap();
    let critical = |lambda: f64| {
        let (n_ground, n_eye) = (air.profile.n_at(0.0, lambda), air.profile.n_at(1.5, lambda));
        (n_ground / n_eye).acos()
    };
    let (blue, red) = (critical(450.0), critical(650.0));
    // About √(2Δn), Δn ≈ (n − 1) ΔT/T = 2.7e-4 · 32/333 ≈ 2.5e-5: 0.41°
    assert!(
        blue > red && (0.35..0.45).contains(&red.to_degrees()),
        "{blue} {red}"
    );
    for lambda in [450.0, 650.0] {
        for (factor, meets_road) in [(0.98, false), (1.02, true)] {
            let angle = critical(lambda) * factor;
            let dir = Vec3::new(0.0, -(angle.sin() as f32), -(angle.cos() as f32));
            let ray = Ray::new(Vec3::new(0.0, 1.5, 0.0), dir);
            let path = curved::intersect(&scene, air, &ray, lambda);
            assert_eq!(path.hit.is_some(), meets_road, "{lambda} nm, {factor} θ_c");
        }
    }
}

#[test]
fn a_vertical_ray_meets_the_rayleigh_optical_depth_of_the_whole_atmosphere() {
    // Straight up from sea level through scenes/green-flash.toml's air (to
    // 80 km): τ(λ) = σ(λ) ∫ N dh, against Bodhaine et al. (1999, J. Atmos.
    // Oceanic Technol. 16, 1854) eq. 30 for 1013.25 hPa at sea level,
    // τ(λ) = 0.0021520 (1.0455996 − 341.29061 λ⁻² − 0.90230850 λ²) /
    // (1 + 0.0027059889 λ⁻² − 85.968563 λ²), λ in µm (0.0971 at 550 nm).
    // Their gravity is a constant 9.79 m/s², the Standard's falls with
    // height (6e-4 apart, src/optics/air.rs), and the ray's long chords
    // are integrated in 1 km of height: 2e-3 allowed
    let scene = green_flash_air();
    let air = scene.atmosphere.as_ref().unwrap();
    let ray = Ray::new(Vec3::new(0.0, 0.0, 0.0), Vec3::Y);
    for lambda_nm in [450.0, 550.0, 650.0] {
        let path = curved::intersect(&scene, air, &ray, lambda_nm);
        let l = lambda_nm / 1000.0;
        let (l2, lm2) = (l * l, 1.0 / (l * l));
        let bodhaine = 0.0021520 * (1.0455996 - 341.29061 * lm2 - 0.90230850 * l2)
            / (1.0 + 0.0027059889 * lm2 - 85.968563 * l2);
        assert!(
            (path.optical_depth / bodhaine - 1.0).abs() < 2e-3,
            "{lambda_nm} nm: {} against {bodhaine}",
            path.optical_depth
        );
    }
}

#[test]
fn shadow_rays_through_air_are_dimmed_and_a_set_sun_is_blocked() {
    // Over flat ground a slant path through horizontal layers holds 1/sin θ
    // of the vertical column, exactly: at 30° the optical depth is twice
    // the vertical one (the Simpson sum is exact to 1e-6 per chord). Over
    // the planet, light from 1° below the horizontal is behind the Earth
    // (transmittance 0)
    use newton::spectrum::SampledWavelengths;
    let planet = green_flash(-4.0, 0.06667, 4, 4, 1);
    let flat = planet.replace("planet_radius_m = 6371000.0\n", "").replace(
        "ground = { type = \"rgb\", rgb = [0.02, 0.03, 0.05] }\n",
        "",
    );
    let wl = SampledWavelengths::sample_visible(0.3);
    let depth = |toml: &str, elevation_deg: f64| {
        let scene = parse_scene(toml, "g.toml", Path::new(".")).unwrap();
        let air = scene.atmosphere.as_ref().unwrap();
        let e = elevation_deg.to_radians();
        let wi = Vec3::new(0.0, e.sin() as f32, -(e.cos() as f32));
        let t = curved::shadow_transmittance(air, Vec3::new(0.0, 1.0, 0.0), wi, f32::INFINITY, &wl);
        let t: [f32; 4] = t.0.into();
        t.map(|x| -(x as f64).ln())
    };
    let (vertical, slant) = (depth(&flat, 90.0), depth(&flat, 30.0));
    for i in 0..4 {
        assert!(
            (slant[i] / vertical[i] - 2.0).abs() < 1e-5,
            "{slant:?} {vertical:?}"
        );
    }
    assert!(depth(&planet, -1.0).iter().all(|d| d.is_infinite()));
    // 1° up, the straight path holds the relative air mass of that
    // elevation: summed independently in 10 m steps along the line to the
    // top (80 km) through the column's own N(h), to 1e-4; and close to
    // Kasten & Young's (Appl. Opt. 28, 4735 (1989)) air mass
    // 1/(sin h + 0.50572 (h + 6.07995°)^−1.6364) = 26.3 for a refracted
    // path, which is longer: the straight one holds 25.0, 8 % allowed
    use newton::optics::air::AirColumn;
    let (up, grazing) = (depth(&planet, 90.0), depth(&planet, 1.0));
    let column = AirColumn::us_standard_1976();
    let (r, e) = (6_371_000.0f64, 1f64.to_radians());
    // The line from 1 m up, r0 = R + 1 from the centre
    let r0 = r + 1.0;
    let height = |s: f64| (r0 * r0 + 2.0 * r0 * s * e.sin() + s * s).sqrt() - r;
    let mut sum = (0.0, 0.0);
    let ds = 10.0;
    let mut along = 0.5 * ds;
    while height(along) < 80_000.0 {
        sum.0 += column.number_density_per_m3(height(along)) * ds;
        along += ds;
    }
    let mut h = 1.0 + 0.5 * ds;
    while h < 80_000.0 {
        sum.1 += column.number_density_per_m3(h) * ds;
        h += ds;
    }
    let brute_air_mass = sum.0 / sum.1;
    let h = 1.0f64;
    let kasten_young = 1.0 / (h.to_radians().sin() + 0.50572 * (h + 6.07995).powf(-1.6364));
    for i in 0..4 {
        let air_mass = grazing[i] / up[i];
        assert!(
            (air_mass / brute_air_mass - 1.0).abs() < 1e-4,
            "{air_mass} against {brute_air_mass}"
        );
        assert!(
            (air_mass / kasten_young - 1.0).abs() < 0.08,
            "{air_mass} against {kasten_young}"
        );
    }
}

#[test]
fn a_ray_that_meets_an_object_is_dimmed_only_up_to_it() {
    // A level ray 1.5 m up in still air (isothermal, so N barely changes
    // over the centimetres the ray sinks in 990 m) to a sphere whose near
    // side is 990 m away: τ = σ(λ) N(1.5 m) · 990 m (Beer–Lambert), to
    // 1e-4, and not the whole chord beyond it
    use newton::optics::air::{rayleigh_cross_section_m2, AirColumn};
    let toml = ROAD
        .replace(
            "profile = { type = \"exponential\", n_inf = 1.00027, delta = -1.8e-5, scale_height_m = 0.4 }",
            "profile = { type = \"air\", temperature = [[0.0, 288.15], [1.0, 288.15]] }\nmax_length_m = 5000.0",
        )
        + "[[objects]]\nshape = { type = \"sphere\", center = [0.0, 1.5, -1000.0], radius = 10.0 }\nmaterial = \"asphalt\"\n";
    let scene = parse_scene(&toml, "road.toml", Path::new(".")).unwrap();
    let air = scene.atmosphere.as_ref().unwrap();
    let ray = Ray::new(Vec3::new(0.0, 1.5, 0.0), Vec3::new(0.0, 0.0, -1.0));
    let path = curved::intersect(&scene, air, &ray, 550.0);
    assert!(path.hit.is_some());
    let column = AirColumn::new(&[(0.0, 288.15), (1.0, 288.15)], 101_325.0).unwrap();
    let expected = rayleigh_cross_section_m2(550.0) * column.number_density_per_m3(1.5) * 990.0;
    assert!(
        (path.optical_depth / expected - 1.0).abs() < 1e-4,
        "{} against {expected}",
        path.optical_depth
    );
}
