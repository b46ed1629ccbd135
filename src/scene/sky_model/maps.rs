//! What importance sampling and the power light sampler need of a
//! [`SkyModel`]: the sky's luminance over a latitude–longitude grid, the sun
//! disc's mean luminance and the radiant integral of both.

use super::{band_position, Geometry, SkyModel, BANDS};
use crate::geometry::Frame;
use crate::spectrum::cie::{TABLE_LAMBDA_MIN_NM, TABLE_LEN};
use crate::spectrum::{xyz_of, Cmf, Observer};
use glam::DVec3;
use std::f64::consts::PI;

/// Rings (in the limb darkening's cos ψ) and azimuths of the midpoint rule
/// over the sun's disc: the limb darkening needs the rings, while across
/// the disc the elevation, and with it the extinction, changes almost
/// linearly, which a few azimuths integrate. 64 × 8 points give the mean
/// within 3·10⁻⁵ of 2048 × 64 (measured on the fixture's suns).
const DISC_RINGS: usize = 64;
const DISC_AZIMUTHS: usize = 8;

/// The direction of the point (`u`, `v`) ∈ [0, 1]² of a latitude–longitude
/// (equirectangular) map: azimuth φ = 2π u from +x towards +z (the sun's
/// azimuth convention), polar angle θ = π v from +y, so v = 0 is the zenith,
/// the top row of the map, and v = ½ the horizon:
/// (sin θ cos φ, cos θ, sin θ sin φ).
pub fn lat_long_direction(u: f64, v: f64) -> DVec3 {
    let (phi, theta) = (2.0 * PI * u, PI * v);
    DVec3::new(
        theta.sin() * phi.cos(),
        theta.cos(),
        theta.sin() * phi.sin(),
    )
}

impl SkyModel {
    /// The sky's luminance Y (without the sun; newton's normalisation, in
    /// which a constant radiance of 1 has Y = 1, docs/design.md §2, CIE 1931
    /// ȳ) over a `width` × `height` latitude–longitude grid
    /// ([`lat_long_direction`]), row-major from the top-left, for a
    /// piecewise-constant sampling density. Each pixel holds the value at its
    /// centre, except that a pixel whose centre is below the horizon but whose
    /// top edge is above it holds the value at the horizon, so that no pixel
    /// that sees sky is zero. The sun's disc, far smaller than a pixel, is
    /// left to be sampled apart ([`SkyModel::sun_mean_luminance`]). Errors
    /// for an empty grid or one whose size overflows.
    pub fn sky_luminance_image(&self, width: usize, height: usize) -> Result<Vec<f32>, String> {
        let weights = luminance_weights();
        self.sky_image(width, height, &weights)
    }

    /// The mean luminance Y of the sun's disc (limb darkening and the
    /// elevation's extinction across it included), in the normalisation of
    /// [`SkyModel::sky_luminance_image`]: times [`SkyModel::sun_solid_angle`]
    /// it is the disc's share, to weigh against the sky's Σ Y ΔΩ.
    pub fn sun_mean_luminance(&self) -> f64 {
        self.disc_mean(|dir| xyz_of(|l| self.sun_radiance(dir, l as f64), Observer::Cie1931).y)
    }

    /// ∫∫ L(ω, λ) dω dλ over the sphere and 360–830 nm (W·m⁻²·nm⁻¹·sr⁻¹
    /// times sr·nm), as [`crate::scene::Background::radiant_integral`] gives
    /// it for the power light sampler: the sky summed over a 512 × 256
    /// latitude–longitude grid of pixel centres (an estimate, within a few
    /// per cent near the sun's aureole), plus the disc's Ω times its mean
    /// ∫ L dλ, each on the 1 nm grid of docs/design.md §2.
    pub fn radiant_integral(&self) -> f64 {
        let (w, h) = (512, 256);
        let weights = band_weights(|_| 1.0);
        let sky = self.sky_image(w, h, &weights).unwrap_or_default();
        let sky_integral: f64 = sky
            .iter()
            .enumerate()
            .map(|(i, &l)| l as f64 * pixel_solid_angle(i / w, w, h))
            .sum();
        let per_nm = |dir: DVec3| {
            (0..TABLE_LEN)
                .map(|i| self.sun_radiance(dir, (TABLE_LAMBDA_MIN_NM as f64) + i as f64))
                .sum::<f64>()
        };
        sky_integral + self.sun_solid_angle() * self.disc_mean(per_nm)
    }

