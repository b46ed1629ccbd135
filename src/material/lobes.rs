//! Sampling the non-delta lobes of a material, for the path tracer: the
//! Lambertian lobe (cosine-weighted, pdf cos θ/π) and the Phong lobe
//! (Lafortune & Willems 1994, "Using the modified Phong reflectance model
//! for physically based rendering": directions about the mirror direction
//! with pdf (n + 1)/(2π) cos^n α). A material with both picks one in
//! proportion to its weight k·mean(ρ) and reports the mixture's pdf, so the
//! estimate f cos θ / pdf is unbiased whichever lobe drew the direction.
//!
//! The delta parts (mirror, refraction, Fresnel, thin films) are not lobes:
//! the path tracer follows them through [`Material::split`].

use super::Material;
use crate::geometry::sampling::{cone_direction, cosine_hemisphere};
use crate::geometry::Frame;
use crate::optics::reflect;
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::{Vec2, Vec3};
use std::f32::consts::{FRAC_1_PI, PI};

/// A direction drawn from a material's lobes.
#[derive(Clone, Copy, Debug)]
pub struct LobeSample {
    /// Unit direction towards the light (the next path segment).
    pub wi: Vec3,
    /// f_d + f_s at `wi`, sr⁻¹.
    pub f: SampledSpectrum,
    /// The mixture's pdf of `wi`, per steradian.
    pub pdf: f32,
}

impl Material {
    /// The weights of the diffuse and the Phong lobe (k·mean ρ over the
    /// wavelengths): how often each is sampled, and with their sum, how often
    /// the path tracer takes a lobe rather than a delta part.
    pub fn lobe_weights(&self, uv: Vec2, wl: &SampledWavelengths) -> (f32, f32) {
        match self {
            Material::Diffuse(m) => (m.eval(uv, wl).average() * PI, 0.0),
            Material::Phong(m) => {
                let d = if m.kd > 0.0 {
                    m.kd * super::checker::pick(&m.diffuse, &m.checker, uv)
                        .sample(wl)
                        .average()
                } else {
                    0.0
                };
                let s = if m.ks > 0.0 {
                    m.ks * m.specular.sample(wl).average()
                } else {
                    0.0
                };
                (d, s)
            }
            _ => (0.0, 0.0),
        }
    }

    /// The Phong exponent of the material's glossy lobe, if it has one.
    fn shininess(&self) -> f32 {
        match self {
            Material::Phong(m) => m.shininess,
            _ => 0.0,
        }
    }

    /// The mixture pdf of direction `wi` (per steradian) given the lobe
    /// weights `(d, s)`.
    pub fn lobe_pdf(&self, wo: Vec3, wi: Vec3, n: Vec3, weights: (f32, f32)) -> f32 {
        let (d, s) = weights;
        let total = d + s;
        if total <= 0.0 {
            return 0.0;
        }
        let mut pdf = 0.0;
        if d > 0.0 {
            pdf += d / total * wi.dot(n).max(0.0) * FRAC_1_PI;
        }
        if s > 0.0 {
            let e = self.shininess();
            let cos_alpha = wi.dot(reflect(wo, n)).max(0.0);
            pdf += s / total * (e + 1.0) / (2.0 * PI) * cos_alpha.powf(e);
        }
        pdf
    }

