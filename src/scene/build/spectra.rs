//! Spectrum-valued keys: each form checked for its role (reflectance,
//! emission, coefficient) and built, CSV files row by row.

use super::*;

/// What a spectrum-valued key means, which decides how RGB is upsampled and
/// which range is checked.
#[derive(Clone, Copy, PartialEq)]
pub(super) enum Role {
    /// In [0, 1]; RGB upsampled as a reflectance.
    Reflectance,
    /// ≥ 0; RGB upsampled as an emission (times D65).
    Emission,
    /// A physical coefficient (σ_a, η, k) ≥ 0; RGB is not meaningful.
    Coefficient,
}

pub(super) fn spectrum(
    def: &SpectrumDef,
    role: Role,
    ctx: &Context,
    path: &KeyPath,
) -> Result<Spectrum> {
    let wrap = |e: SpectrumError| BuildError::new(path, e.to_string());
    let (s, scale) = match def {
        SpectrumDef::Number(v) => (Spectrum::constant(finite(*v, path)?).map_err(wrap)?, None),
        SpectrumDef::Table(t) => match t {
            SpectrumTable::Constant { value, scale } => (
                Spectrum::constant(finite(*value, &path.key("value"))?).map_err(wrap)?,
                *scale,
            ),
            SpectrumTable::Rgb { rgb, scale } => {
                let v = vec3(rgb, &path.key("rgb"))?.to_array();
                // Check the range here, where the values are still as written
                let limit = if role == Role::Reflectance {
                    "in [0, 1]"
                } else {
                    ">= 0"
                };
                for (k, &c) in rgb.iter().enumerate() {
                    if c < 0.0 || (role == Role::Reflectance && c > 1.0) {
                        return Err(BuildError::new(
                            &path.key("rgb").index(k),
                            format!("an rgb component here must be {limit}, got {c}"),
                        ));
                    }
                    if role == Role::Emission && c > MAX_EMISSION as f64 {
                        return Err(BuildError::new(
                            &path.key("rgb").index(k),
                            too_bright(&format!("got {c:e}")),
                        ));
                    }
                }
                let s = match role {
                    Role::Reflectance => Spectrum::rgb_reflectance(v),
                    Role::Emission => Spectrum::rgb_illuminant(v),
                    Role::Coefficient => {
                        return Err(BuildError::new(
                            path,
                            "an optical coefficient cannot be given as rgb; use a number, \
                             tabulated, file or constant spectrum",
                        ))
                    }
                };
                (
                    s.map_err(|e| BuildError::new(&path.key("rgb"), e.to_string()))?,
                    *scale,
                )
            }
            SpectrumTable::Named { name, scale } => (
                Spectrum::named_illuminant(name)
                    .map_err(|e| BuildError::new(&path.key("name"), e.to_string()))?,
                *scale,
            ),
            SpectrumTable::Tabulated {
                wavelengths_nm,
                values,
                scale,
            } => {
                let l = wavelengths_nm
                    .iter()
                    .enumerate()
                    .map(|(i, v)| finite(*v, &path.key("wavelengths_nm").index(i)))
                    .collect::<Result<Vec<_>>>()?;
                let v = values
                    .iter()
                    .enumerate()
                    .map(|(i, v)| finite(*v, &path.key("values").index(i)))
                    .collect::<Result<Vec<_>>>()?;
                (Spectrum::tabulated(l, v).map_err(wrap)?, *scale)
            }
            SpectrumTable::File { path: file, scale } => {
                (spectrum_file(file, role, ctx, &path.key("path"))?, *scale)
            }
            SpectrumTable::Image { .. } => {
                return Err(BuildError::new(
                    &path.key("type"),
                    "an image texture is taken only as a material's colour: the \
                     `reflectance` of a `diffuse` or `mirror` material, or the `diffuse`, \
                     `specular`, `mirror` or `transmission` of a `phong` one",
                ))
            }
            SpectrumTable::Blackbody {
                temperature_k,
                scale,
            } => (
                Spectrum::blackbody(finite(*temperature_k, &path.key("temperature_k"))? as f64)
                    .map_err(|e| BuildError::new(&path.key("temperature_k"), e.to_string()))?,
                *scale,
            ),
        },
    };
    let s = match scale {
        Some(k) => s.scaled(finite(k, &path.key("scale"))?).map_err(wrap)?,
        None => s,
    };
    let min = s.min_value();
    if min < 0.0 {
        return Err(BuildError::new(
            path,
            format!("a spectrum must not be negative, but this one goes down to {min}"),
        ));
    }
    if role == Role::Reflectance {
        let max = s.max_value();
        if max > 1.0 {
            return Err(BuildError::new(
                path,
                format!("a reflectance must stay within [0, 1], but this one reaches {max}"),
            ));
        }
    }
    if role == Role::Emission {
        // The shape's largest value times the scale, in f64: their f32
        // product may overflow
        let shape = Spectrum {
            scale: 1.0,
            ..s.clone()
        };
        let max = shape.max_value() as f64 * s.scale as f64;
        if max.is_nan() || max > MAX_EMISSION as f64 {
            return Err(BuildError::new(
                path,
                too_bright(&format!("this one reaches {max:.3e}")),
            ));
        }
    }
    Ok(s)
}

