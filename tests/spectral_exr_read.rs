//! Reading spectral OpenEXR files in the layout of Fichet, Pacanowski & Wilkie
//! (JCGT 10(3), 2021): the fixtures in `tests/fixtures/spectral/`, written by
//! colour-science 0.4.7's `write_spectral_image_Fichet2021` and by OpenImageIO
//! (`validation/make_spectral_exr_fixtures.py`, which also wrote what
//! colour-science reads back from them and its XYZ and sRGB of every pixel),
//! and files made here with the `exr` crate for what those tools cannot write
//! (f16 channels, subsampling, several parts, NaN).

use std::collections::HashMap;
use std::fs;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use exr::meta::attribute::{AttributeValue, Text};
use exr::prelude::{
    f16, AnyChannel, AnyChannels, Encoding, FlatSamples, Image, Layer, LayerAttributes,
    WritableImage,
};
use newton::film::spectral_exr::{
    read_reflectance_exr, read_spectral_exr, Illuminant, SpectralExrError, SpectralImage,
    SpectralKind,
};
use newton::spectrum::Observer;

const VALID: [&str; 6] = [
    "emissive_nm6.exr",
    "emissive_colour_default.exr",
    "reflective.exr",
    "polarised.exr",
    "frequency_thz.exr",
    "mixed_units.exr",
];

fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/fixtures/spectral")
        .join(name)
}

fn read_fixture(name: &str) -> SpectralImage {
    read_spectral_exr(fixture(name)).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// The rows of a fixture CSV after its `#` comments and header, split at commas.
fn csv_rows(name: &str) -> Vec<Vec<String>> {
    let text = fs::read_to_string(fixture(name)).unwrap();
    text.lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect()
}

/// A fresh folder under the system temporary folder, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> Self {
        static N: AtomicU64 = AtomicU64::new(0);
        let n = N.fetch_add(1, Ordering::Relaxed);
        let dir = std::env::temp_dir().join(format!(
            "newton-spectral-read-{tag}-{}-{n}",
            std::process::id()
        ));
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

/// Channels to write: name and samples.
type Channels<'a> = Vec<(&'a str, FlatSamples)>;
/// Header attributes to write.
type Attributes<'a> = Vec<(&'a str, AttributeValue)>;

/// Writes a one-part EXR of `width` × `height` with the given channels and
/// string attributes, the way another program might.
fn write_exr(
    path: &Path,
    (width, height): (usize, usize),
    channels: Channels,
    attributes: &[(&str, AttributeValue)],
) {
    let mut layer_attributes = LayerAttributes::default();
    for (name, value) in attributes {
        layer_attributes
            .other
            .insert(Text::from(*name), value.clone());
    }
    let list: Vec<_> = channels
        .into_iter()
        .map(|(name, samples)| AnyChannel::new(name, samples))
        .collect();
    let layer = Layer::new(
        (width, height),
        layer_attributes,
        Encoding::SMALL_LOSSLESS,
        AnyChannels::sort(list.into()),
    );
    Image::from_layer(layer).write().to_file(path).unwrap();
}

fn text(value: &str) -> AttributeValue {
    AttributeValue::Text(Text::from(value))
}

fn layout() -> Attributes<'static> {
    vec![
        ("spectralLayoutVersion", text("1.0")),
        ("emissiveUnits", text("W.m^-2.sr^-1")),
    ]
}

fn f32s(values: &[f32]) -> FlatSamples {
    FlatSamples::F32(values.to_vec())
}

