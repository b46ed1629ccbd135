//! Bad input given to the real `newton` binary (docs/design.md §4, §5, §7).
//!
//! Each case writes a tiny scene into a fresh temporary folder, runs the binary
//! there, and checks that it exits with code 2 and prints one `error: ...`
//! message, never a panic, that names the file, the line and column where
//! known, the key and the valid choices. A scene error may be followed by the
//! three lines of its excerpt and caret.

use std::fs;
use std::process::{Command, Output};

mod common;

use common::test_dir::TestDir;

/// `newton render scene.toml -o out.png --quiet`, the run most cases make.
trait RenderScene {
    /// Runs `newton render scene.toml -o out.png --quiet` and the extra
    /// `args` in the folder.
    fn render(&self, args: &[&str]) -> Output;
}

impl RenderScene for TestDir {
    fn render(&self, args: &[&str]) -> Output {
        let mut all = vec!["render", "scene.toml", "-o", "out.png", "--quiet"];
        all.extend_from_slice(args);
        self.newton(&all)
    }
}

/// The `[render]` table of the test scenes: 8×8 pixels, 1 spp, so that a scene
/// that does load renders in milliseconds.
const RENDER: &str = "width = 8\nheight = 8\nspp = 1";

/// Lines 5–19 of every scene built by [`scene`]; what `extra` adds starts on
/// line 20.
const CAMERA_AND_MATERIALS: &str = r#"
[camera]
type = "perspective"
position = [0.0, 0.0, -5.0]
look_at = [0.0, 0.0, 0.0]
fov_deg = 40.0

[materials.red]
type = "diffuse"
reflectance = 0.5

[materials.white]
type = "diffuse"
reflectance = 0.8
"#;

/// A scene with `render` (three lines) as its `[render]` table and `extra`
/// from line 20 on.
fn scene(render: &str, extra: &str) -> String {
    assert_eq!(
        render.lines().count(),
        3,
        "line numbers below assume 3 lines"
    );
    format!("[render]\n{render}\n{CAMERA_AND_MATERIALS}\n{extra}\n")
}

/// A scene whose `extra` starts on line 20.
fn scene_with(extra: &str) -> String {
    scene(RENDER, extra)
}

/// A point light on lines 20–23 whose spectrum is `spectrum` (line 23, from
/// column 12).
fn point_light(spectrum: &str) -> String {
    scene_with(&format!(
        "[[lights]]\ntype = \"point\"\nposition = [0.0, 2.0, 0.0]\nspectrum = {spectrum}"
    ))
}

/// A sphere object on lines 20–22: `shape = { <shape> }` on line 21 and
/// `material = "<material>"` on line 22.
fn object(shape: &str, material: &str) -> String {
    scene_with(&format!(
        "[[objects]]\nshape = {{ {shape} }}\nmaterial = \"{material}\""
    ))
}

/// Checks that the run failed with `code` and printed exactly one `error:`
/// line and no panic; returns that line.
fn one_error(out: &Output, code: i32) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(code), "stderr:\n{stderr}");
    for bad in ["panicked", "RUST_BACKTRACE", "backtrace"] {
        assert!(!stderr.contains(bad), "stderr has {bad:?}:\n{stderr}");
    }
    let lines: Vec<&str> = stderr.lines().collect();
    assert!(
        !lines.is_empty() && lines[0].starts_with("error: "),
        "stderr:\n{stderr}"
    );
    let errors = lines.iter().filter(|l| l.starts_with("error")).count();
    assert_eq!(errors, 1, "one error line expected:\n{stderr}");
    no_doubled_words(lines[0]);
    assert!(
        out.stdout.is_empty(),
        "stdout: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    lines[0].to_string()
}

/// Checks that `message` says nothing twice: no word twice in a row and no
/// negation twice ("… are not supported is not supported"), outside the
/// quoted names and values (`…`, "…") that it repeats on purpose.
fn no_doubled_words(message: &str) {
    let mut prose = String::new();
    let mut quote = None;
    for c in message.chars() {
        match (quote, c) {
            (None, '`' | '"') => quote = Some(c),
            (Some(q), _) if q == c => quote = None,
            (None, _) => prose.push(c),
            _ => {}
        }
    }
    // Words are what whitespace separates, less the punctuation after them
    let words: Vec<String> = prose
        .split_whitespace()
        .map(|w| {
            w.trim_start_matches('(')
                .trim_end_matches([',', ':', ';', '.', ')'])
        })
        .map(|w| {
            let word = w.starts_with(char::is_alphabetic)
                && w.chars().all(|c| c.is_alphabetic() || c == '-');
            // Anything else (numbers, `e.g.`, `{`) keeps its place, as no word
            if word {
                w.to_lowercase()
            } else {
                String::new()
            }
        })
        .collect();
    for (i, pair) in words.windows(2).enumerate() {
        if pair[0].is_empty() {
            continue;
        }
        assert_ne!(pair[0], pair[1], "doubled word in\n{message}");
        let negation = pair[0] == "not";
        assert!(
            !(negation && words[i + 2..].windows(2).any(|later| later == pair)),
            "\"not {}\" twice in\n{message}",
            pair[1]
        );
    }
}

/// Checks a scene error (exit 2): one `error:` line that starts with
/// `error: <place>: <key>: ` and contains every one of `parts`, then either
/// nothing or an excerpt of three lines (` |`, `N | text`, ` | ^^^`) for
/// the line of `place`.
fn scene_error(out: &Output, place: &str, key: &str, parts: &[&str]) {
    let first = one_error(out, 2);
    let prefix = if key.is_empty() {
        format!("error: {place}: ")
    } else {
        format!("error: {place}: {key}: ")
    };
    assert!(
        first.starts_with(&prefix),
        "expected {prefix:?} in\n{first}"
    );
    for part in parts {
        assert!(first.contains(part), "expected {part:?} in\n{first}");
    }
    let stderr = String::from_utf8_lossy(&out.stderr);
    let rest: Vec<&str> = stderr.lines().skip(1).collect();
    // A place with a line number (file:line:column) comes with its excerpt.
    let line = place.split(':').nth(1);
    match line {
        None => assert!(rest.is_empty(), "no excerpt expected:\n{stderr}"),
        Some(line) => {
            assert_eq!(rest.len(), 3, "excerpt of three lines expected:\n{stderr}");
            assert_eq!(rest[0].trim(), "|", "{stderr}");
            assert!(rest[1].starts_with(&format!("{line} | ")), "{stderr}");
            assert!(rest[2].trim_start().starts_with('|'), "{stderr}");
            assert!(rest[2].trim_end().ends_with('^'), "{stderr}");
        }
    }
}

