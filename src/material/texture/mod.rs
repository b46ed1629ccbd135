//! Image textures: a picture on a surface as one of its reflectances
//! (any colour key of a material, [`Textured`]).
//!
//! A texture holds a reflectance spectrum per texel, in one of two forms
//! (an enum, so a lookup dispatches statically):
//!
//! - **RGB** pictures (PNG, RGB OpenEXR): every texel's linear sRGB colour
//!   is turned into a reflectance spectrum once, when the scene is built
//!   (Jakob & Hanika 2019's sigmoid polynomial), three coefficients of 4
//!   bytes per texel. A level of the pyramid with at most
//!   [`REFINED_COLOURS`] distinct colours (a chart, a logo, most 8-bit
//!   artwork) fits each colour as the scene's constant colours are
//!   (`spectrum::rgb::srgb_reflectance_sigmoid`: the table's coefficients
//!   refined until the spectrum's colour under D65 is the texel's to 1e-5);
//!   a level with more reads the table alone, whose trilinear
//!   interpolation can be 2 % off in a dark or saturated channel. Values
//!   above 1 are held at 1 (a reflectance).
//! - **Spectral** pictures (an OpenEXR with the reflectance channels
//!   `T.<λ>` of Fichet et al. 2021): every texel keeps the file's own
//!   spectrum, linear between its wavelengths (`spectral.rs`), so a
//!   multispectral capture is rendered under any light without passing
//!   through RGB.
//!
//! A lookup evaluates the four texels around the point at the ray's
//! wavelengths and blends them bilinearly: the blend of reflectance
//! spectra, which is what an area of the picture reflects.
//!
//! Texture coordinates are those of the shape (`material::checker` lists
//! them), mapped by the texture's own scale, rotation and offset:
//! (u′, v′) = R(θ) (s_u u, s_v v) + (o_u, o_v), R a rotation by θ
//! counter-clockwise in the (u, v) plane. The picture covers
//! [0, 1]² of (u′, v′), its first row at v′ = 1 (an image's top is up,
//! as in pbrt-v4 and Mitsuba 3), and beyond it repeats or clamps.
//!
//! Filtering is trilinear over a MIP pyramid (`mip.rs`), the level chosen
//! by the pixel's footprint on the surface ([`TexCoord`]'s derivatives), so
//! that a texture seen much smaller than its texels does not alias. An RGB
//! texture's pyramid averages the linear sRGB colours and fits each level's
//! texels anew: the sigmoid coefficients are not linear in colour, so their
//! mean would not be the mean colour, while the mean of the texels' colours
//! is, under D65, the colour of the mean of their spectra. A spectral
//! texture's pyramid averages the spectra themselves, exactly.

mod mip;
mod spectral;
#[cfg(test)]
mod tests;
mod textured;

use mip::{level_for, pyramid, trilinear, Level};
use spectral::SpectralTexels;
pub use textured::Textured;

use crate::spectrum::rgb::{srgb_reflectance_sigmoid, RgbSigmoid, RgbToSpectrumTable};
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::{Vec2, Vec3};
use std::collections::HashMap;
use thiserror::Error;

/// Surface coordinates with their screen-space derivatives: what a texture
/// is looked up with.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TexCoord {
    /// The shape's (u, v) (see `geometry::Hit::uv`).
    pub uv: Vec2,
    /// ∂(u, v)/∂x, per pixel to the right; zero where unknown.
    pub duv_dx: Vec2,
    /// ∂(u, v)/∂y, per pixel down; zero where unknown.
    pub duv_dy: Vec2,
}

impl TexCoord {
    /// Coordinates without a footprint: textures read their finest level.
    pub fn at(uv: Vec2) -> Self {
        Self {
            uv,
            ..Self::default()
        }
    }