fn message(result: Result<SpectralImage, SpectralExrError>) -> String {
    match result {
        Ok(_) => panic!("the file was accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn reads_what_colour_science_reads_wavelengths_and_exact_values() {
    let mut expected: HashMap<String, Vec<(u32, u32, f64, f32)>> = HashMap::new();
    for row in csv_rows("expected_spectra.csv") {
        expected.entry(row[0].clone()).or_default().push((
            row[1].parse().unwrap(),
            row[2].parse().unwrap(),
            row[3].parse().unwrap(),
            // repr of an f32 widened to f64: exact, so the cast back is too
            row[4].parse::<f64>().unwrap() as f32,
        ));
    }
    for name in VALID {
        let image = read_fixture(name);
        assert_eq!((image.width(), image.height()), (4, 3), "{name}");
        let rows = &expected[name];
        let n = image.wavelengths_nm().len();
        assert_eq!(n, 6, "{name}");
        assert_eq!(rows.len(), 4 * 3 * n, "{name}");
        for (pixel, chunk) in rows.chunks(n).enumerate() {
            let (x, y) = (chunk[0].0, chunk[0].1);
            assert_eq!((y * 4 + x) as usize, pixel, "{name}: fixture order");
            let spectrum = image.spectrum(x, y).unwrap();
            for (i, &(_, _, lambda_nm, value)) in chunk.iter().enumerate() {
                // colour-science converts units in two roundings
                // (`v *= prefix; v *= 1e9`, or `c / v * 1e9`), newton in one:
                // they may differ by an ulp or two, ~2e-16 relative
                let got = image.wavelengths_nm()[i];
                assert!(
                    (got - lambda_nm).abs() <= 1e-12 * lambda_nm,
                    "{name}: wavelength {i} is {got}, colour-science {lambda_nm}"
                );
                assert_eq!(
                    spectrum[i].to_bits(),
                    value.to_bits(),
                    "{name} ({x}, {y}) at {lambda_nm} nm"
                );
            }
        }
        let kind = if name == "reflective.exr" {
            SpectralKind::Reflective
        } else {
            SpectralKind::Emissive
        };
        assert_eq!(image.kind(), kind, "{name}");
        assert_eq!(image.non_finite_count(), 0);
    }
}

#[test]
fn channel_names_and_order_are_the_files() {
    // Frequencies: the highest frequency is the shortest wavelength
    let thz = read_fixture("frequency_thz.exr");
    assert_eq!(thz.channel_names()[0], "S0.749,481145THz");
    assert!(thz.wavelengths_nm().windows(2).all(|w| w[0] < w[1]));
    let mixed = read_fixture("mixed_units.exr");
    assert_eq!(
        mixed.channel_names(),
        [
            "S0.400nm",
            "S0.0,46um",
            "S0.5,2e-7m",
            "S0.580000pm",
            "S0.0,00064mm",
            "S0.4,28274940e14Hz"
        ]
    );
    // Decimal-shifted parsing makes the metric spellings exact
    assert_eq!(
        mixed.wavelengths_nm()[..5],
        [400.0, 460.0, 520.0, 580.0, 640.0]
    );
    let nm6 = read_fixture("emissive_nm6.exr");
    assert_eq!(nm6.channel_names()[3], "S0.580,000000nm");
    assert_eq!(
        nm6.wavelengths_nm(),
        [400.0, 460.0, 520.0, 580.0, 640.0, 700.0]
    );
    assert_eq!(nm6.other_channels(), ["B", "G", "R"]);
    assert_eq!(nm6.layout_version(), Some("1.0"));
    assert_eq!(nm6.emissive_units(), Some("W.m^-2.sr^-1"));
    let default = read_fixture("emissive_colour_default.exr");
    assert_eq!(default.channel_names()[3], "S0.563,0625nm");
    assert_eq!(default.layout_version(), None);
    assert_eq!(default.emissive_units(), None);
}

#[test]
fn colours_match_colour_science() {
    let mut images: HashMap<String, SpectralImage> = HashMap::new();
    let mut checked = 0;
    for row in csv_rows("expected_colour.csv") {
        let image = images
            .entry(row[0].clone())
            .or_insert_with(|| read_fixture(&row[0]));
        let illuminant = match row[1].as_str() {
            "E" => Illuminant::E,
            "D65" => Illuminant::D65,
            other => panic!("illuminant {other}"),
        };
        let observer = match row[2].as_str() {
            "1931" => Observer::Cie1931,
            _ => Observer::Cie1964,
        };
        let (x, y): (usize, usize) = (row[3].parse().unwrap(), row[4].parse().unwrap());
        let numbers: Vec<f64> = row[5..11].iter().map(|v| v.parse().unwrap()).collect();
        let i = y * 4 + x;
        let xyz = image.to_xyz(Some(illuminant), observer).unwrap()[i];
        let rgb = image.to_rgb(Some(illuminant), observer).unwrap()[i];
        let what = format!("{} {} {} ({x}, {y})", row[0], row[1], row[2]);
        for c in 0..3 {
            // Both sides sum the same f64 products of the same tables, in a
            // different order and with the interpolation written differently:
            // a few ulps (2.3e-15 relative at most, measured), inside 1e-13
            let (got, want) = (xyz[c], numbers[c]);
            assert!(
                (got - want).abs() <= 1e-13 * want.abs().max(1.0),
                "{what}: XYZ[{c}] {got} vs {want}"
            );
            // RGB is rounded to f32 once at the end: half an ulp, 2^-24 relative
            let (got, want) = (f64::from(rgb[c]), numbers[3 + c]);
            assert!(
                (got - want).abs() <= 0.5 * f64::from(f32::EPSILON) * want.abs() + 1e-13,
                "{what}: RGB[{c}] {got} vs {want}"
            );
        }
        checked += 1;
    }
    // 5 emissive files under E and the reflective one under E and D65, each
    // for two observers, 12 pixels each
    assert_eq!(checked, (5 + 2) * 2 * 12);
}

#[test]
fn the_illuminant_lights_reflectances_only() {
    let reflective = read_fixture("reflective.exr");
    let d65 = reflective.to_rgb(Some(Illuminant::D65), Observer::Cie1931);
    assert_eq!(
        reflective.to_rgb(None, Observer::Cie1931).unwrap(),
        d65.unwrap(),
        "a reflective image is seen under D65 unless told"
    );
    let emissive = read_fixture("emissive_nm6.exr");
    assert_eq!(
        emissive.to_rgb(None, Observer::Cie1931).unwrap(),
        emissive
            .to_rgb(Some(Illuminant::E), Observer::Cie1931)
            .unwrap()
    );
    let err = emissive
        .to_rgb(Some(Illuminant::D65), Observer::Cie1931)
        .unwrap_err();
    let msg = err.to_string();
    assert!(msg.contains("emissive_nm6.exr"), "{msg}");
    assert!(msg.contains("reflective (T) images only"), "{msg}");
}

#[test]
fn info_describes_the_file() {
    let info = read_fixture("emissive_nm6.exr").info();
    for line in [
        "emissive_nm6.exr",
        "size: 4 x 3 pixels",
        "spectra: emissive (S0, radiance), 6 channels",
        "wavelengths: 400 to 700 nm, uniform spacing 60 nm",
        "spectralLayoutVersion: 1.0",
        "emissiveUnits: W.m^-2.sr^-1",
        "other channels: B, G, R",
        "  EV = ",
    ] {
        assert!(info.contains(line), "no {line:?} in\n{info}");
    }
    assert!(!info.contains("non-finite"), "{info}");

    let info = read_fixture("emissive_colour_default.exr").info();
    for line in [
        "wavelengths: 380.5 to 684.9 nm, spacing 60.75 to 60.9375 nm (non-uniform)",
        "spectralLayoutVersion: absent (read as 1.0)",
        "emissiveUnits: absent",
        // colour-science's 471-point colour-matching-function attributes
        "  X = 360.0000000nm:0.0001299;361.0000000nm:0.0001458;362.0000000n… (11303 characters)",
    ] {
        assert!(info.contains(line), "no {line:?} in\n{info}");
    }

    // S1–S3 are read beside S0 (tests/spectral_exr_stokes.rs for their values)
    let info = read_fixture("polarised.exr").info();
    assert!(
        info.contains("polarisation: S1, S2, S3 (6 channels each), polarisationHandedness = right"),
        "{info}"
    );
    assert!(!info.contains("not read"), "{info}");
    assert!(info.contains("  polarisationHandedness = right"), "{info}");
    let info = read_fixture("reflective.exr").info();
    assert!(
        info.contains("spectra: reflective (T, reflectance)"),
        "{info}"
    );
    let info = read_fixture("frequency_thz.exr").info();
    // Six decimals of THz put the wavelengths within 1e-6 nm of the 60 nm
    // grid: uniform to the relative 1e-6 that the spacing test allows
    assert!(
        info.contains("400 to 700 nm, uniform spacing 60 nm"),
        "{info}"
    );
}

#[test]
fn pixel_csv_round_trips_and_names_the_valid_range() {
    let image = read_fixture("emissive_nm6.exr");
    let csv = image.pixel_csv(3, 2).unwrap();
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some("wavelength_nm,value"));
    let spectrum = image.spectrum(3, 2).unwrap();
    let rows: Vec<(f64, f32)> = lines
        .map(|l| {
            let (a, b) = l.split_once(',').unwrap();
            (a.parse().unwrap(), b.parse().unwrap())
        })
        .collect();
    assert_eq!(rows.len(), 6);
    for (i, (lambda, v)) in rows.iter().enumerate() {
        assert_eq!(*lambda, image.wavelengths_nm()[i]);
        assert_eq!(v.to_bits(), spectrum[i].to_bits());
    }
    assert!(csv.starts_with("wavelength_nm,value\n400,"), "{csv}");

    for (x, y) in [(4, 0), (0, 3), (u64::MAX, 0)] {
        let msg = image.pixel_csv(x, y).unwrap_err().to_string();
        assert!(msg.contains("emissive_nm6.exr"), "{msg}");
        assert!(
            msg.contains("x must be in 0..=3 and y in 0..=2 (4x3 pixels)"),
            "{msg}"
        );
    }
}

#[test]
fn refuses_inconsistent_fixtures_naming_file_and_problem() {
    for (name, needles) in [
        (
            "rgb_only.exr",
            &["has no spectral channels", "its channels: B, G, R"][..],
        ),
        (
            "duplicate_wavelength.exr",
            &["\"S0.0,55um\" and \"S0.550nm\" are both at 550 nm"],
        ),
        (
            "bad_channel_name.exr",
            &["channel \"S0.6OOnm\" is in the S0 group", "\"6OO\""],
        ),
        (
            "unsupported_version.exr",
            &["spectralLayoutVersion is \"2.0\"; this reader knows version 1.0"],
        ),
    ] {
        let msg = message(read_spectral_exr(fixture(name)));
        assert!(msg.contains(name), "{msg}");
        for needle in needles {
            assert!(msg.contains(needle), "{name}: no {needle:?} in {msg}");
        }
    }
}

#[test]
fn refuses_missing_empty_foreign_and_truncated_files() {
    let dir = TempDir::new("bad");
    let missing = dir.0.join("missing.exr");
    let err = read_spectral_exr(&missing).unwrap_err();
    assert!(matches!(err, SpectralExrError::Io { .. }), "{err}");
    assert!(err
        .to_string()
        .starts_with(&format!("cannot read {}", missing.display())));

    let empty = dir.0.join("empty.exr");
    fs::write(&empty, b"").unwrap();
    let msg = message(read_spectral_exr(&empty));
    assert!(
        msg.contains("empty.exr is not an OpenEXR file (it is empty)"),
        "{msg}"
    );

    let png = dir.0.join("picture.exr");
    fs::write(&png, b"\x89PNG\r\n\x1a\n not an exr").unwrap();
    let msg = message(read_spectral_exr(&png));
    assert!(msg.contains("picture.exr is not an OpenEXR file"), "{msg}");
    assert!(msg.contains("magic number"), "{msg}");

    // Every truncation of a valid file is refused, naming the file
    let bytes = fs::read(fixture("emissive_nm6.exr")).unwrap();
    let cut = dir.0.join("cut.exr");
    for len in 0..bytes.len() {
        fs::write(&cut, &bytes[..len]).unwrap();
        let msg = message(read_spectral_exr(&cut));
        assert!(msg.contains("cut.exr"), "{len} bytes: {msg}");
    }
}

#[test]
fn damaged_files_give_errors_or_images_never_panics() {
    let dir = TempDir::new("flip");
    let bytes = fs::read(fixture("emissive_nm6.exr")).unwrap();
    let path = dir.0.join("flipped.exr");
    for i in 0..bytes.len() {
        let mut damaged = bytes.clone();
        damaged[i] ^= 0x5a;
        fs::write(&path, &damaged).unwrap();
        if let Ok(image) = read_spectral_exr(&path) {
            // A damaged pixel can still decode; what is read stays usable
            let _ = image.info();
            let _ = image.to_rgb(None, Observer::Cie1931);
        }
    }
}

#[test]
fn round_trip_of_a_file_written_here_f16_and_f32() {
    let dir = TempDir::new("round");
    let path = dir.0.join("mine.exr");
    let (w, h) = (3usize, 2usize);
    let values = |k: usize| -> Vec<f32> {
        (0..w * h)
            .map(|i| (k as f32 + 1.0) * 0.1 + i as f32 * 1e-3)
            .collect()
    };
    // Spellings a writer may choose; the f16 channel stores what f16 holds
    let half: Vec<f16> = values(2).into_iter().map(f16::from_f32).collect();
    write_exr(
        &path,
        (w, h),
        vec![
            ("S0.650,25nm", f32s(&values(3))),
            ("S0.0,4um", f32s(&values(0))),
            ("S0.5e2nm", FlatSamples::F16(half.clone())),
            ("S0.450,000nm", f32s(&values(1))),
            ("R", f32s(&values(9))),
            ("Y", f32s(&values(9))),
        ],
        &layout(),
    );
    let image = read_spectral_exr(&path).unwrap();
    assert_eq!((image.width(), image.height()), (3, 2));
    assert_eq!(image.wavelengths_nm(), [400.0, 450.0, 500.0, 650.25]);
    assert_eq!(image.band(0).unwrap(), values(0));
    assert_eq!(image.band(1).unwrap(), values(1));
    let widened: Vec<f32> = half.iter().map(|v| v.to_f32()).collect();
    assert_eq!(image.band(2).unwrap(), widened);
    assert_eq!(image.band(3).unwrap(), values(3));
    assert_eq!(image.other_channels(), ["R", "Y"]);
    assert_eq!(image.spectrum(2, 1).unwrap()[0], values(0)[5]);
}

#[test]
fn refuses_inconsistent_files_written_here() {
    let dir = TempDir::new("inconsistent");
    let path = dir.0.join("odd.exr");
    let px = [1.0f32, 2.0, 3.0, 4.0];
    let cases: Vec<(Channels, Attributes, &str)> = vec![
        (
            vec![
                ("S0.500nm", f32s(&px)),
                ("S0.600nm", f32s(&px)),
                ("S1.500nm", f32s(&px)),
            ],
            layout(),
            "its S1 channels are at other wavelengths than its S0 channels \
             (1 at 500 nm against 2 from 500 to 600 nm)",
        ),
        (
            vec![("S0.500nm", f32s(&px)), ("T.600nm", f32s(&px))],
            layout(),
            "its T channels are at other wavelengths than its S0 channels",
        ),
        (
            vec![("S1.500nm", f32s(&px)), ("R", f32s(&px))],
            layout(),
            "has no spectral channels (named like S0.550,000000nm or T.550nm in the layout \
             of Fichet et al. 2021); it has S1 channels but no S0 to go with them",
        ),
        (
            vec![("T.500nm.600nm", f32s(&px))],
            layout(),
            "it has only bi-spectral",
        ),
        (
            vec![("S0.500nm", f32s(&px)), ("S0.1,5nm.x", f32s(&px))],
            layout(),
            "channel \"S0.1,5nm.x\" is in the S0 group, but \"1,5nm.x\" does not end in a unit",
        ),
        (
            vec![("S0.500nm", f32s(&px))],
            vec![("spectralLayoutVersion", AttributeValue::F32(1.0))],
            "attribute spectralLayoutVersion is a float, not a string",
        ),
        (
            vec![("S0.500nm", f32s(&px))],
            vec![("spectralLayoutVersion", text("1.0beta"))],
            "spectralLayoutVersion is \"1.0beta\"",
        ),
    ];
    for (channels, attributes, needle) in cases {
        write_exr(&path, (2, 2), channels, &attributes);
        let msg = message(read_spectral_exr(&path));
        assert!(msg.contains("odd.exr"), "{msg}");
        assert!(msg.contains(needle), "no {needle:?} in {msg}");
    }

    // A later minor version of the layout is read
    write_exr(
        &path,
        (2, 2),
        vec![("S0.500nm", f32s(&px)), ("T.500nm", f32s(&px))],
        &[("spectralLayoutVersion", text("1.1"))],
    );
    let image = read_spectral_exr(&path).unwrap();
    assert_eq!(image.layout_version(), Some("1.1"));
    assert_eq!(image.unread_groups(), [("T".to_string(), 1)]);
}

#[test]
fn refuses_subsampled_spectral_channels() {
    // The exr crate writes no subsampled channel, so the header of a plain file
    // is patched: a channel-list entry is name\0, pixel type (i32), pLinear
    // (u8), 3 reserved bytes, xSampling (i32), ySampling (i32) (OpenEXR file
    // layout, "Attribute chlist")
    let dir = TempDir::new("subsampled");
    let path = dir.0.join("sub.exr");
    write_exr(
        &path,
        (2, 2),
        vec![("S0.500nm", f32s(&[1.0; 4])), ("S0.600nm", f32s(&[1.0; 4]))],
        &layout(),
    );
    let mut bytes = fs::read(&path).unwrap();
    let name = b"S0.600nm\0";
    let at = bytes
        .windows(name.len())
        .position(|w| w == name)
        .expect("the channel list names the channel")
        + name.len();
    bytes[at + 8..at + 12].copy_from_slice(&2i32.to_le_bytes());
    fs::write(&path, &bytes).unwrap();
    let msg = message(read_spectral_exr(&path));
    assert!(msg.contains("sub.exr"), "{msg}");
    assert!(
        msg.contains("channel \"S0.600nm\" is subsampled (2x1)"),
        "{msg}"
    );
}

#[test]
fn refuses_a_header_that_claims_more_memory_than_allowed_before_reading() {
    // dataWindow is a box2i attribute: name\0 "box2i"\0, size 16, then xMin,
    // yMin, xMax, yMax (i32); 100 000 x 100 000 pixels of 2 f32 channels
    // need 80 GB
    let dir = TempDir::new("huge");
    let path = dir.0.join("huge.exr");
    write_exr(
        &path,
        (2, 2),
        vec![("S0.500nm", f32s(&[1.0; 4])), ("S0.600nm", f32s(&[1.0; 4]))],
        &layout(),
    );
    let mut bytes = fs::read(&path).unwrap();
    let tag = b"dataWindow\0box2i\0";
    let at = bytes
        .windows(tag.len())
        .position(|w| w == tag)
        .expect("the header has a data window")
        + tag.len()
        + 4;
    bytes[at + 8..at + 12].copy_from_slice(&99_999i32.to_le_bytes());
    bytes[at + 12..at + 16].copy_from_slice(&99_999i32.to_le_bytes());
    fs::write(&path, &bytes).unwrap();
    let err = read_spectral_exr(&path).unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, SpectralExrError::TooLarge { .. }), "{msg}");
    assert!(
        msg.contains("huge.exr: 100000x100000 pixels in 2 channels need"),
        "{msg}"
    );
}

