//! Reading spectral OpenEXR images in the layout of Fichet, Pacanowski &
//! Wilkie, "An OpenEXR Layout for Spectral Images", JCGT 10(3), 2021
//! (docs/design.md §6), whoever wrote them.
//!
//! The layout puts one channel per wavelength in one part, the wavelength
//! spelled into the channel name:
//!
//! | channels | holds | read as |
//! |---|---|---|
//! | `S0.<λ>` | emissive spectrum: radiance, units in `emissiveUnits` | the spectra |
//! | `S1.<λ>` … `S3.<λ>` | the other Stokes components (polarisation) | beside `S0`, all three: the Stokes vector's spectra ([`polarisation`]); else listed, not read |
//! | `T.<λ>` | reflectance (transmittance), unitless | the spectra if there is no `S0` |
//! | `T.<λi>.<λo>` | bi-spectral re-radiation | listed, not read |
//!
//! `<λ>` is a number with a decimal comma (a dot separates OpenEXR layers),
//! any number of decimals and an optional exponent, then a unit: `m` or `Hz`
//! with an optional SI prefix (`550,000000nm`, `0,55um`, `5,5e-7m`,
//! `545,077196THz`). Frequencies are converted to vacuum wavelengths,
//! λ = c / f. Channels may come in any order; they are sorted by wavelength.
//! Other channels (the `R`, `G`, `B` preview) are listed by name.
//!
//! A file is refused, with a message naming it, when it is not an OpenEXR
//! file, is damaged or truncated, has no `S0` or `T` channel, has a channel
//! in one of the groups above whose wavelength cannot be read, two channels of
//! one group at the same wavelength, Stokes components or reflectances at
//! other wavelengths than `S0`'s, subsampled channels, spectral channels in
//! parts of different sizes, or a `spectralLayoutVersion` other than 1.x. A
//! missing `spectralLayoutVersion` is accepted (and reported): colour-science
//! 0.4.7's `write_spectral_image_Fichet2021` omits it with its default
//! settings. NaN and infinite values are data, not inconsistencies: they are
//! counted and reported by [`SpectralImage::info`].
//!
//! Colour ([`SpectralImage::to_xyz`]): the channels are a tabulated spectrum,
//! linear between wavelengths and zero outside them (docs/design.md §2), integrated
//! on the 1 nm CIE grid: XYZ = Σ s(λ) S(λ) cmf(λ) / Σ S(λ) ȳ(λ), S the
//! illuminant. An emissive spectrum is the radiance itself, so S = E and XYZ =
//! Σ L cmf / Σ ȳ; a reflectance is lit by the illuminant (D65 unless told),
//! so a perfect white reflector has Y = 1 for the chosen observer (CIE 15:2004
//! §7.1). Asking to light an emissive image by D65 is an error: that would be a
//! white balance, and newton applies no chromatic adaptation.

mod channel_name;
mod colour;
mod describe;
mod error;
mod header;
mod polarisation;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use ::exr::meta::attribute::AttributeValue;
use ::exr::meta::header::Header;
use ::exr::meta::MetaData;
use ::exr::prelude::{read, FlatSamples, ReadChannels, ReadLayers, Vec2};

pub use channel_name::parse_wavelength_nm;
use channel_name::{classify_channel, Group};
pub use error::SpectralExrError;
use header::{corrupt, exr_error, same_wavelength, unsupported};
pub use polarisation::{aolp_rgb8, dolp_grey8, Handedness, LinearPolarisation};
use polarisation::{choose_stokes, StokesChoice};

/// The layout version this reader implements (`spectralLayoutVersion`); any
/// 1.x is read.
pub const SPECTRAL_LAYOUT_VERSION: &str = "1.0";

/// The most bytes of decoded samples a file may hold (all channels, as stored
/// plus the f32 copies): 8 GiB, like [`MAX_FILM_BYTES`](super::MAX_FILM_BYTES).
/// Checked from the header, before any pixel is read.
pub const MAX_SPECTRAL_EXR_BYTES: u64 = 8 << 30;

/// What the spectra of a [`SpectralImage`] are.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SpectralKind {
    /// `S0` channels: spectral radiance (the units are in `emissiveUnits`).
    Emissive,
    /// `T` channels (and no `S0`): reflectance or transmittance, unitless.
    Reflective,
}

