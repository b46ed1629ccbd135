//! Piecewise-constant distributions on [0, 1) and [0, 1)² (pbrt-v4 §A.1,
//! `PiecewiseConstant1D` and `PiecewiseConstant2D`): a function given by
//! its values on equal cells, sampled by inverting its running sums. The
//! environment map draws its directions from the 2-D one.
//!
//! Running sums are kept in f64, so a map of 2²⁶ cells whose brightest cell
//! outweighs the dimmest by 10¹² still gives each cell its share; samples
//! and densities come out in f32.

use glam::Vec2;

/// A density on [0, 1) proportional to non-negative `values` on `n` equal
/// cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution1D {
    /// cdf[i] = Σ_{j<i} v_j / Σ v; n + 1 entries, the first 0, the last 1.
    cdf: Vec<f64>,
    /// Σ v_j / n: the integral of the piecewise-constant function.
    integral: f64,
}

impl Distribution1D {
    /// The distribution of `values` (negative or non-finite ones count as
    /// 0); uniform if none is positive, so that sampling always works.
    /// `None` for no cells.
    pub fn new(values: &[f64]) -> Option<Self> {
        let n = values.len();
        if n == 0 {
            return None;
        }
        let clean = |v: f64| if v.is_finite() && v > 0.0 { v } else { 0.0 };
        let mut cdf = Vec::with_capacity(n + 1);
        let mut acc = 0.0;
        cdf.push(0.0);
        for &v in values {
            acc += clean(v);
            cdf.push(acc);
        }
        let integral = acc / n as f64;
        if acc > 0.0 && acc.is_finite() {
            cdf.iter_mut().for_each(|c| *c /= acc);
        } else {
            cdf.iter_mut()
                .enumerate()
                .for_each(|(i, c)| *c = i as f64 / n as f64);
        }
        cdf[n] = 1.0;
        Some(Self { cdf, integral })
    }

    /// The number of cells.
    pub fn len(&self) -> usize {
        self.cdf.len() - 1
    }

    /// Whether it has no cells (never: [`Distribution1D::new`] refuses).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The mean of the values: the function's integral over [0, 1).
    pub fn integral(&self) -> f64 {
        self.integral
    }

    /// The probability of cell `i` (0 beyond the cells).
    pub fn cell_probability(&self, i: usize) -> f64 {
        match (self.cdf.get(i), self.cdf.get(i + 1)) {
            (Some(a), Some(b)) => b - a,
            _ => 0.0,
        }
    }

    /// A point x ∈ [0, 1) from u ∈ [0, 1), the cell it lies in, and its
    /// density n · P(cell). Cells of probability 0 are never chosen.
    pub fn sample(&self, u: f32) -> (f32, usize, f32) {
        let n = self.len();
        let u = u as f64;
        // The last cell whose running sum does not pass u
        let i = self.cdf.partition_point(|&c| c <= u).clamp(1, n) - 1;
        let p = self.cdf[i + 1] - self.cdf[i];
        let f = if p > 0.0 {
            ((u - self.cdf[i]) / p).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let x = ((i as f64 + f) / n as f64).min(1.0 - f64::EPSILON) as f32;
        (x, i, (p * n as f64) as f32)
    }

    /// The density of the point x ∈ [0, 1) ([`Distribution1D::sample`]'s).
    pub fn pdf(&self, x: f32) -> f32 {
        let n = self.len();
        let i = ((x.clamp(0.0, 1.0) * n as f32) as usize).min(n - 1);
        (self.cell_probability(i) * n as f64) as f32
    }
}

/// A density on [0, 1)² proportional to non-negative values on a grid of
/// `width` × `height` equal cells, row-major from v = 0: a marginal over
/// rows, then a conditional along the row chosen.
#[derive(Clone, Debug, PartialEq)]
pub struct Distribution2D {
    rows: Vec<Distribution1D>,
    marginal: Distribution1D,
}

impl Distribution2D {
    /// The distribution of `values` (`width` × `height`, row-major); `None`
    /// if the sizes do not match or one is 0.
    pub fn new(values: &[f64], width: usize, height: usize) -> Option<Self> {
        if width == 0 || height == 0 || values.len() != width.checked_mul(height)? {
            return None;
        }
        let rows: Vec<Distribution1D> = values
            .chunks_exact(width)
            .map(Distribution1D::new)
            .collect::<Option<_>>()?;
        let integrals: Vec<f64> = rows.iter().map(Distribution1D::integral).collect();
        let marginal = Distribution1D::new(&integrals)?;
        Some(Self { rows, marginal })
    }

