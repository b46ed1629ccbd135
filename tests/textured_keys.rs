//! Image textures on every colour key (scene-format.md §6.1): a picture as
//! a `mirror`'s reflectance and as a `phong` surface's specular, mirror and
//! transmission colours, looked up at the hit and filtered by its footprint.
//!
//! Each render is compared with the render of the same scene whose key is
//! the constant colour of the texel the pixel sees: every pixel's random
//! numbers depend only on its index, so the two take the same rays at the
//! same wavelengths, and where the lookup is right they differ only by the
//! f32 rounding of the texture's bilinear weights.

mod common;

use glam::DVec3;
use newton::scene::{parse_scene, Scene};
use std::path::{Path, PathBuf};

/// A diffuse wall 1 m behind the sheets and cards of these tests, lit by
/// the lights each test adds.
const WALL: &str = r#"
[materials.wall]
type = "diffuse"
reflectance = 0.7

[[objects]]
shape = { type = "mesh", positions = [[-3.0, -3.0, -1.0], [3.0, -3.0, -1.0], [3.0, 3.0, -1.0], [-3.0, 3.0, -1.0]], indices = [0, 1, 2, 0, 2, 3] }
material = "wall"
"#;

/// Linear sRGB of the two texture colours: left (u < ½) and right.
const LEFT: [f32; 3] = [0.8, 0.25, 0.1];
const RIGHT: [f32; 3] = [0.1, 0.45, 0.9];

/// Pixels across the card's middle 1.8 m.
const PIXELS: u32 = 32;

