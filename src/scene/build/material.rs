//! Materials of the scene file: each `[materials.<name>]` table checked and
//! turned into a [`Material`], with the index-of-refraction and thin-film
//! thickness tables they use.

use super::normal_map;
use super::*;
use crate::material::{
    BlackFilm, Checker, Coat, Coated, CoatedBase, CoatingLayer, Conductor, Dielectric, Diffuse,
    FresnelModel, Layered, LayeredBase, Mirror, Phong, SoapFilm, Swirl, Textured, ThicknessError,
    ThicknessField, BLACK_FILM_THICKNESS_NM, BLACK_FILM_THRESHOLD_NM, DEFAULT_MAX_DEPTH,
    DRAINAGE_EXPONENT, MAX_LAYERS, MAX_OCTAVES, SMOOTH_ALPHA, SWIRL_OCTAVES, SWIRL_WARP,
};
use crate::material::{Roughness, TrowbridgeReitz};
use crate::optics::{named_ior, Ior, IorModel, GLASS_NAMES};
use crate::spectrum::metals::{named_conductor, METAL_NAMES};

/// The roughness of a `roughness` key (GGX α in [0, 1], two along the
/// tangent and bitangent, or a map); `None` for a smooth surface (both
/// below [`SMOOTH_ALPHA`]; the default is 0).
fn microfacets(
    alpha: &Option<RoughnessDef>,
    ctx: &Context,
    path: &KeyPath,
) -> Result<Option<Roughness>> {
    let one = |a: f64, path: &KeyPath| {
        let a = non_negative(a, path)?;
        if a > 1.0 {
            return Err(BuildError::new(
                path,
                format!("must be a GGX α from 0 (smooth) to 1, got {a}"),
            ));
        }
        Ok(a)
    };
    let (ax, ay) = match alpha {
        None => (0.0, 0.0),
        Some(RoughnessDef::Isotropic(a)) => {
            let a = one(*a, path)?;
            (a, a)
        }
        Some(RoughnessDef::Anisotropic([u, v])) => {
            (one(*u, &path.index(0))?, one(*v, &path.index(1))?)
        }
        Some(RoughnessDef::Map(table)) => {
            return Ok(Some(scalar_map::roughness_map(table, ctx, path)?));
        }
    };
    Ok((ax.max(ay) >= SMOOTH_ALPHA).then(|| TrowbridgeReitz::new(ax, ay).into()))
}

/// A colour key (`key` of the material at `path`, a reflectance, `default`
/// where absent): an image texture, or a spectrum with the material's
/// `checker` if it has one (only a diffuse colour key is given one). A
/// texture takes no checker.
fn colour(
    def: &Option<SpectrumDef>,
    default: f64,
    checker_def: &Option<CheckerDef>,
    ctx: &Context,
    (path, key): (&KeyPath, &str),
) -> Result<Textured> {
    let at = path.key(key);
    if let Some(texture) = texture::image_texture(def, ctx, &at)? {
        if checker_def.is_some() {
            return Err(BuildError::new(
                &path.key("checker"),
                format!("a checker cannot be combined with an image texture as `{key}`"),
            ));
        }
        return Ok(Textured::Image(texture));
    }
    let s = opt_spectrum(def, default, Role::Reflectance, ctx, &at)?;
    Ok(match checker(checker_def, ctx, &path.key("checker"))? {
        Some(c) => Textured::Checker(Box::new((s, c))),
        None => Textured::Constant(s),
    })
}