    /// Draws a direction from the lobes with the uniform numbers `u_lobe`
    /// (which lobe) and `u` (where in it); `None` if the material has no lobe
    /// or the direction falls below the surface (where f = 0).
    pub fn sample_lobes(
        &self,
        wo: Vec3,
        n: Vec3,
        uv: Vec2,
        wl: &SampledWavelengths,
        u_lobe: f32,
        u: Vec2,
    ) -> Option<LobeSample> {
        let weights = self.lobe_weights(uv, wl);
        let (d, s) = weights;
        if d + s <= 0.0 {
            return None;
        }
        let wi = if u_lobe * (d + s) < d {
            Frame::from_normal(n).to_world(cosine_hemisphere(u))
        } else {
            // cos α distributed as cos^e: cos α = u^(1/(e+1))
            let e = self.shininess();
            let local = cone_direction(u.x.powf(1.0 / (e + 1.0)), u.y);
            Frame::from_normal(reflect(wo, n)).to_world(local)
        };
        if wi.dot(n) <= 0.0 {
            return None;
        }
        let (f_d, f_s) = self.direct(wo, wi, n, uv, wl);
        Some(LobeSample {
            wi,
            f: f_d + f_s,
            pdf: self.lobe_pdf(wo, wi, n, weights),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{Diffuse, Phong};
    use crate::spectrum::Spectrum;
    use rand::{Rng, SeedableRng};

    /// Pearson's χ² test of `material`'s sampled directions against its pdf
    /// (as pbrt-v4's `bsdfs_test.cpp` and Mitsuba's `chi2.py` do): 12 × 24
    /// bins in (cos θ, φ) about the normal, expected counts from a 6 × 6
    /// midpoint quadrature of the pdf in each bin, bins expecting fewer than
    /// 5 pooled. `material` draws the directions, `claimed`'s pdf predicts
    /// them (the same material for the real test). Returns the statistic, the
    /// degrees of freedom, the pdf's mass above the surface and the fraction
    /// of samples drawn above it.
    fn chi2(material: &Material, claimed: &Material, wo: Vec3) -> (f64, usize, f64, f64) {
        let n = Vec3::Z;
        let wl = SampledWavelengths::sample_visible(0.3);
        let weights = material.lobe_weights(Vec2::ZERO, &wl);
        let (nt, np) = (12, 24);
        let samples = 300_000;
        let mut observed = vec![0f64; nt * np];
        let mut below = 0usize;
        let mut rng = rand_pcg::Pcg32::seed_from_u64(17);
        for _ in 0..samples {
            let u = Vec2::new(rng.gen(), rng.gen());
            match material.sample_lobes(wo, n, Vec2::ZERO, &wl, rng.gen(), u) {
                Some(s) => {
                    let (ct, phi) = (s.wi.z, s.wi.y.atan2(s.wi.x).rem_euclid(2.0 * PI));
                    let i = ((ct * nt as f32) as usize).min(nt - 1);
                    let j = ((phi / (2.0 * PI) * np as f32) as usize).min(np - 1);
                    observed[i * np + j] += 1.0;
                    // The reported pdf is the mixture's, at the direction drawn
                    let p = material.lobe_pdf(wo, s.wi, n, weights);
                    assert!((s.pdf - p).abs() <= 1e-4 * p.max(1.0));
                }
                None => below += 1,
            }
        }
        // Expected counts: ∫ pdf dω over each bin, dω = d(cos θ) dφ
        let q = 6;
        let mut expected = vec![0f64; nt * np];
        let mut mass = 0.0;
        for i in 0..nt {
            for j in 0..np {
                let mut sum = 0.0;
                for a in 0..q {
                    for b in 0..q {
                        let ct = (i as f64 + (a as f64 + 0.5) / q as f64) / nt as f64;
                        let phi =
                            2.0 * std::f64::consts::PI * (j as f64 + (b as f64 + 0.5) / q as f64)
                                / np as f64;
                        let st = (1.0 - ct * ct).sqrt();
                        let wi =
                            Vec3::new((st * phi.cos()) as f32, (st * phi.sin()) as f32, ct as f32);
                        sum += claimed.lobe_pdf(wo, wi, n, weights) as f64;
                    }
                }
                let area = (1.0 / nt as f64) * (2.0 * std::f64::consts::PI / np as f64);
                let p = sum / (q * q) as f64 * area;
                mass += p;
                expected[i * np + j] = p * samples as f64;
            }
        }
        let sampled_above = 1.0 - below as f64 / samples as f64;
        // Pool small bins, then Pearson's statistic
        let (mut stat, mut dof, mut pool_o, mut pool_e) = (0.0, 0usize, 0.0, 0.0);
        for (o, e) in observed.iter().zip(&expected) {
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
        (stat, dof.saturating_sub(1), mass, sampled_above)
    }

    /// The χ² value that a correct sampler exceeds with probability 10⁻⁴
    /// (Wilson & Hilferty 1931's normal approximation, z = 3.719).
    fn critical(dof: usize) -> f64 {
        let k = dof as f64;
        let z = 3.719;
        k * (1.0 - 2.0 / (9.0 * k) + z * (2.0 / (9.0 * k)).sqrt()).powi(3)
    }

    fn phong(kd: f32, ks: f32, shininess: f32) -> Material {
        Material::Phong(Phong {
            diffuse: Spectrum::constant(0.6).unwrap(),
            specular: Spectrum::constant(0.9).unwrap(),
            mirror: Spectrum::constant(1.0).unwrap(),
            ka: 0.0,
            kd,
            ks,
            kr: 0.0,
            transmission: Spectrum::constant(1.0).unwrap(),
            kt: 0.0,
            ior: None,
            checker: None,
            shininess,
        })
    }

    #[test]
    fn sampled_directions_follow_the_pdf_chi_square() {
        let diffuse = Material::Diffuse(Diffuse {
            reflectance: Spectrum::constant(0.5).unwrap(),
            checker: None,
        });
        let cases = [
            ("diffuse", diffuse, Vec3::new(0.3, 0.1, 0.95)),
            (
                "phong 20",
                phong(0.0, 1.0, 20.0),
                Vec3::new(0.5, 0.0, 0.866),
            ),
            (
                "phong 200 grazing",
                phong(0.0, 1.0, 200.0),
                Vec3::new(0.94, 0.0, 0.34),
            ),
            (
                "phong mixture",
                phong(0.5, 0.5, 8.0),
                Vec3::new(-0.3, 0.4, 0.866),
            ),
        ];
        for (name, m, wo) in cases {
            let (stat, dof, mass, above) = chi2(&m, &m, wo.normalize());
            assert!(
                stat < critical(dof),
                "{name}: χ² {stat:.1} with {dof} dof (critical {:.1})",
                critical(dof)
            );
            // Energy: the pdf integrates (above the surface) to the fraction
            // of samples that land there; 0.005 is ten standard deviations of
            // that fraction and far above the quadrature's error
            assert!(
                (mass - above).abs() < 0.005,
                "{name}: pdf mass {mass} against {above} sampled"
            );
        }
    }

    #[test]
    fn a_wrong_pdf_fails_the_test() {
        // Directions drawn from a Phong lobe of exponent 20 but predicted with
        // exponent 24 are rejected: the test can fail
        let (stat, dof, ..) = chi2(
            &phong(0.0, 1.0, 20.0),
            &phong(0.0, 1.0, 24.0),
            Vec3::new(0.5, 0.0, 0.866),
        );
        assert!(stat > critical(dof), "χ² {stat:.1} with {dof} dof");
    }
}