/// The error for an emission beyond [`MAX_EMISSION`]: the range, then
/// `what` (what it reaches, and what would do).
pub(super) fn too_bright(what: &str) -> String {
    format!(
        "an emission may reach at most {MAX_EMISSION:e} at any wavelength, so that every \
         output holds it as a finite f32 (docs/scene-format.md §6); {what}"
    )
}

/// Reads a CSV spectrum: relative to the scene file's folder, then to `spectra/`
/// in the working directory. Each row's value is checked against `role`, so
/// that an error names the CSV's line and the value as written there.
pub(super) fn spectrum_file(
    file: &str,
    role: Role,
    ctx: &Context,
    path: &KeyPath,
) -> Result<Spectrum> {
    let candidates = [ctx.base_dir.join(file), PathBuf::from("spectra").join(file)];
    if let Some(folder) = candidates.iter().find(|p| p.is_dir()) {
        return Err(BuildError::new(
            path,
            format!("{} is a folder, not a spectrum file", folder.display()),
        ));
    }
    let found = candidates.iter().find(|p| p.is_file()).ok_or_else(|| {
        BuildError::new(
            path,
            format!(
                "spectrum file \"{file}\" not found (looked for {} and {})",
                candidates[0].display(),
                candidates[1].display()
            ),
        )
    })?;
    let text = std::fs::read_to_string(found)
        .map_err(|e| BuildError::new(path, format!("cannot read {}: {e}", found.display())))?;
    let (allowed, why): (fn(f32) -> bool, &str) = match role {
        Role::Reflectance => (
            |v| (0.0..=1.0).contains(&v),
            "is outside [0, 1], the range of a reflectance",
        ),
        Role::Emission => (|v| v >= 0.0, "is negative: an emission must be >= 0"),
        Role::Coefficient => (
            |v| v >= 0.0,
            "is negative: an optical coefficient must be >= 0",
        ),
    };
    let columns = (&[2][..], "`wavelength_nm,value`");
    let table = checked_csv(&text, found, path, columns, allowed, why)?;
    Spectrum::tabulated(table.lambda_nm, table.values)
        .map_err(|e| BuildError::new(path, e.to_string()))
}

/// The CSV table `text` of the file `file`, read for the key at `path` with
/// rows of `columns` (the numbers of columns allowed, and their names for
/// the message), each row's value checked with `allowed` (`why` says what a
/// refused one breaks): every error names the CSV file, its own line and the
/// value as written.
pub(super) fn checked_csv(
    text: &str,
    file: &Path,
    path: &KeyPath,
    columns: (&[usize], &str),
    allowed: impl Fn(f32) -> bool,
    why: &str,
) -> Result<CsvTable> {
    let in_file = |(line, e): (usize, SpectrumError)| {
        BuildError::new(path, format!("{}:{line}: {e}", file.display()))
    };
    let table = read_table(text, columns.0, columns.1).map_err(in_file)?;
    table.check_values(allowed, why).map_err(in_file)?;
    Ok(table)
}

pub(super) fn opt_spectrum(
    def: &Option<SpectrumDef>,
    default: f64,
    role: Role,
    ctx: &Context,
    path: &KeyPath,
) -> Result<Spectrum> {
    match def {
        Some(d) => spectrum(d, role, ctx, path),
        None => spectrum(&SpectrumDef::Number(default), role, ctx, path),
    }
}
