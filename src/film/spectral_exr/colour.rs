//! Colour of a spectral image: XYZ and linear sRGB of every pixel, and a PNG.
//!
//! The channels are a tabulated spectrum s(λ), linear between wavelengths and
//! zero outside them (docs/design.md §2), integrated on the 1 nm grid of the CIE
//! tables: XYZ = Σ s(λ) S(λ) cmf(λ) / Σ S(λ) ȳ(λ) with S the illuminant,
//! the sum of CIE 15:2004 §7.1 with k chosen so that s = 1 gives Y = 1. As the
//! spectrum is linear in the channel values, each channel's contribution
//! (its interpolation "hat" times S cmf) is summed once into a weight, and a
//! pixel's XYZ is Σ value × weight.

use std::path::Path;

use glam::{DMat3, DVec3};

use super::{Illuminant, SpectralExrError, SpectralImage, SpectralKind};
use crate::film::{stage_png, write_png};
use crate::spectrum::cie::{illuminant_table, Cmf, Observer, TABLE_LAMBDA_MIN_NM, TABLE_LEN};
use crate::spectrum::color::xyz_to_srgb_matrix;
use crate::util::atomic::Staged;

impl SpectralImage {
    /// CIE XYZ of every pixel, row-major (module docs: the integration and
    /// the illuminant). `illuminant`: `None` is E for emissive images and D65
    /// for reflective ones (colour-science's `components_to_sRGB_Fichet2021`
    /// makes the same choice); an emissive image refuses any but E.
    pub fn to_xyz(
        &self,
        illuminant: Option<Illuminant>,
        observer: Observer,
    ) -> Result<Vec<[f64; 3]>, SpectralExrError> {
        let weights = self.xyz_weights(self.illuminant(illuminant)?, observer);
        Ok(self.integrate(&weights))
    }

    /// Linear sRGB of every pixel, row-major: [`Self::to_xyz`] through the
    /// XYZ → linear sRGB matrix (docs/design.md §2; no clamping, no adaptation).
    pub fn to_rgb(
        &self,
        illuminant: Option<Illuminant>,
        observer: Observer,
    ) -> Result<Vec<[f32; 3]>, SpectralExrError> {
        let m: DMat3 = xyz_to_srgb_matrix();
        let weights: Vec<[f64; 3]> = self
            .xyz_weights(self.illuminant(illuminant)?, observer)
            .into_iter()
            .map(|w| (m * DVec3::from_array(w)).to_array())
            .collect();
        Ok(self
            .integrate(&weights)
            .into_iter()
            .map(|c| c.map(|v| v as f32))
            .collect())
    }

    /// Writes [`Self::to_rgb`] as an 8-bit sRGB PNG at `path`, atomically,
    /// after `exposure_stops` ([`write_png`]).
    pub fn write_png(
        &self,
        path: &Path,
        illuminant: Option<Illuminant>,
        observer: Observer,
        exposure_stops: f32,
    ) -> Result<(), SpectralExrError> {
        let rgb = self.to_rgb(illuminant, observer)?;
        write_png(path, self.width, self.height, &rgb, exposure_stops)?;
        Ok(())
    }

    /// [`Self::write_png`] up to the commit: the PNG written beside `path`,
    /// to be put in place by [`Staged::commit`] (with other outputs,
    /// [`Staged::commit_all`]).
    pub fn stage_png(
        &self,
        path: &Path,
        illuminant: Option<Illuminant>,
        observer: Observer,
        exposure_stops: f32,
    ) -> Result<Staged, SpectralExrError> {
        let rgb = self.to_rgb(illuminant, observer)?;
        Ok(stage_png(
            path,
            self.width,
            self.height,
            &rgb,
            exposure_stops,
        )?)
    }

    fn illuminant(&self, asked: Option<Illuminant>) -> Result<Illuminant, SpectralExrError> {
        match (self.kind, asked) {
            (SpectralKind::Emissive, None | Some(Illuminant::E)) => Ok(Illuminant::E),
            (SpectralKind::Emissive, Some(illuminant)) => {
                Err(SpectralExrError::IlluminantOnEmissive {
                    path: self.path.clone(),
                    illuminant,
                })
            }
            (SpectralKind::Reflective, asked) => Ok(asked.unwrap_or(Illuminant::D65)),
        }
    }

    /// Per band, the XYZ that a value of 1 in it adds: the integral on the
    /// 1 nm grid of its linear-interpolation hat times S cmf, over Σ S ȳ.
    pub(super) fn xyz_weights(&self, illuminant: Illuminant, observer: Observer) -> Vec<[f64; 3]> {
        let cmf = Cmf::get(observer);
        let s = illuminant_table(illuminant.name())
            .expect("E and D65 are embedded illuminants (spectrum::cie tests)");
        let lambda = &self.wavelengths_nm;
        let n = lambda.len();
        let mut weights = vec![[0.0; 3]; n];
        let mut norm = 0.0;
        for (g, (c, &s_g)) in cmf.xyz.iter().zip(s.iter()).enumerate().take(TABLE_LEN) {
            let l = f64::from(TABLE_LAMBDA_MIN_NM) + g as f64;
            norm += s_g * c[1];
            if l < lambda[0] || l > lambda[n - 1] {
                continue;
            }
            // The interval [λ_lo, λ_hi] holding l, and l's place in it
            let (lo, t) = if n == 1 {
                (0, 0.0)
            } else {
                let hi = lambda.partition_point(|&x| x <= l).clamp(1, n - 1);
                (hi - 1, (l - lambda[hi - 1]) / (lambda[hi] - lambda[hi - 1]))
            };
            let sc = c.map(|v| s_g * v);
            for (w, v) in weights[lo].iter_mut().zip(sc) {
                *w += (1.0 - t) * v;
            }
            if t > 0.0 {
                for (w, v) in weights[lo + 1].iter_mut().zip(sc) {
                    *w += t * v;
                }
            }
        }
        for w in &mut weights {
            *w = w.map(|v| v / norm);
        }
        weights
    }

    /// Σ over bands of value × weight, per pixel, in f64, band by band.
    fn integrate(&self, weights: &[[f64; 3]]) -> Vec<[f64; 3]> {
        let mut out = vec![[0.0; 3]; self.width as usize * self.height as usize];
        for (band, w) in self.bands.iter().zip(weights) {
            for (acc, &v) in out.iter_mut().zip(band) {
                let v = f64::from(v);
                acc[0] += w[0] * v;
                acc[1] += w[1] * v;
                acc[2] += w[2] * v;
            }
        }
        out
    }
}