pub(super) fn material(m: &MaterialDef, ctx: &Context, path: &KeyPath) -> Result<Material> {
    Ok(match m {
        MaterialDef::Diffuse {
            reflectance,
            checker: c,
            ..
        } => Material::Diffuse(Diffuse {
            reflectance: colour(reflectance, 0.5, c, ctx, (path, "reflectance"))?,
        }),
        MaterialDef::Phong {
            diffuse,
            specular,
            mirror,
            ka,
            kd,
            ks,
            kr,
            shininess,
            transmission,
            kt,
            ior,
            checker: c,
            ..
        } => {
            let k = |v: &Option<f64>, default: f64, key: &str| {
                non_negative(v.unwrap_or(default), &path.key(key))
            };
            let plain =
                |def: &Option<SpectrumDef>, key: &str| colour(def, 1.0, &None, ctx, (path, key));
            Material::Phong(Phong {
                diffuse: colour(diffuse, 0.5, c, ctx, (path, "diffuse"))?,
                specular: plain(specular, "specular")?,
                mirror: plain(mirror, "mirror")?,
                transmission: plain(transmission, "transmission")?,
                ka: k(ka, 0.0, "ka")?,
                kd: k(kd, 1.0, "kd")?,
                ks: k(ks, 0.0, "ks")?,
                kr: k(kr, 0.0, "kr")?,
                kt: k(kt, 0.0, "kt")?,
                shininess: k(shininess, 32.0, "shininess")?,
                ior: match ior {
                    Some(n) => Some(index_of_refraction(*n, &path.key("ior"))?),
                    None => None,
                },
            })
        }
        MaterialDef::Mirror { reflectance, .. } => Material::Mirror(Mirror {
            reflectance: colour(reflectance, 1.0, &None, ctx, (path, "reflectance"))?,
        }),
        MaterialDef::Dielectric {
            ior,
            sigma_a_per_m,
            fresnel,
            roughness,
            multiple_scattering,
            ..
        } => Material::Dielectric(Dielectric {
            ior: dispersive_ior(ior, ctx, &path.key("ior"))?,
            sigma_a_per_m: opt_spectrum(
                sigma_a_per_m,
                0.0,
                Role::Coefficient,
                ctx,
                &path.key("sigma_a_per_m"),
            )?,
            fresnel: match fresnel {
                Some(FresnelDef::Schlick) => FresnelModel::Schlick,
                _ => FresnelModel::Exact,
            },
            roughness: microfacets(roughness, ctx, &path.key("roughness"))?,
            multiple_scattering: multiple_scattering.unwrap_or(false),
        }),
        MaterialDef::Conductor {
            metal,
            eta,
            k,
            roughness,
            multiple_scattering,
            ..
        } => {
            let multiple_scattering = multiple_scattering.unwrap_or(false);
            let roughness = microfacets(roughness, ctx, &path.key("roughness"))?;
            let c = Role::Coefficient;
            match (metal, eta, k) {
                (Some(name), None, None) => {
                    let (eta, k) = named_conductor(name).map_err(|_| {
                        BuildError::new(
                            &path.key("metal"),
                            format!(
                                "unknown metal \"{name}\"; valid: {}",
                                METAL_NAMES.join(", ")
                            ),
                        )
                    })?;
                    Material::Conductor(Conductor {
                        eta,
                        k,
                        roughness,
                        multiple_scattering,
                    })
                }
                (None, Some(eta), Some(k)) => {
                    let eta_s = spectrum(eta, c, ctx, &path.key("eta"))?;
                    if eta_s.min_value() <= 0.0 {
                        return Err(BuildError::new(&path.key("eta"), "η must be > 0"));
                    }
                    Material::Conductor(Conductor {
                        eta: eta_s,
                        k: spectrum(k, c, ctx, &path.key("k"))?,
                        roughness,
                        multiple_scattering,
                    })
                }
                _ => {
                    return Err(BuildError::new(
                        path,
                        format!(
                            "a conductor needs either `metal` (one of {}) or both `eta` and `k`",
                            METAL_NAMES.join(", ")
                        ),
                    ))
                }
            }
        }
        MaterialDef::SoapFilm {
            ior,
            k,
            thickness: t,
            roughness,
            ..
        } => {
            let k = opt_spectrum(k, 0.0, Role::Coefficient, ctx, &path.key("k"))?;
            Material::SoapFilm(Box::new(SoapFilm {
                ior: match ior {
                    Some(_) => dispersive_ior(ior, ctx, &path.key("ior"))?,
                    None => named_glass("water", &path.key("ior"))?,
                },
                lossless: k.max_value() == 0.0,
                k,
                thickness: thickness(t, ctx, &path.key("thickness"))?,
                roughness: microfacets(roughness, ctx, &path.key("roughness"))?,
            }))
        }
        MaterialDef::Coated {
            base,
            layers,
            roughness,
            multiple_scattering,
            ..
        } => {
            let base_path = path.key("base");
            normal_map::refuse_inside(base, &base_path)?;
            let base = match material(base, ctx, &base_path)? {
                Material::Dielectric(d) if d.roughness.is_none() => CoatedBase::Dielectric(d),
                Material::Conductor(c) if c.roughness.is_none() => CoatedBase::Conductor(c),
                Material::Dielectric(_) | Material::Conductor(_) => {
                    return Err(BuildError::new(
                        &base_path.key("roughness"),
                        "must be 0 in a coated material's base: the base under the \
                         thin-film layers is smooth",
                    ))
                }
                _ => {
                    return Err(BuildError::new(
                        &base_path.key("type"),
                        "the base of a coated material must be \"dielectric\" or \"conductor\"",
                    ))
                }
            };
            if layers.is_empty() || layers.len() > MAX_LAYERS {
                return Err(BuildError::new(
                    &path.key("layers"),
                    format!("must hold 1 to {MAX_LAYERS} layers, got {}", layers.len()),
                ));
            }
            let layers = layers
                .iter()
                .enumerate()
                .map(|(i, l)| {
                    let p = path.key("layers").index(i);
                    Ok(CoatingLayer {
                        ior: dispersive_ior(&Some(l.ior.clone()), ctx, &p.key("ior"))?,
                        k: opt_spectrum(&l.k, 0.0, Role::Coefficient, ctx, &p.key("k"))?,
                        thickness: thickness(&l.thickness, ctx, &p.key("thickness"))?,
                    })
                })
                .collect::<Result<Vec<_>>>()?;
            Material::Coated(Coated {
                base,
                layers,
                roughness: microfacets(roughness, ctx, &path.key("roughness"))?,
                multiple_scattering: multiple_scattering.unwrap_or(false),
            })
        }
        MaterialDef::Layered {
            coat,
            base,
            thickness_um,
            samples,
            max_depth,
            ..
        } => Material::Layered(Box::new(layered(
            coat,
            base,
            (*thickness_um, *samples, *max_depth),
            ctx,
            path,
        )?)),
    })
}

