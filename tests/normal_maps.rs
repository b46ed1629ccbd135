//! Normal and bump maps (`material::normal_map`) in renders: a tilted
//! normal shades by Lambert's cosine about itself, its red and green tilt
//! towards +u and +v, a bump map's ramp tilts the normal by its slope, a
//! flat map changes nothing, a white furnace keeps at most its light with
//! no face turned black, and no light passes through a mapped surface.

mod common;

use common::test_dir::TestDir;
use glam::DVec3;
use newton::scene::{parse_scene, Scene};
use std::f64::consts::PI;

/// The scene of `toml`, its files in `dir`.
fn scene_in(dir: &TestDir, toml: &str) -> Scene {
    parse_scene(toml, "scene.toml", &dir.0).unwrap_or_else(|e| panic!("{e}"))
}

/// Writes a normal map of `width` × `height` texels, the unit normal of
/// texel (x, y) (y from the top) given by `normal`, stored as n/2 + ½ in
/// an OpenEXR (exact in f32).
fn write_normals(
    dir: &TestDir,
    file: &str,
    (width, height): (usize, usize),
    normal: impl Fn(usize, usize) -> DVec3 + Sync,
) {
    let texel = |x: usize, y: usize| {
        let n = normal(x, y).normalize() * 0.5 + DVec3::splat(0.5);
        (n.x as f32, n.y as f32, n.z as f32)
    };
    exr::prelude::write_rgb_file(dir.0.join(file), width, height, texel).unwrap();
}

/// A white-lit floor: the plane y = 0 (u along +x, v along −z, m) of a
/// diffuse reflectance 0.5 with `map` (TOML of the material's map keys),
/// seen from above by the Whitted tree, lit by a directional light of
/// irradiance D65 (Y = 1) arriving from `towards_light` (unit, up).
fn floor(map: &str, towards_light: DVec3) -> String {
    let d = -towards_light;
    format!(
        r#"
        [render]
        width = 16
        height = 16
        spp = 64
        [camera]
        type = "perspective"
        position = [5, 4, -3]
        look_at = [5, 0, -5]
        fov_deg = 20
        [materials.floor]
        type = "diffuse"
        reflectance = 0.5
        {map}
        [[objects]]
        shape = {{ type = "plane", point = [0, 0, 0], normal = [0, 1, 0] }}
        material = "floor"
        [[lights]]
        type = "directional"
        direction = [{}, {}, {}]
        spectrum = {{ type = "named", name = "D65" }}
        "#,
        d.x, d.y, d.z
    )
}

/// Lambert's law: the radiance of a surface of reflectance 0.5 lit by an
/// irradiance D65 (Y = 1) at cos θ to its normal, ρ E cos θ / π.
fn lambert(cos_theta: f64) -> DVec3 {
    common::d65_rgb() * (0.5 * cos_theta / PI)
}

/// The unit direction at `deg` degrees from +y towards `side` (unit, level).
fn tilted(deg: f64, side: DVec3) -> DVec3 {
    let (s, c) = deg.to_radians().sin_cos();
    DVec3::Y * c + side * s
}

#[test]
fn a_tilted_normal_shades_by_lambert_cosine_about_itself() {
    // The map tilts the normal 30° towards +u = +x. A light 30° from the
    // vertical on that side meets it head-on (cos 0), one 30° on the other
    // side at 60°; without the map both would be at 30°. Tolerance: the
    // wavelength sampling's noise (common::assert_mean).
    let dir = TestDir::new("normal-map-tilt");
    let (s, c) = 30f64.to_radians().sin_cos();
    write_normals(&dir, "tilt.exr", (1, 1), |_, _| DVec3::new(s, 0.0, c));
    let map = "normal_map = { path = \"tilt.exr\" }";
    for (side, cos) in [(DVec3::X, 1.0), (-DVec3::X, 0.5)] {
        let scene = scene_in(&dir, &floor(map, tilted(30.0, side)));
        common::assert_mean(&common::render_rgb(&scene), lambert(cos), "tilt along u");
    }
    let flat = scene_in(&dir, &floor("", tilted(30.0, DVec3::X)));
    common::assert_mean(&common::render_rgb(&flat), lambert(c), "no map");
}

#[test]
fn green_tilts_the_normal_towards_increasing_v() {
    // On the floor v runs along −z: a normal tilted towards +v faces a
    // light on the −z side head-on (the camera on that side too, so that
    // the view is not adapted: seen from +z the tilted normal would mirror
    // the view below the floor)
    let dir = TestDir::new("normal-map-green");
    let (s, c) = 40f64.to_radians().sin_cos();
    write_normals(&dir, "tilt.exr", (1, 1), |_, _| DVec3::new(0.0, s, c));
    let map = "normal_map = { path = \"tilt.exr\" }";
    let toml = floor(map, tilted(40.0, -DVec3::Z)).replace("[5, 4, -3]", "[5, 4, -7]");
    let scene = scene_in(&dir, &toml);
    common::assert_mean(&common::render_rgb(&scene), lambert(1.0), "tilt along v");
}

#[test]
fn a_bump_ramp_tilts_the_normal_by_its_slope() {
    // Two texels 0 and 1 at u′ = 1/4 and 3/4; with uv_scale 0.1 they lie at
    // x = 2.5 m and 7.5 m, where the floor rises height_m = 5 tan 25° m: a
    // slope of tan 25° along +x, whose normal leans 25° towards −x. The
    // camera sees x from about 4.3 to 5.7 m, within the ramp.
    let dir = TestDir::new("bump-ramp");
    exr::prelude::write_rgb_file(dir.0.join("ramp.exr"), 2, 1, |x, _| {
        let h = x as f32;
        (h, h, h)
    })
    .unwrap();
    let height = 5.0 * 25f64.to_radians().tan();
    let map = format!(
        "bump_map = {{ path = \"ramp.exr\", channel = \"r\", height_m = {height}, \
         uv_scale = [0.1, 0.1], wrap = \"clamp\" }}"
    );
    let scene = scene_in(&dir, &floor(&map, tilted(25.0, -DVec3::X)));
    common::assert_mean(&common::render_rgb(&scene), lambert(1.0), "bump ramp");
}

