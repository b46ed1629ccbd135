//! Polarised spectral EXRs (Fichet, Pacanowski & Wilkie 2021, §3): the
//! Stokes channels `S1`–`S3` read beside `S0`, `newton spectral info`,
//! `pixel` and `to-png --dolp/--aolp` on files of known Stokes states written
//! here with the `exr` crate, and on ART's `Polarised.exr`
//! (tests/fixtures/art/) against what OpenImageIO reads from it
//! (tests/fixtures/polarised_art_pixels.csv, from
//! validation/export_polarised_fixture.py).

use std::fs;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::atomic::{AtomicU64, Ordering};

use exr::meta::attribute::{AttributeValue, Text};
use exr::prelude::{
    AnyChannel, AnyChannels, Encoding, FlatSamples, Image, Layer, LayerAttributes, WritableImage,
};
use newton::film::spectral_exr::{read_spectral_exr, Handedness};

const WAVELENGTHS: [&str; 3] = ["450,000000nm", "550,000000nm", "650,000000nm"];
/// S0 of every pixel at the three wavelengths: exact in f32 and in print.
const S0: [f32; 3] = [1.0, 2.0, 0.5];

/// The states of the six pixels of [`write_states`], left to right, as
/// (S1, S2, S3) / S0: unpolarised; horizontal; +45°; vertical; DoLP 0.5 at
/// 30° (S1 = 0.5 cos 60°, S2 = 0.5 sin 60°); right circular.
fn states() -> [[f32; 3]; 6] {
    let r = 60f32.to_radians();
    [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [-1.0, 0.0, 0.0],
        [0.5 * r.cos(), 0.5 * r.sin(), 0.0],
        [0.0, 0.0, 1.0],
    ]
}

/// A fresh folder under the system temporary folder, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        static N: AtomicU64 = AtomicU64::new(0);
        let n = N.fetch_add(1, Ordering::Relaxed);
        let dir =
            std::env::temp_dir().join(format!("newton-stokes-{tag}-{}-{n}", std::process::id()));
        let _ = fs::remove_dir_all(&dir);
        fs::create_dir_all(&dir).unwrap();
        TempDir(dir)
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = fs::remove_dir_all(&self.0);
    }
}

/// Writes the six [`states`] as a 6 × 1 f32 EXR with the Stokes components
/// in `components` (0–3) and the given `polarisationHandedness`; S3 is
/// multiplied by `s3_scale`.
fn write_states(path: &Path, components: &[usize], handedness: Option<&str>, s3_scale: f32) {
    let mut attributes = LayerAttributes::default();
    for (name, value) in [
        ("spectralLayoutVersion", Some("1.0")),
        ("emissiveUnits", Some("W.m^-2.sr^-1")),
        ("polarisationHandedness", handedness),
    ] {
        if let Some(value) = value {
            attributes
                .other
                .insert(Text::from(name), AttributeValue::Text(Text::from(value)));
        }
    }
    let mut channels = Vec::new();
    for &k in components {
        for (i, lambda) in WAVELENGTHS.iter().enumerate() {
            let values: Vec<f32> = states()
                .iter()
                .map(|s| match k {
                    0 => S0[i],
                    3 => s[2] * S0[i] * s3_scale,
                    _ => s[k - 1] * S0[i],
                })
                .collect();
            channels.push(AnyChannel::new(
                format!("S{k}.{lambda}").as_str(),
                FlatSamples::F32(values),
            ));
        }
    }
    let layer = Layer::new(
        (6, 1),
        attributes,
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(channels.into()),
    );
    Image::from_layer(layer).write().to_file(path).unwrap();
}

fn newton(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_newton"))
        .args(args)
        .output()
        .unwrap()
}

fn stdout(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// One `error:` line, exit code 2, no panic; returns the line.
fn usage_error(out: &Output) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
    stderr
}

fn art() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/art/Polarised.exr")
}