/// The illuminant a reflective image is seen under ([`SpectralImage::to_xyz`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Illuminant {
    /// CIE illuminant E, equal energy: the identity for emissive images.
    E,
    /// CIE standard illuminant D65.
    D65,
}

impl Illuminant {
    /// The CIE name, as in [`cie::ILLUMINANT_NAMES`](crate::spectrum::cie::ILLUMINANT_NAMES).
    pub fn name(self) -> &'static str {
        match self {
            Illuminant::E => "E",
            Illuminant::D65 => "D65",
        }
    }
}

/// A spectral image read from an OpenEXR file ([`read_spectral_exr`]).
///
/// Pixel (x, y) has x to the right and y downwards from the top-left corner,
/// like the film's; each band is row-major, index `y * width + x`.
#[derive(Clone, Debug)]
pub struct SpectralImage {
    path: PathBuf,
    width: u32,
    height: u32,
    kind: SpectralKind,
    wavelengths_nm: Vec<f64>,
    channel_names: Vec<String>,
    bands: Vec<Vec<f32>>,
    /// S1, S2, S3 at the wavelengths of `bands` (3 × n bands, S1's first),
    /// or empty: the file is not read as polarised.
    stokes: Vec<Vec<f32>>,
    /// How S3 was read, for a polarised image.
    handedness: Option<Handedness>,
    /// The `polarisationHandedness` attribute as found (text), if any.
    handedness_attribute: Option<String>,
    /// Why present S1–S3 channels were not read, if they were not.
    stokes_note: Option<String>,
    layout_version: Option<String>,
    emissive_units: Option<String>,
    unread_groups: Vec<(String, usize)>,
    other_channels: Vec<String>,
    attributes: Vec<(String, String)>,
    non_finite: usize,
}

/// One spectral channel found in the header.
struct Found {
    /// Index of the part (layer) that holds it.
    layer: usize,
    name: String,
    group: Group,
    lambda_nm: f64,
}

/// The spectra chosen from the channels found ([`choose_spectra`]).
struct Choice<'a> {
    kind: SpectralKind,
    /// The spectra's channels, by increasing wavelength.
    primary: Vec<&'a Found>,
    /// The S1, S2, S3 groups present, each by increasing wavelength (at the
    /// primary's wavelengths), not yet read nor listed as unread.
    stokes_groups: Vec<(Group, Vec<&'a Found>)>,
    unread_groups: Vec<(String, usize)>,
}

/// Reads a spectral OpenEXR file (module docs: the layout, what is read and
/// what is refused). Never panics on a bad file: every problem is an error
/// naming `path`.
pub fn read_spectral_exr(path: impl AsRef<Path>) -> Result<SpectralImage, SpectralExrError> {
    read_spectra(path.as_ref(), None, u64::MAX)
}

/// Reads the reflectance channels `T.<λ>` of a spectral OpenEXR file, beside
/// `S0` channels or not, as [`read_spectral_exr`] reads its spectra: what a
/// spectral image texture is made of. Refused besides: a file without `T`
/// channels ([`SpectralExrError::NoReflectance`]), and, from the header
/// before any pixel is decoded, one whose reflectances hold more than
/// `max_samples` samples (pixels × channels, [`SpectralExrError::TooManySamples`]).
pub fn read_reflectance_exr(
    path: impl AsRef<Path>,
    max_samples: u64,
) -> Result<SpectralImage, SpectralExrError> {
    read_spectra(path.as_ref(), Some(SpectralKind::Reflective), max_samples)
}

/// True if `name` is a channel of the layout's spectral groups (`S0`–`S3`,
/// `T`, bi-spectral `T`), readable or not: how a spectral file is told from
/// an RGB one by its header.
pub fn is_spectral_channel(name: &str) -> bool {
    !matches!(classify_channel(name), Ok(None))
}