/// A folder of its own for a test's pictures.
fn folder(tag: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("newton-keys-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Writes `halves.exr`: 8 × 1 texels, the left four `LEFT`, the right four
/// `RIGHT`, exact f32 values (linear, as `rgb` keys are).
fn halves_exr(dir: &Path) {
    exr::prelude::write_rgb_file(dir.join("halves.exr"), 8, 1, |x, _| {
        let c = if x < 4 { LEFT } else { RIGHT };
        (c[0], c[1], c[2])
    })
    .unwrap();
}

/// Writes `checks.exr`: 256 × 256 single-texel checks, grey 0.1 and 0.7.
fn checks_exr(dir: &Path) {
    exr::prelude::write_rgb_file(dir.join("checks.exr"), 256, 256, |x, y| {
        let v = if (x + y) % 2 == 0 { 0.1f32 } else { 0.7 };
        (v, v, v)
    })
    .unwrap();
}

/// `rgb` as a scene's constant reflectance.
fn rgb(c: [f32; 3]) -> String {
    format!("{{ type = \"rgb\", rgb = [{}, {}, {}] }}", c[0], c[1], c[2])
}

/// What a card scene holds besides its material: keys added to its
/// `[render]` table, and tables after its objects.
#[derive(Clone, Copy, Default)]
struct Setup<'a> {
    render: &'a str,
    extra: &'a str,
}

/// A 2 m × 2 m card in z = 0 facing the camera at 8 m on +z, its middle
/// 1.8 m across `pixels` × `pixels` of a 1-spp render (one box-filtered
/// sample inside each pixel), its (u, v) those of [0, 1]² from the lower
/// left corner. It is made of `material` (the body of its table), under a
/// uniform D65 background (Y = 1).
fn card(material: &str, pixels: u32, setup: Setup) -> String {
    let fov = 2.0 * (0.9f64 / 8.0).atan().to_degrees();
    let Setup { render, extra } = setup;
    format!(
        r#"
[render]
width = {pixels}
height = {pixels}
spp = 1
filter = {{ type = "box", radius_px = 0.5 }}
{render}

[camera]
type = "perspective"
position = [0.0, 0.0, 8.0]
look_at = [0.0, 0.0, 0.0]
fov_deg = {fov}

[background]
spectrum = {{ type = "named", name = "D65" }}

[materials.card]
{material}

[[objects]]
shape = {{ type = "mesh", positions = [[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [1.0, 1.0, 0.0], [-1.0, 1.0, 0.0]], indices = [0, 1, 2, 0, 2, 3], uvs = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] }}
material = "card"
{extra}
"#
    )
}

/// The scene of `text`, its files in `dir`.
fn scene(text: &str, dir: &Path) -> Scene {
    parse_scene(text, "card.toml", dir).unwrap_or_else(|e| panic!("{e}"))
}

/// The linear sRGB pixels of `text`'s render.
fn render(text: &str, dir: &Path) -> Vec<DVec3> {
    common::render_rgb(&scene(text, dir))
}

/// Which texture half pixel column `col` of `pixels` sees, well inside it
/// (true for the left): the 8 texels blend bilinearly only between the
/// texel centres u = 3/8 and 5/8 (x = ±0.25 m), which a sample may miss by
/// half a pixel.
fn half(col: u32, pixels: u32) -> Option<bool> {
    let x = -0.9 + 1.8 * (col as f64 + 0.5) / pixels as f64;
    match x {
        x if x < -0.35 => Some(true),
        x if x > 0.35 => Some(false),
        _ => None,
    }
}

/// Renders the card with one key an image of two halves (`material` makes
/// the table from the key's value), then with the key each half's constant
/// colour, and checks every pixel of each half against the constant render
/// of its colour: 1e-5 relative, the f32 rounding of four bilinear weights
/// that sum to 1 (a few ulps, 1e-7) with room; a lookup at the wrong texel
/// or a key that ignores its picture misses by 0.02 or more, which the
/// halves' own difference is checked to exceed. Returns each half's mean.
fn halves_match_constants(
    tag: &str,
    material: impl Fn(&str) -> String,
    setup: Setup,
) -> [DVec3; 2] {
    let dir = folder(tag);
    halves_exr(&dir);
    let image = r#"{ type = "image", path = "halves.exr", wrap = "clamp" }"#;
    let textured = render(&card(&material(image), PIXELS, setup), &dir);
    let left = render(&card(&material(&rgb(LEFT)), PIXELS, setup), &dir);
    let right = render(&card(&material(&rgb(RIGHT)), PIXELS, setup), &dir);
    let mut sums = [DVec3::ZERO; 2];
    let mut counts = [0usize; 2];
    for (i, t) in textured.iter().enumerate() {
        let Some(is_left) = half(i as u32 % PIXELS, PIXELS) else {
            continue;
        };
        let (expected, other) = if is_left {
            (left[i], right[i])
        } else {
            (right[i], left[i])
        };
        let off = (*t - expected).abs().max_element();
        assert!(
            off <= 1e-5 * expected.abs().max_element() + 1e-9,
            "{}: pixel {i}: {t} against {expected}",
            material(image)
        );
        assert!(
            (expected - other).abs().max_element() > 0.02,
            "pixel {i}: the halves render alike, {expected} and {other}"
        );
        sums[!is_left as usize] += *t;
        counts[!is_left as usize] += 1;
    }
    assert!(counts.iter().all(|&n| n > 300), "{counts:?}");
    [sums[0] / counts[0] as f64, sums[1] / counts[1] as f64]
}

/// Checks that each half's mean is the background's radiance times its
/// colour: under a D65 background of Y = 1 (linear sRGB (1, 1, 1)), ρ·L
/// renders as the texel's own linear sRGB (its spectrum's colour under D65
/// is the texel's to 1e-5). Bound 0.02 per channel: the wavelength noise
/// of one sample of four wavelengths per pixel, over ~450 pixels; a key
/// that ignores its picture (ρ = 1) renders (1, 1, 1), off by 0.2 or more.
fn means_are_rho_times_l(means: [DVec3; 2], what: &str) {
    for (mean, c) in means.iter().zip([LEFT, RIGHT]) {
        let expected = DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64);
        let off = (*mean - expected).abs().max_element();
        eprintln!("{what}: {mean:.4} against ρ·L = {expected:.4}");
        assert!(off < 0.02, "{what}: {mean:.4} against ρ·L = {expected:.4}");
    }
}

#[test]
fn a_mirror_of_two_colours_reflects_the_background_as_each() {
    // The camera rays meet the mirror head-on and leave to the background:
    // each pixel is ρ(u, v)·L, in the Whitted tree and the path tracer
    for render in ["integrator = \"whitted\"", "integrator = \"path\""] {
        let material = |colour: &str| format!("type = \"mirror\"\nreflectance = {colour}");
        let setup = Setup { render, extra: "" };
        let means = halves_match_constants("mirror", material, setup);
        means_are_rho_times_l(means, render);
    }
}

#[test]
fn phong_mirror_and_transmission_colours_take_a_picture() {
    // k_r ρ_r L(reflected) with nothing else (kd = 0), then k_t ρ_t
    // L(transmitted) through a sheet (no ior): ρ·L again
    for (key, k) in [("mirror", "kr"), ("transmission", "kt")] {
        let material =
            |colour: &str| format!("type = \"phong\"\nkd = 0.0\n{k} = 1.0\n{key} = {colour}");
        let means = halves_match_constants(key, material, Setup::default());
        means_are_rho_times_l(means, key);
    }
}