    /// The coordinates at a point whose ∂p/∂u, ∂p/∂v are `dpduv` (world
    /// space, m per unit of u and v) and whose pixel footprint is ∂p/∂x,
    /// ∂p/∂y (m per pixel): ∂(u, v)/∂x solves ∂p/∂x = ∂p/∂u ∂u/∂x + ∂p/∂v
    /// ∂v/∂x in the least-squares sense, by the normal equations (pbrt-v4
    /// §10.1.1, `SurfaceInteraction::ComputeDifferentials`); zero where
    /// ∂p/∂u and ∂p/∂v are parallel or zero, each held to ±10⁸.
    pub fn from_footprint(uv: Vec2, dpduv: [Vec3; 2], dpdx: Vec3, dpdy: Vec3) -> Self {
        let [dpdu, dpdv] = dpduv;
        let (a00, a01, a11) = (dpdu.dot(dpdu), dpdu.dot(dpdv), dpdv.dot(dpdv));
        let inv_det = 1.0 / (a00 * a11 - a01 * a01);
        let inv_det = if inv_det.is_finite() { inv_det } else { 0.0 };
        let solve = |d: Vec3| {
            let (b0, b1) = (dpdu.dot(d), dpdv.dot(d));
            let duv = Vec2::new(a11 * b0 - a01 * b1, a00 * b1 - a01 * b0) * inv_det;
            let duv = duv.clamp(Vec2::splat(-1e8), Vec2::splat(1e8));
            if duv.is_finite() {
                duv
            } else {
                Vec2::ZERO
            }
        };
        Self {
            uv,
            duv_dx: solve(dpdx),
            duv_dy: solve(dpdy),
        }
    }
}

/// What a texture does beyond [0, 1]² of its coordinates.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Wrap {
    /// The picture tiles the plane.
    Repeat,
    /// The edge texels extend outwards.
    Clamp,
}

/// The map from a shape's (u, v) to the texture's: scale, then rotation,
/// then offset.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UvTransform {
    /// Multiplier of u and of v.
    pub scale: Vec2,
    /// Rotation, radians counter-clockwise.
    pub rotate_rad: f32,
    /// Added after scaling and rotating.
    pub offset: Vec2,
}

impl UvTransform {
    /// The identity.
    pub const IDENTITY: Self = Self {
        scale: Vec2::ONE,
        rotate_rad: 0.0,
        offset: Vec2::ZERO,
    };

    /// (u′, v′) for the shape's `uv`.
    #[inline]
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        self.apply_vector(uv) + self.offset
    }

    /// The linear part alone (scale and rotation), for derivatives.
    #[inline]
    pub fn apply_vector(&self, duv: Vec2) -> Vec2 {
        let p = duv * self.scale;
        let (s, c) = self.rotate_rad.sin_cos();
        Vec2::new(c * p.x - s * p.y, s * p.x + c * p.y)
    }
}

/// A texture's texels that cannot be used.
#[derive(Clone, Debug, Error, PartialEq)]
pub enum TextureError {
    /// As many bands as wavelengths are needed, and at least one.
    #[error("{bands} bands for {wavelengths} wavelengths")]
    Bands {
        /// Wavelengths given.
        wavelengths: usize,
        /// Bands given.
        bands: usize,
    },
    /// The wavelengths are not finite and strictly increasing.
    #[error("the wavelengths are not finite and strictly increasing")]
    Wavelengths,
    /// A picture without texels, or a band of the wrong length.
    #[error("a band holds {found} values for {expected} texels")]
    Size {
        /// Texels of the picture.
        expected: usize,
        /// Values in the band.
        found: usize,
    },
    /// A value that is not a reflectance.
    #[error("texel {texel} holds {value} at band {band}; a reflectance is from 0 to 1")]
    Value {
        /// Index of the texel, row-major from the top.
        texel: usize,
        /// Index of the band.
        band: usize,
        /// The value.
        value: f32,
    },
}

/// What a texture's texels are, level by level from the finest.
#[derive(Clone, Debug, PartialEq)]
enum Texels {
    /// Jakob–Hanika coefficients, one set per texel.
    Rgb(Vec<Level<Vec<RgbSigmoid>>>),
    /// A spectrum per texel on the file's wavelengths.
    Spectral(Vec<Level<SpectralTexels>>),
}

/// A picture of reflectance spectra, one per texel, row-major from the
/// top, with its MIP pyramid.
#[derive(Clone, Debug, PartialEq)]
pub struct ImageTexture {
    texels: Texels,
    /// Level 0's longer side, texels.
    size: usize,
    /// Beyond [0, 1]².
    pub wrap: Wrap,
    /// From the shape's coordinates to the texture's.
    pub transform: UvTransform,
}

/// The most distinct colours a pyramid level may have for each to be fitted
/// exactly (about 8 µs each: half a second at the limit).
pub const REFINED_COLOURS: usize = 1 << 16;