/// A `layered` material: its coat, its base, the coat's thickness and the
/// walk's settings.
fn layered(
    coat: &MaterialDef,
    base: &MaterialDef,
    (thickness_um, samples, max_depth): (Option<f64>, Option<u32>, Option<u32>),
    ctx: &Context,
    path: &KeyPath,
) -> Result<Layered> {
    let coat_path = path.key("coat");
    normal_map::refuse_inside(coat, &coat_path)?;
    let coat = match material(coat, ctx, &coat_path)? {
        Material::Dielectric(d) => Coat::Dielectric(d),
        Material::Coated(c) if c.is_transmissive() => Coat::Filmed(c),
        _ => {
            return Err(BuildError::new(
                &coat_path.key("type"),
                "the coat of a layered material must be \"dielectric\", or \"coated\" \
                 on a dielectric base",
            ))
        }
    };
    let base_path = path.key("base");
    normal_map::refuse_inside(base, &base_path)?;
    let base = match material(base, ctx, &base_path)? {
        Material::Diffuse(d) => LayeredBase::Diffuse(d),
        Material::Conductor(c) => LayeredBase::Conductor(c),
        _ => {
            return Err(BuildError::new(
                &base_path.key("type"),
                "the base of a layered material must be \"diffuse\" or \"conductor\"",
            ))
        }
    };
    let layered = Layered {
        coat,
        base,
        thickness_m: non_negative(thickness_um.unwrap_or(0.0), &path.key("thickness_um"))? * 1e-6,
        samples: at_least_one(&samples, 1, &path.key("samples"))?,
        max_depth: at_least_one(&max_depth, DEFAULT_MAX_DEPTH, &path.key("max_depth"))?,
    };
    if layered.is_delta() {
        return Err(BuildError::new(
            &coat_path.key("roughness"),
            "a smooth coat over a smooth metal reflects as a mirror, which a layered \
             material does not sample: give the coat or the base a roughness, or use \
             \"coated\" for thin layers on a metal",
        ));
    }
    Ok(layered)
}

/// A count of 1 or more, `default` where absent.
fn at_least_one(n: &Option<u32>, default: u32, path: &KeyPath) -> Result<u32> {
    match n {
        Some(0) => Err(BuildError::new(path, "must be at least 1, got 0")),
        Some(n) => Ok(*n),
        None => Ok(default),
    }
}

