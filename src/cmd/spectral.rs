//! `newton spectral`: reading spectral OpenEXR files (Fichet et al. 2021
//! layout): their description, one pixel's spectrum (or Stokes spectra) as
//! CSV, and the image integrated to colour as a PNG, with the degree and
//! angle of linear polarisation of polarised files (docs/spectral-exr.md).

use clap::{Subcommand, ValueEnum};
use newton::film::spectral_exr::{read_spectral_exr, Illuminant, SpectralExrError};
use newton::spectrum::Observer;
use newton::util::atomic::Staged;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::outputs::{check_distinct, check_output};
use super::Failure;

/// The subcommands of `newton spectral`.
#[derive(Subcommand)]
pub enum SpectralCommand {
    /// The channels, wavelength range, attributes and size of a spectral EXR.
    Info {
        /// The spectral EXR file.
        file: PathBuf,
    },
    /// The spectrum at pixel (X, Y) as CSV (`wavelength_nm,value`; for a
    /// polarised file `wavelength_nm,S0,S1,S2,S3`).
    Pixel {
        /// The spectral EXR file.
        file: PathBuf,
        /// Column, from 0 at the left.
        #[arg(allow_negative_numbers = true)]
        x: u64,
        /// Row, from 0 at the top.
        #[arg(allow_negative_numbers = true)]
        y: u64,
    },
    /// Integrate every pixel's spectrum to colour and write an sRGB PNG; for
    /// a polarised file (S1–S3 channels), pictures of its degree and angle
    /// of linear polarisation too. At least one of -o, --dolp, --aolp.
    ToPng {
        /// The spectral EXR file.
        file: PathBuf,
        /// PNG output (8-bit sRGB).
        #[arg(short, long)]
        output: Option<PathBuf>,
        /// PNG of the degree of linear polarisation of the luminance (S0, S1,
        /// S2 integrated with the observer's ȳ): 8-bit grey, linear (no sRGB
        /// curve), 0 black to 1 white. Polarised files only.
        #[arg(long, value_name = "PNG")]
        dolp: Option<PathBuf>,
        /// PNG of the angle of linear polarisation, ½ atan2(S2, S1) from the
        /// image's right towards up, in false colour as polarisation cameras
        /// show it: hue = 2 × AoLP (0° red, +45° chartreuse, ±90° cyan,
        /// −45° violet), saturation 1, value = DoLP (unpolarised is black).
        /// Polarised files only.
        #[arg(long, value_name = "PNG")]
        aolp: Option<PathBuf>,
        /// What lights a reflective (T) image: E or D65 (default D65). An
        /// emissive (S0) image is radiance and takes no illuminant (or E).
        #[arg(long, value_enum, ignore_case = true)]
        illuminant: Option<IlluminantArg>,
        /// Colour-matching functions: CIE 1931 2° or CIE 1964 10°.
        #[arg(long, value_enum, default_value_t = ObserverArg::O1931)]
        observer: ObserverArg,
        /// Exposure of the PNG, stops.
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        exposure: f32,
    },
}

/// The illuminant of `newton spectral to-png --illuminant`.
#[derive(Clone, Copy, ValueEnum)]
pub enum IlluminantArg {
    /// Equal energy.
    #[value(name = "E")]
    E,
    /// CIE D65.
    #[value(name = "D65")]
    D65,
}

/// The observer of `newton spectral to-png --observer`.
#[derive(Clone, Copy, ValueEnum)]
pub enum ObserverArg {
    /// CIE 1931 2°.
    #[value(name = "1931")]
    O1931,
    /// CIE 1964 10°.
    #[value(name = "1964")]
    O1964,
}

/// Writes a command's result to standard output. A reader that stopped
/// reading (a broken pipe, as `head` makes) is not a failure; any other
/// error (a full disk) is a runtime failure (exit 1).
fn print_data(text: &str) -> Result<(), Failure> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(Failure::runtime(format!(
            "cannot write to standard output: {e}"
        ))),
        _ => Ok(()),
    }
}

/// `newton spectral ...`: a file that cannot be read as a spectral EXR is a
/// usage error (exit 2), a PNG that cannot be written a runtime error (1).
pub fn run(cmd: SpectralCommand) -> Result<(), Failure> {
    let read = |file: &Path| read_spectral_exr(file).map_err(Failure::usage);
    match cmd {
        SpectralCommand::Info { file } => {
            print_data(&read(&file)?.info())?;
        }
        SpectralCommand::Pixel { file, x, y } => {
            print_data(&read(&file)?.pixel_csv(x, y).map_err(Failure::usage)?)?;
        }
        SpectralCommand::ToPng {
            file,
            output,
            dolp,
            aolp,
            illuminant,
            observer,
            exposure,
        } => {
            if !exposure.is_finite() {
                return Err(Failure::usage(format!(
                    "--exposure: must be a finite number of stops, got {exposure}"
                )));
            }
            let mut outputs = Vec::new();
            for (flag, path) in [("-o", &output), ("--dolp", &dolp), ("--aolp", &aolp)] {
                if let Some(path) = path {
                    outputs.push((flag, path.as_path(), check_output(flag, path, "png")?));
                }
            }
            if outputs.is_empty() {
                return Err(Failure::usage(
                    "to-png: nothing to write; give -o PNG, --dolp PNG or --aolp PNG",
                ));
            }
            check_distinct(&outputs, Some(("the input", &file)))?;
            let image = read(&file)?;
            let illuminant = illuminant.map(|i| match i {
                IlluminantArg::E => Illuminant::E,
                IlluminantArg::D65 => Illuminant::D65,
            });
            let observer = match observer {
                ObserverArg::O1931 => Observer::Cie1931,
                ObserverArg::O1964 => Observer::Cie1964,
            };
            let failure = |e: SpectralExrError| match e {
                SpectralExrError::Write(_) => Failure::runtime(e),
                other => Failure::usage(other),
            };
            // Refuse before writing anything
            if let Some(flag) = [("--dolp", &dolp), ("--aolp", &aolp)]
                .into_iter()
                .find_map(|(flag, p)| p.is_some().then_some(flag))
            {
                image
                    .check_polarised()
                    .map_err(|e| Failure::usage(format!("{flag}: {e}")))?;
            }
            // Stage every output, then put them in place together
            let mut staged = Vec::new();
            if let Some(path) = &output {
                staged.push(
                    image
                        .stage_png(path, illuminant, observer, exposure)
                        .map_err(failure)?,
                );
            }
            if let Some(path) = &dolp {
                staged.push(image.stage_dolp_png(path, observer).map_err(failure)?);
            }
            if let Some(path) = &aolp {
                staged.push(image.stage_aolp_png(path, observer).map_err(failure)?);
            }
            Staged::commit_all(staged).map_err(Failure::runtime)?;
        }
    }
    Ok(())
}