#[test]
fn a_phong_highlight_takes_its_colour_from_a_picture() {
    // k_s ρ_s (n+2)/(2π) cosⁿα under a point light beside the camera: a
    // broad lobe (n = 1) so that every pixel of both halves is lit; each
    // pixel is the constant specular of its texel's colour
    let material = |colour: &str| {
        format!("type = \"phong\"\nkd = 0.0\nks = 1.0\nshininess = 1.0\nspecular = {colour}")
    };
    let light = "[[lights]]\ntype = \"point\"\nposition = [0.5, 0.5, 6.0]\n\
                 spectrum = { type = \"named\", name = \"D65\", scale = 40.0 }";
    let setup = Setup {
        render: "",
        extra: light,
    };
    let [left, right] = halves_match_constants("specular", material, setup);
    assert!(left.x > right.x && right.z > left.z, "{left} {right}");
}

#[test]
fn a_shadow_through_a_sheet_of_two_colours_takes_each() {
    // A clear sheet (kt = 1, no ior) of two colours before a grey wall lit
    // by a point light behind the camera: a pixel sees the wall through
    // the sheet at ρ_t(u, v), lit through it by a shadow ray that crosses
    // it at 0.94 × the camera ray's x (|x| > 0.33 m, still inside the same
    // half), so each pixel is its half's constant-colour render, ρ_t² of
    // that colour; a shadow ray reading the sheet elsewhere misses one half
    let material =
        |colour: &str| format!("type = \"phong\"\nkd = 0.0\nkt = 1.0\ntransmission = {colour}");
    let extra = &format!(
        "{WALL}{}",
        r#"
[[lights]]
type = "point"
position = [0.0, 0.0, 5.0]
spectrum = { type = "named", name = "D65", scale = 30.0 }
"#
    );
    let setup = Setup { render: "", extra };
    let [left, right] = halves_match_constants("shadow", material, setup);
    assert!(left.x > right.x && right.z > left.z, "{left} {right}");
}

/// The reflectance each pixel's one sample saw through the card of
/// `material(colour)`: its G over the G of the same sample with `colour`
/// white (the same ray and wavelengths), so the wavelength noise cancels.
fn seen(material: &impl Fn(&str) -> String, colour: &str, dir: &Path) -> Vec<f64> {
    let pixels = 28;
    common::seen_reflectance(
        &card(&material(colour), pixels, Setup::default()),
        &card(&material("1.0"), pixels, Setup::default()),
        dir,
    )
}

#[test]
fn a_minified_picture_on_the_mirror_and_transmitted_rays_reads_its_mean() {
    // 256 single-texel checks of 0.1 and 0.7 on 2 m, 1.8 m of them across
    // 28 pixels: the footprint, which reaches the rays' weights in
    // `Interface`, reads MIP level 4.04, where every texel is the mean 0.4
    // (f32 sums and the sigmoid of a grey: 1e-5; tests/textures.rs makes
    // the same card diffuse). Without the footprint the finest level is
    // read: each pixel sees the checks bilinearly at its one point, 0.1 to
    // 0.7, and most miss 0.4 by far more
    let dir = folder("minified");
    checks_exr(&dir);
    let image = r#"{ type = "image", path = "checks.exr" }"#;
    for (kind, weights, key) in [
        ("mirror", "", "reflectance"),
        ("phong", "kd = 0.0\nkr = 1.0", "mirror"),
        ("phong", "kd = 0.0\nkt = 1.0", "transmission"),
    ] {
        let material = |c: &str| format!("type = \"{kind}\"\n{weights}\n{key} = {c}");
        let r = seen(&material, image, &dir);
        let far = r.iter().map(|r| (r - 0.4).abs()).fold(0.0, f64::max);
        assert!(far < 1e-5, "{kind}.{key}: {far} from 0.4 at worst");
    }
}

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
fn a_one_colour_picture_on_every_key_renders_as_its_constant_colour() {
    // A phong sheet with every term on (ambient, diffuse, highlight, mirror
    // and transmitted rays) in front of a grey wall, lit by a point light
    // whose shadow rays cross the sheet (its k_t ρ_t tints the wall), each
    // of its four colours a 2 × 2 PNG of one sRGB colour, against the same
    // scene with the colour's decoded value as `rgb` constants. Both are
    // fitted exactly, from inputs a rounding apart (the PNG's decoding in
    // f32 and this test's in f64), so the renders agree to the fit's 1e-5
    // per pixel, relative; a key reading its picture wrongly (a missing
    // lookup is ρ = 1) is 10 % off or more
    const TEXEL: [u8; 3] = [200, 120, 40];
    let dir = folder("one-colour");
    image::RgbImage::from_pixel(2, 2, image::Rgb(TEXEL))
        .save(dir.join("one.png"))
        .unwrap();
    let decoded = TEXEL.map(|v| srgb_decode(v) as f32);
    let material = |c: &str| {
        format!(
            "type = \"phong\"\nka = 0.2\nkd = 0.5\nks = 0.3\nkr = 0.2\nkt = 0.4\n\
             shininess = 4.0\ndiffuse = {c}\nspecular = {c}\nmirror = {c}\ntransmission = {c}"
        )
    };
    let extra = &format!(
        "{WALL}{}",
        r#"
[[lights]]
type = "point"
position = [0.3, 0.2, 5.0]
spectrum = { type = "named", name = "D65", scale = 30.0 }

[[lights]]
type = "ambient"
spectrum = { type = "named", name = "D65", scale = 0.2 }
"#
    );
    let setup = Setup {
        render: "[render.whitted]\nambient = \"always\"",
        extra,
    };
    let image = r#"{ type = "image", path = "one.png" }"#;
    let textured = render(&card(&material(image), PIXELS, setup), &dir);
    let constant = render(&card(&material(&rgb(decoded)), PIXELS, setup), &dir);
    let mut lit = 0;
    for (i, (t, c)) in textured.iter().zip(&constant).enumerate() {
        let off = (*t - *c).abs().max_element();
        assert!(
            off <= 1e-5 * c.abs().max_element() + 1e-7,
            "pixel {i}: {t} against {c}"
        );
        lit += (c.max_element() > 0.05) as usize;
    }
    assert!(
        lit == textured.len(),
        "{lit} of {} pixels lit",
        textured.len()
    );
}

