//! Image textures of the scene file: the picture read (PNG or OpenEXR) and
//! every texel's colour turned into a reflectance spectrum once, here.

use super::*;
use crate::material::{ImageTexture, UvTransform, Wrap};
use crate::spectrum::color::srgb_decode;
use crate::spectrum::rgb::RgbToSpectrumTable;
use glam::Vec2;

/// The most texels an image texture may have (8192 × 8192): its spectra
/// take 12 bytes each.
pub(super) const MAX_TEXELS: usize = 1 << 26;

/// The image texture of a diffuse colour key, if the key holds one.
pub(super) fn diffuse_texture(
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
    let pair = |v: &Option<[f64; 2]>, default: f32, key: &str| -> Result<Vec2> {
        let [u, w] = v.unwrap_or([default as f64; 2]);
        let key = path.key(key);
        Ok(Vec2::new(
            finite(u, &key.index(0))?,
            finite(w, &key.index(1))?,
        ))
    };
    let transform = UvTransform {
        scale: pair(uv_scale, 1.0, "uv_scale")?,
        rotate_rad: finite(uv_rotate_deg.unwrap_or(0.0), &path.key("uv_rotate_deg"))?.to_radians(),
        offset: pair(uv_offset, 0.0, "uv_offset")?,
    };
    let wrap = match wrap {
        None | Some(WrapDef::Repeat) => Wrap::Repeat,
        Some(WrapDef::Clamp) => Wrap::Clamp,
    };
    let key = path.key("path");
    let (width, height, rgb) = read_image(&ctx.base_dir.join(file), &key)?;
    let table = RgbToSpectrumTable::srgb();
    let texels = rgb
        .iter()
        .map(|c| table.lookup(c.map(|v| v.clamp(0.0, 1.0))))
        .collect();
    let texture = ImageTexture::new(width, height, texels, wrap, transform)
        .ok_or_else(|| BuildError::new(&key, format!("the image \"{file}\" has no pixels")))?;
    Ok(Some(Arc::new(texture)))
}

/// The linear sRGB colours of an image file, row-major from the top, with
/// its width and height: a PNG (8 or 16 bit, grey or colour, its alpha
/// ignored) decoded from sRGB, or an OpenEXR's R, G and B, already linear.
fn read_image(file: &Path, key: &KeyPath) -> Result<(usize, usize, Vec<[f32; 3]>)> {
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
        Some("exr") => read_exr(file).map_err(fail),
        _ => Err(fail(
            "not an image type newton reads; valid: .png (sRGB) or .exr (linear)".into(),
        )),
    }
}

/// A PNG's pixels, sRGB-decoded (IEC 61966-2-1).
fn read_png(file: &Path) -> std::result::Result<(usize, usize, Vec<[f32; 3]>), String> {
    let reader = image::ImageReader::open(file).map_err(|e| format!("cannot read it: {e}"))?;
    let picture = reader
        .with_guessed_format()
        .map_err(|e| format!("cannot read it: {e}"))?
        .decode()
        .map_err(|e| format!("not a readable PNG: {e}"))?;
    let (width, height) = (picture.width() as usize, picture.height() as usize);
    check_size(width, height)?;
    let rgb = picture
        .to_rgb32f()
        .pixels()
        .map(|p| p.0.map(|v| srgb_decode(v as f64) as f32))
        .collect();
    Ok((width, height, rgb))
}

/// An OpenEXR's first layer with R, G and B channels (half or float).
pub(super) fn read_exr(file: &Path) -> std::result::Result<(usize, usize, Vec<[f32; 3]>), String> {
    use ::exr::prelude::{read_first_rgba_layer_from_file, MetaData};
    let meta = MetaData::read_from_file(file, false)
        .map_err(|e| format!("not a readable OpenEXR: {e}"))?;
    let size = meta
        .headers
        .first()
        .map(|h| h.layer_size)
        .unwrap_or_default();
    check_size(size.width(), size.height())?;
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

/// Refuses pictures too large to hold as spectra.
pub(super) fn check_size(width: usize, height: usize) -> std::result::Result<(), String> {
    match width.checked_mul(height) {
        Some(n) if n <= MAX_TEXELS => Ok(()),
        _ => Err(format!(
            "{width} × {height} pixels is more than an image texture may have ({MAX_TEXELS})"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::SampledWavelengths;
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
        diffuse_texture(&image_def(file), &ctx, &KeyPath::root().key("reflectance"))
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
            let r = t.sample(Vec2::splat(0.5), &wl()).0;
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
        let r = t.sample(Vec2::new(0.3, 0.7), &wl());
        assert!(
            (r.0 - expected.0).abs().max_element() < 0.01,
            "{r:?} against {expected:?}"
        );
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