#[test]
fn refuses_spectral_channels_in_parts_of_different_sizes() {
    let dir = TempDir::new("parts");
    let path = dir.0.join("parts.exr");
    let layer = |name: &str, size: (usize, usize), channel: &str| {
        let samples = FlatSamples::F32(vec![0.5; size.0 * size.1]);
        Layer::new(
            size,
            LayerAttributes::named(name),
            Encoding::SMALL_LOSSLESS,
            AnyChannels::sort(vec![AnyChannel::new(channel, samples)].into()),
        )
    };
    let image = Image::from_layers(
        exr::meta::header::ImageAttributes::new(
            exr::meta::attribute::IntegerBounds::from_dimensions((3, 2)),
        ),
        vec![
            layer("a", (3, 2), "S0.500nm"),
            layer("b", (2, 2), "S0.600nm"),
        ],
    );
    image.write().to_file(&path).unwrap();
    let msg = message(read_spectral_exr(&path));
    assert!(msg.contains("parts.exr"), "{msg}");
    assert!(
        msg.contains("channel \"S0.600nm\" has 2x2 pixels but \"S0.500nm\" has 3x2"),
        "{msg}"
    );
}

#[test]
fn non_finite_values_are_read_and_counted() {
    let dir = TempDir::new("nan");
    let path = dir.0.join("nan.exr");
    write_exr(
        &path,
        (2, 2),
        vec![
            ("S0.500nm", f32s(&[1.0, f32::NAN, 1.0, 1.0])),
            ("S0.600nm", f32s(&[1.0, 1.0, f32::INFINITY, 1.0])),
        ],
        &layout(),
    );
    let image = read_spectral_exr(&path).unwrap();
    assert_eq!(image.non_finite_count(), 2);
    assert!(image.info().contains("non-finite values: 2"));
    assert!(image.pixel_csv(1, 0).unwrap().contains("500,NaN"));
    let rgb = image.to_rgb(None, Observer::Cie1931).unwrap();
    assert!(rgb[0].iter().all(|c| c.is_finite()));
    assert!(rgb[1].iter().all(|c| c.is_nan()));
}