/// [`read_spectral_exr`] with the spectra asked for (`None`: `S0`, else
/// `T`) and a cap on their samples.
fn read_spectra(
    path: &Path,
    want: Option<SpectralKind>,
    max_samples: u64,
) -> Result<SpectralImage, SpectralExrError> {
    header::check_magic(path)?;
    let meta = MetaData::read_from_file(path, false).map_err(|e| exr_error(path, e))?;

    // Decide everything the header can tell before reading any pixel
    let (found, mut other_channels) = classify_channels(path, &meta.headers)?;
    let Choice {
        kind,
        primary,
        stokes_groups,
        mut unread_groups,
    } = choose_spectra(path, &found, &other_channels, want)?;
    let spectral_part = &meta.headers[primary[0].layer];
    let StokesChoice {
        read: stokes_read,
        handedness,
        handedness_attribute,
        unread: stokes_unread,
        note: stokes_note,
    } = choose_stokes(kind, stokes_groups, spectral_part);
    unread_groups.splice(0..0, stokes_unread);
    let read_count = primary.len() + stokes_read.len();
    let (width, height) = check_size(path, &meta.headers, &found, &primary, read_count)?;
    let samples = u64::from(width) * u64::from(height) * primary.len() as u64;
    if samples > max_samples {
        return Err(SpectralExrError::TooManySamples {
            path: path.to_path_buf(),
            width,
            height,
            channels: primary.len(),
            limit: max_samples,
        });
    }
    let layout_version = text_attribute(path, spectral_part, "spectralLayoutVersion")?;
    check_version(path, layout_version.as_deref())?;
    let emissive_units = text_attribute(path, spectral_part, "emissiveUnits")?;
    let attributes = header::list_attributes(spectral_part);

    let wanted: Vec<&Found> = primary.iter().chain(&stokes_read).copied().collect();
    let mut bands = read_bands(path, &wanted, width as usize * height as usize)?;
    let mut stokes = bands.split_off(primary.len());
    if handedness == Some(Handedness::Left) {
        // S3 > 0 is left-handed in the file: newton's S3 > 0 is right-handed
        for band in &mut stokes[2 * primary.len()..] {
            band.iter_mut().for_each(|v| *v = -*v);
        }
    }
    let non_finite = bands
        .iter()
        .chain(&stokes)
        .map(|b| b.iter().filter(|v| !v.is_finite()).count())
        .sum();
    other_channels.sort();
    Ok(SpectralImage {
        path: path.to_path_buf(),
        width,
        height,
        kind,
        wavelengths_nm: primary.iter().map(|f| f.lambda_nm).collect(),
        channel_names: primary.iter().map(|f| f.name.clone()).collect(),
        bands,
        stokes,
        handedness,
        handedness_attribute,
        stokes_note,
        layout_version,
        emissive_units,
        unread_groups,
        other_channels,
        attributes,
        non_finite,
    })
}

/// Sorts every channel of every part into the layout's groups, or the other
/// channels; refuses deep parts, unreadable names in a group, subsampling.
fn classify_channels(
    path: &Path,
    headers: &[Header],
) -> Result<(Vec<Found>, Vec<String>), SpectralExrError> {
    let mut found = Vec::new();
    let mut other = Vec::new();
    for (layer, header) in headers.iter().enumerate() {
        if header.deep {
            return Err(unsupported(path, "deep data"));
        }
        for channel in &header.channels.list {
            let name = channel.name.to_string();
            let (group, lambda_nm) = match classify_channel(&name) {
                Ok(Some(spectral)) => spectral,
                Ok(None) => {
                    other.push(name);
                    continue;
                }
                Err((group, reason)) => {
                    return Err(SpectralExrError::BadChannelName {
                        path: path.to_path_buf(),
                        channel: name,
                        group: group.to_string(),
                        reason,
                    })
                }
            };
            if channel.sampling != Vec2(1, 1) {
                return Err(SpectralExrError::Inconsistent {
                    path: path.to_path_buf(),
                    problem: format!(
                        "channel \"{name}\" is subsampled ({}x{}); spectral channels must \
                         have one sample per pixel",
                        channel.sampling.x(),
                        channel.sampling.y()
                    ),
                });
            }
            found.push(Found {
                layer,
                name,
                group,
                lambda_nm,
            });
        }
    }
    Ok((found, other))
}

