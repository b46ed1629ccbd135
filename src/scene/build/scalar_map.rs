//! Scalar maps of the scene file (`material::scalar_map`): one channel of a
//! PNG or OpenEXR read as numbers, mapped linearly to a roughness α or a
//! film thickness in nm, and checked, once, here.
//!
//! A PNG's values are its stored values over their maximum (255 or 65535),
//! linear by default, as non-colour data is (glTF 2.0's roughness maps,
//! Blender's "Non-Color"); `encoding = "srgb"` decodes them by the sRGB
//! curve first. pbrt-v4 and Mitsuba 3 decode a PNG from sRGB unless told
//! otherwise (pbrt-v4's `encoding`, Mitsuba's `raw = true`), so a map made
//! for them may need `encoding = "srgb"`. An OpenEXR's values are used as
//! they are. A grey image's grey is read by default; of a colour image,
//! `channel` must say which: `r`, `g`, `b`, `a`, or `y`, the luminance
//! Y = 0.2127 R + 0.7152 G + 0.0722 B of the (decoded) values, the Y row
//! of the matrix of the sRGB primaries and white (IEC 61966-2-1), derived
//! in `spectrum::color`.

use super::*;
use crate::material::{Roughness, ScalarTexture, ThicknessField, UvTransform, Wrap};
use crate::spectrum::color::{srgb_decode, srgb_to_xyz_matrix};
use glam::Vec2;
use texture::check_size;

/// The keys a roughness map and a thickness map share: the image, its
/// channel and encoding, and how it lies on the surface.
pub(super) struct MapImage<'a> {
    /// The file, relative to the scene's folder.
    pub file: &'a str,
    /// Which channel to read.
    pub channel: Option<ChannelDef>,
    /// How a PNG's values are encoded.
    pub encoding: Option<EncodingDef>,
    /// `uv_scale`, `uv_offset`, `uv_rotate_deg`.
    pub uv: (Option<[f64; 2]>, Option<[f64; 2]>, Option<f64>),
    /// Beyond the picture.
    pub wrap: Option<WrapDef>,
}

/// The roughness map of a `roughness` table: α = black + (white − black)·v,
/// within [0, 1].
pub(super) fn roughness_map(
    def: &RoughnessTable,
    ctx: &Context,
    path: &KeyPath,
) -> Result<Roughness> {
    let RoughnessTable::Image {
        path: file,
        channel,
        encoding,
        black,
        white,
        uv_scale,
        uv_offset,
        uv_rotate_deg,
        wrap,
    } = def;
    let alpha = |v: Option<f64>, default: f64, key: &str| -> Result<f64> {
        let key = path.key(key);
        let a = finite_f64(v.unwrap_or(default), &key)?;
        if !(0.0..=1.0).contains(&a) {
            return Err(BuildError::new(
                &key,
                format!("must be a GGX α from 0 (smooth) to 1, got {}", shown(a)),
            ));
        }
        Ok(a)
    };
    let ends = (alpha(*black, 0.0, "black")?, alpha(*white, 1.0, "white")?);
    let image = MapImage {
        file,
        channel: *channel,
        encoding: *encoding,
        uv: (*uv_scale, *uv_offset, *uv_rotate_deg),
        wrap: *wrap,
    };
    let map = scalar_map(&image, ends, ctx, path)?;
    let (min, max) = map.range();
    if min < 0.0 || max > 1.0 {
        return Err(BuildError::new(
            &path.key("path"),
            format!(
                "{file}: its values give α from {min} to {max}; a GGX α lies in [0, 1] \
                 (an OpenEXR's values are used as they are)"
            ),
        ));
    }
    Ok(Roughness::Map(Arc::new(map)))
}

/// The thickness map of a thickness table: d = black_nm + (white_nm −
/// black_nm)·v, nm, ≥ 0 (the swirl and black film are the caller's).
pub(super) fn thickness_map(
    image: &MapImage,
    (black_nm, white_nm): (f64, f64),
    ctx: &Context,
    path: &KeyPath,
) -> Result<ThicknessField> {
    let nm = |v: f64, key: &str| -> Result<f64> {
        let key = path.key(key);
        let v = finite_f64(v, &key)?;
        if v < 0.0 {
            return Err(BuildError::new(
                &key,
                format!("must be a finite thickness ≥ 0 nm, got {}", shown(v)),
            ));
        }
        Ok(v)
    };
    let ends = (nm(black_nm, "black_nm")?, nm(white_nm, "white_nm")?);
    let map = scalar_map(image, ends, ctx, path)?;
    let (min, max) = map.range();
    let key = path.key("path");
    if min < 0.0 {
        return Err(BuildError::new(
            &key,
            format!(
                "{}: its values give thicknesses from {min} to {max} nm; a thickness is ≥ 0 \
                 (an OpenEXR's values are used as they are)",
                image.file
            ),
        ));
    }
    ThicknessField::image(map)
        .map_err(|e| BuildError::new(&key, format!("must be {}, got {}", e.expected, e.got)))
}

