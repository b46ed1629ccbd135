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
    let bytes = std::fs::read(path).map_err(|e| GeometryError::ObjRead {
        path: path.to_path_buf(),
        message: e.to_string(),
    })?;
    read_obj(&bytes, path)
}

/// Parses the OBJ text `bytes`; `path` is only used in errors. The records
/// are also checked by [`check_records`], on another thread while `tobj`
/// reads them, and its error comes first: `tobj` reports a bad record
/// without its line, and accepts some (a face of two vertices, an index of
/// a texture coordinate the file does not have).
fn read_obj(bytes: &[u8], path: &Path) -> Result<ObjMesh, GeometryError> {
    let (checked, models) = rayon::join(|| check_records(bytes), || parse_models(bytes));
    let parse_error = |message| GeometryError::ObjParse {
        path: path.to_path_buf(),
        message,
    };
    checked.map_err(parse_error)?;
    let models = models.map_err(|e| parse_error(e.to_string()))?;
    merge(&models, path)
}

/// `tobj`'s reading of `bytes`: triangulated, one index per vertex, without
/// points and lines.
fn parse_models(bytes: &[u8]) -> Result<Vec<tobj::Model>, tobj::LoadError> {
    let reader = &mut std::io::Cursor::new(bytes);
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
        tobj::load_obj_buf(reader, &options, |_| Err(tobj::LoadError::OpenFileFailed))?;
    Ok(models)
}

/// Merges `tobj`'s objects into one mesh (see [`ObjMesh`]); `path` names
/// the file in errors.
fn merge(models: &[tobj::Model], path: &Path) -> Result<ObjMesh, GeometryError> {
    let mut mesh = ObjMesh::default();
    let mut normals = Vec::new();
    let mut any_normals = false;
    let mut uvs = Vec::new();
    let mut any_uvs = false;
    for model in models {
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

/// The counts of the three kinds of vertex record so far, and the largest
/// index of each kind a face uses, with its line.
#[derive(Default)]
struct Records {
    count: [i64; 3],
    largest: [(i64, usize); 3],
    /// The first line of a vertex with a colour, and of one without.
    coloured: Option<usize>,
    plain: Option<usize>,
    /// The line being checked.
    line: usize,
}

/// What a face's index of kind `k` (position, texture coordinate, normal)
/// refers to, for messages.
const KINDS: [&str; 3] = ["vertex", "texture coordinate", "normal"];

/// Checks the records that make the mesh, line by line (numbered from 1),
/// as `tobj` reads them: `v` (three finite numbers, then nothing, a
/// non-zero weight w or a colour of three numbers), `vt` (two or three
/// numbers), `vn` (three numbers) and `f` (at least three vertices `v`,
/// `v/vt`, `v//vn` or `v/vt/vn` of non-zero indices, negative ones counting
/// back from the records before the face, each of a record the file has).
/// Comments are lines that start with `#`. Other records are `tobj`'s to
/// read or ignore. The error says which line and why.
fn check_records(bytes: &[u8]) -> Result<(), String> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = 1 + bytes[..e.valid_up_to()]
            .iter()
            .filter(|&&b| b == b'\n')
            .count();
        format!("line {line}: not text (the bytes are not UTF-8)")
    })?;
    let mut records = Records::default();
    for (n, line) in text.split('\n').enumerate() {
        records.line = n + 1;
        check_record(line, &mut records)
            .map_err(|why| format!("line {}: `{}`: {why}", n + 1, excerpt(line)))?;
    }
    if let (Some(c), Some(p)) = (records.coloured, records.plain) {
        return Err(format!(
            "line {}: vertex colours must be given for every vertex or none: the vertex on \
             line {c} has one, the vertex on line {p} has none",
            c.max(p),
        ));
    }
    for (k, &(index, line)) in records.largest.iter().enumerate() {
        if index > records.count[k] {
            return Err(format!(
                "line {line}: {} {index} does not exist (the file has {})",
                KINDS[k], records.count[k]
            ));
        }
    }
    Ok(())
}

