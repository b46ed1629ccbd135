//! Polarised spectral images: the Stokes components `S1.<λ>`, `S2.<λ>`,
//! `S3.<λ>` beside `S0.<λ>` (Fichet, Pacanowski & Wilkie 2021, §3), and the
//! degree and angle of linear polarisation of their luminance.
//!
//! The three are read when all three are there, at `S0`'s wavelengths (which
//! the reader checks for every group), in an emissive file. Their frame is
//! the image's (docs/polarisation.md): x to the right, y up, the beam
//! travelling towards the viewer, so S1 > 0 is horizontal light, S2 > 0 light
//! at +45° (counter-clockwise from the right, as the viewer sees it) and
//! S3 > 0 right-handed. The layout's `polarisationHandedness` attribute says
//! which circular polarisation S3 > 0 is: `right` (ART's, newton's) is read
//! as it is, `left` with S3's sign flipped, a missing attribute as `right`;
//! any other value leaves S1–S3 unread, since S3's sign is then unknown.
//!
//! Stokes components are linear in the field's power, so each integrates
//! over wavelength like radiance: with ȳ, Y(S_k) = Σ S_k(λ) w_Y(λ), the same
//! weights as [`SpectralImage::to_xyz`]'s Y. Then, per pixel,
//! DoLP = √(Y(S1)² + Y(S2)²) / Y(S0) (0 where Y(S0) ≤ 0) and
//! AoLP = ½ atan2(Y(S2), Y(S1)), in (−90°, 90°].

use std::path::Path;

use ::exr::meta::attribute::AttributeValue;
use ::exr::meta::header::Header;

use super::channel_name::Group;
use super::{header, Found, Illuminant, SpectralExrError, SpectralImage, SpectralKind};
use crate::film::{stage_png8, Png8};
use crate::spectrum::Observer;
use crate::util::atomic::Staged;

/// Which circular polarisation the file's S3 > 0 is (`polarisationHandedness`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Handedness {
    /// `right`, or no attribute: S3 as stored.
    Right,
    /// `left`: S3 read with its sign flipped, to newton's right-handed S3 > 0.
    Left,
}

/// The S1–S3 channels to read, or why not ([`choose_stokes`]).
pub(super) struct StokesChoice<'a> {
    /// S1's channels, then S2's, then S3's, each by wavelength; empty if none
    /// is read.
    pub(super) read: Vec<&'a Found>,
    pub(super) handedness: Option<Handedness>,
    pub(super) handedness_attribute: Option<String>,
    /// Groups present and not read, with their channel counts.
    pub(super) unread: Vec<(String, usize)>,
    pub(super) note: Option<String>,
}

/// Reads `groups` (the S1–S3 groups present, in that order, each at the
/// spectra's wavelengths) if the spectra are `S0`, all three are there and
/// the spectral part's `polarisationHandedness` is `right`, `left` or absent.
pub(super) fn choose_stokes<'a>(
    kind: SpectralKind,
    groups: Vec<(Group, Vec<&'a Found>)>,
    part: &Header,
) -> StokesChoice<'a> {
    let (handedness, handedness_attribute) =
        match header::find_attribute(part, "polarisationHandedness") {
            None => (Some(Handedness::Right), None),
            Some(AttributeValue::Text(t)) => {
                let t = t.to_string();
                let h = match t.trim() {
                    v if v.eq_ignore_ascii_case("right") => Some(Handedness::Right),
                    v if v.eq_ignore_ascii_case("left") => Some(Handedness::Left),
                    _ => None,
                };
                (h, Some(t))
            }
            Some(other) => (None, Some(format!("({})", header::kind_name(other)))),
        };
    let unread = groups
        .iter()
        .map(|(g, members)| (g.name().to_string(), members.len()))
        .collect();
    let not_read = |note: String| StokesChoice {
        read: Vec::new(),
        handedness: None,
        handedness_attribute: handedness_attribute.clone(),
        unread,
        note: Some(note),
    };
    if groups.is_empty() {
        return StokesChoice {
            read: Vec::new(),
            handedness: None,
            handedness_attribute,
            unread: Vec::new(),
            note: None,
        };
    }
    if kind != SpectralKind::Emissive {
        return not_read(
            "Stokes components are read beside S0 radiance only, and these spectra are T \
             reflectances"
                .to_string(),
        );
    }
    let missing: Vec<&str> = [1, 2, 3]
        .into_iter()
        .filter(|&k| !groups.iter().any(|(g, _)| *g == Group::Stokes(k)))
        .map(|k| Group::Stokes(k).name())
        .collect();
    if !missing.is_empty() {
        return not_read(format!(
            "no {}: a Stokes vector needs all of S1, S2 and S3",
            missing.join(", ")
        ));
    }
    let Some(handedness) = handedness else {
        return not_read(format!(
            "polarisationHandedness is {}, neither right nor left, so the sign of S3 is unknown",
            handedness_attribute.as_deref().unwrap_or("")
        ));
    };
    StokesChoice {
        read: groups
            .into_iter()
            .flat_map(|(_, members)| members)
            .collect(),
        handedness: Some(handedness),
        handedness_attribute,
        unread: Vec::new(),
        note: None,
    }
}

