//! Wavefront OBJ loading, through the `tobj` crate.
//!
//! Faces are triangulated (fan) and re-indexed so that one index addresses a
//! position and its normal together (`tobj`'s `triangulate` and
//! `single_index` options); points and lines are dropped. All objects and
//! groups of the file are merged into one mesh. Texture coordinates (`vt`)
//! become the triangles' `uv` (a checkerboard follows them); materials
//! (`mtllib`, `usemtl`) are ignored: newton assigns materials in the scene
//! file, per mesh. OBJ faces are counter-clockwise seen from
//! the front, which is newton's triangle convention.

use std::fs::File;
use std::io::{BufRead, BufReader};
use std::path::Path;

use glam::{Vec2, Vec3};

use super::{GeometryError, IndexedMesh};

/// An indexed triangle mesh read from an OBJ file, in the file's own
/// coordinates. Its normals, if the file has `vn` records: an object
/// (`o`/`g`) whose face vertices do not all give a normal gets zero normals
/// for all its vertices, which makes its faces shade flat (`tobj` returns
/// such an object's normals without saying which vertices they belong to).
/// Its texture coordinates, if any object has `vt` records: the vertices of
/// objects without them get NaN, and their triangles report barycentrics.
pub type ObjMesh = IndexedMesh;

/// Reads the OBJ file at `path` into one triangle mesh.
///
/// Errors, each carrying `path`: [`GeometryError::ObjRead`] if the file
/// cannot be opened, [`GeometryError::ObjParse`] with `tobj`'s message if it
/// is not valid OBJ, [`GeometryError::ObjEmpty`] if it holds no face, and
/// [`GeometryError::MeshTooLarge`] past `u32::MAX` vertices.
pub fn load_obj(path: &Path) -> Result<ObjMesh, GeometryError> {
    let file = File::open(path).map_err(|e| GeometryError::ObjRead {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    read_obj(&mut BufReader::new(file), path)
}

/// Parses OBJ text from `reader`; `path` is only used in errors.
fn read_obj<R: BufRead>(reader: &mut R, path: &Path) -> Result<ObjMesh, GeometryError> {
    // tobj adds fields under its optional `merging` and `reordering`
    // features; the struct update keeps this compiling if any crate in the
    // build enables them (they default to off)
    #[allow(clippy::needless_update)]
    let options = tobj::LoadOptions {
        triangulate: true,
        single_index: true,
        ignore_points: true,
        ignore_lines: true,
        ..Default::default()
    };
    // Never open material libraries: materials come from the scene file
    let (models, _materials) =
        tobj::load_obj_buf(reader, &options, |_| Err(tobj::LoadError::OpenFileFailed)).map_err(
            |e| GeometryError::ObjParse {
                path: path.to_path_buf(),
                message: e.to_string(),
            },
        )?;

    let mut mesh = ObjMesh::default();
    let mut normals = Vec::new();
    let mut any_normals = false;
    let mut uvs = Vec::new();
    let mut any_uvs = false;
    for model in &models {
        let m = &model.mesh;
        let base = u32::try_from(mesh.positions.len()).map_err(|_| GeometryError::MeshTooLarge)?;
        let first = mesh.positions.len();
        mesh.positions.extend(
            m.positions
                .chunks_exact(3)
                .map(|c| Vec3::new(c[0], c[1], c[2])),
        );
        let count = mesh.positions.len() - first;
        if u32::try_from(mesh.positions.len()).is_err() {
            return Err(GeometryError::MeshTooLarge);
        }
        // Offset this object's indices past the vertices already merged
        mesh.indices
            .extend(m.indices.iter().map(|&i| i.saturating_add(base)));
        if m.normals.len() == 3 * count && count > 0 {
            any_normals = true;
            normals.extend(
                m.normals
                    .chunks_exact(3)
                    .map(|c| Vec3::new(c[0], c[1], c[2])),
            );
        } else {
            normals.extend(std::iter::repeat_n(Vec3::ZERO, count));
        }
        if m.texcoords.len() == 2 * count && count > 0 {
            any_uvs = true;
            uvs.extend(m.texcoords.chunks_exact(2).map(|c| Vec2::new(c[0], c[1])));
        } else {
            uvs.extend(std::iter::repeat_n(Vec2::NAN, count));
        }
    }
    if mesh.indices.len() < 3 {
        return Err(GeometryError::ObjEmpty {
            path: path.to_path_buf(),
        });
    }
    if any_normals {
        mesh.normals = Some(normals);
    }
    if any_uvs {
        mesh.uvs = Some(uvs);
    }
    Ok(mesh)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Transform;
    use std::io::Cursor;

    fn parse(text: &str) -> Result<ObjMesh, GeometryError> {
        read_obj(&mut Cursor::new(text), Path::new("test.obj"))
    }

    #[test]
    fn quads_are_triangulated_and_objects_merged() {
        let text = "\
mtllib missing.mtl
o quad
v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
usemtl none
f 1 2 3 4
o tri
v 0 0 1
v 1 0 1
v 0 1 1
f 5 6 7
";
        let mesh = parse(text).unwrap();
        assert_eq!(mesh.positions.len(), 7);
        assert_eq!(mesh.indices.len(), 9);
        assert!(mesh.normals.is_none());
        assert!(mesh
            .indices
            .iter()
            .all(|&i| (i as usize) < mesh.positions.len()));
        // The second object's face refers to its own vertices
        assert_eq!(
            mesh.positions[mesh.indices[6] as usize],
            Vec3::new(0.0, 0.0, 1.0)
        );
        let tris = mesh.triangles(&Transform::IDENTITY).unwrap();
        assert_eq!(tris.len(), 3);
    }

    #[test]
    fn normals_are_read_per_vertex() {
        let text = "\
v 0 0 0
v 1 0 0
v 0 1 0
vn 0 0 1
f 1//1 2//1 3//1
";
        let mesh = parse(text).unwrap();
        let normals = mesh.normals.unwrap();
        assert_eq!(normals.len(), mesh.positions.len());
        assert!(normals.iter().all(|&n| n == Vec3::Z));
    }

    #[test]
    fn errors_carry_the_path_and_message() {
        let err = parse("v 0 0 0\nv 1 x 0\n").unwrap_err();
        assert!(matches!(err, GeometryError::ObjParse { .. }), "{err:?}");
        assert!(err.to_string().contains("test.obj"), "{err}");
        let err = parse("v 0 0 0\nv 1 0 0\n").unwrap_err();
        assert!(matches!(err, GeometryError::ObjEmpty { .. }));
        let err = parse("v 0 0 0\nf 1 2 3\n").unwrap_err();
        assert!(matches!(err, GeometryError::ObjParse { .. }), "{err:?}");
        let missing = Path::new("/nonexistent/newton/mesh.obj");
        let err = load_obj(missing).unwrap_err();
        assert!(matches!(err, GeometryError::ObjRead { .. }));
        assert!(
            err.to_string().contains("/nonexistent/newton/mesh.obj"),
            "{err}"
        );
    }

    #[test]
    fn loads_from_a_file() {
        let dir = std::env::temp_dir().join(format!("newton-obj-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("tri.obj");
        std::fs::write(&path, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n").unwrap();
        let mesh = load_obj(&path);
        std::fs::remove_dir_all(&dir).unwrap();
        assert_eq!(mesh.unwrap().indices, vec![0, 1, 2]);
    }
}