/// Checks that the words of a `v`, `vt` or `vn` record (`what`) are finite
/// f32 numbers; returns how many there are and the fourth, if any.
fn numbers(
    words: std::str::SplitAsciiWhitespace,
    what: &str,
) -> Result<(usize, Option<f32>), String> {
    let mut count = 0;
    let mut fourth = None;
    for w in words {
        match w.parse::<f32>() {
            Ok(x) if x.is_finite() => fourth = fourth.or((count == 3).then_some(x)),
            Ok(_) => return Err(format!("`{w}` is not a finite number")),
            Err(_) => {
                return Err(format!(
                    "`{w}` is not a number ({what} coordinates are numbers)"
                ))
            }
        }
        count += 1;
    }
    Ok((count, fourth))
}

/// Checks one line; see [`check_records`].
fn check_record(line: &str, records: &mut Records) -> Result<(), String> {
    let mut words = line.split_ascii_whitespace();
    match words.next() {
        Some("v") => {
            match numbers(words, "vertex")? {
                (6, _) => _ = records.coloured.get_or_insert(records.line),
                (3, _) => _ = records.plain.get_or_insert(records.line),
                (4, Some(w)) if w != 0.0 => _ = records.plain.get_or_insert(records.line),
                (4, _) => return Err("the weight w is 0".into()),
                (n, _) => {
                    return Err(format!(
                        "a vertex is x y z, x y z w or x y z r g b: 3, 4 or 6 numbers, here {n}"
                    ))
                }
            }
            records.count[0] += 1;
        }
        Some("vt") => {
            let (n, _) = numbers(words, "texture")?;
            if !(2..=3).contains(&n) {
                return Err(format!(
                    "a texture coordinate is u v or u v w, here {n} numbers"
                ));
            }
            records.count[1] += 1;
        }
        Some("vn") => {
            let (n, _) = numbers(words, "normal")?;
            if n != 3 {
                return Err(format!("a normal is x y z, here {n} numbers"));
            }
            records.count[2] += 1;
        }
        Some("f") => {
            let mut corners = 0;
            for corner in words {
                check_corner(corner, records)?;
                corners += 1;
            }
            if corners < 3 {
                return Err(format!("a face needs at least 3 vertices, here {corners}"));
            }
        }
        _ => {}
    }
    Ok(())
}

/// Checks one corner of a face, `v`, `v/vt`, `v//vn` or `v/vt/vn`, against
/// the records read so far (negative indices) and records the largest
/// positive ones for the check at the end of the file.
fn check_corner(corner: &str, records: &mut Records) -> Result<(), String> {
    let not_a_vertex = || format!("`{corner}` is not a face vertex (v, v/vt, v//vn or v/vt/vn)");
    let mut parts = 0;
    for (k, part) in corner.as_bytes().split(|&b| b == b'/').enumerate() {
        parts += 1;
        // Only the texture coordinate of v//vn may be left out
        if k > 2 || (part.is_empty() && k != 1) {
            return Err(not_a_vertex());
        }
        if part.is_empty() {
            continue;
        }
        let index = parse_index(part).ok_or_else(|| {
            let part = String::from_utf8_lossy(part);
            format!("`{part}` in `{corner}` is not an index")
        })?;
        let count = records.count[k];
        if index == 0 {
            return Err(format!("{} index 0: OBJ counts from 1", KINDS[k]));
        }
        if index < 0 && count + index < 0 {
            return Err(format!(
                "{} {index} does not exist ({count} before this face)",
                KINDS[k]
            ));
        }
        if index > records.largest[k].0 {
            records.largest[k] = (index, records.line);
        }
    }
    // v/ (a texture coordinate left out without a normal) is no form
    if parts == 2 && corner.ends_with('/') {
        return Err(not_a_vertex());
    }
    Ok(())
}

/// A face index: an optional minus sign and at most 18 decimal digits.
fn parse_index(digits: &[u8]) -> Option<i64> {
    let (negative, digits) = match digits.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, digits),
    };
    if digits.is_empty() || digits.len() > 18 {
        return None;
    }
    let mut value = 0i64;
    for &d in digits {
        if !d.is_ascii_digit() {
            return None;
        }
        value = value * 10 + (d - b'0') as i64;
    }
    Some(if negative { -value } else { value })
}

