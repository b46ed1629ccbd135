//! The sky model as a light: its directions drawn in proportion to its
//! radiance, for next-event estimation and the Whitted tree's shadow rays
//! to the background.
//!
//! A share of the samples goes uniformly into the sun's disc (far brighter
//! than the sky and too small for a grid to resolve: 6.8·10⁻⁵ sr); the rest
//! follow the sky's luminance over a [`LatLong`] grid of 256 × 128 cells
//! (the sky without the sun, `SkyModel::sky_luminance_image`). The sun's
//! share is the disc's part of the luminance, Ω☉ Ȳ☉ / (Ω☉ Ȳ☉ + Σ Y ΔΩ),
//! held within 10–90 % so that neither part is ever left unsampled.

use super::SkyModel;
use crate::scene::background::Disc;
use crate::scene::latlong::LatLong;
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use glam::{DVec3, Mat3, Vec2, Vec3};

/// The sampling grid's columns and rows.
const GRID: (usize, usize) = (256, 128);

/// The sun's share of the samples is held within this range.
const SUN_SHARE: (f64, f64) = (0.1, 0.9);

/// A sky model with what its importance sampling needs.
#[derive(Clone, Debug, PartialEq)]
pub struct SkyLight {
    model: SkyModel,
    grid: LatLong,
    sun: Disc,
    /// The share of the samples drawn in the sun's disc.
    sun_share: f32,
    /// ∫∫ L dω dλ.
    radiant_integral: f64,
}

impl SkyLight {
    /// The light of `model`.
    pub fn new(model: SkyModel) -> Result<Self, String> {
        let (w, h) = GRID;
        let image = model.sky_luminance_image(w, h)?;
        // The model's grid starts at +x (φ from +x towards +z); the
        // sampling grid's at −z, a quarter turn before: its column i is the
        // model's column i − w/4
        let means: Vec<f64> = (0..w * h)
            .map(|t| image[(t / w) * w + (t % w + w - w / 4) % w] as f64)
            .collect();
        let grid = LatLong::new(&means, w, h, Mat3::IDENTITY)
            .ok_or_else(|| "the sky's sampling grid is empty".to_string())?;
        let sun = Disc::new(model.sun_direction(), model.sun_radius_rad().cos());
        let sun_weight = model.sun_mean_luminance() * model.sun_solid_angle();
        let share = sun_weight / (sun_weight + grid.integral());
        let share = if share.is_finite() { share } else { 0.5 };
        Ok(Self {
            radiant_integral: model.radiant_integral(),
            sun_share: share.clamp(SUN_SHARE.0, SUN_SHARE.1) as f32,
            model,
            grid,
            sun,
        })
    }

    /// The model.
    pub fn model(&self) -> &SkyModel {
        &self.model
    }

    /// ∫∫ L(ω, λ) dω dλ over the sphere and 360–830 nm.
    pub fn radiant_integral(&self) -> f64 {
        self.radiant_integral
    }

    /// A spectrum that photons' wavelengths may follow: the radiance of the
    /// sun's centre plus the zenith's, on a 1 nm grid over the model's
    /// 320–720 nm (it gives no light beyond them), held at the bands' ends.
    pub fn wavelength_guide(&self) -> Option<Spectrum> {
        let (sun, up) = (self.model.sun_direction(), DVec3::Y);
        let lambda: Vec<f32> = (320..=720).map(|l| l as f32).collect();
        let values: Vec<f32> = lambda
            .iter()
            .map(|&l| {
                let l = l as f64;
                (self.model.sun_radiance(sun, l) + self.model.sky_radiance(up, l)) as f32
            })
            .collect();
        Spectrum::tabulated(lambda, values).ok()
    }

    /// The radiance, sky and sun, arriving from `-dir` for a ray along the
    /// unit `dir`.
    pub fn eval(&self, dir: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        self.model.eval(dir, wl)
    }