/// The sigmoid spectra of `colours` (in [0, 1]³): refined fits if there are
/// at most [`REFINED_COLOURS`] distinct ones, else `table`'s lookups.
fn fit_colours(
    colours: impl Iterator<Item = [f32; 3]> + Clone,
    table: &RgbToSpectrumTable,
) -> Vec<RgbSigmoid> {
    let mut distinct: HashMap<[u32; 3], RgbSigmoid> = HashMap::new();
    for c in colours.clone() {
        distinct
            .entry(c.map(f32::to_bits))
            .or_insert_with(|| RgbSigmoid::constant(0.0));
        if distinct.len() > REFINED_COLOURS {
            return colours.map(|c| table.lookup(c)).collect();
        }
    }
    for (bits, fit) in distinct.iter_mut() {
        *fit = srgb_reflectance_sigmoid(bits.map(f32::from_bits));
    }
    colours.map(|c| distinct[&c.map(f32::to_bits)]).collect()
}

impl ImageTexture {
    /// A texture of `width` × `height` linear sRGB colours, row-major from
    /// the top, each held to [0, 1] (a NaN to 0) and fitted at every level
    /// of its pyramid (exactly, or by `table` where a level has more than
    /// [`REFINED_COLOURS`] colours); `None` if the sizes do not match or one
    /// is 0.
    pub fn rgb(
        (width, height): (usize, usize),
        rgb: &[[f32; 3]],
        table: &RgbToSpectrumTable,
        wrap: Wrap,
        transform: UvTransform,
    ) -> Option<Self> {
        if rgb.len() != checked_area(width, height)? {
            return None;
        }
        let channel = |c: usize| -> Vec<f32> {
            let held = |v: f32| if v > 0.0 { v.min(1.0) } else { 0.0 };
            rgb.iter().map(|p| held(p[c])).collect()
        };
        let planes = [channel(0), channel(1), channel(2)];
        let planes: Vec<&[f32]> = planes.iter().map(Vec::as_slice).collect();
        let fit = |_: usize, _: usize, p: &[&[f32]]| -> Result<Vec<RgbSigmoid>, ()> {
            let colours = (0..p[0].len()).map(|k| [p[0][k], p[1][k], p[2][k]]);
            Ok(fit_colours(colours, table))
        };
        let levels = pyramid((width, height), &planes, wrap, fit).ok()?;
        Some(Self {
            texels: Texels::Rgb(levels),
            size: width.max(height),
            wrap,
            transform,
        })
    }

    /// A spectral texture of `width` × `height` texels: `bands[b]` holds
    /// every texel's reflectance at `wavelengths_nm[b]`, row-major from the
    /// top (what [`SpectralTexels::new`] takes and checks).
    pub fn spectral(
        (width, height): (usize, usize),
        wavelengths_nm: &[f32],
        bands: &[&[f32]],
        wrap: Wrap,
        transform: UvTransform,
    ) -> Result<Self, TextureError> {
        checked_area(width, height).ok_or(TextureError::Size {
            expected: width.saturating_mul(height),
            found: bands.first().map_or(0, |b| b.len()),
        })?;
        let make = |w: usize, h: usize, p: &[&[f32]]| SpectralTexels::new(wavelengths_nm, p, w * h);
        Ok(Self {
            texels: Texels::Spectral(pyramid((width, height), bands, wrap, make)?),
            size: width.max(height),
            wrap,
            transform,
        })
    }

    /// The reflectance at `tex`, at the ray's wavelengths: trilinear
    /// over the pyramid, at the level of `tex`'s footprint.
    #[inline]
    pub fn sample(&self, tex: TexCoord, wl: &SampledWavelengths) -> SampledSpectrum {
        let st = self.transform.apply(tex.uv);
        let dst = [tex.duv_dx, tex.duv_dy].map(|d| self.transform.apply_vector(d));
        let level = level_for(dst, self.size);
        SampledSpectrum(match &self.texels {
            Texels::Rgb(levels) => {
                trilinear(levels, self.wrap, st, level, |t, k| t[k].eval4(wl.lambda))
            }
            Texels::Spectral(levels) => {
                let w = levels[0].texels.weights(wl.lambda);
                trilinear(levels, self.wrap, st, level, |t, k| t.eval(k, &w))
            }
        })
    }

    /// The number of levels of the pyramid, level 0 included.
    pub fn levels(&self) -> usize {
        match &self.texels {
            Texels::Rgb(levels) => levels.len(),
            Texels::Spectral(levels) => levels.len(),
        }
    }
}

/// `width · height` if neither is 0 and it does not overflow.
fn checked_area(width: usize, height: usize) -> Option<usize> {
    (width > 0 && height > 0).then(|| width.checked_mul(height))?
}
