//! A latitude–longitude (equirectangular) grid over the sphere of
//! directions, and a piecewise-constant density over its cells: how the
//! environment map and the sky model draw their directions (pbrt-v4
//! §12.5.3, `ImageInfiniteLight`).
//!
//! **Directions.** In the grid's own frame (the world's, turned by a
//! rotation), a direction d has polar angle θ = acos d_y from +y and azimuth
//! φ = atan2(d_x, −d_z); its column is u = φ / 2π and its row v = θ / π from
//! the top. So the top row is straight up, the middle row the horizon, the
//! centre looks along +z, the left and right edges along −z, and a quarter
//! of the way across is +x: Mitsuba 3's `envmap` convention.
//!
//! **Density.** Each cell is given a weight, its mean radiance (or
//! luminance) times its solid angle. Within a cell cos θ and φ are
//! uniform, so the density over solid angle is the cell's probability over
//! its solid angle, exactly: equal means are drawn uniformly over the
//! sphere.

use crate::geometry::distribution::Distribution2D;
use glam::{DVec3, Mat3, Vec2, Vec3};
use std::f64::consts::PI;

/// The grid and its density.
#[derive(Clone, Debug, PartialEq)]
pub struct LatLong {
    width: usize,
    height: usize,
    /// From the grid's frame to the world's, and back.
    to_world: Mat3,
    to_map: Mat3,
    /// cos θ at the top edge of each row and the bottom of the last:
    /// height + 1 values from 1 to −1.
    cos_edges: Vec<f64>,
    distribution: Distribution2D,
    /// Σ mean · ΔΩ over the cells.
    integral: f64,
}

impl LatLong {
    /// The grid of `width` × `height` cells (row-major from the top) whose
    /// mean values are `means`, turned by `rotation` (grid frame to world);
    /// `None` if the sizes do not match or one is 0.
    pub fn new(means: &[f64], width: usize, height: usize, rotation: Mat3) -> Option<Self> {
        if width == 0 || height == 0 || means.len() != width.checked_mul(height)? {
            return None;
        }
        let cos_edges: Vec<f64> = (0..=height)
            .map(|j| (PI * j as f64 / height as f64).cos())
            .collect();
        let cells: Vec<f64> = means
            .iter()
            .enumerate()
            .map(|(t, m)| m * (cos_edges[t / width] - cos_edges[t / width + 1]))
            .collect();
        let distribution = Distribution2D::new(&cells, width, height)?;
        // Σ mean Δcos θ times 2π / width, the solid angle per unit Δcos θ
        let integral = cells.iter().sum::<f64>() * 2.0 * PI / width as f64;
        Some(Self {
            width,
            height,
            to_world: rotation,
            to_map: rotation.transpose(),
            cos_edges,
            distribution,
            integral,
        })
    }

    /// Σ mean · ΔΩ: the integral over the sphere of the piecewise-constant
    /// function of the means.
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// The grid's (u, v) ∈ [0, 1]² of the unit world direction `dir`.
    #[inline]
    pub fn uv(&self, dir: Vec3) -> (f32, f32) {
        let d = (self.to_map * dir).as_dvec3().normalize_or_zero();
        let u = (d.x.atan2(-d.z) / (2.0 * PI)).rem_euclid(1.0);
        let v = d.y.clamp(-1.0, 1.0).acos() / PI;
        (u as f32, v as f32)
    }

    /// The unit world direction of the centre of cell (`i`, `j`).
    #[cfg(test)]
    pub fn cell_centre(&self, i: usize, j: usize) -> Vec3 {
        let theta = PI * (j as f64 + 0.5) / self.height as f64;
        let phi = 2.0 * PI * (i as f64 + 0.5) / self.width as f64;
        self.to_world * local(theta.cos(), phi).as_vec3()
    }

    /// A direction from `u` ∈ [0, 1)², and its solid-angle density, sr⁻¹
    /// ([`LatLong::pdf`]).
    pub fn sample(&self, u: Vec2) -> (Vec3, f32) {
        let (p, pdf) = self.distribution.sample(u);
        let y = p.y as f64 * self.height as f64;
        let j = (y as usize).min(self.height - 1);
        let (top, bottom) = (self.cos_edges[j], self.cos_edges[j + 1]);
        // Uniform in cos θ within the row: the cell's solid angle evenly
        let cos_theta = top + (y - j as f64).clamp(0.0, 1.0) * (bottom - top);
        let local = local(cos_theta, 2.0 * PI * p.x as f64);
        let dir = (self.to_world * local.as_vec3()).normalize();
        (dir, self.solid_angle_pdf(pdf, j))
    }

    /// The density with which [`LatLong::sample`] draws the unit `dir`,
    /// sr⁻¹: its cell's probability over the cell's solid angle.
    pub fn pdf(&self, dir: Vec3) -> f32 {
        let (u, v) = self.uv(dir);
        let j = ((v * self.height as f32) as usize).min(self.height - 1);
        let row_centre = (j as f32 + 0.5) / self.height as f32;
        self.solid_angle_pdf(self.distribution.pdf(Vec2::new(u, row_centre)), j)
    }

    /// The density over solid angle of a point of density `pdf` over the
    /// unit square in row `j`: a cell is 1/(W H) of the square and
    /// (2π / W)(cos θ_top − cos θ_bottom) sr.
    fn solid_angle_pdf(&self, pdf: f32, j: usize) -> f32 {
        let dcos = self.cos_edges[j] - self.cos_edges[j + 1];
        (pdf as f64 / (2.0 * PI * self.height as f64 * dcos)) as f32
    }
}

/// The grid-frame direction of polar cosine `cos_theta` and azimuth `phi`.
fn local(cos_theta: f64, phi: f64) -> DVec3 {
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    DVec3::new(sin_theta * phi.sin(), cos_theta, -sin_theta * phi.cos())
}