/// A film thickness field (nm) from a number or a thickness table.
fn thickness(def: &ThicknessDef, ctx: &Context, path: &KeyPath) -> Result<ThicknessField> {
    // ThicknessError names a parameter relative to the table, e.g.
    // "swirl.scale_m"; the scene error puts the table's path in front
    let wrap = |e: ThicknessError| {
        let key = e
            .key
            .split('.')
            .fold(path.clone(), |p, segment| p.key(segment));
        BuildError::new(&key, format!("must be {}, got {}", e.expected, e.got))
    };
    let table = match def {
        ThicknessDef::Number(nm) => {
            return ThicknessField::constant(finite(*nm, path)?).map_err(|e| {
                BuildError::new(path, format!("must be {}, got {}", e.expected, e.got))
            })
        }
        ThicknessDef::Table(t) => t,
    };
    let (field, swirl, black_film) = match table {
        ThicknessTable::Constant {
            thickness_nm,
            swirl,
            black_film,
        } => (
            ThicknessField::constant(finite(*thickness_nm, &path.key("thickness_nm"))?),
            swirl,
            black_film,
        ),
        ThicknessTable::Linear {
            from_nm,
            to_nm,
            origin,
            direction,
            length_m,
            from_point,
            to_point,
            swirl,
            black_film,
        } => {
            let from = finite(*from_nm, &path.key("from_nm"))?;
            let to = finite(*to_nm, &path.key("to_nm"))?;
            let field =
                match (origin, direction, length_m, from_point, to_point) {
                    (Some(o), Some(d), Some(l), None, None) => ThicknessField::linear(
                        from,
                        to,
                        vec3(o, &path.key("origin"))?,
                        vec3(d, &path.key("direction"))?,
                        finite(*l, &path.key("length_m"))?,
                    ),
                    (None, None, None, Some(a), Some(b)) => ThicknessField::linear_between(
                        from,
                        to,
                        vec3(a, &path.key("from_point"))?,
                        vec3(b, &path.key("to_point"))?,
                    ),
                    _ => return Err(BuildError::new(
                        path,
                        "a linear thickness needs either `origin`, `direction` and `length_m`, \
                         or `from_point` and `to_point`",
                    )),
                };
            (field, swirl, black_film)
        }
        ThicknessTable::Drainage {
            top_nm,
            bottom_nm,
            exponent,
            y_top_m,
            y_bottom_m,
            swirl,
            black_film,
        } => (
            ThicknessField::drainage(
                finite(*top_nm, &path.key("top_nm"))?,
                finite(*bottom_nm, &path.key("bottom_nm"))?,
                match exponent {
                    Some(e) => finite(*e, &path.key("exponent"))?,
                    None => DRAINAGE_EXPONENT,
                },
                finite(*y_top_m, &path.key("y_top_m"))?,
                finite(*y_bottom_m, &path.key("y_bottom_m"))?,
            ),
            swirl,
            black_film,
        ),
        ThicknessTable::Image {
            path: file,
            channel,
            encoding,
            black_nm,
            white_nm,
            uv_scale,
            uv_offset,
            uv_rotate_deg,
            wrap: wrap_def,
            swirl,
            black_film,
        } => {
            let image = scalar_map::MapImage {
                file,
                channel: *channel,
                encoding: *encoding,
                uv: (*uv_scale, *uv_offset, *uv_rotate_deg),
                wrap: *wrap_def,
            };
            let ends = (*black_nm, *white_nm);
            let field = scalar_map::thickness_map(&image, ends, ctx, path)?;
            (Ok(field), swirl, black_film)
        }
    };
    let mut field = field.map_err(wrap)?;
    if let Some(sw) = swirl {
        let p = path.key("swirl");
        let seed = match sw.seed {
            None => 0,
            Some(v) if v >= 0 => v as u64,
            Some(v) => {
                return Err(BuildError::new(
                    &p.key("seed"),
                    format!("must be an integer >= 0, got {v}"),
                ))
            }
        };
        let octaves = match sw.octaves {
            None => SWIRL_OCTAVES,
            Some(v) => int_in(v, 1, MAX_OCTAVES as i64, &p.key("octaves"))?,
        };
        let swirl = Swirl::new(
            finite(sw.amplitude_nm, &p.key("amplitude_nm"))?,
            finite(sw.scale_m, &p.key("scale_m"))?,
            seed,
            octaves,
            match sw.warp {
                Some(w) => finite(w, &p.key("warp"))?,
                None => SWIRL_WARP,
            },
        )
        .map_err(wrap)?;
        field = field.with_swirl(swirl);
    }
    if let Some(b) = black_film {
        let p = path.key("black_film");
        let black = BlackFilm::new(
            match b.threshold_nm {
                Some(v) => finite(v, &p.key("threshold_nm"))?,
                None => BLACK_FILM_THRESHOLD_NM,
            },
            match b.thickness_nm {
                Some(v) => finite(v, &p.key("thickness_nm"))?,
                None => BLACK_FILM_THICKNESS_NM,
            },
        )
        .map_err(wrap)?;
        field = field.with_black_film(black);
    }
    Ok(field)
}

