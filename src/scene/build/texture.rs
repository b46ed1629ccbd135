//! Image textures of the scene file: the picture read (PNG, RGB OpenEXR or
//! spectral OpenEXR) and every texel's reflectance spectrum made once, here.

use super::scalar_map::uv_transform;
use super::*;
use crate::film::spectral_exr::{is_spectral_channel, read_reflectance_exr, SpectralImage};
use crate::material::{ImageTexture, TextureError, UvTransform, Wrap};
use crate::spectrum::color::srgb_decode;
use crate::spectrum::rgb::RgbToSpectrumTable;
use crate::spectrum::{LAMBDA_MAX_NM, LAMBDA_MIN_NM};

/// The most texels an image texture may have (8192 × 8192): an RGB
/// texture's spectra take 12 bytes each.
pub(super) const MAX_TEXELS: usize = 1 << 26;

/// The most values a spectral texture may hold, texels × wavelengths (2²⁸:
/// 512 MiB of half floats; 1832 × 1832 texels of 80 bands, 8192 × 8192 of 4).
pub(super) const MAX_SPECTRAL_SAMPLES: u64 = 1 << 28;

/// A picture as read: linear sRGB colours, or a spectral file's reflectances.
enum Picture {
    /// Width, height and the colours, row-major from the top.
    Rgb(usize, usize, Vec<[f32; 3]>),
    /// The `T` channels of a spectral OpenEXR.
    Spectral(Box<SpectralImage>),
}

/// The image texture of a colour key, if the key holds one.
pub(super) fn image_texture(
    def: &Option<SpectrumDef>,
    ctx: &Context,
    path: &KeyPath,
) -> Result<Option<Arc<ImageTexture>>> {
    let Some(SpectrumDef::Table(SpectrumTable::Image {
        path: file,
        uv_scale,
        uv_offset,
        uv_rotate_deg,
        wrap,
    })) = def
    else {
        return Ok(None);
    };
    let transform = uv_transform((*uv_scale, *uv_offset, *uv_rotate_deg), path)?;
    let wrap = match wrap {
        None | Some(WrapDef::Repeat) => Wrap::Repeat,
        Some(WrapDef::Clamp) => Wrap::Clamp,
    };
    let key = path.key("path");
    let texture = match read_image(&ctx.base_dir.join(file), &key)? {
        Picture::Rgb(width, height, rgb) => {
            let table = RgbToSpectrumTable::srgb();
            ImageTexture::rgb((width, height), &rgb, table, wrap, transform)
        }
        Picture::Spectral(image) => Some(spectral_texture(&image, wrap, transform, &key)?),
    };
    let texture = texture
        .ok_or_else(|| BuildError::new(&key, format!("the image \"{file}\" has no pixels")))?;
    Ok(Some(Arc::new(texture)))
}

/// The texture of a spectral file's reflectances, which must reach into
/// newton's domain and be reflectances, finite and in [0, 1].
fn spectral_texture(
    image: &SpectralImage,
    wrap: Wrap,
    transform: UvTransform,
    key: &KeyPath,
) -> Result<ImageTexture> {
    let fail = |why: String| BuildError::new(key, format!("{}: {why}", image.path().display()));
    let (width, height) = (image.width() as usize, image.height() as usize);
    check_size(width, height, "an image texture").map_err(fail)?;
    let nm = image.wavelengths_nm();
    let (first, last) = (nm[0], nm[nm.len() - 1]);
    if last < LAMBDA_MIN_NM as f64 || first > LAMBDA_MAX_NM as f64 {
        return Err(fail(format!(
            "its reflectances, at {first}–{last} nm, lie outside the visible domain \
             {LAMBDA_MIN_NM}–{LAMBDA_MAX_NM} nm"
        )));
    }
    let wavelengths: Vec<f32> = nm.iter().map(|&l| l as f32).collect();
    let bands: Vec<&[f32]> = (0..nm.len()).filter_map(|b| image.band(b)).collect();
    ImageTexture::spectral((width, height), &wavelengths, &bands, wrap, transform).map_err(|e| {
        fail(match e {
            TextureError::Value { texel, band, value } => format!(
                "channel \"{}\" holds {value} at pixel ({}, {}); valid: a reflectance, \
                 finite and from 0 to 1",
                image.channel_names()[band],
                texel % width,
                texel / width
            ),
            other => other.to_string(),
        })
    })
}