/// Per pixel of a polarised image, row-major, the linear polarisation of its
/// luminance ([`SpectralImage::linear_polarisation`]).
#[derive(Clone, Debug)]
pub struct LinearPolarisation {
    /// Y of S0, S1, S2 ([`SpectralImage::stokes_luminance`]).
    pub luminance: [Vec<f64>; 3],
    /// Degree of linear polarisation, √(S1² + S2²) / S0, 0 where S0 ≤ 0.
    pub dolp: Vec<f64>,
    /// Angle of linear polarisation, ½ atan2(S2, S1), degrees in (−90, 90].
    pub aolp_deg: Vec<f64>,
}

/// DoLP and AoLP (degrees, in (−90, 90]) of a Stokes vector's S0, S1, S2:
/// √(S1² + S2²) / S0, 0 where S0 ≤ 0, and ½ atan2(S2, S1) (docs/polarisation.md;
/// Chipman, Lam & Young 2018, §6.4). NaN in, NaN out (S0 NaN gives DoLP 0).
pub fn dolp_aolp(s0: f64, s1: f64, s2: f64) -> (f64, f64) {
    let dolp = if s0 > 0.0 { s1.hypot(s2) / s0 } else { 0.0 };
    let mut aolp_deg = 0.5 * s2.atan2(s1).to_degrees();
    // atan2 gives −180° for S2 = −0: the same angle as +90°
    if aolp_deg <= -90.0 {
        aolp_deg += 180.0;
    }
    (dolp, aolp_deg)
}

/// The 8-bit grey of the DoLP picture: DoLP clamped to [0, 1], linear (no
/// sRGB curve), ⌊255·DoLP + 0.5⌋; NaN is black.
pub fn dolp_grey8(dolp: f64) -> u8 {
    code8(dolp)
}

/// The 8-bit colour of the AoLP picture, as polarisation cameras show it
/// (the HSV map of Sony's Polarsens and LUCID's Arena "AoLP"): hue 2·AoLP
/// around the circle, saturation 1, value DoLP (clamped to [0, 1]), so that
/// 0° is red, +45° chartreuse (hue 90°), ±90° cyan, −45° violet (hue 270°)
/// and unpolarised light black. The HSV triple is turned into R, G, B code
/// values directly (as those cameras' software does), ⌊255·c + 0.5⌋; NaN
/// is black.
pub fn aolp_rgb8(aolp_deg: f64, dolp: f64) -> [u8; 3] {
    if aolp_deg.is_nan() || dolp.is_nan() {
        return [0; 3];
    }
    let v = dolp.clamp(0.0, 1.0);
    let h = (2.0 * aolp_deg).rem_euclid(360.0) / 60.0;
    let f = h - h.floor();
    let (q, t) = (v * (1.0 - f), v * f);
    let rgb = match h.floor() as u32 % 6 {
        0 => [v, t, 0.0],
        1 => [q, v, 0.0],
        2 => [0.0, v, t],
        3 => [0.0, q, v],
        4 => [t, 0.0, v],
        _ => [v, 0.0, q],
    };
    rgb.map(code8)
}

/// ⌊255·v + 0.5⌋ of v clamped to [0, 1], NaN as 0.
fn code8(v: f64) -> u8 {
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    (v * 255.0 + 0.5).floor() as u8
}

impl SpectralImage {
    /// Whether S1, S2 and S3 were read (module docs).
    pub fn is_polarised(&self) -> bool {
        !self.stokes.is_empty()
    }