/// The first 60 characters of `line`, for a message.
fn excerpt(line: &str) -> String {
    let line = line.trim();
    match line.char_indices().nth(60) {
        Some((at, _)) => format!("{}…", &line[..at]),
        None => line.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Transform;

    fn parse(text: &str) -> Result<ObjMesh, GeometryError> {
        read_obj(text.as_bytes(), Path::new("test.obj"))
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
    fn bad_records_are_reported_with_their_line() {
        let head = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
        // Each case: what follows the three vertices, and the message's start
        let cases = [
            ("f 1 2 99\n", "line 4: vertex 99 does not exist (the file has 3)"),
            ("f 0 1 2\n", "line 4: `f 0 1 2`: vertex index 0: OBJ counts from 1"),
            ("f -1 -2 -4\n", "line 4: `f -1 -2 -4`: vertex -4 does not exist (3 before"),
            ("f 1 2\n", "line 4: `f 1 2`: a face needs at least 3 vertices, here 2"),
            ("f 1/5 3/5 2/5\n", "line 4: texture coordinate 5 does not exist (the file has 0)"),
            ("vn 0 0 1\nf 1//7 3//1 2//1\n", "line 5: normal 7 does not exist (the file has 1)"),
            ("f 1/ 2 3\n", "line 4: `f 1/ 2 3`: `1/` is not a face vertex"),
            ("f 1 x 3\n", "line 4: `f 1 x 3`: `x` in `x` is not an index"),
            ("v 0 0\n", "line 4: `v 0 0`: a vertex is x y z, x y z w or x y z r g b: 3, 4 or 6"),
            ("v 0 0 0 1 1\n", "line 4: `v 0 0 0 1 1`: a vertex is x y z, x y z w or x y"),
            ("v 0 0 0 0\n", "line 4: `v 0 0 0 0`: the weight w is 0"),
            (
                "v 0 0 1 1 0 0\nf 1 2 4\n",
                "line 4: vertex colours must be given for every vertex or none: the vertex on line 4",
            ),
            ("v 0 zero 1\n", "line 4: `v 0 zero 1`: `zero` is not a number"),
            ("v 0 nan 1\n", "line 4: `v 0 nan 1`: `nan` is not a finite number"),
            ("v 0 1e 1\n", "line 4: `v 0 1e 1`: `1e` is not a number"),
            ("v 0 1e39 1\n", "line 4: `v 0 1e39 1`: `1e39` is not a finite number"),
            ("vt 0.5\n", "line 4: `vt 0.5`: a texture coordinate is u v or u v w, here 1"),
            ("vn 0 1\n", "line 4: `vn 0 1`: a normal is x y z, here 2 numbers"),
            ("# fine\nv 1 1 0 # a comment\n", "line 5: `v 1 1 0 # a comment`: `#` is not a number"),
        ];
        for (tail, message) in cases {
            let err = parse(&format!("{head}{tail}")).unwrap_err();
            let text = err.to_string();
            assert!(
                matches!(err, GeometryError::ObjParse { .. }),
                "{tail:?}: {err:?}"
            );
            assert!(
                text.starts_with(&format!("cannot parse OBJ file test.obj: {message}")),
                "{tail:?}: {text}"
            );
        }
        let err = read_obj(b"v 0 0 0\n\xff\xfe\n", Path::new("test.obj")).unwrap_err();
        assert!(
            err.to_string()
                .ends_with("line 2: not text (the bytes are not UTF-8)"),
            "{err}"
        );
        // Comments, weights, colours, relative indices and the usual forms
        let good = "# a triangle\nv 0 0 0\nv 2 0 0 2\nv 0 1 0\nvt 0 0\nvn 0 0 1\n\
                    f -3/-1/-1 -2/1/1 -1/1/1\nf 1//1 2//1 3//1\nf 1/1 2/1 3/1\n";
        assert_eq!(parse(good).unwrap().indices.len(), 9);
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
