//! Image textures: texel centres, wrapping, the coordinate transform, the
//! orientation, spectral texels, and the MIP pyramid's choice of level.

use super::*;
use crate::spectrum::rgb::RgbToSpectrumTable;
use crate::spectrum::Spectrum;
use glam::Vec4;

fn wl() -> SampledWavelengths {
    SampledWavelengths {
        lambda: Vec4::new(450.0, 520.0, 600.0, 680.0),
        pdf: Vec4::ONE,
    }
}

/// A texture of greys (exact constant spectra, `RgbToSpectrumTable::lookup`).
fn greys(size: (usize, usize), values: &[f32], wrap: Wrap, t: UvTransform) -> ImageTexture {
    let rgb: Vec<[f32; 3]> = values.iter().map(|&v| [v; 3]).collect();
    ImageTexture::rgb(size, &rgb, RgbToSpectrumTable::srgb(), wrap, t).unwrap()
}

/// Two texels side by side, reflecting 0.2 and 0.6 at every wavelength.
fn two(wrap: Wrap, transform: UvTransform) -> ImageTexture {
    greys((2, 1), &[0.2, 0.6], wrap, transform)
}

/// The reflectance at `uv` without a footprint, at the first wavelength.
fn at(t: &ImageTexture, uv: Vec2) -> f32 {
    t.sample(TexCoord::at(uv), &wl()).0.x
}

#[test]
fn texel_centres_give_their_texels_and_between_them_the_blend() {
    // Centres at u = 1/4 and 3/4; halfway, the mean of the two; a
    // quarter of the way, 3:1. f32 arithmetic: 1e-6
    let t = two(Wrap::Clamp, UvTransform::IDENTITY);
    for (u, expected) in [(0.25, 0.2), (0.75, 0.6), (0.5, 0.4), (0.375, 0.3)] {
        let r = t.sample(TexCoord::at(Vec2::new(u, 0.5)), &wl()).0;
        assert!(
            (r - Vec4::splat(expected)).abs().max_element() < 1e-6,
            "u {u}: {r}"
        );
    }
}

#[test]
fn beyond_the_picture_it_repeats_or_clamps() {
    let repeat = two(Wrap::Repeat, UvTransform::IDENTITY);
    let clamp = two(Wrap::Clamp, UvTransform::IDENTITY);
    let u = |t: &ImageTexture, u: f32| at(t, Vec2::new(u, 0.5));
    // Repeat: u + 1 is u, and between u = 3/4 and 5/4 it blends back
    assert!((u(&repeat, 1.25) - 0.2).abs() < 1e-6);
    assert!((u(&repeat, 1.0) - 0.4).abs() < 1e-6);
    assert!((u(&repeat, -0.25) - 0.6).abs() < 1e-6);
    // Clamp: the edge texel, whatever the distance
    assert!((u(&clamp, 1.0) - 0.6).abs() < 1e-6);
    assert!((u(&clamp, 7.5) - 0.6).abs() < 1e-6);
    assert!((u(&clamp, -3.0) - 0.2).abs() < 1e-6);
}

#[test]
fn the_transform_scales_rotates_and_offsets() {
    // A quarter turn takes (u, v) to (−v, u): the shape's v = −3/4 then
    // reads u′ = 3/4, the right texel; a scale of 2 in u takes u = 3/8
    // there too; an offset of ½ takes u = 1/4 there
    let quarter = UvTransform {
        rotate_rad: std::f32::consts::FRAC_PI_2,
        ..UvTransform::IDENTITY
    };
    let scaled = UvTransform {
        scale: Vec2::new(2.0, 1.0),
        ..UvTransform::IDENTITY
    };
    let offset = UvTransform {
        offset: Vec2::new(0.5, 0.0),
        ..UvTransform::IDENTITY
    };
    for (transform, uv) in [
        (quarter, Vec2::new(0.5, -0.75)),
        (scaled, Vec2::new(0.375, 0.5)),
        (offset, Vec2::new(0.25, 0.5)),
    ] {
        let r = at(&two(Wrap::Clamp, transform), uv);
        assert!((r - 0.6).abs() < 1e-5, "{transform:?} at {uv}: {r}");
    }
}

#[test]
fn the_top_row_is_up() {
    // A column of two: the first row (top) at v = 3/4
    let t = greys((1, 2), &[0.9, 0.1], Wrap::Clamp, UvTransform::IDENTITY);
    assert!((at(&t, Vec2::new(0.5, 0.75)) - 0.9).abs() < 1e-6);
    assert!((at(&t, Vec2::new(0.5, 0.25)) - 0.1).abs() < 1e-6);
}