#[test]
fn writes_the_png_atomically_through_the_film_writer() {
    let dir = TempDir::new("png");
    let image = read_fixture("reflective.exr");
    let out = dir.0.join("chart.png");
    image
        .write_png(&out, Some(Illuminant::D65), Observer::Cie1931, 0.0)
        .unwrap();
    let png = newton::film::to_srgb8(
        &image
            .to_rgb(Some(Illuminant::D65), Observer::Cie1931)
            .unwrap(),
        0.0,
    )
    .unwrap();
    let decoded = image::open(&out).unwrap();
    assert_eq!(decoded.as_rgb8().unwrap().as_raw(), &png);
    let names: Vec<_> = fs::read_dir(&dir.0).unwrap().collect();
    assert_eq!(names.len(), 1, "no temporary file left");

    let nowhere = dir.0.join("no-such-folder").join("x.png");
    let err = image
        .write_png(&nowhere, None, Observer::Cie1931, 0.0)
        .unwrap_err();
    assert!(
        err.to_string()
            .starts_with(&format!("cannot write {}", nowhere.display())),
        "{err}"
    );
    let err = read_fixture("emissive_nm6.exr")
        .write_png(&out, Some(Illuminant::D65), Observer::Cie1931, 0.0)
        .unwrap_err();
    assert!(matches!(err, SpectralExrError::IlluminantOnEmissive { .. }));
}