/// Checks a command-line usage error from clap (exit 2) that names `option`.
fn usage_error(out: &Output, option: &str, parts: &[&str]) {
    let first = one_error(out, 2);
    assert!(first.contains(option), "expected {option:?} in\n{first}");
    for part in parts {
        assert!(first.contains(part), "expected {part:?} in\n{first}");
    }
}

const SPHERE: &str = r#"type = "sphere", center = [0.0, 0.0, 0.0], radius = 1.0"#;

#[test]
fn a_valid_scene_renders() {
    let dir = TestDir::new("valid");
    dir.write("scene.toml", &object(SPHERE, "red"));
    let out = dir.render(&[]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "stderr:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        out.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let png = fs::read(dir.0.join("out.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"));
    // The temporary file of the atomic write is gone.
    assert_eq!(dir.entries(), ["out.png", "scene.toml"]);
}

#[test]
fn unknown_key_in_a_table() {
    let dir = TestDir::new("unknown-key");
    dir.write(
        "scene.toml",
        &format!("{}colour = 3\n", object(SPHERE, "red")),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:1",
        "objects[0].colour",
        &["unknown key `colour`", "`shape`, `material`, `transform`"],
    );
}

#[test]
fn unknown_key_in_an_inline_table() {
    let dir = TestDir::new("unknown-inline-key");
    dir.write(
        "scene.toml",
        &object(&format!("{SPHERE}, colour = 1"), "red"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:68",
        "objects[0].shape.colour",
        &["unknown key `colour`", "`center` or `radius`"],
    );
}

#[test]
fn wrong_type() {
    let dir = TestDir::new("wrong-type");
    dir.write(
        "scene.toml",
        &object(
            r#"type = "sphere", center = [0.0, 0.0, 0.0], radius = "big""#,
            "red",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:63",
        "objects[0].shape.radius",
        &["invalid type: string \"big\", expected a number"],
    );
}

#[test]
fn wrong_type_of_an_integer() {
    let dir = TestDir::new("wrong-type-int");
    dir.write("scene.toml", &scene("width = 8.5\nheight = 8\nspp = 1", ""));
    scene_error(
        &dir.render(&[]),
        "scene.toml:2:9",
        "render.width",
        &["floating point `8.5`, expected an integer"],
    );
}

#[test]
fn unknown_material_lists_the_materials() {
    let dir = TestDir::new("unknown-material");
    dir.write("scene.toml", &object(SPHERE, "blue"));
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:12",
        "objects[0].material",
        &["unknown material \"blue\"", "valid: red, white"],
    );
}

#[test]
fn unknown_named_spectrum_lists_the_names() {
    let dir = TestDir::new("unknown-named");
    dir.write(
        "scene.toml",
        &point_light(r#"{ type = "named", name = "D66" }"#),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:37",
        "lights[0].spectrum.name",
        &["\"D66\"", "valid: D65, D50, A, E, F2, F11"],
    );
}

#[test]
fn misspelled_shape_type() {
    let dir = TestDir::new("shape-type");
    dir.write(
        "scene.toml",
        &object(
            r#"type = "spere", center = [0.0, 0.0, 0.0], radius = 1.0"#,
            "red",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:18",
        "objects[0].shape.type",
        &[
            "unknown variant `spere`",
            "`sphere`, `plane`, `box`, `lens`, `triangle`, `mesh`, `obj`",
        ],
    );
}

#[test]
fn misspelled_material_type() {
    let dir = TestDir::new("material-type");
    dir.write(
        "scene.toml",
        &scene_with("[materials.glass]\ntype = \"difuse\""),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:8",
        "materials.glass.type",
        &[
            "unknown variant `difuse`",
            "`diffuse`, `phong`, `mirror`, `dielectric`, `conductor`",
        ],
    );
}

#[test]
fn misspelled_light_type() {
    let dir = TestDir::new("light-type");
    dir.write(
        "scene.toml",
        &scene_with("[[lights]]\ntype = \"spto\"\nposition = [0.0, 2.0, 0.0]\nspectrum = 1.0"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:8",
        "lights[0].type",
        &[
            "unknown variant `spto`",
            "`point`, `spot`, `beam`, `directional`, `sphere`, `ambient`",
        ],
    );
}

#[test]
fn misspelled_spectrum_type() {
    let dir = TestDir::new("spectrum-type");
    dir.write(
        "scene.toml",
        &point_light(r#"{ type = "nmed", name = "D65" }"#),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:21",
        "lights[0].spectrum.type",
        &[
            "unknown variant `nmed`",
            "`constant`, `rgb`, `named`, `tabulated`, `file`, `blackbody`",
        ],
    );
}

#[test]
fn missing_required_key() {
    let dir = TestDir::new("missing-key");
    dir.write(
        "scene.toml",
        "[camera]\ntype = \"perspective\"\nposition = [0.0, 0.0, -5.0]\nlook_at = [0.0, 0.0, 0.0]\n",
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:1:1",
        "camera",
        &["missing key `fov_deg`"],
    );
}

#[test]
fn missing_camera_table() {
    // The whole document lacks it: there is no line to point at.
    let dir = TestDir::new("missing-camera");
    dir.write("scene.toml", &format!("[render]\n{RENDER}\n"));
    scene_error(
        &dir.render(&[]),
        "scene.toml",
        "",
        &["missing key `camera`"],
    );
}

#[test]
fn toml_syntax_error() {
    let dir = TestDir::new("syntax");
    dir.write(
        "scene.toml",
        &object(
            r#"type = "sphere", center = [0.0, 0.0, 0.0], radius ="#,
            "red",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:63",
        "",
        &["invalid string"],
    );
}

#[test]
fn negative_radius() {
    let dir = TestDir::new("negative-radius");
    dir.write(
        "scene.toml",
        &object(
            r#"type = "sphere", center = [0.0, 0.0, 0.0], radius = -1.0"#,
            "red",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:63",
        "objects[0].shape.radius",
        &["must be > 0, got -1"],
    );
}

#[test]
fn zero_radius_of_a_sphere_light() {
    let dir = TestDir::new("zero-radius");
    dir.write(
        "scene.toml",
        &scene_with(
            "[[lights]]\ntype = \"sphere\"\ncenter = [0.0, 2.0, 0.0]\nradius = 0.0\nspectrum = 1.0",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:10",
        "lights[0].radius",
        &["must be > 0, got 0"],
    );
}

#[test]
fn zero_width_in_the_file() {
    let dir = TestDir::new("zero-width");
    dir.write("scene.toml", &scene("width = 0\nheight = 8\nspp = 1", ""));
    scene_error(
        &dir.render(&[]),
        "scene.toml:2:9",
        "render.width",
        &["from 1 to 4294967295, got 0"],
    );
}

#[test]
fn negative_height_in_the_file() {
    let dir = TestDir::new("negative-height");
    dir.write("scene.toml", &scene("width = 8\nheight = -3\nspp = 1", ""));
    scene_error(
        &dir.render(&[]),
        "scene.toml:3:10",
        "render.height",
        &["from 1 to 4294967295, got -3"],
    );
}

#[test]
fn a_date_for_a_number_is_called_a_date() {
    // serde sees a TOML date as a map; the message says what was written
    let dir = TestDir::new("date-spp");
    dir.write(
        "scene.toml",
        &scene("width = 8\nheight = 8\nspp = 1979-05-27", ""),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:4:7",
        "render.spp",
        &["invalid type: a date or time, expected an integer"],
    );
}

#[test]
fn zero_spp_in_the_file() {
    let dir = TestDir::new("zero-spp");
    dir.write("scene.toml", &scene("width = 8\nheight = 8\nspp = 0", ""));
    scene_error(
        &dir.render(&[]),
        "scene.toml:4:7",
        "render.spp",
        &["from 1 to 16777216, got 0"],
    );
}

#[test]
fn zero_spp_on_the_command_line() {
    let dir = TestDir::new("cli-spp");
    dir.write("scene.toml", &scene_with(""));
    usage_error(&dir.render(&["--spp", "0"]), "--spp", &["1..=16777216"]);
}

#[test]
fn negative_numbers_on_the_command_line_name_their_flag() {
    // Not "unexpected argument '-1'": the value is the flag's, and wrong
    let dir = TestDir::new("cli-negative");
    dir.write("scene.toml", &scene_with(""));
    usage_error(
        &dir.render(&["--spp", "-1"]),
        "--spp",
        &["'-1'", "1..=16777216"],
    );
    usage_error(
        &dir.render(&["--max-depth", "-3"]),
        "--max-depth",
        &["'-3'"],
    );
    let out = dir.render(&["--spectral-exr", "s.exr", "--lambda-min", "-inf"]);
    let first = one_error(&out, 2);
    assert!(
        first.contains("--lambda-min") && first.contains("-inf"),
        "{first}"
    );
}

#[test]
fn zero_width_on_the_command_line() {
    let dir = TestDir::new("cli-width");
    dir.write("scene.toml", &scene_with(""));
    usage_error(&dir.render(&["--width", "0"]), "--width", &["'0'"]);
}

#[test]
fn zero_threads_on_the_command_line() {
    let dir = TestDir::new("cli-threads");
    dir.write("scene.toml", &scene_with(""));
    usage_error(&dir.render(&["--threads", "0"]), "--threads", &["1..=1024"]);
}

#[test]
fn reflectance_above_one() {
    let dir = TestDir::new("reflectance");
    dir.write(
        "scene.toml",
        &scene_with("[materials.glow]\ntype = \"diffuse\"\nreflectance = 1.5"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:15",
        "materials.glow.reflectance",
        &["within [0, 1]", "1.5"],
    );
}

#[test]
fn rgb_reflectance_above_one() {
    let dir = TestDir::new("reflectance-rgb");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.glow]\ntype = \"diffuse\"\nreflectance = { type = \"rgb\", rgb = [1.2, 0.5, 0.5] }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:38",
        "materials.glow.reflectance.rgb[0]",
        &["must be in [0, 1], got 1.2"],
    );
}

#[test]
fn film_too_large_in_the_file() {
    let dir = TestDir::new("film-file");
    dir.write(
        "scene.toml",
        &scene("width = 100000\nheight = 100000\nspp = 1", ""),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:2:9",
        "render.width",
        &["100000×100000", "fit in memory"],
    );
}

#[test]
fn film_too_large_on_the_command_line() {
    let dir = TestDir::new("film-cli");
    dir.write("scene.toml", &scene_with(""));
    let out = dir.render(&["--width", "100000", "--height", "100000"]);
    let first = one_error(&out, 2);
    assert!(first.starts_with("error: --width/--height: "), "{first}");
    assert!(first.contains("100000×100000"), "{first}");
    assert!(first.contains("fit in memory"), "{first}");
    assert_eq!(dir.entries(), ["scene.toml"]);
}

#[test]
fn spp_beyond_the_sample_indices_in_the_file() {
    let dir = TestDir::new("spp-file");
    dir.write(
        "scene.toml",
        &scene("width = 8\nheight = 8\nspp = 20000000", ""),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:4:7",
        "render.spp",
        &["at most 16777216", "got 20000000"],
    );
}

#[test]
fn spp_beyond_the_sample_indices_on_the_command_line() {
    let dir = TestDir::new("spp-cli");
    dir.write("scene.toml", &scene_with(""));
    usage_error(
        &dir.render(&["--spp", "20000000"]),
        "--spp",
        &["20000000", "1..=16777216"],
    );
}

#[test]
fn nan_radius() {
    let dir = TestDir::new("nan");
    dir.write(
        "scene.toml",
        &object(
            r#"type = "sphere", center = [0.0, 0.0, 0.0], radius = nan"#,
            "red",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:63",
        "objects[0].shape.radius",
        &["must be a finite number, got NaN"],
    );
}

#[test]
fn infinite_position() {
    let dir = TestDir::new("inf");
    dir.write(
        "scene.toml",
        &scene_with("[[lights]]\ntype = \"point\"\nposition = [inf, 0, 0]\nspectrum = 1.0"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:13",
        "lights[0].position[0]",
        &["must be a finite number, got inf"],
    );
}

#[test]
fn missing_scene_file() {
    let dir = TestDir::new("missing-scene");
    for command in ["render", "check"] {
        let first = one_error(&dir.newton(&[command, "nope.toml"]), 2);
        assert!(
            first.starts_with("error: cannot read scene file nope.toml: "),
            "{first}"
        );
    }
    assert!(dir.entries().is_empty());
}

#[test]
fn missing_obj_file() {
    let dir = TestDir::new("missing-obj");
    dir.write(
        "scene.toml",
        &object(r#"type = "obj", path = "nope.obj""#, "red"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:32",
        "objects[0].shape.path",
        &["nope.obj"],
    );
}

#[test]
fn missing_and_truncated_ply_files_name_the_file_and_the_row() {
    let dir = TestDir::new("ply");
    dir.write(
        "scene.toml",
        &object(r#"type = "ply", path = "nope.ply""#, "red"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:32",
        "objects[0].shape.path",
        &["cannot read PLY file", "nope.ply"],
    );
    dir.write(
        "cut.ply",
        "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n\
         property float z\nelement face 1\nproperty list uchar int vertex_indices\n\
         end_header\n0 0 0\n1 0 0\n0 1\n",
    );
    dir.write(
        "scene.toml",
        &object(r#"type = "ply", path = "cut.ply""#, "red"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:32",
        "objects[0].shape.path",
        &["cut.ply", "element vertex row 3 of 3", "ends early"],
    );
}

#[test]
fn missing_spectrum_file() {
    let dir = TestDir::new("missing-spectrum");
    dir.write(
        "scene.toml",
        &point_light(r#"{ type = "file", path = "nope.csv" }"#),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:36",
        "lights[0].spectrum.path",
        &["\"nope.csv\" not found", "spectra/nope.csv"],
    );
}

#[test]
fn malformed_csv_names_the_csv_file_and_line() {
    let dir = TestDir::new("bad-csv");
    dir.write(
        "bad.csv",
        "# wavelength_nm,value\n400,1.0\n500;0.5\n600,0.2\n",
    );
    dir.write(
        "scene.toml",
        &point_light(r#"{ type = "file", path = "bad.csv" }"#),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:36",
        "lights[0].spectrum.path",
        &["bad.csv:3: ", "\"500;0.5\""],
    );
}

#[test]
fn output_in_a_missing_folder_fails_and_leaves_nothing() {
    let dir = TestDir::new("missing-out");
    dir.write("scene.toml", &object(SPHERE, "red"));
    let out = dir.newton(&[
        "render",
        "scene.toml",
        "-o",
        "no-such-folder/out.png",
        "--quiet",
    ]);
    let first = one_error(&out, 2);
    assert!(
        first.starts_with("error: -o: cannot write no-such-folder/out.png: the folder"),
        "{first}"
    );
    // Neither the image nor its temporary file, here or anywhere else.
    assert_eq!(dir.entries(), ["scene.toml"]);
}

#[test]
fn outputs_that_cannot_be_written_fail_before_the_render_and_touch_nothing() {
    let dir = TestDir::new("bad-outputs");
    dir.write("scene.toml", &object(SPHERE, "red"));
    dir.write("out.png", "earlier image");
    // Each case: the extra arguments, and what the message must say
    let cases: [(&[&str], &str); 5] = [
        // A bad second output must not cost the first one
        (
            &["--exr", "scene.toml/x.exr"],
            "error: --exr: cannot write scene.toml/x.exr: scene.toml is not a folder",
        ),
        (
            &["--exr", "."],
            "error: --exr: cannot write .: it is a folder",
        ),
        // A name that does not match the format, such as the scene itself
        (
            &["-o", "scene.toml"],
            "error: -o scene.toml: the file name must end in .png",
        ),
        (
            &["--exr", "out.png"],
            "error: --exr out.png: the file name must end in .exr",
        ),
        (
            &["--exr", "x.exr", "--spectral-exr", "./x.exr"],
            "error: --spectral-exr ./x.exr: the same file as --exr x.exr",
        ),
    ];
    for (args, message) in cases {
        let mut all = vec!["render", "scene.toml", "--quiet"];
        if !args.contains(&"-o") {
            all.extend(["-o", "out.png"]);
        }
        all.extend_from_slice(args);
        let out = dir.newton(&all);
        let first = one_error(&out, 2);
        assert!(first.starts_with(message), "{args:?}: {first}");
        assert_eq!(fs::read(dir.0.join("out.png")).unwrap(), b"earlier image");
        assert_eq!(
            fs::read_to_string(dir.0.join("scene.toml")).unwrap(),
            object(SPHERE, "red")
        );
        assert_eq!(dir.entries(), ["out.png", "scene.toml"], "{args:?}");
    }
}

#[test]
fn an_image_written_through_a_link_replaces_the_linked_file() {
    let dir = TestDir::new("linked-out");
    dir.write("scene.toml", &object(SPHERE, "red"));
    dir.write("real.png", "earlier image");
    std::os::unix::fs::symlink("real.png", dir.0.join("link.png")).unwrap();
    let out = dir.newton(&["render", "scene.toml", "-o", "link.png", "--quiet"]);
    assert_eq!(out.status.code(), Some(0));
    let link = fs::symlink_metadata(dir.0.join("link.png")).unwrap();
    assert!(link.file_type().is_symlink());
    assert_eq!(&fs::read(dir.0.join("real.png")).unwrap()[1..4], b"PNG");
    assert_eq!(dir.entries(), ["link.png", "real.png", "scene.toml"]);
}

// An existing folder that cannot be written to is not tested: the tests may run
// as root, who can write anywhere regardless of the folder's permissions.

#[test]
fn negative_reflectance() {
    let dir = TestDir::new("negative-reflectance");
    dir.write(
        "scene.toml",
        &scene_with("[materials.dark]\ntype = \"diffuse\"\nreflectance = -0.5"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:15",
        "materials.dark.reflectance",
        &["must not be negative", "-0.5"],
    );
}

#[test]
fn negative_scale_of_an_emission() {
    let dir = TestDir::new("negative-scale");
    dir.write(
        "scene.toml",
        &point_light(r#"{ type = "named", name = "D65", scale = -3.0 }"#),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:12",
        "lights[0].spectrum",
        &["must not be negative"],
    );
}

#[test]
fn unknown_observer_lists_the_observers() {
    let dir = TestDir::new("observer");
    dir.write(
        "scene.toml",
        &scene("width = 8\nheight = 8\nobserver = 1965", ""),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:4:12",
        "render.observer",
        &["unknown observer \"1965\"", "valid: \"1931\", \"1964\""],
    );
}

#[test]
fn camera_error_points_at_the_key() {
    let dir = TestDir::new("fov");
    let text = scene_with("").replace("fov_deg = 40.0", "fov_deg = 400.0");
    dir.write("scene.toml", &text);
    scene_error(
        &dir.render(&[]),
        "scene.toml:10:11",
        "camera.fov_deg",
        &["400"],
    );
}

#[test]
fn mesh_without_triangles() {
    let dir = TestDir::new("empty-mesh");
    dir.write(
        "scene.toml",
        &object(r#"type = "mesh", positions = [], indices = []"#, "red"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:9",
        "objects[0].shape",
        &["no triangles"],
    );
}

#[test]
fn csv_with_decreasing_wavelengths_names_the_line() {
    let dir = TestDir::new("csv-order");
    dir.write("order.csv", "wavelength_nm,value\n400,1\n500,1\n450,1\n");
    dir.write(
        "scene.toml",
        &point_light(r#"{ type = "file", path = "order.csv" }"#),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:36",
        "lights[0].spectrum.path",
        &["order.csv:4", "increase strictly"],
    );
}

#[test]
fn unknown_glass_lists_the_glasses() {
    let dir = TestDir::new("glass");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.g]\ntype = \"dielectric\"\nior = { type = \"named\", name = \"BK7\" }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:32",
        "materials.g.ior.name",
        &["unknown glass \"BK7\"", "N-BK7, N-SF11", "diamond"],
    );
}

#[test]
fn lens_radius_smaller_than_its_aperture() {
    let dir = TestDir::new("lens-radius");
    dir.write(
        "scene.toml",
        &object(
            r#"type = "lens", front_radius = 0.03, back_radius = -0.1, thickness = 0.02, diameter = 0.08"#,
            "red",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:41",
        "objects[0].shape.front_radius",
        &[
            "|R| >= diameter / 2 = 0.04 m",
            "inf for a flat face",
            "got 0.03",
        ],
    );
}

#[test]
fn lens_whose_faces_cross() {
    let dir = TestDir::new("lens-cross");
    dir.write(
        "scene.toml",
        &object(
            r#"type = "lens", front_radius = 0.1, back_radius = -0.1, thickness = 0.005, diameter = 0.08"#,
            "red",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:9",
        "objects[0].shape",
        &[
            "faces cross inside the aperture",
            "edge thickness",
            "make the lens at least 0.0166",
        ],
    );
}

#[test]
fn thin_film_swirl_of_zero_scale() {
    let dir = TestDir::new("swirl-scale");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.bubble]\ntype = \"soap_film\"\nthickness = { type = \"constant\", thickness_nm = 300, swirl = { amplitude_nm = 100, scale_m = 0.0 } }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:94",
        "materials.bubble.thickness.swirl.scale_m",
        &["must be a finite length > 0 m, got 0"],
    );
}

#[test]
fn coated_base_that_is_not_a_dielectric_or_conductor() {
    let dir = TestDir::new("coated-base");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.coat]\ntype = \"coated\"\nbase = { type = \"diffuse\" }\nlayers = [{ ior = 1.38, thickness = 100 }]",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:17",
        "materials.coat.base.type",
        &["\"dielectric\" or \"conductor\""],
    );
}

#[test]
fn bad_caustic_settings_name_the_key_and_the_valid_range() {
    let dir = TestDir::new("caustics");
    for (line, key, parts) in [
        (
            "alpha = 1.5",
            "alpha",
            &["must be between 0 and 1 (exclusive), got 1.5"][..],
        ),
        ("photons = 0", "photons", &["from 1 to 67108864, got 0"][..]),
        ("radius = -1", "radius", &["must be > 0, got -1"][..]),
        (
            "bandwith_nm = 3",
            "bandwith_nm",
            &["unknown key `bandwith_nm`", "`bandwidth_nm`"][..],
        ),
    ] {
        dir.write(
            "scene.toml",
            &scene_with(&format!("[render.caustics]\nenabled = true\n{line}")),
        );
        let column = if key == "bandwith_nm" {
            1
        } else {
            key.len() + 4
        };
        scene_error(
            &dir.render(&[]),
            &format!("scene.toml:22:{column}"),
            &format!("render.caustics.{key}"),
            parts,
        );
    }
}

#[test]
fn unknown_instanced_shape_lists_the_shapes() {
    let dir = TestDir::new("unknown-instance");
    dir.write(
        "scene.toml",
        &scene_with(concat!(
            "[[objects]]\n",
            "shape = { type = \"instance\", of = \"bunny\" }\n",
            "material = \"red\"\n",
            "[shapes.ball]\n",
            "type = \"sphere\"\n",
            "center = [0.0, 0.0, 0.0]\n",
            "radius = 1.0",
        )),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:35",
        "objects[0].shape.of",
        &["unknown shape \"bunny\"", "valid: ball"],
    );
}

#[test]
fn a_plane_cannot_be_a_named_shape() {
    let dir = TestDir::new("plane-shape");
    dir.write(
        "scene.toml",
        &scene_with(
            "[shapes.ground]\ntype = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 1.0, 0.0]",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:8",
        "shapes.ground.type",
        &["a plane cannot be a named shape", "place it as an object"],
    );
}

#[test]
fn an_atmosphere_layer_needs_a_positive_thickness() {
    let dir = TestDir::new("atmosphere-scale");
    dir.write(
        "scene.toml",
        &scene_with(
            "[atmosphere]\nprofile = { type = \"exponential\", n_inf = 1.0, delta = 1e-5, scale_height_m = 0.0 }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:79",
        "atmosphere.profile.scale_height_m",
        &["must be > 0, got 0"],
    );
}

#[test]
fn an_atmosphere_table_needs_increasing_heights() {
    let dir = TestDir::new("atmosphere-table");
    dir.write(
        "scene.toml",
        &scene_with(
            "[atmosphere]\nprofile = { type = \"tabulated\", heights_m = [0.0, 10.0, 5.0], n = [1.0003, 1.0002, 1.0001] }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:57",
        "atmosphere.profile.heights_m[2]",
        &["strictly increasing", "5 after 10"],
    );
}

#[test]
fn a_disk_cannot_reach_inside_the_innermost_stable_orbit() {
    let dir = TestDir::new("disk-inner");
    dir.write(
        "scene.toml",
        &scene_with(
            "[black_hole]\nschwarzschild_radius_m = 1.0\n[black_hole.disk]\nouter_radius_m = 10.0\ninner_radius_m = 2.0\ntemperature_k = 5000.0",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:24:18",
        "black_hole.disk.inner_radius_m",
        &["innermost stable circular orbit", "3 r_s = 3 m"],
    );
}

#[test]
fn a_camera_inside_the_horizon_is_refused() {
    let dir = TestDir::new("inside-horizon");
    dir.write(
        "scene.toml",
        &scene_with("[black_hole]\nschwarzschild_radius_m = 10.0"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:8:12",
        "camera.position",
        &["outside the horizon", "1.01 r_s = 10.1 m"],
    );
}

#[test]
fn a_black_hole_scene_has_no_objects() {
    let dir = TestDir::new("hole-objects");
    dir.write(
        "scene.toml",
        &scene_with(
            "[black_hole]\nschwarzschild_radius_m = 1.0\n[[objects]]\nshape = { type = \"sphere\", center = [0.0, 0.0, 0.0], radius = 1.0 }\nmaterial = \"red\"",
        ),
    );
    let first = one_error(&dir.render(&[]), 2);
    assert!(
        first.contains("objects") && first.contains("[black_hole]"),
        "{first}"
    );
}

#[test]
fn stars_must_fit_between_each_other() {
    let dir = TestDir::new("stars-wide");
    dir.write(
        "scene.toml",
        &scene_with("[background]\ntype = \"stars\"\ncount = 1000\nradius_deg = 5.0"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:14",
        "background.radius_deg",
        &[
            "too wide for 968 stars",
            "at most a quarter of their spacing",
        ],
    );
}

#[test]
fn an_air_profile_takes_a_preset_or_a_temperature_profile() {
    let dir = TestDir::new("air-both");
    dir.write(
        "scene.toml",
        &scene_with(
            "[atmosphere]\nprofile = { type = \"air\", preset = \"us_standard_1976\", temperature = [[0.0, 300.0], [10.0, 290.0]] }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:70",
        "atmosphere.profile.temperature",
        &["a preset or a temperature profile, not both"],
    );
}

#[test]
fn an_air_temperature_profile_must_climb() {
    let dir = TestDir::new("air-heights");
    dir.write(
        "scene.toml",
        &scene_with(
            "[atmosphere]\nprofile = { type = \"air\", temperature = [[0.0, 300.0], [0.0, 290.0]] }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:21:57",
        "atmosphere.profile.temperature[1][0]",
        &["point 1 at 0 m must be above the previous point, at 0 m"],
    );
}

#[test]
fn a_planet_needs_the_adaptive_curve_and_ground_needs_a_planet() {
    let dir = TestDir::new("planet-layered");
    dir.write(
        "scene.toml",
        &scene_with(
            "[atmosphere]\nprofile = { type = \"air\", preset = \"us_standard_1976\" }\ncurve = \"layered\"\nplanet_radius_m = 6371000.0",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:9",
        "atmosphere.curve",
        &["flat layers", "curve = \"adaptive\""],
    );
    dir.write(
        "scene.toml",
        &scene_with(
            "[atmosphere]\nprofile = { type = \"air\", preset = \"us_standard_1976\" }\nground = 0.1",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:10",
        "atmosphere.ground",
        &["needs planet_radius_m"],
    );
}

#[test]
fn a_black_hole_needs_its_size() {
    let dir = TestDir::new("hole-size");
    dir.write(
        "scene.toml",
        &scene_with("[black_hole]\ncenter = [0.0, 0.0, 0.0]"),
    );
    let first = one_error(&dir.render(&[]), 2);
    assert!(
        first.contains("black_hole")
            && first.contains("schwarzschild_radius_m")
            && first.contains("mass_kg"),
        "{first}"
    );
    dir.write(
        "scene.toml",
        &scene_with("[black_hole]\nschwarzschild_radius_m = 1.0\nmass_kg = 2e30"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:11",
        "black_hole.mass_kg",
        &["not both"],
    );
}

#[test]
fn a_named_mesh_without_an_area_is_refused() {
    // Collinear vertices: the one face spans no area
    let dir = TestDir::new("flat-named-mesh");
    dir.write(
        "scene.toml",
        &scene_with(
            "[shapes.flat]\ntype = \"mesh\"\npositions = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 0.0, 0.0]]\nindices = [0, 1, 2]",
        ),
    );
    let first = one_error(&dir.render(&[]), 2);
    assert!(
        first.contains("shapes.flat") && first.contains("no triangles with an area"),
        "{first}"
    );
}

#[test]
fn a_table_of_the_wrong_type_says_what_is_expected_in_words() {
    // Not the Rust type behind it ("internally tagged enum ShapeDef")
    let cases = [
        (
            "[[objects]]\nshape = 3\nmaterial = \"red\"",
            "scene.toml:21:9",
            "objects[0].shape",
            "expected a shape table with a type, e.g. { type = \"sphere\"",
        ),
        (
            "[[objects]]\nshape = { type = \"sphere\", center = [0, 0, 0], radius = 1 }\n\
             material = \"red\"\ntransform = { scale = \"2\" }",
            "scene.toml:23:23",
            "objects[0].transform.scale",
            "must be a number (the same scale on every axis) or [sx, sy, sz]",
        ),
        (
            "[[objects]]\nshape = { type = \"sphere\", center = [0, 0, 0], radius = 1 }\n\
             material = \"red\"\ntransform = { rotate = 30 }",
            "scene.toml:23:24",
            "objects[0].transform.rotate",
            "expected a rotation table { axis = [x, y, z], angle_deg = a }",
        ),
    ];
    for (extra, place, key, message) in cases {
        let dir = TestDir::new("wrong-type-words");
        dir.write("scene.toml", &scene_with(extra));
        scene_error(&dir.render(&[]), place, key, &[message]);
        let stderr = String::from_utf8_lossy(&dir.render(&[]).stderr).into_owned();
        assert!(!stderr.contains("Def"), "{stderr}");
    }
}

#[test]
fn numbers_beyond_32_bits_are_named_as_such() {
    // The renderer computes in f32: 1e39 overflows it, 1e-50 rounds to 0
    let dir = TestDir::new("f32-range");
    for (radius, message) in [
        (
            "1e39",
            "must be a finite 32-bit number (at most 3.4028235e38 in magnitude), got 1e39",
        ),
        (
            "1e-50",
            "must be > 0 as a 32-bit number (at least 1e-45), got 1e-50, which rounds to 0",
        ),
    ] {
        dir.write(
            "scene.toml",
            &object(
                &format!("type = \"sphere\", center = [0, 0, 0], radius = {radius}"),
                "red",
            ),
        );
        scene_error(
            &dir.render(&[]),
            "scene.toml:21:57",
            "objects[0].shape.radius",
            &[message],
        );
    }
}

#[test]
fn layers_too_thin_for_the_ray_length_are_refused() {
    // 1e-6 m layers over the default 10 km: 10¹⁰ refractions per ray, a
    // render that would not end
    let dir = TestDir::new("thin-layers");
    dir.write(
        "scene.toml",
        &scene_with(
            "[atmosphere]\nprofile = { type = \"linear\", n0 = 1.0003, gradient_per_m = -1e-6 }\n\
             curve = \"layered\"\nlayer_m = 1e-6",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:11",
        "atmosphere.layer_m",
        &["cross up to 1.0e10 layers; at most 1e7"],
    );
}

/// Checks that a failed run left nothing but its inputs in `dir`.
fn nothing_written(dir: &TestDir, inputs: &[&str]) {
    let entries = dir.entries();
    assert!(
        entries.iter().all(|e| inputs.contains(&e.as_str())),
        "{entries:?}"
    );
}

/// A scene with material `x` (`[materials.x]` on line 20, `x_body` from
/// line 21) on a sphere.
fn material_x(x_body: &str) -> String {
    scene_with(&format!(
        "[materials.x]\n{x_body}\n\n[[objects]]\nshape = {{ {SPHERE} }}\nmaterial = \"x\""
    ))
}

#[test]
fn errors_inside_a_csv_name_its_line_and_the_value_as_written() {
    // Not the scene's key alone, the file's last line, or a value
    // interpolated between rows
    let dir = TestDir::new("csv-values");
    dir.write(
        "x.csv",
        "# measured\nwavelength_nm,value\n380,0.1\n450,0.2\n500,0.3\n600,0.4\n700,-0.2\n830,0.5\n",
    );
    dir.write("big.csv", "400,0.1\n500,1e39\n600,0.2\n");
    dir.write("n.csv", "wavelength_nm,n\n400,1.5\n500,0.5\n600,1.4\n");
    let inputs = ["big.csv", "n.csv", "scene.toml", "x.csv"];
    let cases = [
        (
            material_x("type = \"diffuse\"\nreflectance = { type = \"file\", path = \"x.csv\" }"),
            "scene.toml:22:39",
            "materials.x.reflectance.path",
            "x.csv:7: value -0.2 is outside [0, 1], the range of a reflectance",
        ),
        (
            point_light(r#"{ type = "file", path = "big.csv" }"#),
            "scene.toml:23:36",
            "lights[0].spectrum.path",
            "big.csv:2: value 1e39 is beyond the 32-bit range",
        ),
        (
            material_x("type = \"dielectric\"\nior = { type = \"file\", path = \"n.csv\" }"),
            "scene.toml:22:31",
            "materials.x.ior.path",
            "n.csv:3: value 0.5 is below 1: an index of refraction must be >= 1",
        ),
    ];
    for (scene, place, key, message) in cases {
        dir.write("scene.toml", &scene);
        scene_error(&dir.render(&[]), place, key, &[message]);
        nothing_written(&dir, &inputs);
    }
}

#[test]
fn numbers_whose_matrices_overflow_32_bits_name_their_own_key() {
    // 3e38 is a 32-bit number, but a sphere's matrix holds radius³ and a
    // camera normalises look_at − position through its squared length
    let dir = TestDir::new("f32-derived");
    let cases = [
        (
            object(
                r#"type = "sphere", center = [0, 0, 0], radius = 3e38"#,
                "red",
            ),
            "scene.toml:21:57",
            "objects[0].shape.radius",
            "must be from 2.274e-13 to 6.981e12 m here, got 3e38",
        ),
        (
            format!("{}transform = {{ scale = 3e38 }}\n", object(SPHERE, "red")),
            "scene.toml:23:23",
            "objects[0].transform.scale",
            "sx·sy·sz = 2.700e115, must lie within 32-bit range",
        ),
        (
            object(SPHERE, "red").replace(
                "position = [0.0, 0.0, -5.0]",
                "position = [0.0, 0.0, -3e38]",
            ),
            "scene.toml:8:12",
            "camera.position",
            "puts look_at 3.000e38 m from position; at most 1.845e19 m",
        ),
    ];
    for (scene, place, key, message) in cases {
        dir.write("scene.toml", &scene);
        scene_error(&dir.render(&[]), place, key, &[message]);
        nothing_written(&dir, &["scene.toml"]);
    }
}

#[test]
fn dates_tables_and_arrays_inside_tagged_tables_name_the_inner_key() {
    // Shapes, the camera, materials, lights and spectra are tables with a
    // `type`: a wrong value inside one names its own key
    let dir = TestDir::new("tagged-inner");
    let cases = [
        (
            object(r#"type = "sphere", center = [0, 0, 0], radius = 1979-05-27"#, "red"),
            "scene.toml:21:57",
            "objects[0].shape.radius",
            "invalid type: a date or time, expected a number",
        ),
        (
            object(r#"type = "sphere", center = [0, 0, 0], radius = [1.0]"#, "red"),
            "scene.toml:21:57",
            "objects[0].shape.radius",
            "invalid type: sequence, expected a number",
        ),
        (
            object(SPHERE, "red").replace("fov_deg = 40.0", "fov_deg = { x = 1 }"),
            "scene.toml:10:11",
            "camera.fov_deg",
            "invalid type: map, expected a number",
        ),
        (
            scene_with("[[lights]]\ntype = \"point\"\nposition = [0.0, 1979-05-27, 0.0]\nspectrum = 1.0"),
            "scene.toml:22:18",
            "lights[0].position[1]",
            "invalid type: a date or time, expected a number",
        ),
        (
            material_x(
                "type = \"coated\"\nbase = { type = \"dielectric\", ior = 1.5 }\nlayers = [{ ior = 1.5, thickness = 1979-05-27 }]",
            ),
            "scene.toml:23:36",
            "materials.x.layers[0].thickness",
            "invalid type: a date or time, expected a thickness in nm or a thickness table",
        ),
        (
            point_light(r#"{ type = "blackbody", temperature_k = { k = 1 } }"#),
            "scene.toml:23:50",
            "lights[0].spectrum.temperature_k",
            "invalid type: map, expected a number",
        ),
    ];
    for (scene, place, key, message) in cases {
        dir.write("scene.toml", &scene);
        scene_error(&dir.render(&[]), place, key, &[message]);
        nothing_written(&dir, &["scene.toml"]);
    }
}

#[test]
fn atmosphere_errors_name_the_key_that_is_wrong() {
    let dir = TestDir::new("air-keys");
    let air = |rest: &str| {
        scene_with(&format!(
            "[atmosphere]\nprofile = {{ type = \"air\", temperature = [[0.0, 288.0], [1000.0, {rest} }}"
        ))
    };
    let cases = [
        (
            air("281.5]], pressure_pa = -5.0"),
            "scene.toml:21:88",
            "atmosphere.profile.pressure_pa",
            "the surface pressure must be finite and > 0, got -5 Pa",
        ),
        (
            air("-1.0]]"),
            "scene.toml:21:65",
            "atmosphere.profile.temperature[1][1]",
            "the temperature of point 1 must be finite and > 0, got -1 K",
        ),
    ];
    for (scene, place, key, message) in cases {
        dir.write("scene.toml", &scene);
        scene_error(&dir.render(&[]), place, key, &[message]);
        nothing_written(&dir, &["scene.toml"]);
    }
}

#[test]
#[should_panic(expected = "\"not supported\" twice")]
fn the_doubled_words_check_finds_a_doubled_negation() {
    no_doubled_words(
        "error: x.exr: file versions other than 2.0 are not supported is not supported",
    );
}

#[test]
#[should_panic(expected = "doubled word")]
fn the_doubled_words_check_finds_a_word_twice_in_a_row() {
    no_doubled_words("error: x.toml:1:1: a: the the radius");
}

#[test]
fn a_closed_output_stream_is_no_panic() {
    // A reader that stops reading (`newton check bad.toml 2>&1 | head -1`)
    // closes the pipe: the error and its excerpt then meet a broken pipe,
    // where `eprintln!` would panic (exit 101). The exit code must stay the
    // command's own, here 2 for the scene error
    let dir = TestDir::new("closed-pipe");
    dir.write("bad.toml", "[render]\nwidth = \"x\"\n");
    for closed in ["stdout", "stderr"] {
        let mut command = Command::new(env!("CARGO_BIN_EXE_newton"));
        command.current_dir(&dir.0).args(["check", "bad.toml"]);
        command.stdout(std::process::Stdio::piped());
        command.stderr(std::process::Stdio::piped());
        let mut child = command.spawn().unwrap();
        // Close the read end before the child writes
        match closed {
            "stdout" => drop(child.stdout.take()),
            _ => drop(child.stderr.take()),
        }
        let status = child.wait().unwrap();
        assert_eq!(status.code(), Some(2), "closed {closed}: {status}");
    }
}

#[test]
fn roughness_beyond_one() {
    let dir = TestDir::new("roughness-beyond-one");
    dir.write(
        "scene.toml",
        &scene_with("[materials.metal]\ntype = \"conductor\"\nmetal = \"Au\"\nroughness = 1.5"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:13",
        "materials.metal.roughness",
        &["must be a GGX α from 0 (smooth) to 1, got 1.5"],
    );
}

#[test]
fn anisotropic_roughness_beyond_one() {
    let dir = TestDir::new("anisotropic-roughness-beyond-one");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.metal]\ntype = \"conductor\"\nmetal = \"Au\"\nroughness = [0.1, 1.5]",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:19",
        "materials.metal.roughness[1]",
        &["must be a GGX α from 0 (smooth) to 1, got 1.5"],
    );
}

#[test]
fn multiple_scattering_is_a_boolean() {
    let dir = TestDir::new("multiple-scattering-boolean");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.metal]\ntype = \"conductor\"\nmetal = \"Au\"\nroughness = 0.5\n\
             multiple_scattering = \"yes\"",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:24:23",
        "materials.metal.multiple_scattering",
        &["invalid type: string \"yes\", expected a boolean"],
    );
}

#[test]
fn a_layered_coat_must_be_a_dielectric() {
    let dir = TestDir::new("layered-coat");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.paint]\ntype = \"layered\"\ncoat = { type = \"diffuse\" }\n\
             base = { type = \"diffuse\" }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:17",
        "materials.paint.coat.type",
        &["must be \"dielectric\", or \"coated\" on a dielectric base"],
    );
}

#[test]
fn a_layered_mirror_is_refused() {
    let dir = TestDir::new("layered-mirror");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.paint]\ntype = \"layered\"\ncoat = { type = \"dielectric\" }\n\
             base = { type = \"conductor\", metal = \"Au\" }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:8",
        "materials.paint.coat.roughness",
        &[
            "a smooth coat over a smooth metal reflects as a mirror",
            "use \"coated\"",
        ],
    );
}

#[test]
fn a_layered_walk_needs_a_sample() {
    let dir = TestDir::new("layered-samples");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.paint]\ntype = \"layered\"\ncoat = { type = \"dielectric\" }\n\
             base = { type = \"diffuse\" }\nsamples = 0",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:24:11",
        "materials.paint.samples",
        &["must be at least 1, got 0"],
    );
}

#[test]
fn roughness_of_one_element() {
    let dir = TestDir::new("roughness-one-element");
    dir.write(
        "scene.toml",
        &scene_with("[materials.metal]\ntype = \"conductor\"\nmetal = \"Au\"\nroughness = [0.1]"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:13",
        "materials.metal.roughness",
        &["invalid length 1, expected a GGX α (a number), two [α_u, α_v], or a roughness map"],
    );
}

#[test]
fn a_rough_base_under_thin_film_layers() {
    let dir = TestDir::new("rough-coated-base");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.film]\ntype = \"coated\"\n\
             base = { type = \"conductor\", metal = \"Ti\", roughness = 0.2 }\n\
             layers = [{ ior = 2.4, thickness = 100.0 }]",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:56",
        "materials.film.base.roughness",
        &["must be 0 in a coated material's base"],
    );
}

#[test]
fn a_soap_film_takes_no_multiple_scattering() {
    let dir = TestDir::new("soap-film-multiple-scattering");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.film]\ntype = \"soap_film\"\nthickness = 400\nroughness = 0.2\n\
             multiple_scattering = true",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:24:1",
        "materials.film.multiple_scattering",
        &["unknown key `multiple_scattering`", "`roughness`"],
    );
}

#[test]
fn a_missing_image_texture() {
    let dir = TestDir::new("missing-texture");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.wood]\ntype = \"diffuse\"\n\
             reflectance = { type = \"image\", path = \"wood.png\" }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:40",
        "materials.wood.reflectance.path",
        &["wood.png: no such image file"],
    );
}

#[test]
fn a_missing_image_texture_on_a_mirror() {
    // Every colour key reads its picture as the diffuse colour does, and a
    // bad one is the same exit-2 error at its own key
    let dir = TestDir::new("missing-mirror-texture");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.glass]\ntype = \"mirror\"\n\
             reflectance = { type = \"image\", path = \"tarnish.png\" }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:40",
        "materials.glass.reflectance.path",
        &["tarnish.png: no such image file"],
    );
}

#[test]
fn an_image_texture_of_the_wrong_type_as_a_specular_colour() {
    let dir = TestDir::new("jpeg-specular-texture");
    dir.write("shine.jpg", "jpeg");
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.plastic]\ntype = \"phong\"\n\
             specular = { type = \"image\", path = \"shine.jpg\" }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:37",
        "materials.plastic.specular.path",
        &["shine.jpg", "valid: .png (sRGB) or .exr (linear)"],
    );
}

#[test]
fn an_image_texture_as_an_emission() {
    let dir = TestDir::new("texture-emission");
    dir.write("glow.png", "not read");
    dir.write(
        "scene.toml",
        &point_light("{ type = \"image\", path = \"glow.png\" }"),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:23:21",
        "lights[0].spectrum.type",
        &[
            "an image texture is taken only as a material's colour",
            "`mirror` material",
        ],
    );
}

#[test]
fn a_spectral_texture_with_a_negative_reflectance() {
    // A spectral OpenEXR's reflectance channels T.<λ> must hold
    // reflectances: the message names the file, the channel, the pixel
    // and what is valid
    use exr::prelude::{AnyChannel, AnyChannels, FlatSamples, Image, WritableImage};
    let dir = TestDir::new("spectral-texture-negative");
    let channels = [("T.500nm", 0.5f32), ("T.600nm", -0.25)]
        .into_iter()
        .map(|(name, v)| AnyChannel::new(name, FlatSamples::F32(vec![v; 4])))
        .collect();
    Image::from_channels((2, 2), AnyChannels::sort(channels))
        .write()
        .to_file(dir.0.join("scan.exr"))
        .unwrap();
    dir.write(
        "scene.toml",
        &scene_with(
            "[materials.scan]\ntype = \"diffuse\"\n\
             reflectance = { type = \"image\", path = \"scan.exr\" }",
        ),
    );
    scene_error(
        &dir.render(&[]),
        "scene.toml:22:40",
        "materials.scan.reflectance.path",
        &[
            "scan.exr: channel \"T.600nm\" holds -0.25 at pixel (0, 0)",
            "valid: a reflectance, finite and from 0 to 1",
        ],
    );
}
