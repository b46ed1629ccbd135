//! What is decided from the OpenEXR header alone, before any pixel is read:
//! the magic number, the decoder's errors, attributes, memory, and the checks
//! on the channel groups.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

use ::exr::error::Error as ExrError;
use ::exr::meta::attribute::{AttributeValue, Text};
use ::exr::meta::header::Header;
use ::exr::prelude::{SampleType, Vec2};

use super::channel_name::Group;
use super::describe::nm;
use super::{Found, SpectralExrError, MAX_SPECTRAL_EXR_BYTES};

/// The first four bytes of every OpenEXR file.
const EXR_MAGIC: [u8; 4] = [0x76, 0x2f, 0x31, 0x01];

/// Two wavelengths closer than this, relative, are the same channel.
const SAME_WAVELENGTH_REL: f64 = 1e-9;

/// Whether two wavelengths are the same channel's (within [`SAME_WAVELENGTH_REL`]).
pub(super) fn same_wavelength(a: f64, b: f64) -> bool {
    (a - b).abs() <= SAME_WAVELENGTH_REL * a.abs().max(b.abs())
}

/// Refuses two channels at one wavelength in `sorted` (by wavelength).
pub(super) fn check_duplicates(path: &Path, sorted: &[&Found]) -> Result<(), SpectralExrError> {
    match sorted
        .windows(2)
        .find(|w| same_wavelength(w[0].lambda_nm, w[1].lambda_nm))
    {
        Some(w) => Err(SpectralExrError::DuplicateWavelength {
            path: path.to_path_buf(),
            first: w[0].name.clone(),
            second: w[1].name.clone(),
            lambda_nm: nm(w[0].lambda_nm),
        }),
        None => Ok(()),
    }
}

/// "6 from 400 to 700 nm": the count and range of a sorted group.
pub(super) fn describe_range(sorted: &[&Found]) -> String {
    match sorted {
        [] => "none".to_string(),
        [one] => format!("1 at {} nm", nm(one.lambda_nm)),
        [first, .., last] => format!(
            "{} from {} to {} nm",
            sorted.len(),
            nm(first.lambda_nm),
            nm(last.lambda_nm)
        ),
    }
}

/// The error for a file without `S0` or `T` channels, saying what it has.
pub(super) fn no_spectra(path: &Path, found: &[Found], other: &[String]) -> SpectralExrError {
    let found = if let Some(f) = found.iter().find(|f| f.group != Group::BiSpectral) {
        format!(
            "; it has {} channels but no S0 to go with them (e.g. \"{}\")",
            f.group.name(),
            f.name
        )
    } else if !found.is_empty() {
        "; it has only bi-spectral T.<λi>.<λo> channels, which are not read".to_string()
    } else if other.is_empty() {
        "; it has no channel at all".to_string()
    } else {
        let mut names = other.to_vec();
        names.sort();
        format!("; its channels: {}", names.join(", "))
    };
    SpectralExrError::NoSpectralChannels {
        path: path.to_path_buf(),
        found,
    }
}

/// The error for a file without `T` channels where reflectances are asked
/// for, saying what it has instead.
pub(super) fn no_reflectance(path: &Path, found: &[Found], other: &[String]) -> SpectralExrError {
    let found = if let Some(f) = found.iter().find(|f| f.group == Group::Stokes(0)) {
        format!(
            "; it has emissive S0 channels (spectral radiance, e.g. \"{}\"), which are not \
             reflectances",
            f.name
        )
    } else if found.is_empty() && !other.is_empty() {
        let mut names = other.to_vec();
        names.sort();
        format!("; its channels: {}", names.join(", "))
    } else {
        match no_spectra(path, found, other) {
            SpectralExrError::NoSpectralChannels { found, .. } => found,
            _ => String::new(),
        }
    };
    SpectralExrError::NoReflectance {
        path: path.to_path_buf(),
        found,
    }
}

/// Refuses, from the header alone, a file whose samples would not fit.
pub(super) fn check_memory(
    path: &Path,
    headers: &[Header],
    size: Vec2<usize>,
    bands: usize,
) -> Result<(), SpectralExrError> {
    let mut bytes: u128 = 0;
    let mut channels = 0;
    for h in headers {
        let area = h.layer_size.x() as u128 * h.layer_size.y() as u128;
        for c in &h.channels.list {
            let sample = match c.sample_type {
                SampleType::F16 => 2,
                SampleType::F32 | SampleType::U32 => 4,
            };
            bytes += area * sample;
            channels += 1;
        }
    }
    // The f32 bands converted from f16 or u32 are copies
    bytes += size.x() as u128 * size.y() as u128 * 4 * bands as u128;
    if bytes > u128::from(MAX_SPECTRAL_EXR_BYTES) {
        return Err(SpectralExrError::TooLarge {
            path: path.to_path_buf(),
            width: size.x(),
            height: size.y(),
            channels,
            bytes,
        });
    }
    Ok(())
}