#[test]
fn a_spectral_texture_blends_spectra_bilinearly() {
    // Two texels, one flat at 0.2 and one rising from 0.4 at 400 nm to
    // 0.8 at 700 nm; halfway between their centres the mean of the two
    // spectra at each wavelength. Half floats: 2.4e-4
    let wavelengths = [400.0, 700.0];
    let bands: [&[f32]; 2] = [&[0.2, 0.4], &[0.2, 0.8]];
    let id = UvTransform::IDENTITY;
    let t = ImageTexture::spectral((2, 1), &wavelengths, &bands, Wrap::Clamp, id).unwrap();
    let r = t.sample(TexCoord::at(Vec2::new(0.5, 0.5)), &wl()).0;
    let rising = |l: f32| 0.4 + 0.4 * (l - 400.0) / 300.0;
    let expected = wl().lambda.to_array().map(|l| 0.5 * (0.2 + rising(l)));
    assert!(
        (r - Vec4::from_array(expected)).abs().max_element() < 2.5e-4,
        "{r}"
    );
    let right = t.sample(TexCoord::at(Vec2::new(0.75, 0.5)), &wl()).0;
    let expected = wl().lambda.to_array().map(rising);
    assert!((right - Vec4::from_array(expected)).abs().max_element() < 2.5e-4);
}

#[test]
fn sizes_must_match_the_texels() {
    let (table, id) = (RgbToSpectrumTable::srgb(), UvTransform::IDENTITY);
    let rgb = [[0.5f32; 3]; 3];
    assert!(ImageTexture::rgb((2, 2), &rgb, table, Wrap::Clamp, id).is_none());
    assert!(ImageTexture::rgb((0, 3), &rgb, table, Wrap::Clamp, id).is_none());
    assert!(ImageTexture::rgb((3, 1), &rgb, table, Wrap::Clamp, id).is_some());
    let band: &[f32] = &[0.5; 3];
    assert!(ImageTexture::spectral((2, 2), &[500.0], &[band], Wrap::Clamp, id).is_err());
    assert!(ImageTexture::spectral((0, 3), &[500.0], &[band], Wrap::Clamp, id).is_err());
    assert!(ImageTexture::spectral((3, 1), &[500.0], &[band], Wrap::Clamp, id).is_ok());
}

/// A 64 × 64 checkerboard of single texels, 0.1 and 0.7 (mean 0.4).
fn checkerboard() -> ImageTexture {
    let values: Vec<f32> = (0..64 * 64)
        .map(|k| if (k % 64 + k / 64) % 2 == 0 { 0.1 } else { 0.7 })
        .collect();
    greys((64, 64), &values, Wrap::Repeat, UvTransform::IDENTITY)
}

/// `tex` at `uv` with a footprint of `texels` level-0 texels of 64 per
/// pixel in x and y.
fn with_footprint(uv: Vec2, texels: f32) -> TexCoord {
    let d = texels / 64.0;
    TexCoord {
        uv,
        duv_dx: Vec2::new(d, 0.0),
        duv_dy: Vec2::new(0.0, d),
    }
}

#[test]
fn a_minified_checkerboard_reads_its_mean_and_a_magnified_one_its_texels() {
    // 7 levels: 64² … 1². A footprint of 64 texels or more reads the last
    // level, the mean 0.4 exactly (sums of quarters, exact in f32 to
    // 1e-6); one of 16 texels reads level 5 (2 × 2 texels of the mean,
    // the checks averaged away). A footprint of ¼ texel (a magnified
    // texture) reads level 0 as a lookup without footprint does, bit for bit
    let t = checkerboard();
    assert_eq!(t.levels(), 7);
    let wl = wl();
    for k in 0..50 {
        let uv = Vec2::new(0.013 * k as f32, 0.007 * k as f32 + 0.3);
        for texels in [64.0, 1000.0, 16.0] {
            let r = t.sample(with_footprint(uv, texels), &wl).0.x;
            assert!((r - 0.4).abs() < 1e-6, "{texels} texels at {uv}: {r}");
        }
        let sharp = t.sample(TexCoord::at(uv), &wl).0;
        assert_eq!(t.sample(with_footprint(uv, 0.25), &wl).0, sharp);
    }
    // At a texel centre without a footprint, the texel itself
    let centre = Vec2::new(0.5 / 64.0, 1.0 - 0.5 / 64.0);
    assert!((at(&t, centre) - 0.1).abs() < 1e-6);
}