#[test]
fn pixel_prints_the_four_stokes_components_of_known_states() {
    let dir = TempDir::new("pixel");
    let file = dir.0.join("states.exr");
    write_states(&file, &[0, 1, 2, 3], Some("right"), 1.0);
    let f = file.to_str().unwrap();
    let pixel = |x: &str| stdout(&newton(&["spectral", "pixel", f, x, "0"]));
    // Written by hand from the states: horizontal S1 = S0, +45° S2 = S0,
    // vertical S1 = −S0, circular S3 = S0
    let header = "wavelength_nm,S0,S1,S2,S3\n";
    assert_eq!(
        pixel("0"),
        format!("{header}450,1,0,0,0\n550,2,0,0,0\n650,0.5,0,0,0\n")
    );
    assert_eq!(
        pixel("1"),
        format!("{header}450,1,1,0,0\n550,2,2,0,0\n650,0.5,0.5,0,0\n")
    );
    assert_eq!(
        pixel("2"),
        format!("{header}450,1,0,1,0\n550,2,0,2,0\n650,0.5,0,0.5,0\n")
    );
    assert_eq!(
        pixel("3"),
        format!("{header}450,1,-1,0,0\n550,2,-2,0,0\n650,0.5,-0.5,0,0\n")
    );
    assert_eq!(
        pixel("5"),
        format!("{header}450,1,0,0,1\n550,2,0,0,2\n650,0.5,0,0,0.5\n")
    );
    // The partial state: the f32 values written, read back bit for bit
    let partial = pixel("4");
    let rows: Vec<Vec<f32>> = partial
        .lines()
        .skip(1)
        .map(|l| l.split(',').skip(1).map(|v| v.parse().unwrap()).collect())
        .collect();
    let s = states()[4];
    for (i, row) in rows.iter().enumerate() {
        let want = [S0[i], s[0] * S0[i], s[1] * S0[i], 0.0];
        assert_eq!(
            row.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            want.map(f32::to_bits),
            "{partial}"
        );
    }

    // info: the Stokes line and the mean DoLP of the six pixels,
    // (0 + 1 + 1 + 1 + 0.5 + 0) / 6 = 0.58333
    let info = stdout(&newton(&["spectral", "info", f]));
    for line in [
        "polarisation: S1, S2, S3 (3 channels each), polarisationHandedness = right\n",
        "mean DoLP of the luminance (CIE 1931 ȳ): 0.5833 over 6 of 6 pixels",
    ] {
        assert!(info.contains(line), "no {line:?} in\n{info}");
    }
    assert!(!info.contains("not read"), "{info}");
}

#[test]
fn dolp_and_aolp_pictures_have_the_documented_values() {
    let dir = TempDir::new("png");
    let file = dir.0.join("states.exr");
    write_states(&file, &[0, 1, 2, 3], Some("right"), 1.0);
    let (dolp, aolp, colour) = (
        dir.0.join("dolp.png"),
        dir.0.join("aolp.png"),
        dir.0.join("colour.png"),
    );
    stdout(&newton(&[
        "spectral",
        "to-png",
        file.to_str().unwrap(),
        "-o",
        colour.to_str().unwrap(),
        "--dolp",
        dolp.to_str().unwrap(),
        "--aolp",
        aolp.to_str().unwrap(),
    ]));
    let grey = image::open(&dolp).unwrap();
    let grey = grey.as_luma8().expect("an 8-bit grey PNG");
    let rgb = image::open(&aolp).unwrap();
    let rgb = rgb.as_rgb8().expect("an 8-bit RGB PNG");
    assert_eq!((grey.dimensions(), rgb.dimensions()), ((6, 1), (6, 1)));
    // DoLP, linear: 0, 1, 1, 1, 0.5 (255 × 0.5 = 127.5, so 127 or 128 after
    // the f32 values' rounding), circular 0
    let codes: Vec<u8> = (0..6).map(|x| grey.get_pixel(x, 0).0[0]).collect();
    assert_eq!(
        [codes[0], codes[1], codes[2], codes[3], codes[5]],
        [0, 255, 255, 255, 0]
    );
    assert!(codes[4].abs_diff(128) <= 1, "{codes:?}");
    // AoLP: HSV with hue 2·AoLP, value DoLP (docs/spectral-exr.md): 0° red,
    // +45° hue 90° (R = 0.5), 90° cyan, 30° at DoLP 0.5 hue 60° (yellow at
    // half value), unpolarised and circular black; ±1 for 8-bit rounding
    let want: [[u8; 3]; 6] = [
        [0, 0, 0],
        [255, 0, 0],
        [128, 255, 0],
        [0, 255, 255],
        [128, 128, 0],
        [0, 0, 0],
    ];
    for (x, want) in want.iter().enumerate() {
        let got = rgb.get_pixel(x as u32, 0).0;
        assert!(
            got.iter().zip(want).all(|(g, w)| g.abs_diff(*w) <= 1),
            "pixel {x}: {got:?}, want {want:?}"
        );
    }
    // The colour PNG is the S0 image's, as without the new outputs
    assert!(image::open(&colour).is_ok());
}

