//! Image textures through a render: the ColorChecker chart of
//! scenes/colorchecker.toml, lit by D65 alone, comes out as the picture;
//! a texture lies on every shape with texture coordinates; MIP maps keep a
//! minified texture from aliasing.

mod common;

use glam::DVec3;
use newton::scene::parse_scene;
use std::path::Path;

/// IEC 61966-2-1's sRGB decoding of an 8-bit value.
fn srgb_decode(v: u8) -> f64 {
    let c = v as f64 / 255.0;
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

#[test]
fn a_chart_under_d65_renders_as_its_picture() {
    // The card's only light is the ambient D65 times the texture's
    // reflectance, so each patch's linear sRGB is that of its texel's
    // Jakob–Hanika spectrum under D65: the texel's own colour (each of the
    // chart's few colours is fitted exactly), to within the noise of 9
    // pixels × 64 samples of four wavelengths: measured at most 0.0020
    // (0.0024 when the table alone fitted them). Bound: 0.005 +
    // 1 % of the value, per channel; a picture read upside down, mirrored
    // or left sRGB-encoded misses by 0.1 or more
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let text = std::fs::read_to_string(dir.join("colorchecker.toml"))
        .unwrap()
        .replace("width = 480", "width = 120")
        .replace("height = 320", "height = 80")
        .replace("spp = 16", "spp = 64");
    let scene = parse_scene(&text, "colorchecker.toml", &dir).unwrap();
    let rgb = common::render_rgb(&scene);
    let chart = image::open(dir.join("textures/colorchecker.png"))
        .unwrap()
        .to_rgb8();
    let (w, h) = (120usize, 80usize);
    // The pinhole's focal length in pixels, for a vertical field of 31°
    let f = (h as f64 / 2.0) / (31f64.to_radians() / 2.0).tan();
    for row in 0..4 {
        for col in 0..6 {
            // The patch's centre: texel (40 col + 20, 40 row + 20) of the
            // 240 × 160 picture; on the card, 3 m × 2 m at 4 m
            let texel = chart.get_pixel(40 * col + 20, 40 * row + 20).0;
            let expected = DVec3::new(
                srgb_decode(texel[0]),
                srgb_decode(texel[1]),
                srgb_decode(texel[2]),
            );
            let x = -1.5 + 3.0 * (40.0 * col as f64 + 20.0) / 240.0;
            let y = 1.0 - 2.0 * (40.0 * row as f64 + 20.0) / 160.0;
            let (px, py) = (w as f64 / 2.0 + f * x / 4.0, h as f64 / 2.0 - f * y / 4.0);
            let (px, py) = (px as usize, py as usize);
            let mean = common::mean_3x3(&rgb, w, (px, py));
            let off = (mean - expected).abs();
            let bound = DVec3::splat(0.005) + 0.01 * expected;
            assert!(
                off.cmplt(bound).all(),
                "patch {row},{col}: rendered {mean:.4} against the picture's {expected:.4}"
            );
        }
    }
}

/// A card 2 m × 2 m at 8 m, its middle 1.8 m across `pixels` × `pixels`
/// of a 1-spp render with a box filter of one pixel (each sample inside its
/// pixel), its diffuse colour `colour` lit by an ambient D65 alone.
fn card(colour: &str, pixels: u32) -> String {
    let card = "{ type = \"mesh\", positions = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], \
                [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]], indices = [0, 1, 2, 0, 2, 3], \
                uvs = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] }";
    ambient_lit(card, colour, pixels)
}

/// The shape `shape` (TOML) seen from 8 m on +z across 1.8 m in `pixels` ×
/// `pixels` at 1 spp (box filter of one pixel), its Phong colour `colour`
/// lit by an ambient D65 alone (k_a = 1, k_d = 0): each pixel is ρ times
/// D65, with no other light and no randomness but the wavelengths.
fn ambient_lit(shape: &str, colour: &str, pixels: u32) -> String {
    let fov = 2.0 * (0.9f64 / 8.0).atan().to_degrees();
    format!(
        r#"
[render]
width = {pixels}
height = {pixels}
spp = 1
filter = {{ type = "box", radius_px = 0.5 }}

[camera]
type = "perspective"
position = [0.0, 0.0, 8.0]
look_at = [0.0, 0.0, 0.0]
fov_deg = {fov}

[background]
spectrum = 0.0

[materials.card]
type = "phong"
ka = 1.0
kd = 0.0
{colour}

[[lights]]
type = "ambient"
spectrum = {{ type = "named", name = "D65" }}

[[objects]]
shape = {shape}
material = "card"
"#
    )
}

/// Writes a 256 × 256 OpenEXR checkerboard of single texels, linear 0.1
/// and 0.7 (mean 0.4), into a folder of its own.
fn checkerboard_exr(tag: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("newton-mip-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    exr::prelude::write_rgb_file(dir.join("checks.exr"), 256, 256, |x, y| {
        let v = if (x + y) % 2 == 0 { 0.1f32 } else { 0.7 };
        (v, v, v)
    })
    .unwrap();
    dir
}

/// The reflectance each pixel's one sample saw: its G over the G of the
/// same sample on a white card (the same ray and wavelengths: each pixel's
/// random numbers depend only on its index), so the wavelength noise of a
/// single sample cancels.
fn seen(colour: &str, pixels: u32, dir: &Path) -> Vec<f64> {
    common::seen_reflectance(&card(colour, pixels), &card("diffuse = 1.0", pixels), dir)
}

