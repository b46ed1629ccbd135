//! Text about a spectral image: `newton spectral info` and `newton spectral
//! pixel`.

use std::fmt::Write as _;

use super::{Handedness, SpectralExrError, SpectralImage, SpectralKind, SPECTRAL_LAYOUT_VERSION};
use crate::spectrum::Observer;

impl SpectralImage {
    /// A description for `newton spectral info`: file, size, spectra, channel
    /// count, wavelength range and spacing, the layout's attributes, the
    /// channels and attributes not read, and any non-finite values.
    pub fn info(&self) -> String {
        let mut s = String::new();
        let (kind, group) = match self.kind {
            SpectralKind::Emissive => ("emissive", "S0, radiance"),
            SpectralKind::Reflective => ("reflective", "T, reflectance"),
        };
        let n = self.wavelengths_nm.len();
        let _ = writeln!(s, "file: {}", self.path.display());
        let _ = writeln!(s, "size: {} x {} pixels", self.width, self.height);
        let _ = writeln!(s, "spectra: {kind} ({group}), {n} channels");
        let _ = writeln!(s, "wavelengths: {}", self.describe_wavelengths());
        let version = match &self.layout_version {
            Some(v) => v.clone(),
            None => format!("absent (read as {SPECTRAL_LAYOUT_VERSION})"),
        };
        let _ = writeln!(s, "spectralLayoutVersion: {version}");
        // Units matter for radiance; a reflectance is unitless
        match (&self.emissive_units, self.kind) {
            (Some(units), _) => {
                let _ = writeln!(s, "emissiveUnits: {units}");
            }
            (None, SpectralKind::Emissive) => {
                let _ = writeln!(s, "emissiveUnits: absent");
            }
            (None, SpectralKind::Reflective) => {}
        }
        self.describe_polarisation(&mut s);
        if !self.unread_groups.is_empty() {
            let groups: Vec<String> = self
                .unread_groups
                .iter()
                .map(|(g, count)| format!("{g} ({count} channels)"))
                .collect();
            let _ = writeln!(s, "not read: {}", groups.join(", "));
        }
        if !self.other_channels.is_empty() {
            let _ = writeln!(s, "other channels: {}", self.other_channels.join(", "));
        }
        if !self.attributes.is_empty() {
            let _ = writeln!(s, "other attributes:");
            for (name, value) in &self.attributes {
                let _ = writeln!(s, "  {name} = {value}");
            }
        }
        if self.non_finite > 0 {
            let _ = writeln!(s, "non-finite values: {}", self.non_finite);
        }
        s
    }

    /// The spectrum of pixel (x, y) as CSV: a `wavelength_nm,value` header,
    /// then one line per wavelength, ascending; both numbers in the shortest
    /// form that reads back to the same f64 / f32 (the format of spectrum
    /// files, `{ type = "file" }`). For a polarised image the header is
    /// `wavelength_nm,S0,S1,S2,S3` and each line has the four Stokes
    /// components (S3 in newton's convention, [`Self::stokes_band`]).
    pub fn pixel_csv(&self, x: u64, y: u64) -> Result<String, SpectralExrError> {
        let out_of_range = || SpectralExrError::PixelOutOfRange {
            path: self.path.clone(),
            x,
            y,
            width: self.width,
            height: self.height,
        };
        let x32 = u32::try_from(x).map_err(|_| out_of_range())?;
        let y32 = u32::try_from(y).map_err(|_| out_of_range())?;
        let values = self.spectrum(x32, y32).ok_or_else(out_of_range)?;
        if let Some(stokes) = self.stokes_spectra(x32, y32) {
            let mut s = String::from("wavelength_nm,S0,S1,S2,S3\n");
            for (lambda, [s0, s1, s2, s3]) in self.wavelengths_nm.iter().zip(stokes) {
                let _ = writeln!(s, "{lambda},{s0},{s1},{s2},{s3}");
            }
            return Ok(s);
        }
        let mut s = String::from("wavelength_nm,value\n");
        for (lambda, v) in self.wavelengths_nm.iter().zip(values) {
            let _ = writeln!(s, "{lambda},{v}");
        }
        Ok(s)
    }

    /// The `polarisation:` lines of [`Self::info`]: the Stokes components
    /// read and their handedness, and the mean DoLP of the luminance; or why
    /// present S1–S3 channels were not read.
    fn describe_polarisation(&self, s: &mut String) {
        let handedness = match (&self.handedness_attribute, self.handedness) {
            (None, _) => "polarisationHandedness absent (read as right)".to_string(),
            (Some(v), Some(Handedness::Left)) => format!(
                "polarisationHandedness = {v} (S3 read with its sign flipped, S3 > 0 \
                 right-handed)"
            ),
            (Some(v), _) => format!("polarisationHandedness = {v}"),
        };
        if self.is_polarised() {
            let n = self.wavelengths_nm.len();
            let _ = writeln!(
                s,
                "polarisation: S1, S2, S3 ({n} channels each), {handedness}"
            );
            if let Some((mean, count)) = self.mean_dolp(Observer::Cie1931) {
                let _ = writeln!(
                    s,
                    "mean DoLP of the luminance (CIE 1931 ȳ): {mean:.4} over {count} of {} \
                     pixels (those with S0 > 0)",
                    self.width as u64 * self.height as u64
                );
            }
        } else if let Some(note) = &self.stokes_note {
            let _ = match &self.handedness_attribute {
                Some(v) if !note.starts_with("polarisationHandedness") => writeln!(
                    s,
                    "polarisation: not read, {note} (polarisationHandedness = {v})"
                ),
                _ => writeln!(s, "polarisation: not read, {note}"),
            };
        }
    }

    fn describe_wavelengths(&self) -> String {
        let l = &self.wavelengths_nm;
        let (first, last) = (l[0], l[l.len() - 1]);
        if l.len() == 1 {
            return format!("{} nm (one channel)", nm(first));
        }
        let (lo, hi) = l.windows(2).fold((f64::INFINITY, 0.0f64), |(lo, hi), w| {
            (lo.min(w[1] - w[0]), hi.max(w[1] - w[0]))
        });
        let spacing = if hi - lo <= 1e-6 * hi {
            format!(
                "uniform spacing {} nm",
                nm((last - first) / (l.len() - 1) as f64)
            )
        } else {
            format!("spacing {} to {} nm (non-uniform)", nm(lo), nm(hi))
        };
        format!("{} to {} nm, {spacing}", nm(first), nm(last))
    }
}

/// A wavelength for people: six decimals at most, trailing zeros dropped.
pub(super) fn nm(lambda: f64) -> String {
    let s = format!("{lambda:.6}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wavelength_formatting_for_people() {
        assert_eq!(nm(550.0), "550");
        assert_eq!(nm(382.5), "382.5");
        assert_eq!(nm(459.999_999_846_560_5), "460");
        assert_eq!(nm(519.999_997), "519.999997");
    }
}