#[test]
fn art_polarised_file_reads_what_openimageio_reads() {
    let image = read_spectral_exr(art()).unwrap();
    assert!(image.is_polarised());
    assert_eq!(image.handedness(), Some(Handedness::Right));
    assert_eq!(image.handedness_attribute(), Some("right"));
    assert!(
        image.unread_groups().is_empty(),
        "{:?}",
        image.unread_groups()
    );
    let text = fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/polarised_art_pixels.csv"),
    )
    .unwrap();
    let mut rows = 0;
    for line in text.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let f: Vec<&str> = line.split(',').collect();
        let (x, y): (u32, u32) = (f[0].parse().unwrap(), f[1].parse().unwrap());
        let lambda: f64 = f[2].parse().unwrap();
        let i = image
            .wavelengths_nm()
            .iter()
            .position(|&l| l == lambda)
            .unwrap_or_else(|| panic!("no channel at {lambda} nm"));
        for k in 0..4 {
            // The file's channels are f32, printed widened to f64 by the
            // script: exact, so the bits must agree
            let want = f[3 + k].parse::<f64>().unwrap() as f32;
            let got = image.stokes_band(k, i).unwrap()[(y * 32 + x) as usize];
            assert_eq!(got.to_bits(), want.to_bits(), "S{k} ({x}, {y}) {lambda} nm");
        }
        rows += 1;
    }
    assert_eq!(rows, 8 * 8);

    let info = stdout(&newton(&["spectral", "info", art().to_str().unwrap()]));
    assert!(
        info.contains(
            "polarisation: S1, S2, S3 (8 channels each), polarisationHandedness = right\n"
        ),
        "{info}"
    );
    assert!(!info.contains("not read"), "{info}");
    assert!(info.contains("  polarisationHandedness = right"), "{info}");
    let csv = stdout(&newton(&[
        "spectral",
        "pixel",
        art().to_str().unwrap(),
        "16",
        "16",
    ]));
    assert!(csv.starts_with("wavelength_nm,S0,S1,S2,S3\n400,"), "{csv}");
    assert_eq!(csv.lines().count(), 9);
}

#[test]
fn dolp_on_an_unpolarised_file_is_a_usage_error_and_writes_nothing() {
    let dir = TempDir::new("unpolarised");
    let file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fixtures/spectral/emissive_nm6.exr");
    let png = dir.0.join("colour.png");
    for flag in ["--dolp", "--aolp"] {
        let out = newton(&[
            "spectral",
            "to-png",
            file.to_str().unwrap(),
            "-o",
            png.to_str().unwrap(),
            flag,
            dir.0.join("p.png").to_str().unwrap(),
        ]);
        let line = usage_error(&out);
        assert!(
            line.contains(&format!("{flag}: {}", file.display()))
                && line.contains("has no S1–S3 channels"),
            "{line}"
        );
    }
    assert_eq!(fs::read_dir(&dir.0).unwrap().count(), 0);
    // Nothing to write at all
    let out = newton(&["spectral", "to-png", file.to_str().unwrap()]);
    assert!(usage_error(&out).contains("nothing to write"));
    // Two outputs on one file
    let out = newton(&[
        "spectral",
        "to-png",
        art().to_str().unwrap(),
        "--dolp",
        png.to_str().unwrap(),
        "--aolp",
        png.to_str().unwrap(),
    ]);
    assert!(usage_error(&out).contains("the same file as --dolp"));
}