    /// Σ_b weights[b] · L_b over the grid, the sky's spectrum being linear
    /// between its bands.
    fn sky_image(
        &self,
        width: usize,
        height: usize,
        weights: &[f64; BANDS],
    ) -> Result<Vec<f32>, String> {
        let len = width
            .checked_mul(height)
            .filter(|&n| n > 0)
            .ok_or_else(|| format!("a {width} × {height} sky map has no pixels or too many"))?;
        let mut image = Vec::with_capacity(len);
        for row in 0..height {
            let top = row as f64 / height as f64;
            let v = ((row as f64 + 0.5) / height as f64).min(if top < 0.5 { 0.5 } else { 1.0 });
            for col in 0..width {
                let dir = lat_long_direction((col as f64 + 0.5) / width as f64, v);
                image.push(
                    self.geometry(dir)
                        .map_or(0.0, |g| self.sky_weighted(&g, weights)) as f32,
                );
            }
        }
        Ok(image)
    }

    fn sky_weighted(&self, g: &Geometry, weights: &[f64; BANDS]) -> f64 {
        (0..BANDS).map(|b| weights[b] * self.sky_band(b, g)).sum()
    }

    /// The mean of `f` over the sun's disc, by the midpoint rule in the limb
    /// darkening's cos ψ = μ and in azimuth about the centre: with
    /// sin γ = sin ρ √(1 − μ²), dω = sin²ρ μ dμ dφ / cos γ, so the rings are
    /// weighted by μ / cos γ and the limb darkening, a polynomial in μ, is
    /// integrated without the square root's edge that the rule in γ meets.
    pub(super) fn disc_mean(&self, f: impl Fn(DVec3) -> f64) -> f64 {
        let frame = Frame::from_normal(self.sun_direction.as_vec3());
        let (s, t, n) = (frame.s.as_dvec3(), frame.t.as_dvec3(), self.sun_direction);
        let (mut sum, mut weight) = (0.0, 0.0);
        for i in 0..DISC_RINGS {
            let mu = (i as f64 + 0.5) / DISC_RINGS as f64;
            let sin_gamma = self.sun_radius_rad.sin() * (1.0 - mu * mu).sqrt();
            let cos_gamma = (1.0 - sin_gamma * sin_gamma).sqrt();
            for j in 0..DISC_AZIMUTHS {
                let phi = 2.0 * PI * (j as f64 + 0.5) / DISC_AZIMUTHS as f64;
                let dir = n * cos_gamma + (s * phi.cos() + t * phi.sin()) * sin_gamma;
                sum += mu / cos_gamma * f(dir);
                weight += mu / cos_gamma;
            }
        }
        sum / weight
    }
}

/// Solid angle of a pixel of row `row` in a `width` × `height` grid, sr.
fn pixel_solid_angle(row: usize, width: usize, height: usize) -> f64 {
    let theta = |r: usize| PI * r as f64 / height as f64;
    2.0 * PI / width as f64 * (theta(row).cos() - theta(row + 1).cos())
}

/// Per band, ∫ hat_b(λ) w(λ) dλ on the 1 nm grid of 360–830 nm, hat_b the
/// band's weight in the linear interpolation between bands: Σ_b weight_b L_b
/// is then the sum of w(λ) L(λ) over the grid.
fn band_weights(w: impl Fn(f64) -> f64) -> [f64; BANDS] {
    let mut weights = [0.0; BANDS];
    for i in 0..TABLE_LEN {
        let lambda = TABLE_LAMBDA_MIN_NM as f64 + i as f64;
        if let Some((b, f)) = band_position(lambda) {
            weights[b] += (1.0 - f) * w(lambda);
            weights[b + 1] += f * w(lambda);
        }
    }
    weights
}

/// The band weights of Y = Σ L ȳ / Σ ȳ (CIE 1931).
fn luminance_weights() -> [f64; BANDS] {
    let cmf = Cmf::get(Observer::Cie1931);
    let first = TABLE_LAMBDA_MIN_NM as f64;
    band_weights(|l| cmf.xyz[(l - first) as usize][1] / cmf.y_integral)
}