#[test]
fn reflectances_are_read_beside_radiance_and_capped_from_the_header() {
    // A texture asks for the T channels: it gets them even beside S0 (which
    // read_spectral_exr prefers), is refused a file that has only S0, and
    // a file of more samples than it allows before any pixel is decoded
    let dir = TempDir::new("reflectance");
    let both = dir.0.join("both.exr");
    let channels = vec![
        ("S0.500nm", f32s(&[7.0; 6])),
        ("S0.600nm", f32s(&[8.0; 6])),
        ("T.500nm", f32s(&[0.25; 6])),
        ("T.600nm", f32s(&[0.75; 6])),
    ];
    write_exr(&both, (3, 2), channels, &layout());
    assert_eq!(
        read_spectral_exr(&both).unwrap().kind(),
        SpectralKind::Emissive
    );
    let t = read_reflectance_exr(&both, 12).unwrap();
    assert_eq!(t.kind(), SpectralKind::Reflective);
    assert_eq!(t.wavelengths_nm(), &[500.0, 600.0]);
    assert_eq!(t.band(1).unwrap(), &[0.75; 6]);
    assert_eq!(t.unread_groups(), &[("S0".to_string(), 2)]);
    let e = message(read_reflectance_exr(&both, 11));
    assert!(
        e.contains("3x2 pixels in 2 spectral channels are 12 samples, more than the limit of 11"),
        "{e}"
    );
    let radiance = dir.0.join("radiance.exr");
    write_exr(
        &radiance,
        (3, 2),
        vec![("S0.500nm", f32s(&[7.0; 6]))],
        &layout(),
    );
    let e = message(read_reflectance_exr(&radiance, 100));
    assert!(
        e.contains("no reflectance channels") && e.contains("emissive S0 channels"),
        "{e}"
    );
}
