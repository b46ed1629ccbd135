//! The backgrounds that are lights of their own: `[background] type =
//! "envmap"` (the picture read, OpenEXR, RGB or spectral, or Radiance HDR,
//! checked, and turned into an [`EnvMap`]) and `type = "sky_model"` (the
//! Hošek–Wilkie sky, [`SkyLight`]).

use super::texture::{check_size, read_exr_rgb};
use super::*;
use crate::film::spectral_exr::{read_spectral_exr, SpectralExrError, SpectralKind};
use crate::scene::sky_model::{SkyLight, SkyModel};
use crate::scene::EnvMap;
use glam::Mat3;

/// The environment map of `b`, whose kind is `"envmap"`.
pub(super) fn envmap(b: &BackgroundDef, ctx: &Context, path: &KeyPath) -> Result<Background> {
    let Some(file) = &b.path else {
        return Err(BuildError::new(
            &path.key("path"),
            "an envmap background needs the path of its picture (.exr or .hdr)",
        ));
    };
    let scale = finite(b.scale.unwrap_or(1.0), &path.key("scale"))?;
    if scale < 0.0 {
        return Err(BuildError::new(
            &path.key("scale"),
            format!("must be >= 0, got {scale}"),
        ));
    }
    let rotation = rotation(&b.rotate, path)?;
    let key = path.key("path");
    let full = ctx.base_dir.join(file);
    let fail = |why: String| BuildError::new(&key, format!("{}: {why}", full.display()));
    let map = read_envmap(&full, rotation, scale).map_err(fail)?;
    Ok(Background::EnvMap(Arc::new(map)))
}

/// The Hošek–Wilkie sky of `b`, whose kind is `"sky_model"`: the sun's
/// elevation is required, the turbidity is 3 and the ground's albedo 0.3
/// (Mitsuba 3's `sunsky` defaults) unless given, the disc the real Sun's.
pub(super) fn sky_model(b: &BackgroundDef, path: &KeyPath) -> Result<Background> {
    let Some(elevation) = b.sun_elevation_deg else {
        return Err(BuildError::new(
            &path.key("sun_elevation_deg"),
            "a sky_model background needs the sun's elevation, 0 to 90 degrees",
        ));
    };
    let number = |v: Option<f64>, default: f64, key: &str| -> Result<(f64, KeyPath)> {
        let at = path.key(key);
        Ok((finite_f64(v.unwrap_or(default), &at)?, at))
    };
    // Each key checked against the model's range, so that the error names it
    let within = |(v, at): (f64, KeyPath), (lo, hi): (f64, f64), what: &str| -> Result<f64> {
        if (lo..=hi).contains(&v) {
            Ok(v)
        } else {
            Err(BuildError::new(
                &at,
                format!(
                    "must be from {lo} to {hi}{what} (the Hošek–Wilkie model's range), got {v}"
                ),
            ))
        }
    };
    let elevation = within(
        number(Some(elevation), 0.0, "sun_elevation_deg")?,
        (0.0, 90.0),
        " degrees",
    )?;
    let turbidity = within(number(b.turbidity, 3.0, "turbidity")?, (1.0, 10.0), "")?;
    let albedo = within(
        number(b.ground_albedo, 0.3, "ground_albedo")?,
        (0.0, 1.0),
        "",
    )?;
    let (azimuth, _) = number(b.sun_azimuth_deg, 0.0, "sun_azimuth_deg")?;
    let mut model = SkyModel::new(elevation.to_radians(), turbidity, albedo)
        .and_then(|m| m.with_sun_azimuth(azimuth.to_radians()))
        .map_err(|why| BuildError::new(path, why))?;
    if let Some(r) = b.sun_radius_deg {
        let at = path.key("sun_radius_deg");
        model = model
            .with_sun_radius(finite_f64(r, &at)?.to_radians())
            .map_err(|why| BuildError::new(&at, why))?;
    }
    let sky = SkyLight::new(model).map_err(|why| BuildError::new(path, why))?;
    Ok(Background::SkyModel(Arc::new(sky)))
}