    /// A direction from `u` ∈ [0, 1)² and its solid-angle density, sr⁻¹.
    pub fn sample(&self, u: Vec2) -> (Vec3, f32) {
        let s = self.sun_share;
        if u.x < s {
            let dir = self.sun.sample(Vec2::new(u.x / s, u.y));
            return (dir, self.pdf(dir));
        }
        // The grid's density of the cell it drew from (a direction on a
        // cell's edge would find the neighbour's), with the disc's
        let (dir, grid) = self.grid.sample(Vec2::new((u.x - s) / (1.0 - s), u.y));
        (dir, (1.0 - s) * grid + self.disc_pdf(dir))
    }

    /// The disc's part of the density of the unit `dir`.
    fn disc_pdf(&self, dir: Vec3) -> f32 {
        if self.sun.covers(dir) {
            self.sun_share / self.sun.solid_angle() as f32
        } else {
            0.0
        }
    }

    /// The density with which [`SkyLight::sample`] draws the unit `dir`.
    pub fn pdf(&self, dir: Vec3) -> f32 {
        (1.0 - self.sun_share) * self.grid.pdf(dir) + self.disc_pdf(dir)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::chi2::{critical, directions_chi2};
    use crate::geometry::Frame;
    use crate::spectrum::{xyz_of, Observer};
    use rand::Rng;

    #[test]
    fn sampled_directions_follow_the_pdf_chi_square() {
        // A low sun, hazy, with a disc of cos ρ = 11/12 (23.6°) seen in a
        // frame about its centre, so that it fills exactly the top row of
        // the test's bins (its density is a step the bins' quadrature
        // cannot resolve elsewhere): Pearson's test at the 10⁻⁴ level
        // against the mixture's density, which integrates to 1 (3e-3: the
        // quadrature across the grid's cells)
        let radius = (11.0f64 / 12.0).acos();
        let model = SkyModel::new(20f64.to_radians(), 4.0, 0.3)
            .and_then(|m| m.with_sun_azimuth(1.0))
            .and_then(|m| m.with_sun_radius(radius))
            .unwrap();
        let sky = SkyLight::new(model).unwrap();
        let frame = Frame::from_normal(sky.sun.direction.as_vec3());
        // Each sample's density is the pdf's, but for directions that
        // rounding puts on a cell's edge, where the sample keeps its own
        // cell's (at most one in 10⁴)
        let off_edge = std::cell::Cell::new(0usize);
        let draw = |rng: &mut rand_pcg::Pcg32| {
            let (d, p) = sky.sample(Vec2::new(rng.gen(), rng.gen()));
            assert!(p > 0.0 && p.is_finite(), "{d}: {p}");
            if (p - sky.pdf(d)).abs() > 1e-4 * p {
                off_edge.set(off_edge.get() + 1);
            }
            Some(frame.to_local(d))
        };
        let pdf = |w: Vec3| sky.pdf(frame.to_world(w)) as f64;
        let t = directions_chi2(300_000, draw, pdf);
        assert!(
            off_edge.get() <= 30,
            "{} samples off their pdf",
            off_edge.get()
        );
        assert!(t.stat < critical(t.dof), "χ² {:.1}, {} dof", t.stat, t.dof);
        assert!((t.mass - 1.0).abs() < 3e-3, "mass {}", t.mass);
    }

    #[test]
    fn the_density_follows_the_sky() {
        // The grid's density is the luminance's: towards the zenith and
        // towards the horizon opposite the sun, their ratio is the sky's
        // luminance ratio there (within the cells' 1.4° spread: 3 %); below
        // the horizon, where the model gives nothing, it is 0
        let model = SkyModel::new(30f64.to_radians(), 3.0, 0.3).unwrap();
        let sky = SkyLight::new(model).unwrap();
        let lum = |d: Vec3| {
            let radiance = |l: f32| sky.model.sky_radiance(d.as_dvec3(), l as f64);
            xyz_of(radiance, Observer::Cie1931).y
        };
        let up = Vec3::new(0.0, 1.0, 0.0);
        let away = Vec3::new(-0.9, 0.2, 0.05).normalize();
        let ratio = sky.pdf(away) as f64 / sky.pdf(up) as f64;
        let want = lum(away) / lum(up);
        assert!((ratio / want - 1.0).abs() < 0.03, "{ratio} against {want}");
        assert_eq!(sky.pdf(Vec3::new(0.3, -0.5, 0.2).normalize()), 0.0);
    }
}
