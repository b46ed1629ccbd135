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
        let (leaving, hit) = curved::intersect(&scene, air, &ray);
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