/// The map of `image`'s channel, each value v mapped to
/// `black + (white − black)·v` (in f64, then rounded to f32).
pub(super) fn scalar_map(
    image: &MapImage,
    ends: (f64, f64),
    ctx: &Context,
    path: &KeyPath,
) -> Result<ScalarTexture> {
    let file = ctx.base_dir.join(image.file);
    let (width, height, values) = read_channel(&file, image, path)?;
    texture_of(image, &file, (width, height), values, ends, path)
}

/// The maps of a colour image's red, green and blue, each value mapped as
/// [`scalar_map`] maps it: a normal map's three components.
pub(super) fn rgb_maps(
    image: &MapImage,
    ends: (f64, f64),
    ctx: &Context,
    path: &KeyPath,
) -> Result<[ScalarTexture; 3]> {
    let file = ctx.base_dir.join(image.file);
    let channels = read_channels(&file, image, path)?;
    let size = (channels.width, channels.height);
    let Some([r, g, b]) = channels.rgb else {
        return Err(BuildError::new(
            &path.key("path"),
            format!(
                "{}: a grey image; a normal map needs red, green and blue channels (x, y, z)",
                file.display()
            ),
        ));
    };
    Ok([
        texture_of(image, &file, size, r, ends, path)?,
        texture_of(image, &file, size, g, ends, path)?,
        texture_of(image, &file, size, b, ends, path)?,
    ])
}

/// The map of `values` (row-major from the top), each mapped to `black +
/// (white − black)·v`, laid on the surface as `image` says.
fn texture_of(
    image: &MapImage,
    file: &Path,
    (width, height): (usize, usize),
    values: Vec<f32>,
    (black, white): (f64, f64),
    path: &KeyPath,
) -> Result<ScalarTexture> {
    let transform = uv_transform(image.uv, path)?;
    let wrap = match image.wrap {
        None | Some(WrapDef::Repeat) => Wrap::Repeat,
        Some(WrapDef::Clamp) => Wrap::Clamp,
    };
    let texels = values
        .into_iter()
        .map(|v| (black + (white - black) * v as f64) as f32)
        .collect();
    ScalarTexture::new(width, height, texels, wrap, transform).ok_or_else(|| {
        BuildError::new(
            &path.key("path"),
            format!(
                "{}: the map has no pixels, or a value beyond f32's range",
                file.display()
            ),
        )
    })
}

/// The map from the shape's (u, v) to the picture's.
pub(super) fn uv_transform(
    (scale, offset, rotate_deg): (Option<[f64; 2]>, Option<[f64; 2]>, Option<f64>),
    path: &KeyPath,
) -> Result<UvTransform> {
    let pair = |v: Option<[f64; 2]>, default: f64, key: &str| -> Result<Vec2> {
        let [u, w] = v.unwrap_or([default; 2]);
        let key = path.key(key);
        Ok(Vec2::new(
            finite(u, &key.index(0))?,
            finite(w, &key.index(1))?,
        ))
    };
    Ok(UvTransform {
        scale: pair(scale, 1.0, "uv_scale")?,
        rotate_rad: finite(rotate_deg.unwrap_or(0.0), &path.key("uv_rotate_deg"))?.to_radians(),
        offset: pair(offset, 0.0, "uv_offset")?,
    })
}

/// The channels of an image, each row-major from the top: a grey image's
/// grey, a colour image's red, green and blue, and the alpha if it has one.
struct Channels {
    width: usize,
    height: usize,
    grey: Option<Vec<f32>>,
    rgb: Option<[Vec<f32>; 3]>,
    alpha: Option<Vec<f32>>,
}

/// The values of the channel `image` asks for, with the width and height.
fn read_channel(file: &Path, image: &MapImage, path: &KeyPath) -> Result<(usize, usize, Vec<f32>)> {
    let channels = read_channels(file, image, path)?;
    pick(channels, image.channel, file, path)
}