    /// Stokes component `component` (0–3) at `wavelengths_nm()[i]`,
    /// row-major: 0 is [`Self::band`]; 1–3 only for a polarised image, S3 in
    /// newton's convention (S3 > 0 right-handed, whatever the file's
    /// handedness).
    pub fn stokes_band(&self, component: usize, i: usize) -> Option<&[f32]> {
        let n = self.wavelengths_nm.len();
        match component {
            0 => self.band(i),
            1..=3 if i < n => self.stokes.get((component - 1) * n + i).map(Vec::as_slice),
            _ => None,
        }
    }

    /// The Stokes spectra of pixel (x, y), (S0, S1, S2, S3) per wavelength,
    /// or `None` outside the image or for an image that is not polarised.
    pub fn stokes_spectra(&self, x: u32, y: u32) -> Option<Vec<[f32; 4]>> {
        if !self.is_polarised() || x >= self.width || y >= self.height {
            return None;
        }
        let p = y as usize * self.width as usize + x as usize;
        let n = self.wavelengths_nm.len();
        Some(
            (0..n)
                .map(|i| {
                    [
                        self.bands[i][p],
                        self.stokes[i][p],
                        self.stokes[n + i][p],
                        self.stokes[2 * n + i][p],
                    ]
                })
                .collect(),
        )
    }

    /// How S3 was read, for a polarised image.
    pub fn handedness(&self) -> Option<Handedness> {
        self.handedness
    }

    /// The `polarisationHandedness` attribute as found, if there is one.
    pub fn handedness_attribute(&self) -> Option<&str> {
        self.handedness_attribute.as_deref()
    }

    /// Why the file's S1–S3 channels were not read, if some are there and
    /// were not.
    pub fn stokes_note(&self) -> Option<&str> {
        self.stokes_note.as_deref()
    }

    /// The luminance Y of S0, S1 and S2 of every pixel, row-major, with the
    /// observer's ȳ (the weights of [`Self::to_xyz`]'s Y); `None` if the
    /// image is not polarised.
    pub fn stokes_luminance(&self, observer: Observer) -> Option<[Vec<f64>; 3]> {
        if !self.is_polarised() {
            return None;
        }
        let n = self.wavelengths_nm.len();
        let weights: Vec<f64> = self
            .xyz_weights(Illuminant::E, observer)
            .into_iter()
            .map(|w| w[1])
            .collect();
        let pixels = self.width as usize * self.height as usize;
        let integrate = |bands: &[Vec<f32>]| {
            let mut y = vec![0.0; pixels];
            for (band, &w) in bands.iter().zip(&weights) {
                for (acc, &v) in y.iter_mut().zip(band) {
                    *acc += w * f64::from(v);
                }
            }
            y
        };
        Some([
            integrate(&self.bands),
            integrate(&self.stokes[..n]),
            integrate(&self.stokes[n..2 * n]),
        ])
    }

    /// DoLP and AoLP of every pixel's luminance (module docs); `None` if the
    /// image is not polarised.
    pub fn linear_polarisation(&self, observer: Observer) -> Option<LinearPolarisation> {
        let luminance = self.stokes_luminance(observer)?;
        let (dolp, aolp_deg) = luminance[0]
            .iter()
            .zip(&luminance[1])
            .zip(&luminance[2])
            .map(|((&s0, &s1), &s2)| dolp_aolp(s0, s1, s2))
            .unzip();
        Some(LinearPolarisation {
            luminance,
            dolp,
            aolp_deg,
        })
    }

    /// The mean DoLP of the luminance over the pixels with Y(S0) > 0 and a
    /// finite DoLP, and their count; `None` if the image is not polarised.
    pub fn mean_dolp(&self, observer: Observer) -> Option<(f64, usize)> {
        let lp = self.linear_polarisation(observer)?;
        let (sum, count) = lp
            .dolp
            .iter()
            .zip(&lp.luminance[0])
            .filter(|(d, &s0)| s0 > 0.0 && d.is_finite())
            .fold((0.0, 0usize), |(sum, count), (d, _)| (sum + d, count + 1));
        Some((if count > 0 { sum / count as f64 } else { 0.0 }, count))
    }