#[test]
fn the_footprint_follows_the_uv_transform() {
    // uv_scale 4 makes a footprint of 4 texels in the shape's (u, v) one
    // of 16 in the texture's: the mean, where the identity would still
    // show the checks at level 2's blend
    let mut t = checkerboard();
    let tex = with_footprint(Vec2::new(0.3, 0.6), 4.0);
    t.transform.scale = Vec2::splat(4.0);
    assert!((t.sample(tex, &wl()).0.x - 0.4).abs() < 1e-6);
}

#[test]
fn uv_derivatives_solve_the_footprint() {
    // On a plane with ∂p/∂u = 2x̂ and ∂p/∂v = 0.5ŷ, a pixel step of
    // (0.1, 0.2, 0) m is (0.05, 0.4) in (u, v); a step along the normal
    // moves neither; parallel derivatives give no footprint
    let dpduv = [Vec3::new(2.0, 0.0, 0.0), Vec3::new(0.0, 0.5, 0.0)];
    let tex = TexCoord::from_footprint(Vec2::ZERO, dpduv, Vec3::new(0.1, 0.2, 0.0), Vec3::Z);
    assert!(
        (tex.duv_dx - Vec2::new(0.05, 0.4)).length() < 1e-6,
        "{tex:?}"
    );
    assert_eq!(tex.duv_dy, Vec2::ZERO);
    let parallel = [Vec3::X, 2.0 * Vec3::X];
    let tex = TexCoord::from_footprint(Vec2::ZERO, parallel, Vec3::X, Vec3::Y);
    assert_eq!((tex.duv_dx, tex.duv_dy), (Vec2::ZERO, Vec2::ZERO));
}

/// The linear sRGB, under D65 (Y = 1), of the reflectance `s`.
fn colour_under_d65(s: &RgbSigmoid) -> glam::DVec3 {
    let d65 = Spectrum::named_illuminant("D65").unwrap();
    let xyz = crate::spectrum::xyz_of(
        |l| s.eval(l) as f64 * d65.eval(l) as f64,
        crate::spectrum::Observer::Cie1931,
    );
    crate::spectrum::color::xyz_to_linear_srgb(xyz)
}

#[test]
fn a_picture_of_few_colours_fits_each_exactly() {
    // The ColorChecker's dark skin, orange and purplish blue (linear sRGB
    // of the 8-bit values 115,82,68 / 214,126,44 / 94,60,108): refined,
    // each texel's spectrum has its colour under D65 to 1e-4 (the fit's
    // goal is 1e-5 in ΔE; the 1 nm integration adds the rest), where the
    // table alone gives the orange's blue 0.02452 for 0.02519, 2.7 % low
    // (the race's textured-chart measured the same against Mitsuba); a
    // picture of more than REFINED_COLOURS colours reads the table alone
    let decode = |v: f64| crate::spectrum::color::srgb_decode(v / 255.0) as f32;
    let colours: Vec<[f32; 3]> = [
        [115.0, 82.0, 68.0],
        [214.0, 126.0, 44.0],
        [94.0, 60.0, 108.0],
    ]
    .iter()
    .map(|c: &[f64; 3]| c.map(decode))
    .collect();
    let table = RgbToSpectrumTable::srgb();
    let fits = fit_colours(colours.iter().copied(), table);
    for (c, fit) in colours.iter().zip(&fits) {
        let want = glam::DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64);
        let got = colour_under_d65(fit);
        assert!(
            (got - want).abs().max_element() < 1e-4,
            "{got} against {want}"
        );
    }
    let orange = glam::DVec3::new(
        colours[1][0] as f64,
        colours[1][1] as f64,
        colours[1][2] as f64,
    );
    let table_only = colour_under_d65(&table.lookup(colours[1]));
    assert!(
        ((table_only - orange).z / orange.z).abs() > 0.01,
        "{table_only} against {orange}"
    );
    let many: Vec<[f32; 3]> = (0..=REFINED_COLOURS)
        .map(|i| {
            [
                (i % 256) as f32 / 255.0,
                (i / 256 % 256) as f32 / 255.0,
                0.5 + (i >> 16) as f32 / 4.0,
            ]
        })
        .collect();
    let fits = fit_colours(many.iter().copied(), table);
    assert_eq!(fits[1000], table.lookup(many[1000]));
}