/// The map's frame to the world's: `rotate = { axis, angle_deg }`.
fn rotation(rotate: &Option<RotateDef>, path: &KeyPath) -> Result<Mat3> {
    let Some(r) = rotate else {
        return Ok(Mat3::IDENTITY);
    };
    let at = path.key("rotate");
    let axis = vec3(&r.axis, &at.key("axis"))?;
    let angle = finite(r.angle_deg, &at.key("angle_deg"))?;
    let t = Transform::from_scale_rotate_translate(Vec3::ONE, Some((axis, angle)), Vec3::ZERO)
        .map_err(geometry_error(&at))?;
    Ok(Mat3::from(t.matrix().matrix3))
}

/// The map in `file`, by its extension.
fn read_envmap(file: &Path, rotation: Mat3, scale: f32) -> std::result::Result<EnvMap, String> {
    if !file.is_file() {
        return Err("no such picture file".into());
    }
    let ext = file
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let (width, height, rgb) = match ext.as_deref() {
        Some("exr") => match read_spectral_exr(file) {
            Ok(image) => return spectral_envmap(&image, rotation, scale),
            Err(SpectralExrError::NoSpectralChannels { .. }) => read_exr_rgb(file)?,
            Err(e) => return Err(strip_path(&e.to_string(), file)),
        },
        Some("hdr") => read_hdr(file)?,
        _ => {
            return Err(
                "not a picture an environment map reads; valid: .exr (RGB or spectral, \
                 linear) or .hdr (Radiance RGBE)"
                    .into(),
            )
        }
    };
    // Lossy compression rings below zero next to bright lights: held at 0,
    // as pbrt-v4's `ImageInfiniteLight` does (`ClampZero`)
    let rgb: Vec<[f32; 3]> = rgb.iter().map(|c| c.map(|v| v.max(0.0))).collect();
    EnvMap::from_rgb(width, height, &rgb, rotation, scale)
}

/// The map of a spectral OpenEXR's `S0` radiance channels.
fn spectral_envmap(
    image: &crate::film::spectral_exr::SpectralImage,
    rotation: Mat3,
    scale: f32,
) -> std::result::Result<EnvMap, String> {
    if image.kind() == SpectralKind::Reflective {
        return Err(
            "holds reflectance (T channels), not the radiance (S0 channels) that an \
                    environment map needs"
                .into(),
        );
    }
    if image.non_finite_count() > 0 {
        return Err(format!(
            "holds {} values that are not finite",
            image.non_finite_count()
        ));
    }
    let (width, height) = (image.width() as usize, image.height() as usize);
    check_size(width, height, "an environment map")?;
    let lambda_nm: Vec<f32> = image.wavelengths_nm().iter().map(|&l| l as f32).collect();
    let n = lambda_nm.len();
    let mut values = vec![0.0f32; width * height * n];
    for k in 0..n {
        let band = image.band(k).unwrap_or_default();
        for (t, v) in band.iter().enumerate() {
            values[t * n + k] = v.max(0.0);
        }
    }
    EnvMap::from_spectra(width, height, lambda_nm, values, rotation, scale)
}

/// A Radiance HDR (RGBE) picture's linear RGB, row-major from the top.
fn read_hdr(file: &Path) -> std::result::Result<(usize, usize, Vec<[f32; 3]>), String> {
    use image::ImageDecoder;
    let open = std::fs::File::open(file).map_err(|e| format!("cannot read it: {e}"))?;
    let decoder = image::codecs::hdr::HdrDecoder::new(std::io::BufReader::new(open))
        .map_err(|e| format!("not a readable Radiance HDR file: {e}"))?;
    let (w, h) = decoder.dimensions();
    let (width, height) = (w as usize, h as usize);
    check_size(width, height, "an environment map")?;
    let picture = image::DynamicImage::from_decoder(decoder)
        .map_err(|e| format!("not a readable Radiance HDR file: {e}"))?;
    let rgb: Vec<[f32; 3]> = picture.to_rgb32f().pixels().map(|p| p.0).collect();
    if let Some(bad) = rgb.iter().flatten().find(|v| !v.is_finite()) {
        return Err(format!("holds a value that is not finite ({bad})"));
    }
    Ok((width, height, rgb))
}

/// The reader's message without the file name it starts with (the build
/// error names the file itself).
fn strip_path(message: &str, file: &Path) -> String {
    let name = file.display().to_string();
    message
        .strip_prefix(&name)
        .map(|rest| rest.trim_start_matches([':', ' ']))
        .unwrap_or(message)
        .to_string()
}