fn checker(c: &Option<CheckerDef>, ctx: &Context, path: &KeyPath) -> Result<Option<Checker>> {
    let Some(c) = c else { return Ok(None) };
    Ok(Some(Checker {
        size: positive(c.size.unwrap_or(1.0), &path.key("size"))?,
        reflectance: opt_spectrum(
            &c.reflectance,
            0.1,
            Role::Reflectance,
            ctx,
            &path.key("reflectance"),
        )?,
    }))
}

/// An index of refraction n(λ) from a number or a dispersion-model table.
pub(super) fn dispersive_ior(
    def: &Option<IorDef>,
    ctx: &Context,
    path: &KeyPath,
) -> Result<IorModel> {
    let wrap = |p: &KeyPath| {
        let p = p.clone();
        move |e: SpectrumError| BuildError::new(&p, e.to_string())
    };
    let table = match def {
        None => return Ok(Ior::constant(1.5).map_err(wrap(path))?.into()),
        Some(IorDef::Number(n)) => {
            return Ok(Ior::constant(index_of_refraction(*n, path)?)
                .map_err(wrap(path))?
                .into())
        }
        Some(IorDef::Table(t)) => t,
    };
    let model: IorModel = match table {
        IorTable::Constant { value } => {
            Ior::constant(index_of_refraction(*value, &path.key("value"))?)
                .map_err(wrap(path))?
                .into()
        }
        IorTable::Cauchy { coefficients } => Ior::cauchy(coefficients.clone())
            .map_err(wrap(&path.key("coefficients")))?
            .into(),
        IorTable::Sellmeier { b, c, preset } => match (b, c, preset) {
            (Some(b), Some(c), None) => Ior::sellmeier(*b, *c).map_err(wrap(path))?.into(),
            (None, None, Some(name)) => named_glass(name, &path.key("preset"))?,
            _ => {
                return Err(BuildError::new(
                    path,
                    "a Sellmeier index needs either `b` and `c` or a `preset`",
                ))
            }
        },
        IorTable::Abbe { n_d, v_d } => Ior::abbe(*n_d, *v_d).map_err(wrap(path))?.into(),
        IorTable::Tabulated {
            wavelengths_nm,
            values,
        } => Ior::tabulated(
            wavelengths_nm.iter().map(|&v| v as f32).collect(),
            values.iter().map(|&v| v as f32).collect(),
        )
        .map_err(wrap(path))?
        .into(),
        IorTable::File { path: file } => {
            let full = ctx.base_dir.join(file);
            let text = std::fs::read_to_string(&full).map_err(|e| {
                BuildError::new(
                    &path.key("path"),
                    format!("cannot read {}: {e}", full.display()),
                )
            })?;
            ior_file(&text, &full, &path.key("path"))?.into()
        }
        IorTable::Named { name } => named_glass(name, &path.key("name"))?,
    };
    Ok(model)
}

/// An index table read from the CSV `text` of the file `full`: each row's n
/// is checked, so that an error names the CSV's line and the value as
/// written there (the k column of a `wavelength_nm,n,k` file is not used).
fn ior_file(text: &str, full: &Path, path: &KeyPath) -> Result<Ior> {
    let columns = (&[2, 3][..], "`wavelength_nm,n` or `wavelength_nm,n,k`");
    let table = checked_csv(
        text,
        full,
        path,
        columns,
        |n| n >= 1.0,
        "is below 1: an index of refraction must be >= 1",
    )?;
    Ior::tabulated(table.lambda_nm, table.values).map_err(|e| BuildError::new(path, e.to_string()))
}

/// A named glass or medium, or an error listing the names.
fn named_glass(name: &str, path: &KeyPath) -> Result<IorModel> {
    named_ior(name).map_err(|_| {
        BuildError::new(
            path,
            format!(
                "unknown glass \"{name}\"; valid: {}",
                GLASS_NAMES.join(", ")
            ),
        )
    })
}

/// An index of refraction: finite and ≥ 1 (newton's media are denser than
/// vacuum).
fn index_of_refraction(v: f64, path: &KeyPath) -> Result<f32> {
    let n = finite(v, path)?;
    if n >= 1.0 {
        Ok(n)
    } else {
        Err(BuildError::new(
            path,
            format!("an index of refraction must be >= 1, got {v}"),
        ))
    }
}
