//! Scalar maps (roughness and film-thickness images) through the scene
//! file: mistakes in them are scene errors of the real binary (exit 2, one
//! message naming the file, line, column and key, never a panic), a map of
//! one value renders exactly as that value does, and a roughness map keeps
//! a compensated white furnace's light.

mod common;

use common::test_dir::TestDir;
use std::process::Output;

/// Lines 1–12 of every error scene, the last the material table's header
/// `[materials.m]`; its body starts on line 13.
const HEAD: &str = r#"[render]
width = 8
height = 8
spp = 1

[camera]
type = "perspective"
position = [0.0, 0.0, -5.0]
look_at = [0.0, 0.0, 0.0]
fov_deg = 40.0

[materials.m]"#;

/// A folder holding `scene.toml` of the material body `material` (from
/// line 13), a sphere of it, and the pictures a grey 2 × 2 `grey.png`, a
/// colour `colour.png` and an RGB `rgb.exr`.
fn folder(name: &str, material: &str) -> TestDir {
    let dir = TestDir::new(name);
    let scene = format!(
        "{HEAD}\n{material}\n\n[[objects]]\n\
         shape = {{ type = \"sphere\", center = [0, 0, 0], radius = 1 }}\nmaterial = \"m\"\n"
    );
    dir.write("scene.toml", &scene);
    image::GrayImage::from_pixel(2, 2, image::Luma([128u8]))
        .save(dir.0.join("grey.png"))
        .unwrap();
    image::RgbImage::from_pixel(2, 2, image::Rgb([10, 200, 30]))
        .save(dir.0.join("colour.png"))
        .unwrap();
    exr::prelude::write_rgb_file(dir.0.join("rgb.exr"), 2, 2, |_, _| (0.2f32, 0.4, -0.5)).unwrap();
    dir
}

/// Asserts that the run failed with a scene error (exit 2, no panic) whose
/// one `error:` line begins `error: scene.toml:<place>: <key>: ` and
/// contains each of `parts`.
fn scene_error(out: &Output, place: &str, key: &str, parts: &[&str]) {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    let first = stderr.lines().next().unwrap_or_default();
    let prefix = format!("error: scene.toml:{place}: {key}: ");
    assert!(
        first.starts_with(&prefix),
        "expected {prefix:?} in\n{stderr}"
    );
    for part in parts {
        assert!(first.contains(part), "expected {part:?} in\n{first}");
    }
    assert_eq!(stderr.lines().filter(|l| l.starts_with("error")).count(), 1);
}

/// Renders the folder's scene.
fn render(dir: &TestDir) -> Output {
    dir.newton(&["render", "scene.toml", "-o", "out.png", "--quiet"])
}

/// A conductor whose roughness is the map `{ <map> }`, on line 15.
fn rough(map: &str) -> String {
    format!("type = \"conductor\"\nmetal = \"Ti\"\nroughness = {{ type = \"image\", {map} }}")
}

/// A soap film whose thickness is the map `{ <map> }`, on line 14.
fn film(map: &str) -> String {
    format!("type = \"soap_film\"\nthickness = {{ type = \"image\", {map} }}")
}