#[test]
fn a_file_without_s3_reads_s0_and_says_what_is_missing() {
    let dir = TempDir::new("partial");
    let file = dir.0.join("no_s3.exr");
    write_states(&file, &[0, 1, 2], Some("right"), 1.0);
    let image = read_spectral_exr(&file).unwrap();
    assert!(!image.is_polarised());
    assert_eq!(image.spectrum(2, 0).unwrap(), S0);
    assert_eq!(
        image.unread_groups(),
        [("S1".to_string(), 3), ("S2".to_string(), 3)]
    );
    let info = image.info();
    for line in [
        "polarisation: not read, no S3: a Stokes vector needs all of S1, S2 and S3 \
         (polarisationHandedness = right)",
        "not read: S1 (3 channels), S2 (3 channels)",
    ] {
        assert!(info.contains(line), "no {line:?} in\n{info}");
    }
    // pixel keeps the unpolarised form; --aolp says why
    let f = file.to_str().unwrap();
    let csv = stdout(&newton(&["spectral", "pixel", f, "1", "0"]));
    assert_eq!(csv, "wavelength_nm,value\n450,1\n550,2\n650,0.5\n");
    let out = newton(&[
        "spectral",
        "to-png",
        f,
        "--aolp",
        dir.0.join("a.png").to_str().unwrap(),
    ]);
    let line = usage_error(&out);
    assert!(
        line.contains("has no S1–S3 channels") && line.contains("no S3"),
        "{line}"
    );
}

#[test]
fn handedness_left_flips_s3_and_an_unknown_one_is_not_read() {
    let dir = TempDir::new("handedness");
    let file = dir.0.join("left.exr");
    write_states(&file, &[0, 1, 2, 3], Some("left"), 1.0);
    let image = read_spectral_exr(&file).unwrap();
    assert_eq!(image.handedness(), Some(Handedness::Left));
    // Circular pixel 5: stored S3 = S0, read as −S0 (left-handed)
    assert_eq!(image.stokes_band(3, 1).unwrap()[5], -2.0);
    assert_eq!(image.stokes_band(1, 1).unwrap()[1], 2.0);
    assert!(image
        .info()
        .contains("polarisationHandedness = left (S3 read with its sign flipped"));

    // No attribute: read as right
    write_states(&file, &[0, 1, 2, 3], None, 1.0);
    let image = read_spectral_exr(&file).unwrap();
    assert_eq!(image.handedness(), Some(Handedness::Right));
    assert_eq!(image.stokes_band(3, 1).unwrap()[5], 2.0);
    assert!(image
        .info()
        .contains("polarisationHandedness absent (read as right)"));

    // NaN in S3 is data, counted with S0's
    write_states(&file, &[0, 1, 2, 3], None, f32::NAN);
    let image = read_spectral_exr(&file).unwrap();
    assert_eq!(image.non_finite_count(), 6 * 3);
    assert!(image.info().contains("non-finite values: 18"));

    // Another value: S3's sign unknown, so S1–S3 are listed, S0 is read
    write_states(&file, &[0, 1, 2, 3], Some("clockwise"), 1.0);
    let image = read_spectral_exr(&file).unwrap();
    assert!(!image.is_polarised());
    assert_eq!(image.unread_groups().len(), 3);
    assert!(
        image
            .info()
            .contains("polarisation: not read, polarisationHandedness is clockwise"),
        "{}",
        image.info()
    );
}