/// The channels of `image`'s file.
fn read_channels(file: &Path, image: &MapImage, path: &KeyPath) -> Result<Channels> {
    let key = path.key("path");
    let fail = |why: String| BuildError::new(&key, format!("{}: {why}", file.display()));
    if !file.is_file() {
        return Err(fail("no such image file".into()));
    }
    let ext = file
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") => read_png(file, image.encoding).map_err(fail),
        Some("exr") if image.encoding.is_some() => Err(BuildError::new(
            &path.key("encoding"),
            format!(
                "{}: `encoding` applies to PNG files; an OpenEXR's values are linear",
                file.display()
            ),
        )),
        Some("exr") => read_exr(file).map_err(fail),
        _ => Err(fail(
            "not an image type newton reads; valid: .png (8 or 16 bit) or .exr".into(),
        )),
    }
}

/// The channel `channel` of `c`, or the grey of a grey image by default.
fn pick(
    c: Channels,
    channel: Option<ChannelDef>,
    file: &Path,
    path: &KeyPath,
) -> Result<(usize, usize, Vec<f32>)> {
    let (width, height) = (c.width, c.height);
    let colour = "valid: r, g, b, a (where it has alpha) or y (luminance)";
    let values = match (channel, c.grey, c.rgb) {
        (Some(ChannelDef::A), ..) => c.alpha.ok_or_else(|| {
            BuildError::new(
                &path.key("channel"),
                format!(
                    "{} has no alpha channel; valid: r, g, b or y",
                    file.display()
                ),
            )
        })?,
        (None | Some(ChannelDef::Y), Some(grey), _) => grey,
        (Some(ChannelDef::R | ChannelDef::G | ChannelDef::B), Some(grey), None) => grey,
        (Some(ChannelDef::R), _, Some([r, _, _])) => r,
        (Some(ChannelDef::G), _, Some([_, g, _])) => g,
        (Some(ChannelDef::B), _, Some([_, _, b])) => b,
        (Some(ChannelDef::Y), None, Some(rgb)) => luminance(&rgb),
        (None, None, Some(_)) => {
            return Err(BuildError::new(
                &path.key("path"),
                format!(
                    "{} is a colour image: say which channel the map reads with `channel`; \
                     {colour}",
                    file.display()
                ),
            ))
        }
        (_, None, None) => {
            return Err(BuildError::new(
                &path.key("path"),
                format!(
                    "{} has no channel a map reads: R, G, B, A, Y, or an image's only channel",
                    file.display()
                ),
            ))
        }
    };
    Ok((width, height, values))
}

/// Y of linear sRGB values: the Y row of the sRGB-to-XYZ matrix.
fn luminance([r, g, b]: &[Vec<f32>; 3]) -> Vec<f32> {
    let y = srgb_to_xyz_matrix().row(1).as_vec3();
    r.iter()
        .zip(g)
        .zip(b)
        .map(|((r, g), b)| y.x * r + y.y * g + y.z * b)
        .collect()
}

/// A PNG's channels as stored values over their maximum, decoded from sRGB
/// (but its alpha) with `encoding = "srgb"`.
fn read_png(file: &Path, encoding: Option<EncodingDef>) -> std::result::Result<Channels, String> {
    let (picture, width, height) = texture::decode_png(file, "a map")?;
    let (has_colour, has_alpha) = (picture.color().has_color(), picture.color().has_alpha());
    let rgba = picture.to_rgba32f();
    let decode = |v: f32| match encoding {
        Some(EncodingDef::Srgb) => srgb_decode(v as f64) as f32,
        None | Some(EncodingDef::Linear) => v,
    };
    let channel = |k: usize, f: &dyn Fn(f32) -> f32| rgba.pixels().map(|p| f(p.0[k])).collect();
    Ok(Channels {
        width,
        height,
        grey: (!has_colour).then(|| channel(0, &decode)),
        rgb: has_colour.then(|| [0, 1, 2].map(|k| channel(k, &decode))),
        alpha: has_alpha.then(|| channel(3, &|v| v)),
    })
}