/// A custom attribute of a part by name (the exr crate keeps them per part or
/// for the whole file).
pub(super) fn find_attribute<'a>(header: &'a Header, name: &str) -> Option<&'a AttributeValue> {
    let key = Text::from(name);
    header
        .own_attributes
        .other
        .get(&key)
        .or_else(|| header.shared_attributes.other.get(&key))
}

/// The OpenEXR type name of an attribute, e.g. `float`, `string`.
pub(super) fn kind_name(value: &AttributeValue) -> String {
    String::from_utf8_lossy(value.kind_name()).into_owned()
}

/// The header's attributes outside OpenEXR's standard set, as (name, text),
/// sorted; long texts shortened.
pub(super) fn list_attributes(header: &Header) -> Vec<(String, String)> {
    const SHOWN: usize = 60;
    let mut list: Vec<(String, String)> = header
        .own_attributes
        .other
        .iter()
        .chain(&header.shared_attributes.other)
        .map(|(name, value)| (name.to_string(), value))
        .filter(|(name, _)| name != "spectralLayoutVersion" && name != "emissiveUnits")
        .map(|(name, value)| {
            let text = match value {
                AttributeValue::Text(t) => {
                    let t = t.to_string();
                    let count = t.chars().count();
                    if count > SHOWN {
                        let head: String = t.chars().take(SHOWN).collect();
                        format!("{head}… ({count} characters)")
                    } else {
                        t
                    }
                }
                AttributeValue::F32(v) => v.to_string(),
                AttributeValue::F64(v) => v.to_string(),
                AttributeValue::I32(v) => v.to_string(),
                other => format!("({})", kind_name(other)),
            };
            (name, text)
        })
        .collect();
    list.sort();
    list
}

/// Refuses a missing, empty or foreign file before the decoder sees it.
pub(super) fn check_magic(path: &Path) -> Result<(), SpectralExrError> {
    let io_err = |error| SpectralExrError::Io {
        path: path.to_path_buf(),
        error,
    };
    let mut magic = [0u8; 4];
    let mut file = File::open(path).map_err(io_err)?;
    let mut got = 0;
    while got < magic.len() {
        match file.read(&mut magic[got..]) {
            Ok(0) => break,
            Ok(k) => got += k,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(io_err(e)),
        }
    }
    let reason = match got {
        0 => "it is empty",
        _ if got < 4 || magic != EXR_MAGIC => {
            "it does not start with the OpenEXR magic number 76 2f 31 01"
        }
        _ => return Ok(()),
    };
    Err(SpectralExrError::NotExr {
        path: path.to_path_buf(),
        reason,
    })
}

/// The decoder's error as one naming the file.
pub(super) fn exr_error(path: &Path, error: ExrError) -> SpectralExrError {
    match error {
        ExrError::Io(error) => SpectralExrError::Io {
            path: path.to_path_buf(),
            error,
        },
        ExrError::Invalid(message) => corrupt(path, message.into_owned()),
        ExrError::NotSupported(what) => unsupported(path, feature(&what)),
        ExrError::Aborted => corrupt(path, "reading was aborted".to_string()),
    }
}

/// The feature the decoder's "not supported" message names, without the
/// "… not supported (yet)" that some of its messages end with, since
/// [`SpectralExrError::Unsupported`] says that itself.
fn feature(message: &str) -> &str {
    [
        " are not supported",
        " is not supported",
        " not supported yet",
        " not supported",
    ]
    .iter()
    .find_map(|ending| message.strip_suffix(ending))
    .unwrap_or(message)
}

/// A [`SpectralExrError::Corrupt`] for `path`.
pub(super) fn corrupt(path: &Path, message: String) -> SpectralExrError {
    SpectralExrError::Corrupt {
        path: path.to_path_buf(),
        message,
    }
}

/// A [`SpectralExrError::Unsupported`] for `path`.
pub(super) fn unsupported(path: &Path, what: &str) -> SpectralExrError {
    SpectralExrError::Unsupported {
        path: path.to_path_buf(),
        what: what.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_unsupported_feature_is_named_without_the_decoders_own_not_supported() {
        // The exr crate's messages (exr 1.74: error.rs and its callers) end
        // in either form, or in neither
        let named = |message: &'static str| {
            let e = exr_error(Path::new("x.exr"), ExrError::NotSupported(message.into()));
            e.to_string()
        };
        assert_eq!(
            named("file versions other than 2.0 are not supported"),
            "x.exr: this reader does not support file versions other than 2.0"
        );
        assert_eq!(
            named("deep data not supported yet"),
            "x.exr: this reader does not support deep data"
        );
        assert_eq!(
            named("unknown compression method"),
            "x.exr: this reader does not support unknown compression method"
        );
    }
}
