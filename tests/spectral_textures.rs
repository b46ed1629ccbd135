//! Spectral image textures through a render: the metameric pairs of
//! scenes/textures/metamers.exr (a spectral OpenEXR written by
//! colour-science) match under D65 and come apart under illuminant A, by
//! the colours colour-science computes for them (tests/fixtures/metamers.csv,
//! written by scenes/textures/make_metamers.py).

mod common;

use glam::DVec3;
use newton::scene::parse_scene;
use std::path::Path;

/// The card of the texture alone, lit only by an ambient light of the
/// named illuminant: each pixel is the texture's reflectance under it.
fn card_under(illuminant: &str) -> String {
    format!(
        r#"
[render]
width = 120
height = 80
spp = 64

[camera]
type = "perspective"
position = [0.0, 0.0, 4.0]
look_at = [0.0, 0.0, 0.0]
fov_deg = 31.0

[background]
spectrum = 0.0

[materials.card]
type = "phong"
ka = 1.0
kd = 0.0
diffuse = {{ type = "image", path = "textures/metamers.exr", wrap = "clamp" }}

[[lights]]
type = "ambient"
spectrum = {{ type = "named", name = "{illuminant}" }}

[[objects]]
shape = {{ type = "mesh", positions = [[-1.5, -1.0, 0.0], [1.5, -1.0, 0.0], [1.5, 1.0, 0.0], [-1.5, 1.0, 0.0]], indices = [0, 1, 2, 0, 2, 3], uvs = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]] }}
material = "card"
"#
    )
}

/// colour-science's linear sRGB of patch (row, column) under `illuminant`.
fn expected(row: usize, col: usize, illuminant: &str) -> DVec3 {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/metamers.csv");
    let text = std::fs::read_to_string(path).unwrap();
    let line = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .find(|l| l.starts_with(&format!("{row},{col},{illuminant},")))
        .unwrap();
    let v: Vec<f64> = line
        .split(',')
        .skip(6)
        .map(|x| x.parse().unwrap())
        .collect();
    DVec3::new(v[0], v[1], v[2])
}

/// The rendered linear sRGB of the six patches' centres (9 pixels each),
/// row by row from the top left.
fn rendered_patches(illuminant: &str) -> Vec<DVec3> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let scene = parse_scene(&card_under(illuminant), "card.toml", &dir).unwrap();
    let rgb = common::render_rgb(&scene);
    let (w, h) = (120usize, 80usize);
    // The pinhole's focal length in pixels, for a vertical field of 31°
    let f = (h as f64 / 2.0) / (31f64.to_radians() / 2.0).tan();
    let mut patches = Vec::new();
    for row in 0..2 {
        for col in 0..3 {
            // The patch's centre: texel (10 col + 5, 10 row + 5) of 30 × 20,
            // on a 3 m × 2 m card at 4 m
            let x = -1.5 + 3.0 * (10.0 * col as f64 + 5.0) / 30.0;
            let y = 1.0 - 2.0 * (10.0 * row as f64 + 5.0) / 20.0;
            let (px, py) = (w as f64 / 2.0 + f * x / 4.0, h as f64 / 2.0 - f * y / 4.0);
            let (px, py) = (px as usize, py as usize);
            let mean = common::mean_3x3(&rgb, w, (px, py));
            patches.push(mean);
        }
    }
    patches
}

#[test]
fn metamers_match_under_d65_and_part_under_a_as_colour_science_says() {
    // Each patch is its spectrum under the ambient light alone, so its
    // linear sRGB is colour-science's for that spectrum and illuminant, to
    // within the noise of 9 pixels × 64 samples of four wavelengths (the
    // ColorChecker test measures 0.0024 at most) and the texture's half
    // floats (2.4e-4 in reflectance): bound 0.005 + 1 % of the value. The
    // pairs' differences under A are 0.03 to 0.15 in a channel, far beyond
    // that bound, so a texture that went through RGB (one spectrum per
    // colour) would fail here
    for illuminant in ["D65", "A"] {
        let patches = rendered_patches(illuminant);
        for (k, got) in patches.iter().enumerate() {
            let want = expected(k / 3, k % 3, illuminant);
            let bound = DVec3::splat(0.005) + 0.01 * want;
            assert!(
                (*got - want).abs().cmplt(bound).all(),
                "{illuminant}, patch {k}: rendered {got:.4} against colour-science's {want:.4}"
            );
        }
        for col in 0..3 {
            let (top, bottom) = (patches[col], patches[col + 3]);
            let apart = (top - bottom).abs().max_element();
            let want_apart = (expected(0, col, illuminant) - expected(1, col, illuminant))
                .abs()
                .max_element();
            match illuminant {
                "D65" => assert!(apart < 0.01 && want_apart < 1e-5, "column {col}: {apart}"),
                _ => assert!(apart > 0.02 && want_apart > 0.03, "column {col}: {apart}"),
            }
        }
    }
}
