//! The errors of reading a spectral OpenEXR file and of converting it.
//!
//! Every message names the file as the user gave it, then the problem, e.g.
//! `scan.exr: channels "S0.0,55um" and "S0.550nm" are both at 550 nm`.

use std::io;
use std::path::PathBuf;

use thiserror::Error;

use super::{Illuminant, MAX_SPECTRAL_EXR_BYTES, SPECTRAL_LAYOUT_VERSION};
use crate::film::FilmError;

/// A spectral OpenEXR file that cannot be read, or a request it cannot
/// answer. Every message names the file.
#[derive(Debug, Error)]
pub enum SpectralExrError {
    /// The file cannot be opened or read.
    #[error("cannot read {}: {error}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        error: io::Error,
    },
    /// The file does not start with the OpenEXR magic number.
    #[error("{} is not an OpenEXR file ({reason})", path.display())]
    NotExr {
        /// The file.
        path: PathBuf,
        /// What was found instead.
        reason: &'static str,
    },
    /// The OpenEXR decoder found the file damaged or truncated.
    #[error("{} is a damaged or truncated OpenEXR file: {message}", path.display())]
    Corrupt {
        /// The file.
        path: PathBuf,
        /// The decoder's message.
        message: String,
    },
    /// A valid OpenEXR feature that this reader does not handle.
    #[error("{}: this reader does not support {what}", path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// What the file uses.
        what: String,
    },
    /// No `S0` or `T` channel.
    #[error(
        "{} has no spectral channels (named like S0.550,000000nm or T.550nm in the \
         layout of Fichet et al. 2021){found}", path.display()
    )]
    NoSpectralChannels {
        /// The file.
        path: PathBuf,
        /// What the file has instead, e.g. `"; its channels: B, G, R"`.
        found: String,
    },
    /// No `T` channel where reflectances were asked for.
    #[error(
        "{} has no reflectance channels (named like T.550,000000nm in the layout of \
         Fichet et al. 2021){found}", path.display()
    )]
    NoReflectance {
        /// The file.
        path: PathBuf,
        /// What the file has instead, e.g. `"; it has emissive S0 channels …"`.
        found: String,
    },
    /// More spectral samples than the caller allows (pixels × channels).
    #[error(
        "{}: {width}x{height} pixels in {channels} spectral channels are {} samples, more \
         than the limit of {limit}", path.display(), *width as u64 * *height as u64 * *channels as u64
    )]
    TooManySamples {
        /// The file.
        path: PathBuf,
        /// Width, pixels.
        width: u32,
        /// Height, pixels.
        height: u32,
        /// The spectra's channels.
        channels: usize,
        /// The most samples allowed.
        limit: u64,
    },
    /// A channel in a spectral group whose wavelength cannot be read.
    #[error("{}: channel \"{channel}\" is in the {group} group, but {reason}", path.display())]
    BadChannelName {
        /// The file.
        path: PathBuf,
        /// The channel name.
        channel: String,
        /// `S0`, `S1`, `S2`, `S3` or `T`.
        group: String,
        /// Why it cannot be read.
        reason: String,
    },
    /// Two channels of one group at the same wavelength.
    #[error(
        "{}: channels \"{first}\" and \"{second}\" are both at {lambda_nm} nm",
        path.display()
    )]
    DuplicateWavelength {
        /// The file.
        path: PathBuf,
        /// One channel.
        first: String,
        /// The other.
        second: String,
        /// Their wavelength, nm.
        lambda_nm: String,
    },
    /// Channel groups that should share wavelengths do not.
    #[error("{}: {problem}", path.display())]
    Inconsistent {
        /// The file.
        path: PathBuf,
        /// What disagrees with what.
        problem: String,
    },
    /// A `spectralLayoutVersion` this reader does not know.
    #[error(
        "{}: spectralLayoutVersion is {found}; this reader knows version {}",
        path.display(), SPECTRAL_LAYOUT_VERSION
    )]
    UnsupportedVersion {
        /// The file.
        path: PathBuf,
        /// The attribute as found, e.g. `"\"2.0\""`.
        found: String,
    },
    /// A file whose samples would need more memory than allowed.
    #[error(
        "{}: {width}x{height} pixels in {channels} channels need {bytes} bytes, more than \
         the limit of {} bytes", path.display(), MAX_SPECTRAL_EXR_BYTES
    )]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// Width of the spectral part, pixels.
        width: usize,
        /// Height of the spectral part, pixels.
        height: usize,
        /// Channels in the file, all parts.
        channels: usize,
        /// Bytes needed.
        bytes: u128,
    },
    /// A pixel outside the image.
    #[error(
        "pixel ({x}, {y}) is outside {}: x must be in 0..={} and y in 0..={} \
         ({width}x{height} pixels)", path.display(), width.saturating_sub(1), height.saturating_sub(1)
    )]
    PixelOutOfRange {
        /// The file.
        path: PathBuf,
        /// Requested column.
        x: u64,
        /// Requested row.
        y: u64,
        /// Width, pixels.
        width: u32,
        /// Height, pixels.
        height: u32,
    },
    /// An illuminant other than E asked for an emissive image.
    #[error(
        "{} holds emissive spectra (S0 radiance), which no illuminant lights: illuminant \
         {} applies to reflective (T) images only; use E (the radiance as it is)", path.display(), illuminant.name()
    )]
    IlluminantOnEmissive {
        /// The file.
        path: PathBuf,
        /// The illuminant asked for.
        illuminant: Illuminant,
    },
    /// DoLP or AoLP asked of an image without S1–S3 read.
    #[error(
        "{} has no S1–S3 channels (the Stokes components of polarised light), which the \
         degree and angle of linear polarisation need{note}", path.display()
    )]
    NotPolarised {
        /// The file.
        path: PathBuf,
        /// Why present S1–S3 channels were not read, e.g. `"; its S1–S3
        /// channels are not read: no S3: …"`, or empty.
        note: String,
    },
    /// The image could not be written (the message names the target).
    #[error(transparent)]
    Write(#[from] FilmError),
}