    /// The mean of the values: the function's integral over [0, 1)².
    pub fn integral(&self) -> f64 {
        self.marginal.integral()
    }

    /// A point (x, y) ∈ [0, 1)² from u ∈ [0, 1)² (u.x picks the column
    /// within the row that u.y picks), and its density.
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (y, row, p_row) = self.marginal.sample(u.y);
        let (x, _, p_x) = self.rows[row].sample(u.x);
        (Vec2::new(x, y), p_row * p_x)
    }

    /// The density of the point `p` ∈ [0, 1)².
    pub fn pdf(&self, p: Vec2) -> f32 {
        let h = self.rows.len();
        let row = ((p.y.clamp(0.0, 1.0) * h as f32) as usize).min(h - 1);
        self.marginal.pdf(p.y) * self.rows[row].pdf(p.x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_1d_distribution_follows_its_values() {
        // Values 1, 0, 3 on thirds: P = 1/4, 0, 3/4, density n·P; u at a
        // cell's cdf boundary lands in the next cell of non-zero share, and
        // the zero cell is never chosen
        let d = Distribution1D::new(&[1.0, 0.0, 3.0]).unwrap();
        assert!((d.integral() - 4.0 / 3.0).abs() < 1e-12);
        for (x, pdf) in [(0.1, 0.75), (0.5, 0.0), (0.9, 2.25)] {
            assert!((d.pdf(x) - pdf).abs() < 1e-6, "{x}");
        }
        let (x, i, p) = d.sample(0.125);
        assert_eq!(i, 0);
        assert!((x - 1.0 / 6.0).abs() < 1e-6 && (p - 0.75).abs() < 1e-6);
        let (x, i, _) = d.sample(0.25);
        assert_eq!(i, 2);
        assert!((x - 2.0 / 3.0).abs() < 1e-6);
        for k in 0..1000 {
            let (_, i, _) = d.sample(k as f32 / 1000.0);
            assert_ne!(i, 1);
        }
        let (x, _, _) = d.sample(1.0 - f32::EPSILON);
        assert!(x < 1.0);
    }

    #[test]
    fn nothing_positive_is_uniform_and_no_cells_is_none() {
        let d = Distribution1D::new(&[0.0, -1.0, f64::NAN, f64::INFINITY]).unwrap();
        for x in [0.1, 0.4, 0.6, 0.9] {
            assert!((d.pdf(x) - 1.0).abs() < 1e-6);
        }
        assert!(Distribution1D::new(&[]).is_none());
        assert!(Distribution2D::new(&[1.0; 6], 4, 2).is_none());
        assert!(Distribution2D::new(&[], 0, 0).is_none());
    }

    #[test]
    fn a_2d_distribution_samples_its_density() {
        // 2 × 2 cells of 1, 2 / 3, 6 (row 0 first): densities 4 v / Σ v;
        // a stratified sweep lands in each cell in proportion to its
        // value, to the 1/64 of a stratum's width
        let v = [1.0, 2.0, 3.0, 6.0];
        let d = Distribution2D::new(&v, 2, 2).unwrap();
        assert!((d.integral() - 3.0).abs() < 1e-12);
        let mut counts = [0usize; 4];
        let n = 64;
        for j in 0..n {
            for i in 0..n {
                let u = Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
                let (p, pdf) = d.sample(u);
                let cell = (p.y >= 0.5) as usize * 2 + (p.x >= 0.5) as usize;
                counts[cell] += 1;
                assert!((pdf - d.pdf(p)).abs() < 1e-5 * pdf, "{p}: {pdf}");
                assert!((pdf - 4.0 * v[cell] as f32 / 12.0).abs() < 1e-5);
            }
        }
        for (c, v) in counts.iter().zip(v) {
            let expected = (n * n) as f64 * v / 12.0;
            assert!((*c as f64 - expected).abs() <= n as f64, "{counts:?}");
        }
    }
}