#[test]
fn every_colour_key_with_a_picture_asks_for_surface_coordinates() {
    // `uses_uv` decides whether a hit computes (u, v) and its footprint: a
    // picture on any key needs them, constant keys do not
    let dir = folder("uses-uv");
    halves_exr(&dir);
    let image = r#"{ type = "image", path = "halves.exr" }"#;
    for (table, textured) in [
        ("type = \"mirror\"", "reflectance"),
        ("type = \"phong\"", "diffuse"),
        ("type = \"phong\"", "specular"),
        ("type = \"phong\"", "mirror"),
        ("type = \"phong\"", "transmission"),
    ] {
        let plain = scene(&card(table, 4, Setup::default()), &dir);
        assert!(!plain.materials[0].uses_uv(), "{table}");
        let with = format!("{table}\n{textured} = {image}");
        let s = scene(&card(&with, 4, Setup::default()), &dir);
        assert!(s.materials[0].uses_uv(), "{with}");
    }
}

/// The error of the scene whose card is made of `material`.
fn error(material: &str, dir: &Path) -> String {
    match parse_scene(&card(material, 4, Setup::default()), "card.toml", dir) {
        Ok(_) => panic!("{material}: built"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn a_checker_beside_a_picture_is_refused_on_the_diffuse_colour_only() {
    let dir = folder("checker");
    halves_exr(&dir);
    let image = r#"{ type = "image", path = "halves.exr" }"#;
    let checker = "checker = { size = 0.5, reflectance = 0.1 }";
    let e = error(
        &format!("type = \"phong\"\ndiffuse = {image}\n{checker}"),
        &dir,
    );
    assert!(
        e.contains("materials.card.checker")
            && e.contains("a checker cannot be combined with an image texture as `diffuse`"),
        "{e}"
    );
    // The checker is the diffuse colour's: a picture as the highlight's
    // colour leaves it be
    let both = format!("type = \"phong\"\nspecular = {image}\n{checker}");
    let s = scene(&card(&both, 4, Setup::default()), &dir);
    assert!(s.materials[0].uses_uv());
    // A checker's own colour is no colour key
    let e = error(
        &format!("type = \"diffuse\"\nchecker = {{ reflectance = {image} }}"),
        &dir,
    );
    assert!(
        e.contains("materials.card.checker.reflectance.type")
            && e.contains("an image texture is taken only as a material's colour"),
        "{e}"
    );
}

#[test]
fn a_bad_picture_on_any_key_names_the_key_and_the_file() {
    let dir = folder("bad");
    std::fs::write(dir.join("shine.jpg"), b"jpeg").unwrap();
    for (material, key, why) in [
        (
            "type = \"mirror\"\nreflectance = { type = \"image\", path = \"tarnish.png\" }",
            "materials.card.reflectance.path",
            "tarnish.png: no such image file",
        ),
        (
            "type = \"phong\"\nspecular = { type = \"image\", path = \"shine.jpg\" }",
            "materials.card.specular.path",
            "valid: .png (sRGB) or .exr (linear)",
        ),
        (
            "type = \"phong\"\ntransmission = { type = \"image\", path = \"gel.exr\" }",
            "materials.card.transmission.path",
            "gel.exr: no such image file",
        ),
    ] {
        let e = error(material, &dir);
        assert!(e.contains(key) && e.contains(why), "{e}");
    }
}