#[test]
fn a_minified_checkerboard_renders_as_its_mean_where_a_point_sampled_one_aliases() {
    // 256 single-texel checks on 2 m, 1.8 m of them across 28 pixels, at 1
    // sample per pixel: the footprint is 2 × 8.2 texels wide (pbrt-v4's
    // width), so the MIP pyramid reads level 4.04,
    // where every texel is the mean 0.4: each pixel sees 0.4 (f32 sums and
    // the sigmoid of a constant: 1e-5). The same checks drawn by the
    // procedural `checker`, which takes one point per ray, alias: pixels
    // see 0.1 or 0.7, whatever check their sample hit
    let dir = checkerboard_exr("minified");
    let textured = seen(
        r#"diffuse = { type = "image", path = "checks.exr" }"#,
        28,
        &dir,
    );
    let far = textured.iter().map(|r| (r - 0.4).abs()).fold(0.0, f64::max);
    assert!(far < 1e-5, "MIP-mapped: {far} from 0.4 at worst");
    let checker = "diffuse = 0.1\nchecker = { size = 0.00390625, reflectance = 0.7 }";
    let point_sampled = seen(checker, 28, &dir);
    let near = point_sampled
        .iter()
        .map(|r| (r - 0.4).abs())
        .fold(1.0, f64::min);
    assert!(near > 0.29, "point-sampled: a pixel {near} from 0.4");
}

#[test]
fn a_magnified_checkerboard_keeps_its_texels() {
    // Up close, 28.8 texels across 256 pixels (8.9 pixels a texel): the
    // footprint is under a texel, level 0, the picture's own texels
    // blended bilinearly between their centres, so the checks stay sharp:
    // pixels near texel centres see 0.1 and 0.7 (within the ±1/18 of a
    // texel their sample strays: 0.04), and all of them lie between
    let dir = checkerboard_exr("magnified");
    let colour = r#"diffuse = { type = "image", path = "checks.exr", uv_scale = [0.125, 0.125] }"#;
    let r = seen(colour, 256, &dir);
    let (low, high) = r
        .iter()
        .fold((1.0f64, 0.0f64), |(l, h), &v| (l.min(v), h.max(v)));
    assert!(low > 0.1 - 1e-5 && high < 0.7 + 1e-5, "{low} … {high}");
    assert!(low < 0.15 && high > 0.65, "blurred: {low} … {high}");
}

#[test]
fn a_texture_lies_on_every_shape_with_texture_coordinates() {
    // Four texels 0.2, 0.2, 0.8, 0.8 repeating along u: between the
    // centres of equal texels (a quarter of each period) the picture is
    // exactly 0.2 or 0.8, elsewhere a blend. On each shape the pixels see
    // only values in [0.2, 0.8], and a tenth at least see each end (the fit
    // of a grey and the wavelengths' weights: 1e-3)
    let dir = std::env::temp_dir().join(format!("newton-shapes-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    exr::prelude::write_rgb_file(dir.join("bands.exr"), 4, 1, |x, _| {
        let v = if x < 2 { 0.2f32 } else { 0.8 };
        (v, v, v)
    })
    .unwrap();
    let quad = "{ type = \"mesh\", positions = [[-0.9, -0.9, 0.0], [0.9, -0.9, 0.0], \
                [0.9, 0.9, 0.0], [-0.9, 0.9, 0.0]], indices = [0, 1, 2, 0, 2, 3], \
                uvs = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] }";
    let shapes = [
        (
            "sphere",
            "{ type = \"sphere\", center = [0, 0, 0], radius = 0.85 }",
            "[4, 1]",
        ),
        (
            "plane",
            "{ type = \"plane\", point = [0, 0, 0], normal = [0, 0, 1] }",
            "[1, 1]",
        ),
        (
            "box",
            "{ type = \"box\", min = [-0.8, -0.8, -0.8], max = [0.8, 0.8, 0.8] }",
            "[1, 1]",
        ),
        ("mesh", quad, "[1, 1]"),
    ];
    for (name, shape, scale) in shapes {
        let colour =
            format!("diffuse = {{ type = \"image\", path = \"bands.exr\", uv_scale = {scale} }}");
        let seen: Vec<f64> = common::seen_reflectance(
            &ambient_lit(shape, &colour, 48),
            &ambient_lit(shape, "diffuse = 1.0", 48),
            &dir,
        )
        .into_iter()
        .filter(|r| r.is_finite())
        .collect();
        assert!(seen.len() > 500, "{name}: {} pixels on it", seen.len());
        assert!(seen.iter().all(|r| (0.199..=0.801).contains(r)), "{name}");
        let share = |v: f64| seen.iter().filter(|r| (*r - v).abs() < 1e-3).count() as f64;
        let n = seen.len() as f64;
        eprintln!(
            "{name}: {n} pixels, {} at 0.2, {} at 0.8",
            share(0.2),
            share(0.8)
        );
        assert!(
            share(0.2) > 0.1 * n && share(0.8) > 0.1 * n,
            "{name}: {} {}",
            share(0.2),
            share(0.8)
        );
    }
}
