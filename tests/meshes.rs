//! Mesh files: the same mesh read from OBJ and from binary PLY renders the
//! same image (to within the OBJ's six-decimal rounding).

use newton::geometry::bumpy_sphere::BumpySphere;
use newton::integrator::render;
use newton::scene::load_scene;
use std::path::PathBuf;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("newton-meshes-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn obj_and_ply_files_of_one_mesh_render_the_same_image() {
    let dir = scratch("obj-ply");
    let mesh = BumpySphere::new(24);
    std::fs::write(dir.join("m.obj"), mesh.to_obj("test mesh")).unwrap();
    std::fs::write(dir.join("m.ply"), mesh.to_ply("test mesh")).unwrap();
    let scene_for = |file: &str| {
        let toml = format!(
            r#"# a bumpy sphere under a point light
[render]
width = 48
height = 36
spp = 2
max_depth = 0
[camera]
type = "perspective"
position = [0.0, 0.8, 3.0]
look_at = [0.0, 0.0, 0.0]
fov_deg = 45.0
[materials.grey]
type = "diffuse"
reflectance = 0.7
[[lights]]
type = "point"
position = [3.0, 4.0, 4.0]
spectrum = 10.0
[[objects]]
shape = {{ type = "{}", path = "{file}" }}
material = "grey"
"#,
            if file.ends_with(".ply") { "ply" } else { "obj" }
        );
        let path = dir.join(format!("{file}.toml"));
        std::fs::write(&path, toml).unwrap();
        load_scene(&path).unwrap()
    };
    let (obj, stats) = render(&scene_for("m.obj"), &|_| {}).unwrap();
    let (ply, _) = render(&scene_for("m.ply"), &|_| {}).unwrap();
    // The sphere fills part of the view: some pixels are lit
    assert!(obj.to_xyz().iter().any(|c| c.y > 0.01));
    assert!(stats.rays > 0);
    // The OBJ's six decimals round the coordinates; the PLY keeps f32.
    // tobj re-indexes vertices, so compare the images, not the meshes: the
    // rounding is far below a pixel, and the images agree to 1e-3
    let (a, b) = (obj.to_xyz(), ply.to_xyz());
    let worst = a
        .iter()
        .zip(&b)
        .map(|(p, q)| (*p - *q).abs().max_element())
        .fold(0.0, f64::max);
    assert!(worst < 1e-3, "largest difference {worst}");
    std::fs::remove_dir_all(&dir).ok();
}