/// The spectra are `S0` if there is any, else `T` (with `want` =
/// `Some(Reflective)`: `T`, which must be there); no two of their channels
/// may share a wavelength, and the other groups of `S0`–`S3` and `T` must be
/// at the same wavelengths (as the layout's reference reader requires).
fn choose_spectra<'a>(
    path: &Path,
    found: &'a [Found],
    other_channels: &[String],
    want: Option<SpectralKind>,
) -> Result<Choice<'a>, SpectralExrError> {
    let group = |g: Group| -> Vec<&'a Found> {
        let mut v: Vec<&Found> = found.iter().filter(|f| f.group == g).collect();
        v.sort_by(|a, b| a.lambda_nm.total_cmp(&b.lambda_nm));
        v
    };
    let (s0, t) = (group(Group::Stokes(0)), group(Group::Reflective));
    let (kind, primary) = match (want, s0.is_empty(), t.is_empty()) {
        (Some(SpectralKind::Reflective), _, false) => (SpectralKind::Reflective, t),
        (Some(SpectralKind::Reflective), _, true) => {
            return Err(header::no_reflectance(path, found, other_channels))
        }
        (_, false, _) => (SpectralKind::Emissive, s0),
        (_, true, false) => (SpectralKind::Reflective, t),
        (_, true, true) => return Err(header::no_spectra(path, found, other_channels)),
    };
    header::check_duplicates(path, &primary)?;

    let mut unread_groups = Vec::new();
    let mut stokes_groups = Vec::new();
    let others = [Group::Stokes(0), Group::Reflective]
        .into_iter()
        .filter(|&g| g != primary[0].group);
    for g in [Group::Stokes(1), Group::Stokes(2), Group::Stokes(3)]
        .into_iter()
        .chain(others)
    {
        let members = group(g);
        if members.is_empty() {
            continue;
        }
        let same = members.len() == primary.len()
            && members
                .iter()
                .zip(&primary)
                .all(|(a, b)| same_wavelength(a.lambda_nm, b.lambda_nm));
        if !same {
            return Err(SpectralExrError::Inconsistent {
                path: path.to_path_buf(),
                problem: format!(
                    "its {} channels are at other wavelengths than its {} channels \
                     ({} against {})",
                    g.name(),
                    primary[0].group.name(),
                    header::describe_range(&members),
                    header::describe_range(&primary)
                ),
            });
        }
        match g {
            Group::Stokes(1..=3) => stokes_groups.push((g, members)),
            _ => unread_groups.push((g.name().to_string(), members.len())),
        }
    }
    let bi_spectral = found
        .iter()
        .filter(|f| f.group == Group::BiSpectral)
        .count();
    if bi_spectral > 0 {
        unread_groups.push(("T (bi-spectral)".to_string(), bi_spectral));
    }
    Ok(Choice {
        kind,
        primary,
        stokes_groups,
        unread_groups,
    })
}

/// The image size: every spectral channel's part must have the same, the
/// samples of the file and of the `read_count` bands kept as f32 must fit in
/// memory, and there must be a pixel.
fn check_size(
    path: &Path,
    headers: &[Header],
    found: &[Found],
    primary: &[&Found],
    read_count: usize,
) -> Result<(u32, u32), SpectralExrError> {
    let size_of = |f: &Found| headers[f.layer].layer_size;
    let size = size_of(primary[0]);
    if let Some(f) = found.iter().find(|f| size_of(f) != size) {
        return Err(SpectralExrError::Inconsistent {
            path: path.to_path_buf(),
            problem: format!(
                "channel \"{}\" has {}x{} pixels but \"{}\" has {}x{}",
                f.name,
                size_of(f).x(),
                size_of(f).y(),
                primary[0].name,
                size.x(),
                size.y()
            ),
        });
    }
    header::check_memory(path, headers, size, read_count)?;
    let width = u32::try_from(size.x()).map_err(|_| unsupported(path, "a width over 2^32"))?;
    let height = u32::try_from(size.y()).map_err(|_| unsupported(path, "a height over 2^32"))?;
    if width == 0 || height == 0 {
        return Err(unsupported(path, "an image with no pixel"));
    }
    Ok((width, height))
}

/// A string attribute of the spectral part, `None` if absent.
fn text_attribute(
    path: &Path,
    part: &Header,
    name: &str,
) -> Result<Option<String>, SpectralExrError> {
    match header::find_attribute(part, name) {
        None => Ok(None),
        Some(AttributeValue::Text(t)) => Ok(Some(t.to_string())),
        Some(other) => Err(SpectralExrError::Inconsistent {
            path: path.to_path_buf(),
            problem: format!(
                "attribute {name} is a {}, not a string",
                header::kind_name(other)
            ),
        }),
    }
}

