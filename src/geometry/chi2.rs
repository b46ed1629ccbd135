//! Pearson's χ² test of a direction sampler against its claimed density
//! (as pbrt-v4's `bsdfs_test.cpp` and Mitsuba's `chi2.py` do), for the
//! tests of every sampler of directions: the materials' lobes and the
//! environment map.

use glam::Vec3;
use rand::SeedableRng;
use rand_pcg::Pcg32;
use std::f64::consts::PI;

/// What the test found: the statistic, its degrees of freedom, the pdf's
/// mass over the sphere and the fraction of draws that gave a direction.
pub struct Chi2 {
    /// Pearson's statistic.
    pub stat: f64,
    /// Degrees of freedom (bins used, less one).
    pub dof: usize,
    /// ∫ pdf dω over the sphere, by the quadrature.
    pub mass: f64,
    /// The fraction of the draws that gave a direction.
    pub drawn: f64,
}

/// Bins `samples` draws of `draw` (seeded with a fixed PCG32; `None` for a
/// draw that gives no direction) in 24 × 24 bins of (cos θ, φ) over the
/// sphere about +z, and compares them with the counts `pdf` predicts: a
/// 16 × 16 midpoint quadrature of it in each bin (a refraction's Jacobian
/// peaks sharply at grazing incidence, which 6 × 6 misses); bins expecting
/// fewer than 5 are pooled.
pub fn directions_chi2(
    samples: usize,
    mut draw: impl FnMut(&mut Pcg32) -> Option<Vec3>,
    pdf: impl Fn(Vec3) -> f64,
) -> Chi2 {
    let (nt, np) = (24, 24);
    let bin = |w: Vec3| {
        let phi = (w.y as f64).atan2(w.x as f64).rem_euclid(2.0 * PI);
        let i = (((w.z as f64 + 1.0) * 0.5 * nt as f64) as usize).min(nt - 1);
        let j = ((phi / (2.0 * PI) * np as f64) as usize).min(np - 1);
        i * np + j
    };
    let mut observed = vec![0f64; nt * np];
    let mut drawn = 0usize;
    let mut rng = Pcg32::seed_from_u64(17);
    for _ in 0..samples {
        if let Some(w) = draw(&mut rng) {
            observed[bin(w)] += 1.0;
            drawn += 1;
        }
    }
    // Expected counts: ∫ pdf dω over each bin, dω = d(cos θ) dφ
    let q = 16;
    let mut expected = vec![0f64; nt * np];
    let mut mass = 0.0;
    let (dz, dphi) = (2.0 / nt as f64, 2.0 * PI / np as f64);
    for i in 0..nt {
        for j in 0..np {
            let mut sum = 0.0;
            for a in 0..q {
                for b in 0..q {
                    let ct = -1.0 + dz * (i as f64 + (a as f64 + 0.5) / q as f64);
                    let phi = dphi * (j as f64 + (b as f64 + 0.5) / q as f64);
                    let st = (1.0 - ct * ct).max(0.0).sqrt();
                    let w = Vec3::new((st * phi.cos()) as f32, (st * phi.sin()) as f32, ct as f32);
                    sum += pdf(w);
                }
            }
            let p = sum / (q * q) as f64 * dz * dphi;
            mass += p;
            expected[i * np + j] = p * samples as f64;
        }
    }
    let (stat, dof) = pearson(&observed, &expected);
    Chi2 {
        stat,
        dof,
        mass,
        drawn: drawn as f64 / samples as f64,
    }
}

/// Pearson's statistic and its degrees of freedom, bins expecting fewer
/// than 5 pooled into one.
fn pearson(observed: &[f64], expected: &[f64]) -> (f64, usize) {
    let (mut stat, mut dof, mut pool_o, mut pool_e) = (0.0, 0usize, 0.0, 0.0);
    for (o, e) in observed.iter().zip(expected) {
        if *e < 5.0 {
            pool_o += o;
            pool_e += e;
            continue;
        }
        stat += (o - e).powi(2) / e;
        dof += 1;
    }
    if pool_e >= 5.0 {
        stat += (pool_o - pool_e).powi(2) / pool_e;
        dof += 1;
    }
    (stat, dof.saturating_sub(1))
}

/// The χ² value that a correct sampler exceeds with probability 10⁻⁴
/// (Wilson & Hilferty 1931's normal approximation, z = 3.719).
pub fn critical(dof: usize) -> f64 {
    let k = dof as f64;
    let z = 3.719;
    k * (1.0 - 2.0 / (9.0 * k) + z * (2.0 / (9.0 * k)).sqrt()).powi(3)
}