/// The white furnace of `common::furnace_toml`, 48 × 48 pixels, its
/// files in `dir`.
fn furnace(dir: &TestDir, material: &str, spp: u32) -> Scene {
    scene_in(dir, &common::furnace_toml(material, 48, spp))
}

/// Writes `rough.exr`: 16 × 8 texels, each tilted 55° towards one of eight
/// azimuths, so that every part of a sphere has normals leaning every way.
fn write_rough_normals(dir: &TestDir) {
    write_normals(dir, "rough.exr", (16, 8), |x, y| {
        let phi = (x * 3 + y * 5) as f64 * PI / 4.0;
        let (s, c) = 55f64.to_radians().sin_cos();
        DVec3::new(s * phi.cos(), s * phi.sin(), c)
    });
}

#[test]
fn a_flat_map_renders_as_no_map() {
    // (0, 0, 1) in tangent space is the shading normal (to its rounding in
    // normalising, which moves no pixel by more than 1e-4 relative)
    let dir = TestDir::new("normal-map-flat");
    write_normals(&dir, "flat.exr", (2, 2), |_, _| DVec3::Z);
    let body = "type = \"conductor\"\nmetal = \"Cu\"\nroughness = 0.3";
    let plain = common::render_rgb(&furnace(&dir, body, 4));
    let with_map = format!("{body}\nnormal_map = {{ path = \"flat.exr\" }}");
    let mapped = common::render_rgb(&furnace(&dir, &with_map, 4));
    for (a, b) in plain.iter().zip(&mapped) {
        assert!(
            (*a - *b).length() <= 1e-4 * a.length().max(1e-3),
            "{a} vs {b}"
        );
    }
}

#[test]
fn a_white_furnace_keeps_at_most_its_light_and_no_face_turns_black() {
    // A white Lambertian sphere in a uniform radiance of 1 reflects exactly
    // 1 without a map. Normals tilted by 55° lose the part of each lobe
    // that lies below the surface (dropped, not leaked), so the mean is
    // at most 1 (within 4 standard errors: 1e-3 at 64 spp) and, for these
    // tilts, at least 0.8. Where the view grazes the sphere a facet leans
    // away from the camera; adapted to the view it still faces the camera,
    // so no pixel on the sphere falls below 0.3 (unadapted, the rim's
    // facets are black: the BSDF sees the viewer behind them).
    let dir = TestDir::new("normal-map-furnace");
    write_rough_normals(&dir);
    let body = "type = \"diffuse\"\nreflectance = 1.0\nnormal_map = { path = \"rough.exr\" }";
    let scene = furnace(&dir, body, 64);
    let mean = common::mean_y_on_unit_sphere(&scene);
    assert!((0.8..=1.001).contains(&mean), "mean Y {mean}");
    let xyz = common::render_xyz(&scene);
    let darkest = on_the_sphere(&scene)
        .map(|i| xyz[i].y)
        .fold(f64::INFINITY, f64::min);
    assert!(darkest > 0.3, "darkest pixel on the sphere: {darkest}");
}

/// The pixels whose centre's ray meets the unit sphere at the origin.
fn on_the_sphere(scene: &Scene) -> impl Iterator<Item = usize> + '_ {
    let (w, h) = (scene.settings.width, scene.settings.height);
    (0..w * h)
        .filter(move |&i| {
            let (x, y) = (i % w, i / w);
            let r = scene
                .camera
                .generate_ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
            let b = r.origin.dot(r.dir);
            b * b - (r.origin.length_squared() - 1.0) > 0.0
        })
        .map(|i| i as usize)
}

#[test]
fn no_light_passes_through_a_mapped_surface() {
    // A floor lit only from below (a sky whose ground alone is bright),
    // seen from above: every light path to the camera would pass through
    // the floor, so every pixel is exactly 0. Its normals lean 55°, so that
    // many directions sampled about them lie below it; they are dropped.
    let dir = TestDir::new("normal-map-leak");
    write_rough_normals(&dir);
    let materials = [
        "type = \"conductor\"\nmetal = \"Al\"\nroughness = 0.4",
        "type = \"diffuse\"\nreflectance = 0.8",
    ];
    for integrator in ["whitted", "path"] {
        for body in materials {
            let toml = format!(
                r#"
                [render]
                width = 16
                height = 16
                spp = 16
                max_depth = 8
                integrator = "{integrator}"
                [render.whitted]
                glossy_samples = 4
                env_samples = 4
                [camera]
                type = "perspective"
                position = [0, 2, 0.5]
                look_at = [0, 0, 0]
                fov_deg = 30
                [background]
                type = "sky"
                ground = 10.0
                [materials.m]
                {body}
                normal_map = {{ path = "rough.exr", uv_scale = [2, 2] }}
                [[objects]]
                shape = {{ type = "plane", point = [0, 0, 0], normal = [0, 1, 0] }}
                material = "m"
                "#
            );
            let rgb = common::render_rgb(&scene_in(&dir, &toml));
            let brightest = rgb.iter().map(|p| p.max_element()).fold(0.0, f64::max);
            assert_eq!(brightest, 0.0, "{integrator}, {body}");
        }
    }
}