    /// Stages the DoLP picture at `path` ([`dolp_grey8`]: 8-bit grey, 0
    /// black to 1 white, linear), to be put in place by [`Staged::commit`].
    pub fn stage_dolp_png(
        &self,
        path: &Path,
        observer: Observer,
    ) -> Result<Staged, SpectralExrError> {
        let lp = self.polarisation_or_error(observer)?;
        let codes: Vec<u8> = lp.dolp.iter().map(|&d| dolp_grey8(d)).collect();
        Ok(stage_png8(
            path,
            self.width,
            self.height,
            &codes,
            Png8::Grey,
        )?)
    }

    /// Stages the false-colour AoLP picture at `path` ([`aolp_rgb8`]), to be
    /// put in place by [`Staged::commit`].
    pub fn stage_aolp_png(
        &self,
        path: &Path,
        observer: Observer,
    ) -> Result<Staged, SpectralExrError> {
        let lp = self.polarisation_or_error(observer)?;
        let codes: Vec<u8> = lp
            .aolp_deg
            .iter()
            .zip(&lp.dolp)
            .flat_map(|(&a, &d)| aolp_rgb8(a, d))
            .collect();
        Ok(stage_png8(
            path,
            self.width,
            self.height,
            &codes,
            Png8::Rgb,
        )?)
    }

    /// Refuses an image that is not polarised
    /// ([`SpectralExrError::NotPolarised`], saying why its S1–S3 channels
    /// were not read if it has some).
    pub fn check_polarised(&self) -> Result<(), SpectralExrError> {
        match self.is_polarised() {
            true => Ok(()),
            false => Err(self.not_polarised()),
        }
    }

    fn not_polarised(&self) -> SpectralExrError {
        SpectralExrError::NotPolarised {
            path: self.path.clone(),
            note: self
                .stokes_note
                .as_ref()
                .map(|n| format!("; its S1–S3 channels are not read: {n}"))
                .unwrap_or_default(),
        }
    }

    fn polarisation_or_error(
        &self,
        observer: Observer,
    ) -> Result<LinearPolarisation, SpectralExrError> {
        self.linear_polarisation(observer)
            .ok_or_else(|| self.not_polarised())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dolp_and_aolp_of_known_states() {
        // Chipman, Lam & Young §6.4: horizontal, +45°, vertical, −45°
        assert_eq!(dolp_aolp(1.0, 1.0, 0.0), (1.0, 0.0));
        assert_eq!(dolp_aolp(1.0, 0.0, 1.0), (1.0, 45.0));
        assert_eq!(dolp_aolp(1.0, -1.0, 0.0), (1.0, 90.0));
        assert_eq!(dolp_aolp(1.0, -1.0, -0.0), (1.0, 90.0));
        assert_eq!(dolp_aolp(1.0, 0.0, -1.0), (1.0, -45.0));
        // No light: DoLP 0, not NaN
        assert_eq!(dolp_aolp(0.0, 0.0, 0.0).0, 0.0);
        // DoLP 0.5 at 30°: S1 = 0.5 cos 60°, S2 = 0.5 sin 60°
        let r = 60f64.to_radians();
        let (d, a) = dolp_aolp(2.0, r.cos(), r.sin());
        assert!(
            (d - 0.5).abs() < 1e-15 && (a - 30.0).abs() < 1e-13,
            "{d} {a}"
        );
    }

    #[test]
    fn aolp_colours_follow_the_hue_circle() {
        // HSV with S = 1: hue 0 red, 90 chartreuse, 180 cyan, 270 violet
        assert_eq!(aolp_rgb8(0.0, 1.0), [255, 0, 0]);
        assert_eq!(aolp_rgb8(45.0, 1.0), [128, 255, 0]);
        assert_eq!(aolp_rgb8(90.0, 1.0), [0, 255, 255]);
        assert_eq!(aolp_rgb8(-45.0, 1.0), [128, 0, 255]);
        // Hue 60 (yellow) at half value; unpolarised and NaN are black
        assert_eq!(aolp_rgb8(30.0, 0.5), [128, 128, 0]);
        assert_eq!(aolp_rgb8(12.0, 0.0), [0, 0, 0]);
        assert_eq!(aolp_rgb8(f64::NAN, 1.0), [0, 0, 0]);
        // −90° and +90° are one angle
        assert_eq!(aolp_rgb8(-90.0, 1.0), aolp_rgb8(90.0, 1.0));
        assert_eq!(dolp_grey8(0.5), 128);
        assert_eq!(dolp_grey8(1.7), 255);
        assert_eq!(dolp_grey8(f64::NAN), 0);
    }
}