#[test]
fn a_map_of_a_valid_image_renders() {
    let dir = folder(
        "scalar-ok",
        &rough("path = \"grey.png\", black = 0.1, white = 0.5"),
    );
    let out = render(&dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dir = folder(
        "scalar-ok-film",
        &film("path = \"rgb.exr\", channel = \"g\", black_nm = 100, white_nm = 900"),
    );
    let out = render(&dir);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn a_missing_image_is_named() {
    let dir = folder("scalar-missing", &rough("path = \"gone.png\""));
    let out = render(&dir);
    scene_error(
        &out,
        "15:38",
        "materials.m.roughness.path",
        &["gone.png: no such image file"],
    );
}

#[test]
fn an_image_of_another_type_is_refused_with_the_valid_ones() {
    let dir = folder("scalar-jpeg", &rough("path = \"photo.jpg\""));
    dir.write("photo.jpg", "not read");
    let out = render(&dir);
    scene_error(
        &out,
        "15:38",
        "materials.m.roughness.path",
        &["photo.jpg: not an image type newton reads; valid: .png (8 or 16 bit) or .exr"],
    );
    let dir = folder("scalar-garbage", &rough("path = \"bad.png\""));
    dir.write("bad.png", "not a PNG");
    scene_error(
        &render(&dir),
        "15:38",
        "materials.m.roughness.path",
        &["not a readable PNG"],
    );
}

#[test]
fn a_colour_image_needs_a_channel() {
    let dir = folder(
        "scalar-colour",
        &film("path = \"colour.png\", black_nm = 0, white_nm = 500"),
    );
    scene_error(
        &render(&dir),
        "14:38",
        "materials.m.thickness.path",
        &[
            "colour.png is a colour image",
            "`channel`",
            "valid: r, g, b, a (where it has alpha) or y",
        ],
    );
}

#[test]
fn a_bad_channel_lists_the_valid_ones() {
    let dir = folder(
        "scalar-channel",
        &rough("path = \"grey.png\", channel = \"z\""),
    );
    scene_error(
        &render(&dir),
        "15:60",
        "materials.m.roughness.channel",
        &["unknown variant `z`, expected one of `r`, `g`, `b`, `a`, `y`"],
    );
    let dir = folder(
        "scalar-alpha",
        &rough("path = \"colour.png\", channel = \"a\""),
    );
    scene_error(
        &render(&dir),
        "15:62",
        "materials.m.roughness.channel",
        &["colour.png has no alpha channel; valid: r, g, b or y"],
    );
}

#[test]
fn an_encoding_is_for_pngs_and_one_of_two() {
    let dir = folder(
        "scalar-exr-srgb",
        &rough("path = \"rgb.exr\", channel = \"r\", encoding = \"srgb\""),
    );
    scene_error(
        &render(&dir),
        "15:75",
        "materials.m.roughness.encoding",
        &["`encoding` applies to PNG files; an OpenEXR's values are linear"],
    );
    let dir = folder(
        "scalar-gamma",
        &rough("path = \"grey.png\", encoding = \"gamma\""),
    );
    scene_error(
        &render(&dir),
        "15:61",
        "materials.m.roughness.encoding",
        &["unknown variant `gamma`, expected `linear` or `srgb`"],
    );
}

#[test]
fn film_thicknesses_must_be_finite_and_not_negative() {
    let dir = folder(
        "scalar-black",
        &film("path = \"grey.png\", black_nm = -5, white_nm = 500"),
    );
    scene_error(
        &render(&dir),
        "14:61",
        "materials.m.thickness.black_nm",
        &["must be a finite thickness ≥ 0 nm, got -5"],
    );
    let dir = folder(
        "scalar-white",
        &film("path = \"grey.png\", black_nm = 5, white_nm = inf"),
    );
    scene_error(
        &render(&dir),
        "14:75",
        "materials.m.thickness.white_nm",
        &["must be a finite number, got inf"],
    );
    let dir = folder(
        "scalar-exr-negative",
        &film("path = \"rgb.exr\", channel = \"b\", black_nm = 0, white_nm = 100"),
    );
    scene_error(
        &render(&dir),
        "14:38",
        "materials.m.thickness.path",
        &["its values give thicknesses from -50 to -50 nm; a thickness is ≥ 0"],
    );
    let dir = folder(
        "scalar-no-white",
        &film("path = \"grey.png\", black_nm = 5"),
    );
    scene_error(
        &render(&dir),
        "14:13",
        "materials.m.thickness",
        &["missing key `white_nm`"],
    );
}

#[test]
fn roughness_ends_are_ggx_alphas() {
    let dir = folder(
        "scalar-alpha-range",
        &rough("path = \"grey.png\", white = 1.5"),
    );
    scene_error(
        &render(&dir),
        "15:58",
        "materials.m.roughness.white",
        &["must be a GGX α from 0 (smooth) to 1, got 1.5"],
    );
}

#[test]
fn a_map_table_knows_its_keys_and_type() {
    let dir = folder("scalar-key", &rough("path = \"grey.png\", scale = 2"));
    scene_error(
        &render(&dir),
        "15:50",
        "materials.m.roughness.scale",
        &["unknown key `scale`"],
    );
    let dir = folder(
        "scalar-type",
        "type = \"conductor\"\nmetal = \"Ti\"\nroughness = { type = \"noise\" }",
    );
    scene_error(
        &render(&dir),
        "15:22",
        "materials.m.roughness.type",
        &["unknown variant `noise`, expected `image`"],
    );
}

/// The white furnace of `common::furnace_toml`, 32 × 32 pixels.
fn sphere_scene(material: &str, spp: u32) -> newton::scene::Scene {
    common::scene(&common::furnace_toml(material, 32, spp))
}

/// A folder with `ramp.png`, 16 × 16 grey from black on the left to white
/// on the right, and the path to it.
fn ramp(name: &str) -> (TestDir, String) {
    let dir = TestDir::new(name);
    let file = dir.0.join("ramp.png");
    image::GrayImage::from_fn(16, 16, |x, _| image::Luma([(x * 17) as u8]))
        .save(&file)
        .unwrap();
    let path = file.to_string_lossy().replace('\\', "/");
    (dir, path)
}

#[test]
fn a_map_of_one_value_renders_as_that_value() {
    // black = white makes every texel the same α or thickness, exactly:
    // the image is the constant material's, bit for bit (a rough metal,
    // a rough oxide on titanium with Turquin's compensation, a soap film)
    let (_dir, png) = ramp("scalar-one-value");
    let map = |ends: &str| format!("{{ type = \"image\", path = \"{png}\", {ends} }}");
    let cases = [
        (
            "type = \"conductor\"\nmetal = \"Au\"\nroughness = 0.3".to_string(),
            format!("type = \"conductor\"\nmetal = \"Au\"\nroughness = {}", map("black = 0.3, white = 0.3")),
        ),
        (
            "type = \"coated\"\nbase = { type = \"conductor\", metal = \"Ti\" }\nroughness = 0.2\n\
             multiple_scattering = true\nlayers = [{ ior = 2.4, thickness = 60 }]"
                .to_string(),
            format!(
                "type = \"coated\"\nbase = {{ type = \"conductor\", metal = \"Ti\" }}\nroughness = {}\n\
                 multiple_scattering = true\nlayers = [{{ ior = 2.4, thickness = {} }}]",
                map("black = 0.2, white = 0.2"),
                map("black_nm = 60, white_nm = 60"),
            ),
        ),
        (
            "type = \"soap_film\"\nthickness = 500".to_string(),
            format!("type = \"soap_film\"\nthickness = {}", map("black_nm = 500, white_nm = 500")),
        ),
    ];
    for (constant, mapped) in cases {
        let a = common::render_rgb(&sphere_scene(&constant, 4));
        let b = common::render_rgb(&sphere_scene(&mapped, 4));
        assert!(a == b, "{mapped}");
    }
}

#[test]
fn a_roughness_map_keeps_a_compensated_furnaces_light() {
    // A white metal (η = 0.01, k = 1000: R > 0.9999) whose α runs from 0 to
    // 1 across the sphere's u keeps all of a white furnace's light with
    // Turquin's compensation looked up at each hit's α (tables good to 1 %,
    // multiple_scattering/tests.rs; 600-odd pixels × 128 samples: standard
    // error under 0.3 %; bound 1.5 %, as for constant α in
    // tests/rough_surfaces.rs). Uncompensated, the rough half loses light
    let (_dir, png) = ramp("scalar-furnace");
    let metal = |compensate: bool| {
        format!(
            "type = \"conductor\"\neta = 0.01\nk = 1000.0\nmultiple_scattering = {compensate}\n\
             roughness = {{ type = \"image\", path = \"{png}\" }}"
        )
    };
    let y = common::mean_y_on_unit_sphere(&sphere_scene(&metal(true), 128));
    assert!((y - 1.0).abs() < 0.015, "compensated: {y}");
    let lossy = common::mean_y_on_unit_sphere(&sphere_scene(&metal(false), 128));
    eprintln!("white furnace, α map 0 to 1: {y} compensated, {lossy} not");
    assert!(lossy < 0.97, "uncompensated: {lossy}");
}

/// A diffuse material with the map keys `maps` on line 14.
fn mapped(maps: &str) -> String {
    format!("type = \"diffuse\"\n{maps}")
}

#[test]
fn a_normal_map_names_its_missing_or_colourless_image() {
    let dir = folder(
        "normal-missing",
        &mapped("normal_map = { path = \"gone.png\" }"),
    );
    scene_error(
        &render(&dir),
        "14:23",
        "materials.m.normal_map.path",
        &["gone.png: no such image file"],
    );
    let dir = folder(
        "normal-grey",
        &mapped("normal_map = { path = \"grey.png\" }"),
    );
    scene_error(
        &render(&dir),
        "14:23",
        "materials.m.normal_map.path",
        &["grey.png: a grey image; a normal map needs red, green and blue channels (x, y, z)"],
    );
    let dir = folder(
        "normal-key",
        &mapped("normal_map = { path = \"rgb.exr\", strength = 2 }"),
    );
    scene_error(
        &render(&dir),
        "14:34",
        "materials.m.normal_map.strength",
        &["unknown key `strength`, expected one of `path`, `uv_scale`"],
    );
}

#[test]
fn a_bump_map_needs_a_positive_height() {
    let dir = folder(
        "bump-no-height",
        &mapped("bump_map = { path = \"grey.png\" }"),
    );
    scene_error(
        &render(&dir),
        "14:12",
        "materials.m.bump_map",
        &["missing key `height_m`"],
    );
    let dir = folder(
        "bump-zero",
        &mapped("bump_map = { path = \"grey.png\", height_m = 0 }"),
    );
    scene_error(
        &render(&dir),
        "14:44",
        "materials.m.bump_map.height_m",
        &["must be a height > 0 m (what white stands for), got 0"],
    );
}

#[test]
fn a_material_takes_one_map_and_only_on_the_outside() {
    let both = "normal_map = { path = \"rgb.exr\" }\n\
                bump_map = { path = \"grey.png\", height_m = 0.01 }";
    let dir = folder("maps-both", &mapped(both));
    scene_error(
        &render(&dir),
        "15:12",
        "materials.m.bump_map",
        &["a material takes a normal_map or a bump_map, not both"],
    );
    let nested = "type = \"coated\"\n\
                  base = { type = \"conductor\", metal = \"Ti\", normal_map = { path = \"rgb.exr\" } }\n\
                  layers = [{ ior = 2.0, thickness = 100 }]";
    let dir = folder("maps-nested", nested);
    scene_error(
        &render(&dir),
        "14:57",
        "materials.m.base.normal_map",
        &["a material inside another takes no normal or bump map: give it to the outer material"],
    );
}
