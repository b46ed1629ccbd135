//! Renders of a `[black_hole]`: the shadow's size in the image, and the
//! disk's Doppler asymmetry with its switch.

mod common;

use common::{render_xyz, scene};
use newton::optics::schwarzschild::critical_impact_parameter;

/// A hole of r_s = 1 m seen from r0 = 1000 m against a uniform white
/// background, no disk, `size`² pixels with the shadow about 60 pixels in
/// radius.
fn shadow_scene(size: u32, fov_deg: f64) -> String {
    format!(
        r#"
[render]
width = {size}
height = {size}
spp = 4
filter = {{ type = "box", radius_px = 0.5 }}
[camera]
type = "perspective"
position = [0.0, 0.0, 1000.0]
look_at = [0.0, 0.0, 0.0]
fov_deg = {fov_deg}
[background]
type = "constant"
spectrum = 1.0
[black_hole]
schwarzschild_radius_m = 1.0
"#
    )
}

#[test]
fn the_shadow_has_the_critical_impact_parameter_as_its_radius() {
    // Seen from far away the shadow's edge is the ray with b = b_c =
    // (3√3/2) r_s = √27 GM/c² (Hartle, Gravity, §9.3); from a static
    // observer at r0 its angular radius is sin α = (b_c/r0) √(1 − r_s/r0)
    // (Synge 1966). In pixels (a cone about the view axis projects to a
    // circle of radius tan α on the image plane): R = tan α / (2 tan(fov/2)/H).
    // Measured from the image as the radius of a disc of the same area, the
    // area being Σ (1 − Y) over the pixels (edge pixels count in part):
    // within a pixel, as the issue asks (measured: 0.01 px off).
    let (size, r0) = (200u32, 1000.0f64);
    let b_c = critical_impact_parameter(1.0);
    let alpha = (b_c / r0 * (1.0 - 1.0 / r0).sqrt()).asin();
    let expected_px = 60.0;
    let half_fov = (alpha.tan() * size as f64 / (2.0 * expected_px)).atan();
    let s = scene(&shadow_scene(size, 2.0 * half_fov.to_degrees()));
    let xyz = render_xyz(&s);
    // Unclamped: the background's Y is 1 only on average over its
    // wavelength samples
    let area: f64 = xyz.iter().map(|p| 1.0 - p.y).sum();
    let radius_px = (area / std::f64::consts::PI).sqrt();
    assert!(
        (radius_px - expected_px).abs() < 1.0,
        "shadow radius {radius_px} px against {expected_px} px"
    );
    // And as an impact parameter, the measured radius is √27 GM/c² within
    // a pixel's worth of b
    let measured_alpha = (radius_px * 2.0 * half_fov.tan() / size as f64).atan();
    let b = r0 * measured_alpha.sin() / (1.0 - 1.0 / r0).sqrt();
    let b_per_px = b_c / expected_px;
    assert!((b - 27f64.sqrt() / 2.0).abs() < b_per_px, "b = {b} r_s");
}

/// A disk seen nearly edge-on from 60 r_s, without stars: `shifts` on or off.
fn disk_scene(shifts: bool) -> String {
    format!(
        r#"
[render]
width = 120
height = 40
spp = 32
[camera]
type = "perspective"
position = [0.0, 6.0, 60.0]
look_at = [0.0, 0.0, 0.0]
fov_deg = 12.0
[black_hole]
schwarzschild_radius_m = 1.0
shifts = {shifts}
[black_hole.disk]
outer_radius_m = 12.0
temperature_k = 8000.0
"#
    )
}

/// Luminance summed over the left and right halves of a render.
fn halves(toml: &str) -> (f64, f64) {
    let s = scene(toml);
    let width = s.settings.width as usize;
    let xyz = render_xyz(&s);
    let (mut left, mut right) = (0.0, 0.0);
    for (i, p) in xyz.iter().enumerate() {
        if i % width < width / 2 {
            left += p.y;
        } else {
            right += p.y;
        }
    }
    (left, right)
}

#[test]
fn the_approaching_side_is_brighter_and_the_switch_removes_it() {
    // Counter-clockwise about +y, seen from +z: the gas on the left comes
    // towards the camera. With the shifts its light is boosted by g⁴ or
    // more (g up to about 1.3 at this inclination); without them the
    // image is mirror-symmetric, so the halves agree to the noise of the
    // wavelength sampling (0.1 % measured at 32 spp; 1 % allowed)
    let (left, right) = halves(&disk_scene(true));
    assert!(
        left > 2.0 * right,
        "with shifts: left {left}, right {right}"
    );
    let (left, right) = halves(&disk_scene(false));
    assert!(
        (left / right - 1.0).abs() < 0.01,
        "without: left {left}, right {right}"
    );
}

#[test]
fn a_black_hole_scene_refuses_objects() {
    let toml = format!(
        "{}\n[materials.m]\ntype = \"diffuse\"\n[[objects]]\nshape = {{ type = \"sphere\", center = [0.0, 0.0, 0.0], radius = 1.0 }}\nmaterial = \"m\"\n",
        disk_scene(true)
    );
    let err = newton::scene::parse_scene(&toml, "bh.toml", std::path::Path::new("."))
        .err()
        .unwrap()
        .to_string();
    assert!(
        err.contains("objects") && err.contains("black_hole"),
        "{err}"
    );
}