/// An OpenEXR's first layer: its R, G, B, A and Y channels (half, float
/// or integer), or its only channel as the grey, whatever its name.
fn read_exr(file: &Path) -> std::result::Result<Channels, String> {
    use ::exr::prelude::{read, FlatSamples, MetaData, ReadChannels, ReadLayers};
    let meta = MetaData::read_from_file(file, false)
        .map_err(|e| format!("not a readable OpenEXR: {e}"))?;
    let size = meta
        .headers
        .first()
        .map(|h| h.layer_size)
        .unwrap_or_default();
    check_size(size.width(), size.height(), "a map")?;
    let image = read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_file(file)
        .map_err(|e| format!("not a readable OpenEXR: {e}"))?;
    let layer = image.layer_data;
    let mut named: Vec<(String, Vec<f32>)> = Vec::new();
    for channel in layer.channel_data.list {
        let values: Vec<f32> = match channel.sample_data {
            FlatSamples::F32(v) => v,
            FlatSamples::F16(v) => v.into_iter().map(f32::from).collect(),
            FlatSamples::U32(v) => v.into_iter().map(|u| u as f32).collect(),
        };
        if let Some(bad) = values.iter().find(|v| !v.is_finite()) {
            return Err(format!("holds a value that is not finite ({bad})"));
        }
        named.push((channel.name.to_string(), values));
    }
    let only = named.len() == 1;
    let mut take = |name: &str| {
        let i = named.iter().position(|(n, _)| n == name || only)?;
        Some(named.swap_remove(i).1)
    };
    let grey = take("Y");
    let alpha = take("A");
    let rgb = match (take("R"), take("G"), take("B")) {
        (Some(r), Some(g), Some(b)) => Some([r, g, b]),
        _ => None,
    };
    Ok(Channels {
        width: layer.size.width(),
        height: layer.size.height(),
        grey,
        rgb,
        alpha,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A folder of its own under the system's temporary one.
    fn folder(tag: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!("newton-scalar-{tag}-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn table(
        file: &str,
        channel: Option<ChannelDef>,
        encoding: Option<EncodingDef>,
    ) -> RoughnessTable {
        RoughnessTable::Image {
            path: file.into(),
            channel,
            encoding,
            black: None,
            white: None,
            uv_scale: None,
            uv_offset: None,
            uv_rotate_deg: None,
            wrap: None,
        }
    }

    /// α at the centre of the map `file` in `dir`, or the error's message.
    fn alpha(dir: &Path, t: RoughnessTable) -> std::result::Result<f32, String> {
        let ctx = Context { base_dir: dir };
        match roughness_map(&t, &ctx, &KeyPath::root().key("roughness")) {
            Ok(Roughness::Map(m)) => Ok(m.sample(Vec2::splat(0.5))),
            Ok(Roughness::Constant(_)) => Err("not a map".into()),
            Err(e) => Err(e.message),
        }
    }

    fn grey8(dir: &Path, file: &str, v: u8) {
        image::GrayImage::from_pixel(2, 2, image::Luma([v]))
            .save(dir.join(file))
            .unwrap();
    }

    #[test]
    fn png_values_are_linear_unless_told_srgb() {
        // 8 bit: 51/255 = 0.2 exactly as read; 16 bit: 13107/65535 = 0.2;
        // with encoding = "srgb", IEC 61966-2-1 decodes 188/255 to 0.50289
        // (colour-science's eotf_sRGB gives the same). f32: 1e-6
        let dir = folder("png");
        grey8(&dir, "a8.png", 51);
        grey8(&dir, "srgb.png", 188);
        image::ImageBuffer::<image::Luma<u16>, _>::from_pixel(2, 2, image::Luma([13107u16]))
            .save(dir.join("a16.png"))
            .unwrap();
        let srgb = Some(EncodingDef::Srgb);
        for (t, expected) in [
            (table("a8.png", None, None), 0.2),
            (table("a16.png", None, None), 0.2),
            (
                table("srgb.png", None, Some(EncodingDef::Linear)),
                188.0 / 255.0,
            ),
            (table("srgb.png", None, srgb), 0.50289),
        ] {
            let a = alpha(&dir, t).unwrap();
            assert!((a - expected).abs() < 1e-5, "{a} against {expected}");
        }
    }

    #[test]
    fn black_and_white_map_the_values_linearly() {
        // α = black + (white − black)·v: 0.3 + (0.1 − 0.3)·0.2 = 0.26
        let dir = folder("ends");
        grey8(&dir, "a.png", 51);
        let mut t = table("a.png", None, None);
        let RoughnessTable::Image { black, white, .. } = &mut t;
        (*black, *white) = (Some(0.3), Some(0.1));
        assert!((alpha(&dir, t).unwrap() - 0.26).abs() < 1e-6);
    }

    #[test]
    fn a_colour_image_needs_its_channel() {
        // (0.2, 0.4, 0.6) of 255 and alpha 0.8: each channel as asked, and
        // y its luminance 0.2126729·0.2 + 0.7151522·0.4 + 0.0721750·0.6 =
        // 0.371911 (the Y row of the sRGB primaries' matrix, as
        // colour-science's RGB_COLOURSPACE_sRGB.matrix_RGB_to_XYZ)
        let dir = folder("rgb");
        image::RgbaImage::from_pixel(2, 2, image::Rgba([51, 102, 153, 204]))
            .save(dir.join("c.png"))
            .unwrap();
        image::RgbImage::from_pixel(2, 2, image::Rgb([51, 102, 153]))
            .save(dir.join("opaque.png"))
            .unwrap();
        use ChannelDef::*;
        for (c, expected) in [(R, 0.2), (G, 0.4), (B, 0.6), (A, 0.8), (Y, 0.371911)] {
            let a = alpha(&dir, table("c.png", Some(c), None)).unwrap();
            assert!((a - expected).abs() < 1e-4, "{c:?}: {a}");
        }
        let e = alpha(&dir, table("c.png", None, None)).unwrap_err();
        assert!(
            e.contains("is a colour image") && e.contains("valid: r, g, b, a"),
            "{e}"
        );
        let e = alpha(&dir, table("opaque.png", Some(A), None)).unwrap_err();
        assert!(
            e.contains("has no alpha channel; valid: r, g, b or y"),
            "{e}"
        );
    }

    #[test]
    fn exr_channels_are_read_as_they_are() {
        // A one-channel OpenEXR of any name is its grey; of an RGB one
        // `channel` picks; `encoding` is refused, as an OpenEXR is linear
        use ::exr::prelude::{Image, SpecificChannels, WritableImage};
        let dir = folder("exr");
        let one = SpecificChannels::build()
            .with_channel("thickness")
            .with_pixel_fn(|_| (0.25f32,));
        Image::from_channels((2, 2), one)
            .write()
            .to_file(dir.join("one.exr"))
            .unwrap();
        ::exr::prelude::write_rgb_file(dir.join("rgb.exr"), 2, 2, |_, _| (0.1f32, 0.5f32, 0.7f32))
            .unwrap();
        assert_eq!(alpha(&dir, table("one.exr", None, None)), Ok(0.25));
        assert_eq!(
            alpha(&dir, table("rgb.exr", Some(ChannelDef::G), None)),
            Ok(0.5)
        );
        let e = alpha(&dir, table("one.exr", None, Some(EncodingDef::Srgb))).unwrap_err();
        assert!(e.contains("`encoding` applies to PNG files"), "{e}");
        let e = alpha(&dir, table("rgb.exr", None, None)).unwrap_err();
        assert!(e.contains("is a colour image"), "{e}");
    }

    #[test]
    fn values_beyond_the_parameters_range_are_refused() {
        // An OpenEXR's 1.5 is no GGX α; −2 is no thickness
        let dir = folder("range");
        ::exr::prelude::write_rgb_file(dir.join("big.exr"), 2, 2, |_, _| (1.5f32, -2.0f32, 0.0f32))
            .unwrap();
        let e = alpha(&dir, table("big.exr", Some(ChannelDef::R), None)).unwrap_err();
        assert!(
            e.contains("give α from 1.5 to 1.5; a GGX α lies in [0, 1]"),
            "{e}"
        );
        let image = MapImage {
            file: "big.exr",
            channel: Some(ChannelDef::G),
            encoding: None,
            uv: (None, None, None),
            wrap: None,
        };
        let ctx = Context { base_dir: &dir };
        let path = KeyPath::root().key("thickness");
        let e = thickness_map(&image, (0.0, 100.0), &ctx, &path).unwrap_err();
        assert!(
            e.message.contains("thicknesses from -200 to -200 nm"),
            "{}",
            e.message
        );
        let e = thickness_map(&image, (-1.0, 100.0), &ctx, &path).unwrap_err();
        assert!(e.message.contains("≥ 0 nm, got -1"), "{}", e.message);
    }

    #[test]
    fn a_missing_or_foreign_file_is_an_error_naming_it() {
        let dir = folder("bad");
        std::fs::write(dir.join("noise.png"), b"not a png").unwrap();
        std::fs::write(dir.join("photo.jpg"), b"jpeg").unwrap();
        for (file, why) in [
            ("absent.png", "no such image file"),
            ("noise.png", "not a readable PNG"),
            ("photo.jpg", "valid: .png (8 or 16 bit) or .exr"),
        ] {
            let e = alpha(&dir, table(file, None, None)).unwrap_err();
            assert!(e.contains(file) && e.contains(why), "{e}");
        }
    }
}
