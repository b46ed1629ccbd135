//! Helpers shared by the render tests: build a scene from TOML, render it,
//! and compare pixel means with closed-form values within their Monte-Carlo
//! error.

#![allow(dead_code)] // each test file uses its own subset

pub mod test_dir;

use glam::DVec3;
use newton::film::Film;
use newton::integrator::{render, RenderStats};
use newton::scene::{parse_scene, Scene};
use newton::spectrum::{Observer, Spectrum};
use std::path::Path;

/// The scene of a TOML string (paths relative to the working directory).
pub fn scene(toml: &str) -> Scene {
    parse_scene(toml, "test.toml", Path::new(".")).unwrap_or_else(|e| panic!("{e}"))
}

pub fn render_film(scene: &Scene) -> (Film, RenderStats) {
    let (film, stats) = render(scene, &|_| {}).unwrap();
    assert_eq!(stats.non_finite, 0);
    (film, stats)
}

/// The film's per-pixel linear sRGB values.
pub fn film_rgb(film: &Film) -> Vec<DVec3> {
    film.to_linear_srgb()
        .into_iter()
        .map(|p| DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64))
        .collect()
}

/// Renders and returns the per-pixel linear sRGB values.
pub fn render_rgb(scene: &Scene) -> Vec<DVec3> {
    film_rgb(&render_film(scene).0)
}

/// Renders and returns the per-pixel CIE XYZ values (f64, all ≥ 0).
pub fn render_xyz(scene: &Scene) -> Vec<DVec3> {
    render_film(scene).0.to_xyz()
}

/// Asserts that the pixel mean is within 4 standard errors of `expected`, per
/// channel, and that the test is sharp (standard error < 0.5% of the value).
pub fn assert_mean(pixels: &[DVec3], expected: DVec3, what: &str) {
    let n = pixels.len() as f64;
    let mean = pixels.iter().copied().sum::<DVec3>() / n;
    let var = pixels
        .iter()
        .map(|p| (*p - mean) * (*p - mean))
        .sum::<DVec3>()
        / (n - 1.0);
    let se = (var / n).powf(0.5);
    eprintln!(
        "{what}: mean {mean:.6} expected {expected:.6} SE {:.1e} {:.1e} {:.1e}",
        se.x, se.y, se.z
    );
    for c in 0..3 {
        assert!(
            (mean[c] - expected[c]).abs() <= 4.0 * se[c] + 1e-6,
            "{what}: channel {c}: mean {} expected {} (SE {})",
            mean[c],
            expected[c],
            se[c]
        );
        assert!(
            se[c] < 5e-3 * expected[c].abs().max(1e-3),
            "{what}: SE {se}"
        );
    }
}

/// A white furnace: a unit sphere of the material body `material` (TOML
/// keys of `[materials.m]`) at the origin in a uniform background of
/// radiance 1, seen from 4 m on +z by the path tracer (depth 64, box
/// filter of one pixel): `size` × `size` pixels of `spp` samples.
pub fn furnace_toml(material: &str, size: u32, spp: u32) -> String {
    format!(
        r#"
        [render]
        width = {size}
        height = {size}
        spp = {spp}
        max_depth = 64
        integrator = "path"
        filter = {{ type = "box", radius_px = 0.5 }}
        [camera]
        type = "perspective"
        position = [0, 0, 4]
        look_at = [0, 0, 0]
        fov_deg = 35
        [background]
        spectrum = 1.0
        [materials.m]
        {material}
        [[objects]]
        shape = {{ type = "sphere", center = [0, 0, 0], radius = 1 }}
        material = "m"
        "#
    )
}

/// The reflectance each pixel saw in the scene `toml` (its files in `dir`):
/// its linear-sRGB G over the G of the same scene `white` with a white
/// colour in its place. The two draw the same rays and wavelengths (each
/// pixel's random numbers depend on its index alone), so the wavelength
/// noise cancels; NaN where neither scene sees anything.
pub fn seen_reflectance(toml: &str, white: &str, dir: &Path) -> Vec<f64> {
    let render = |toml: &str| {
        let scene = parse_scene(toml, "scene.toml", dir).unwrap_or_else(|e| panic!("{e}"));
        render_rgb(&scene)
    };
    let white = render(white);
    render(toml)
        .iter()
        .zip(&white)
        .map(|(c, w)| c.y / w.y)
        .collect()
}

/// The mean Y of the pixels whose ray meets the unit sphere at the origin
/// with room to spare (for the furnace scenes with the camera at 4 m on +z).
pub fn mean_y_on_unit_sphere(scene: &Scene) -> f64 {
    let xyz = render_xyz(scene);
    let (w, h) = (scene.settings.width, scene.settings.height);
    let (mut sum, mut n) = (0.0, 0);
    for y in 0..h {
        for x in 0..w {
            let r = scene
                .camera
                .generate_ray(x as f32 + 0.5, y as f32 + 0.5, w, h);
            let b = r.origin.dot(r.dir);
            if b * b - (r.origin.length_squared() - 1.0) > 0.1 {
                sum += xyz[(y * w + x) as usize].y;
                n += 1;
            }
        }
    }
    assert!(n > 100, "{n} pixels on the sphere");
    sum / n as f64
}

/// The mean of the 3 × 3 pixels of `rgb` (rows of `w`) centred on pixel
/// (`px`, `py`).
pub fn mean_3x3(rgb: &[DVec3], w: usize, (px, py): (usize, usize)) -> DVec3 {
    let mut mean = DVec3::ZERO;
    for dy in 0..3 {
        for dx in 0..3 {
            mean += rgb[(py + dy - 1) * w + px + dx - 1] / 9.0;
        }
    }
    mean
}

/// D65 (Y = 1).
pub fn d65() -> Spectrum {
    Spectrum::named_illuminant("D65").unwrap()
}

/// Linear sRGB of D65 (Y = 1): (1.000162, 0.999976, 0.999758), colour-science's
/// D65 white point being (0.3127270, 0.3290232).
pub fn d65_rgb() -> DVec3 {
    d65().to_linear_srgb(Observer::Cie1931)
}