/// The picture of an image file: a PNG (8 or 16 bit, grey or colour, its
/// alpha ignored) decoded from sRGB, an OpenEXR's R, G and B, already
/// linear, or, where an OpenEXR has channels of the spectral layout, its
/// reflectances `T.<λ>`.
fn read_image(file: &Path, key: &KeyPath) -> Result<Picture> {
    let fail = |why: String| BuildError::new(key, format!("{}: {why}", file.display()));
    if !file.is_file() {
        return Err(fail("no such image file".into()));
    }
    let ext = file
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") => read_png(file).map_err(fail),
        Some("exr") if has_spectral_channels(file) => {
            read_reflectance_exr(file, MAX_SPECTRAL_SAMPLES)
                .map(|image| Picture::Spectral(Box::new(image)))
                .map_err(|e| BuildError::new(key, e.to_string()))
        }
        Some("exr") => read_exr(file).map_err(fail),
        _ => Err(fail(
            "not an image type newton reads; valid: .png (sRGB) or .exr (linear)".into(),
        )),
    }
}

/// True if the header of the OpenEXR `file` names a channel of the spectral
/// layout (false for a file that cannot be read, which the RGB reader then
/// reports).
fn has_spectral_channels(file: &Path) -> bool {
    ::exr::prelude::MetaData::read_from_file(file, false).is_ok_and(|meta| {
        meta.headers
            .iter()
            .flat_map(|h| h.channels.list.iter())
            .any(|c| is_spectral_channel(&c.name.to_string()))
    })
}

/// The decoded PNG `file` with its width and height, refused where it
/// cannot be read or holds more texels than `what` (an image texture, a
/// map) may have ([`check_size`]).
pub(super) fn decode_png(
    file: &Path,
    what: &str,
) -> std::result::Result<(image::DynamicImage, usize, usize), String> {
    let reader = image::ImageReader::open(file).map_err(|e| format!("cannot read it: {e}"))?;
    let picture = reader
        .with_guessed_format()
        .map_err(|e| format!("cannot read it: {e}"))?
        .decode()
        .map_err(|e| format!("not a readable PNG: {e}"))?;
    let (width, height) = (picture.width() as usize, picture.height() as usize);
    check_size(width, height, what)?;
    Ok((picture, width, height))
}

/// A PNG's pixels, sRGB-decoded (IEC 61966-2-1).
fn read_png(file: &Path) -> std::result::Result<Picture, String> {
    let (picture, width, height) = decode_png(file, "an image texture")?;
    let rgb = picture
        .to_rgb32f()
        .pixels()
        .map(|p| p.0.map(|v| srgb_decode(v as f64) as f32))
        .collect();
    Ok(Picture::Rgb(width, height, rgb))
}

/// An OpenEXR's first layer with R, G and B channels (half or float).
fn read_exr(file: &Path) -> std::result::Result<Picture, String> {
    let (width, height, rgb) = read_exr_rgb(file)?;
    Ok(Picture::Rgb(width, height, rgb))
}