/// Any version 1.x (`1`, `1.0`, `1.1`, …) is read; a missing one too.
fn check_version(path: &Path, version: Option<&str>) -> Result<(), SpectralExrError> {
    let Some(v) = version else {
        return Ok(());
    };
    let mut parts = v.split('.');
    let numeric = v
        .split('.')
        .all(|p| !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit()));
    if parts.next() == Some("1") && numeric {
        Ok(())
    } else {
        Err(SpectralExrError::UnsupportedVersion {
            path: path.to_path_buf(),
            found: format!("\"{v}\""),
        })
    }
}

/// Decodes the file and keeps the channels `primary` as f32 bands (f32
/// channels moved, f16 widened exactly, u32 converted), in `primary`'s order.
fn read_bands(
    path: &Path,
    primary: &[&Found],
    pixel_count: usize,
) -> Result<Vec<Vec<f32>>, SpectralExrError> {
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .all_layers()
        .all_attributes()
        .from_file(path)
        .map_err(|e| exr_error(path, e))?;
    let index: HashMap<(usize, &str), usize> = primary
        .iter()
        .enumerate()
        .map(|(i, f)| ((f.layer, f.name.as_str()), i))
        .collect();
    let mut bands: Vec<Option<Vec<f32>>> = vec![None; primary.len()];
    for (layer, data) in image.layer_data.into_iter().enumerate() {
        for channel in data.channel_data.list {
            let name = channel.name.to_string();
            let Some(&i) = index.get(&(layer, name.as_str())) else {
                continue;
            };
            let samples = match channel.sample_data {
                FlatSamples::F32(v) => v,
                FlatSamples::F16(v) => v.into_iter().map(f32::from).collect(),
                FlatSamples::U32(v) => v.into_iter().map(|u| u as f32).collect(),
            };
            if samples.len() != pixel_count {
                return Err(corrupt(
                    path,
                    format!("channel \"{name}\" has the wrong size"),
                ));
            }
            bands[i] = Some(samples);
        }
    }
    bands
        .into_iter()
        .zip(primary)
        .map(|(b, f)| b.ok_or_else(|| corrupt(path, format!("no pixels for \"{}\"", f.name))))
        .collect()
}

impl SpectralImage {
    /// The file it was read from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Width, pixels.
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height, pixels.
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Emissive (`S0`) or reflective (`T`) spectra.
    pub fn kind(&self) -> SpectralKind {
        self.kind
    }

    /// The channels' wavelengths, nm, strictly increasing.
    pub fn wavelengths_nm(&self) -> &[f64] {
        &self.wavelengths_nm
    }

    /// The channel names as in the file, in the order of [`Self::wavelengths_nm`].
    pub fn channel_names(&self) -> &[String] {
        &self.channel_names
    }

    /// The values of band `i` (the channel at `wavelengths_nm()[i]`),
    /// row-major, as stored (f16 and u32 channels converted to f32).
    pub fn band(&self, i: usize) -> Option<&[f32]> {
        self.bands.get(i).map(Vec::as_slice)
    }

    /// The spectrum of pixel (x, y), one value per wavelength, or `None`
    /// outside the image.
    pub fn spectrum(&self, x: u32, y: u32) -> Option<Vec<f32>> {
        (x < self.width && y < self.height).then(|| {
            let i = y as usize * self.width as usize + x as usize;
            self.bands.iter().map(|b| b[i]).collect()
        })
    }

    /// The `spectralLayoutVersion` attribute, `None` if the file has none.
    pub fn layout_version(&self) -> Option<&str> {
        self.layout_version.as_deref()
    }

    /// The `emissiveUnits` attribute (e.g. `W.m^-2.sr^-1`), if present.
    pub fn emissive_units(&self) -> Option<&str> {
        self.emissive_units.as_deref()
    }

    /// Spectral channel groups present but not read (`S1`–`S3` when not all
    /// three are there or their handedness is unknown, `T` beside `S0`,
    /// bi-spectral `T`), with their channel counts.
    pub fn unread_groups(&self) -> &[(String, usize)] {
        &self.unread_groups
    }

    /// The names of the channels outside the layout (e.g. `R`, `G`, `B`), sorted.
    pub fn other_channels(&self) -> &[String] {
        &self.other_channels
    }

    /// The spectral part's other header attributes, (name, value as text),
    /// sorted by name.
    pub fn attributes(&self) -> &[(String, String)] {
        &self.attributes
    }

    /// How many samples of the spectra are NaN or infinite.
    pub fn non_finite_count(&self) -> usize {
        self.non_finite
    }
}