/// The R, G and B of an OpenEXR's first layer that has them (half or
/// float), row-major from the top, with its width and height.
pub(super) fn read_exr_rgb(
    file: &Path,
) -> std::result::Result<(usize, usize, Vec<[f32; 3]>), String> {
    use ::exr::prelude::{read_first_rgba_layer_from_file, MetaData};
    let meta = MetaData::read_from_file(file, false)
        .map_err(|e| format!("not a readable OpenEXR: {e}"))?;
    let size = meta
        .headers
        .first()
        .map(|h| h.layer_size)
        .unwrap_or_default();
    check_size(size.width(), size.height(), "an image texture")?;
    let image = read_first_rgba_layer_from_file(
        file,
        |size, _| (size.width(), vec![[0f32; 3]; size.area()]),
        |(width, pixels): &mut (usize, Vec<[f32; 3]>), at, (r, g, b, _): (f32, f32, f32, f32)| {
            pixels[at.y() * *width + at.x()] = [r, g, b];
        },
    )
    .map_err(|e| format!("not an OpenEXR with R, G and B channels: {e}"))?;
    let (width, pixels) = image.layer_data.channel_data.pixels;
    let height = pixels.len() / width.max(1);
    if let Some(bad) = pixels.iter().flatten().find(|v| !v.is_finite()) {
        return Err(format!("holds a value that is not finite ({bad})"));
    }
    Ok((width, height, pixels))
}

/// Refuses pictures too large to hold: `what` (an image texture, a map,
/// an environment map) may have at most [`MAX_TEXELS`] texels.
pub(super) fn check_size(
    width: usize,
    height: usize,
    what: &str,
) -> std::result::Result<(), String> {
    match width.checked_mul(height) {
        Some(n) if n <= MAX_TEXELS => Ok(()),
        _ => Err(format!(
            "{width} × {height} pixels is more than {what} may have ({MAX_TEXELS})"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::TexCoord;
    use crate::spectrum::SampledWavelengths;
    use glam::Vec2;
    use glam::Vec4;

    /// A folder of its own under the system's temporary one.
    fn folder(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("newton-texture-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn image_def(file: &str) -> Option<SpectrumDef> {
        Some(SpectrumDef::Table(SpectrumTable::Image {
            path: file.into(),
            uv_scale: None,
            uv_offset: None,
            uv_rotate_deg: None,
            wrap: None,
        }))
    }

    fn load(dir: &Path, file: &str) -> Result<Option<Arc<ImageTexture>>> {
        let ctx = Context { base_dir: dir };
        image_texture(&image_def(file), &ctx, &KeyPath::root().key("reflectance"))
    }

    fn wl() -> SampledWavelengths {
        SampledWavelengths {
            lambda: Vec4::new(420.0, 500.0, 580.0, 660.0),
            pdf: Vec4::ONE,
        }
    }

    #[test]
    fn png_grey_levels_are_decoded_from_srgb() {
        // IEC 61966-2-1's decoding of 188/255 is 0.50289 and of 32768/65535
        // is 0.21404 (colour-science's eotf_sRGB gives the same); a grey's
        // Jakob–Hanika spectrum is flat to within the table's 1e-3
        let dir = folder("png");
        image::GrayImage::from_pixel(2, 2, image::Luma([188u8]))
            .save(dir.join("grey8.png"))
            .unwrap();
        image::ImageBuffer::<image::Luma<u16>, _>::from_pixel(2, 2, image::Luma([32768u16]))
            .save(dir.join("grey16.png"))
            .unwrap();
        for (file, expected) in [("grey8.png", 0.50289), ("grey16.png", 0.21404)] {
            let t = load(&dir, file).unwrap().unwrap();
            let r = t.sample(TexCoord::at(Vec2::splat(0.5)), &wl()).0;
            assert!(
                (r - Vec4::splat(expected)).abs().max_element() < 1e-3,
                "{file}: {r} against {expected}"
            );
        }
    }

    #[test]
    fn exr_colours_are_linear() {
        // An OpenEXR's values are used as they are: a colour's spectrum is
        // the one the same rgb written in the scene gets (that one fitted
        // exactly, the texture's from the table: 0.01 apart at most)
        let dir = folder("exr");
        let rgb = (0.25f32, 0.5f32, 0.75f32);
        ::exr::prelude::write_rgb_file(dir.join("blue.exr"), 3, 2, |_, _| rgb).unwrap();
        let t = load(&dir, "blue.exr").unwrap().unwrap();
        let expected = Spectrum::rgb_reflectance([rgb.0, rgb.1, rgb.2])
            .unwrap()
            .sample(&wl());
        let r = t.sample(TexCoord::at(Vec2::new(0.3, 0.7)), &wl());
        assert!(
            (r.0 - expected.0).abs().max_element() < 0.01,
            "{r:?} against {expected:?}"
        );
    }

    /// Writes a spectral OpenEXR of `width` × `height` pixels whose channel
    /// `names[b]` holds `value(x, y, b)`, as float.
    fn write_spectral(
        dir: &Path,
        file: &str,
        (width, height): (usize, usize),
        names: &[String],
        value: impl Fn(usize, usize, usize) -> f32,
    ) {
        use ::exr::prelude::{AnyChannel, AnyChannels, FlatSamples, Image, WritableImage};
        let channels = names
            .iter()
            .enumerate()
            .map(|(b, name)| {
                let plane = (0..width * height)
                    .map(|k| value(k % width, k / width, b))
                    .collect();
                AnyChannel::new(name.as_str(), FlatSamples::F32(plane))
            })
            .collect();
        Image::from_channels((width, height), AnyChannels::sort(channels))
            .write()
            .to_file(dir.join(file))
            .unwrap();
    }

    /// Channel names `T.<λ>nm` in the layout's spelling (six decimals, a
    /// decimal comma), 380–780 nm every 5 nm.
    fn t_channels() -> (Vec<f64>, Vec<String>) {
        let nm: Vec<f64> = (0..81).map(|i| 380.0 + 5.0 * i as f64).collect();
        let names = nm
            .iter()
            .map(|l| format!("T.{}nm", format!("{l:.6}").replace('.', ",")))
            .collect();
        (nm, names)
    }

    /// Pixel (x, y)'s reflectance at λ: a different smooth curve per pixel,
    /// within [0.1, 0.9].
    fn analytic(x: usize, y: usize, lambda_nm: f64) -> f64 {
        let period = 90.0 + 40.0 * (x + 3 * y) as f64;
        0.5 + 0.4 * (std::f64::consts::TAU * (lambda_nm - 380.0) / period).sin()
    }

    #[test]
    fn spectral_exr_texels_are_their_spectra() {
        // At each texel centre the texture's reflectance is the file's
        // spectrum, linear between its 5 nm samples and held beyond
        // 380–780 nm: the expected value is that interpolant of the
        // analytic curve's samples. Tolerance: half floats' 2.4e-4 (the
        // storage) plus f32 rounding
        let dir = folder("spectral");
        let (nm, names) = t_channels();
        let (w, h) = (3usize, 2usize);
        write_spectral(&dir, "six.exr", (w, h), &names, |x, y, b| {
            analytic(x, y, nm[b]) as f32
        });
        let t = load(&dir, "six.exr").unwrap().unwrap();
        let lambdas = [[362.0, 452.5, 611.0, 795.0], [380.0, 401.25, 550.0, 780.0]];
        let interpolant = |x: usize, y: usize, l: f64| {
            let l = l.clamp(380.0, 780.0);
            let i = (((l - 380.0) / 5.0).floor() as usize).min(79);
            let f = (l - nm[i]) / 5.0;
            analytic(x, y, nm[i]) * (1.0 - f) + analytic(x, y, nm[i + 1]) * f
        };
        for (x, y) in (0..w).flat_map(|x| (0..h).map(move |y| (x, y))) {
            // The texel's centre; and one picture over, which repeats
            let u = (x as f32 + 0.5) / w as f32;
            let v = 1.0 - (y as f32 + 0.5) / h as f32;
            for lambda in lambdas {
                let wl = SampledWavelengths {
                    lambda: Vec4::from_array(lambda),
                    pdf: Vec4::ONE,
                };
                for uv in [Vec2::new(u, v), Vec2::new(u + 1.0, v - 2.0)] {
                    let r = t.sample(TexCoord::at(uv), &wl).0;
                    for (k, &l) in lambda.iter().enumerate() {
                        let expected = interpolant(x, y, l as f64) as f32;
                        assert!(
                            (r[k] - expected).abs() < 2.5e-4,
                            "texel ({x}, {y}) at {l} nm: {} against {expected}",
                            r[k]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn a_bad_spectral_exr_is_an_error_naming_file_channel_and_what_is_valid() {
        let dir = folder("spectral-bad");
        let (nm, names) = t_channels();
        let grey = |_: usize, _: usize, _: usize| 0.5f32;
        let one_bad = |bad: f32| {
            move |x: usize, y: usize, b: usize| {
                if (x, y, b) == (1, 0, 40) {
                    bad
                } else {
                    0.5
                }
            }
        };
        write_spectral(&dir, "negative.exr", (2, 2), &names, one_bad(-0.1));
        write_spectral(&dir, "bright.exr", (2, 2), &names, one_bad(1.5));
        write_spectral(&dir, "nan.exr", (2, 2), &names, one_bad(f32::NAN));
        let emissive: Vec<String> = names.iter().map(|n| n.replacen('T', "S0", 1)).collect();
        write_spectral(&dir, "radiance.exr", (2, 2), &emissive, grey);
        let infrared: Vec<String> = nm.iter().map(|l| format!("T.{}nm", l + 600.0)).collect();
        write_spectral(&dir, "infrared.exr", (2, 2), &infrared, grey);
        let twice = ["T.500nm".to_string(), "T.500,0nm".to_string()];
        write_spectral(&dir, "twice.exr", (2, 2), &twice, grey);
        let unreadable = ["T.500nm".to_string(), "T.green".to_string()];
        write_spectral(&dir, "unreadable.exr", (2, 2), &unreadable, grey);
        for (file, why) in [
            (
                "negative.exr",
                "channel \"T.580,000000nm\" holds -0.1 at pixel (1, 0)",
            ),
            (
                "bright.exr",
                "holds 1.5 at pixel (1, 0); valid: a reflectance, finite and from 0 to 1",
            ),
            ("nan.exr", "holds NaN at pixel (1, 0)"),
            (
                "radiance.exr",
                "no reflectance channels (named like T.550,000000nm",
            ),
            ("radiance.exr", "emissive S0 channels"),
            (
                "infrared.exr",
                "at 980–1380 nm, lie outside the visible domain 360–830 nm",
            ),
            ("twice.exr", "are both at 500 nm"),
            ("unreadable.exr", "channel \"T.green\" is in the T group"),
        ] {
            let e = load(&dir, file).unwrap_err();
            let at = format!("{:?}", e.path);
            assert!(e.message.contains(file) && e.message.contains(why), "{e:?}");
            assert!(at.contains("reflectance") && at.contains("path"), "{at}");
        }
    }

    #[test]
    fn a_missing_or_foreign_file_is_an_error_naming_it() {
        let dir = folder("bad");
        std::fs::write(dir.join("noise.png"), b"not a png").unwrap();
        std::fs::write(dir.join("photo.jpg"), b"jpeg").unwrap();
        std::fs::write(dir.join("cut.exr"), b"v/1\x01\x02\x00\x00\x00").unwrap();
        {
            use ::exr::prelude::{Image, SpecificChannels, WritableImage};
            let grey = SpecificChannels::build()
                .with_channel("Y")
                .with_pixel_fn(|_| (0.5f32,));
            Image::from_channels((2, 2), grey)
                .write()
                .to_file(dir.join("grey.exr"))
                .unwrap();
        }
        for (file, why) in [
            ("cut.exr", "not a readable OpenEXR"),
            ("grey.exr", "not an OpenEXR with R, G and B channels"),
            ("absent.png", "no such image file"),
            ("noise.png", "not a readable PNG"),
            ("photo.jpg", "valid: .png (sRGB) or .exr (linear)"),
        ] {
            let e = load(&dir, file).unwrap_err().message;
            assert!(e.contains(file) && e.contains(why), "{e}");
        }
    }
}
