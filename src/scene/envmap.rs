//! Environment maps: the light of a real place, as an equirectangular
//! (latitude–longitude) picture of the radiance arriving from every
//! direction.
//!
//! **Directions.** The picture is a [`LatLong`] grid, turned by the
//! scene's `rotate`: Mitsuba 3's `envmap` convention, so the same file
//! lights a scene the same way in both. Between texel centres the radiance
//! is bilinear, wrapping across the seam in u and clamped at the poles.
//!
//! **Spectra.** An RGB texel is an illuminant, as newton's RGB emission is
//! (`Spectrum::rgb_illuminant`, pbrt-v4's `RGBIlluminantSpectrum`): the
//! Jakob–Hanika sigmoid of rgb / (2 max) times 2 max times D65 (luminance 1),
//! fitted once per texel when the map is built. A spectral texel is the
//! file's radiance spectrum, linear between its wavelengths and held at the
//! end values beyond them.
//!
//! **Sampling.** Directions are drawn from the grid's piecewise-constant
//! density ([`LatLong`]), each cell weighed by the mean of the bilinear
//! radiance over it (a texel and its eight neighbours, with weights ⅛, ¾, ⅛
//! along each axis, so a cell that any light reaches by interpolation can
//! be drawn) times its solid angle: a constant map is drawn with 1/(4π)
//! everywhere. The weight of an RGB texel is its luminance Y; of a
//! spectral one its integral over 360–830 nm.

use super::latlong::LatLong;
use crate::spectrum::rgb::{RgbSigmoid, RgbToSpectrumTable};
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use glam::{Mat3, Vec2, Vec3, Vec4};

/// Luminance of linear sRGB (ITU-R BT.709 primaries, D65 white: the Y row
/// of the sRGB-to-XYZ matrix).
const LUMINANCE: [f32; 3] = [0.2126, 0.7152, 0.0722];

/// The radiance of every texel.
#[derive(Clone, Debug, PartialEq)]
enum Texels {
    /// Per texel amplitude · sigmoid(λ); times D65(λ), the common factor.
    Rgb {
        texels: Vec<(RgbSigmoid, f32)>,
        d65: Spectrum,
    },
    /// Per texel a spectrum at `lambda_nm`: `values[texel · n + k]`.
    Spectral {
        lambda_nm: Vec<f32>,
        values: Vec<f32>,
    },
}

/// An equirectangular environment map, radiance W·m⁻²·sr⁻¹·nm⁻¹.
#[derive(Clone, Debug, PartialEq)]
pub struct EnvMap {
    width: usize,
    height: usize,
    texels: Texels,
    /// Multiplier of every texel.
    scale: f32,
    /// The picture's directions and their density.
    grid: LatLong,
    /// ∫∫ L dω dλ, for the power light sampler.
    radiant_integral: f64,
}

impl EnvMap {
    /// A map of `width` × `height` linear-sRGB radiances (row-major from
    /// the top; finite and non-negative, which the caller checks) turned
    /// by `rotation` (map frame to world) and scaled by `scale`.
    pub fn from_rgb(
        width: usize,
        height: usize,
        rgb: &[[f32; 3]],
        rotation: Mat3,
        scale: f32,
    ) -> Result<Self, String> {
        let table = RgbToSpectrumTable::srgb();
        let texels: Vec<(RgbSigmoid, f32)> = rgb
            .iter()
            .map(|&c| {
                let amplitude = 2.0 * c[0].max(c[1]).max(c[2]);
                let fit = if amplitude > 0.0 {
                    c.map(|v| (v / amplitude).clamp(0.0, 1.0))
                } else {
                    [0.0; 3]
                };
                (table.lookup(fit), amplitude)
            })
            .collect();
        let weights: Vec<f64> = rgb
            .iter()
            .map(|c| (0..3).map(|i| (LUMINANCE[i] * c[i]) as f64).sum())
            .collect();
        let d65 = Spectrum::named_illuminant("D65").map_err(|e| e.to_string())?;
        // A texel of luminance Y emits Y · D65 (of luminance 1) over the band
        let per_luminance = d65.integral();
        let texels = Texels::Rgb { texels, d65 };
        Self::new(
            width,
            height,
            texels,
            &weights,
            per_luminance,
            rotation,
            scale,
        )
    }

    /// A map of `width` × `height` radiance spectra at the increasing
    /// wavelengths `lambda_nm` (`values[texel · n + k]`, row-major from the
    /// top; finite and non-negative, which the caller checks).
    pub fn from_spectra(
        width: usize,
        height: usize,
        lambda_nm: Vec<f32>,
        values: Vec<f32>,
        rotation: Mat3,
        scale: f32,
    ) -> Result<Self, String> {
        let n = lambda_nm.len();
        if n == 0 || lambda_nm.windows(2).any(|w| w[0] >= w[1]) {
            return Err("its wavelengths must be increasing".into());
        }
        if Some(values.len()) != width.checked_mul(height).and_then(|t| t.checked_mul(n)) {
            return Err("its spectra do not fill the picture".into());
        }
        let weights: Vec<f64> = values
            .chunks_exact(n)
            .map(|s| band_integral(&lambda_nm, s))
            .collect();
        let texels = Texels::Spectral { lambda_nm, values };
        Self::new(width, height, texels, &weights, 1.0, rotation, scale)
    }

    /// The map of `texels`, whose sampling weights are `weights` (one per
    /// texel) and whose radiance integrates over the band to
    /// `per_weight` · weight.
    fn new(
        width: usize,
        height: usize,
        texels: Texels,
        weights: &[f64],
        per_weight: f64,
        rotation: Mat3,
        scale: f32,
    ) -> Result<Self, String> {
        if width == 0 || height == 0 || weights.len() != width * height {
            return Err("the picture has no pixels".into());
        }
        let grid = LatLong::new(&cell_means(weights, width, height), width, height, rotation)
            .ok_or_else(|| "the picture has no pixels".to_string())?;
        let radiant_integral = grid.integral() * per_weight * scale as f64;
        Ok(Self {
            width,
            height,
            texels,
            scale,
            grid,
            radiant_integral,
        })
    }

    /// Whether no direction gives any light.
    pub fn is_black(&self) -> bool {
        self.radiant_integral.is_nan() || self.radiant_integral <= 0.0
    }

    /// ∫∫ L(ω, λ) dω dλ over the sphere and 360–830 nm (for an RGB map, the
    /// luminance's integral times D65's: exact for grey texels).
    pub fn radiant_integral(&self) -> f64 {
        self.radiant_integral
    }

    /// A spectrum that photons' wavelengths may follow: D65 for an RGB map
    /// (the factor every texel shares), the mean of the texels for a
    /// spectral one (`None` only if its spectra make no valid table).
    pub fn wavelength_guide(&self) -> Option<Spectrum> {
        match &self.texels {
            Texels::Rgb { d65, .. } => Some(d65.clone()),
            Texels::Spectral { lambda_nm, values } => {
                let n = lambda_nm.len();
                let texels = (values.len() / n).max(1) as f64;
                let mut mean = vec![0.0f64; n];
                for s in values.chunks_exact(n) {
                    mean.iter_mut()
                        .zip(s)
                        .for_each(|(m, v)| *m += *v as f64 / texels);
                }
                let mean: Vec<f32> = mean.iter().map(|&m| m as f32).collect();
                // Held beyond the ends, as the texels are
                let mut l = lambda_nm.clone();
                let mut v = mean;
                l.insert(0, crate::spectrum::LAMBDA_MIN_NM.min(l[0] - 1.0));
                v.insert(0, v[0]);
                l.push(crate::spectrum::LAMBDA_MAX_NM.max(l[l.len() - 1] + 1.0));
                v.push(v[v.len() - 1]);
                Spectrum::tabulated(l, v).ok()
            }
        }
    }

    /// The radiance arriving from `-dir` for a ray along the unit `dir`.
    pub fn eval(&self, dir: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        let (u, v) = self.grid.uv(dir);
        let x = u * self.width as f32 - 0.5;
        let y = v * self.height as f32 - 0.5;
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let w = self.width as i64;
        let (i0, i1) = ((x0 as i64).rem_euclid(w), (x0 as i64 + 1).rem_euclid(w));
        let row = |j: f32| (j.max(0.0) as usize).min(self.height - 1) * self.width;
        let (r0, r1) = (row(y0), row(y0 + 1.0));
        let corners = [
            (r0 + i0 as usize, (1.0 - fx) * (1.0 - fy)),
            (r0 + i1 as usize, fx * (1.0 - fy)),
            (r1 + i0 as usize, (1.0 - fx) * fy),
            (r1 + i1 as usize, fx * fy),
        ];
        SampledSpectrum(self.blend(&corners, wl) * self.scale)
    }

    /// Σ weight · texel at the wavelengths of `wl`.
    #[inline]
    fn blend(&self, corners: &[(usize, f32); 4], wl: &SampledWavelengths) -> Vec4 {
        let lambda = wl.lambda;
        match &self.texels {
            Texels::Rgb { texels, d65 } => {
                let sum = corners.iter().fold(Vec4::ZERO, |acc, &(t, w)| {
                    let (sigmoid, amplitude) = &texels[t];
                    acc + sigmoid.eval4(lambda) * (amplitude * w)
                });
                sum * d65.sample(wl).0
            }
            Texels::Spectral { lambda_nm, values } => {
                let n = lambda_nm.len();
                let mut out = [0.0f32; 4];
                for (o, l) in out.iter_mut().zip(lambda.to_array()) {
                    let (k, f) = bracket(lambda_nm, l);
                    let k1 = (k + 1).min(n - 1);
                    *o = corners.iter().fold(0.0, |acc, &(t, w)| {
                        let s = &values[t * n..t * n + n];
                        acc + w * (s[k] * (1.0 - f) + s[k1] * f)
                    });
                }
                Vec4::from_array(out)
            }
        }
    }

    /// A direction towards the map from `u` ∈ [0, 1)², and its solid-angle
    /// density, sr⁻¹ ([`EnvMap::pdf`]).
    pub fn sample(&self, u: Vec2) -> (Vec3, f32) {
        self.grid.sample(u)
    }

    /// The density with which [`EnvMap::sample`] draws the unit `dir`, sr⁻¹.
    pub fn pdf(&self, dir: Vec3) -> f32 {
        self.grid.pdf(dir)
    }
}

/// Each cell's mean of the bilinear interpolation of the texels' `weights`
/// (⅛, ¾, ⅛ of the texel before, itself and the one after, along each axis;
/// wrapping in u, clamped in v).
fn cell_means(weights: &[f64], width: usize, height: usize) -> Vec<f64> {
    const K: [f64; 3] = [0.125, 0.75, 0.125];
    let along_rows: Vec<f64> = (0..width * height)
        .map(|t| {
            let (i, j) = (t % width, t / width);
            (0..3)
                .map(|k| K[k] * weights[j * width + (i + width + k - 1) % width])
                .sum()
        })
        .collect();
    (0..width * height)
        .map(|t| {
            let (i, j) = (t % width, t / width);
            let mean: f64 = (0..3)
                .map(|k| {
                    let jj = (j + k).saturating_sub(1).min(height - 1);
                    K[k] * along_rows[jj * width + i]
                })
                .sum();
            mean
        })
        .collect()
}

/// The index k and fraction f with λ between `lambda_nm[k]` and the next
/// (f = 0 below the first, 1 past the last: the end values held).
#[inline]
fn bracket(lambda_nm: &[f32], l: f32) -> (usize, f32) {
    let n = lambda_nm.len();
    let k = lambda_nm
        .partition_point(|&x| x <= l)
        .clamp(1, n.max(2) - 1)
        - 1;
    if n == 1 {
        return (0, 0.0);
    }
    let (a, b) = (lambda_nm[k], lambda_nm[k + 1]);
    (k, ((l - a) / (b - a)).clamp(0.0, 1.0))
}

/// ∫ s(λ) dλ over 360–830 nm, s linear between the samples at `lambda_nm`
/// and held beyond them: the trapezoid rule on a 1 nm grid.
fn band_integral(lambda_nm: &[f32], s: &[f32]) -> f64 {
    (0..470)
        .map(|i| {
            let l = 360.5 + i as f32;
            let (k, f) = bracket(lambda_nm, l);
            let k1 = (k + 1).min(s.len() - 1);
            (s[k] * (1.0 - f) + s[k1] * f) as f64
        })
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::chi2::{critical, directions_chi2};
    use crate::scene::background::UNIFORM_SPHERE_PDF;
    use glam::DVec3;
    use rand::Rng;
    use std::f64::consts::PI;

    fn wl() -> SampledWavelengths {
        SampledWavelengths {
            lambda: Vec4::new(450.0, 520.0, 600.0, 680.0),
            pdf: Vec4::ONE,
        }
    }

    fn direction(theta: f64, phi: f64) -> Vec3 {
        let (s, c) = theta.sin_cos();
        DVec3::new(s * phi.sin(), c, -s * phi.cos()).as_vec3()
    }

    #[test]
    fn a_constant_map_is_the_constant_background() {
        // White texels of rgb (2, 2, 2) are 2 · D65 (luminance 1): the
        // constant background of that spectrum, in every direction, with
        // the uniform density 1/(4π) and ∫∫ L = 4π · 2 ∫ D65. The sigmoid
        // of a grey is exact, so only f32 rounding remains (1e-5)
        let d65 = Spectrum::named_illuminant("D65").unwrap();
        let map = EnvMap::from_rgb(8, 4, &[[2.0; 3]; 32], Mat3::IDENTITY, 1.0).unwrap();
        for k in 0..200 {
            let d = direction(PI * (k as f64 + 0.5) / 200.0, 0.37 * k as f64);
            let got = map.eval(d, &wl()).0;
            let want = d65.sample(&wl()).0 * 2.0;
            assert!(((got - want) / want).abs().max_element() < 1e-5, "{d}");
            let p = map.pdf(d);
            assert!((p / UNIFORM_SPHERE_PDF - 1.0).abs() < 1e-5, "{d}: {p}");
        }
        let want = 4.0 * PI * 2.0 * d65.integral();
        assert!((map.radiant_integral() / want - 1.0).abs() < 1e-9);
        let (d, p) = map.sample(Vec2::new(0.3, 0.8));
        assert!((p / UNIFORM_SPHERE_PDF - 1.0).abs() < 1e-5 && (d.length() - 1.0).abs() < 1e-6);
    }

    #[test]
    fn the_picture_is_laid_out_as_mitsubas_envmap() {
        // A 4 × 2 map, one bright texel per quadrant of azimuth in the
        // upper row: its centre, u = (i + ½)/4, looks along φ = 2π u
        // (u = 1/8: between −z and +x); the lower row is dark
        let mut rgb = vec![[0.0; 3]; 8];
        for (i, c) in rgb.iter_mut().take(4).enumerate() {
            *c = [i as f32 + 1.0; 3];
        }
        let map = EnvMap::from_rgb(4, 2, &rgb, Mat3::IDENTITY, 1.0).unwrap();
        let d65 = Spectrum::named_illuminant("D65").unwrap().sample(&wl()).0;
        let lum = |d: Vec3| map.eval(d, &wl()).0 / d65;
        for i in 0..4 {
            let d = direction(PI / 4.0, 2.0 * PI * (i as f64 + 0.5) / 4.0);
            let want = Vec4::splat(i as f32 + 1.0);
            assert!(
                (lum(d) - want).abs().max_element() < 1e-4,
                "{i}: {}",
                lum(d)
            );
        }
        // Straight down, the dark row
        assert_eq!(lum(Vec3::NEG_Y), Vec4::ZERO);
        // A quarter turn about +y takes the map's −z to the world's −x
        let turned = Mat3::from_axis_angle(Vec3::Y, std::f32::consts::FRAC_PI_2);
        let map2 = EnvMap::from_rgb(4, 2, &rgb, turned, 1.0).unwrap();
        let a = map.eval(direction(PI / 4.0, 0.3), &wl()).0;
        let world = turned * direction(PI / 4.0, 0.3);
        let b = map2.eval(world, &wl()).0;
        assert!((a - b).abs().max_element() < 1e-4 * a.max_element());
    }

    /// A map with a bright patch, a dim gradient and black texels, turned.
    fn lumpy() -> EnvMap {
        let (w, h) = (32, 16);
        let rgb: Vec<[f32; 3]> = (0..w * h)
            .map(|t| {
                let (i, j) = (t % w, t / w);
                if (5..8).contains(&i) && (3..5).contains(&j) {
                    [40.0, 30.0, 10.0]
                } else if j > 12 {
                    [0.0; 3]
                } else {
                    [0.1 * i as f32 / w as f32, 0.2, 0.3 * j as f32 / h as f32]
                }
            })
            .collect();
        let r = Mat3::from_axis_angle(Vec3::new(1.0, 2.0, 0.5).normalize(), 0.7);
        EnvMap::from_rgb(w, h, &rgb, r, 1.0).unwrap()
    }

    #[test]
    fn sampled_directions_follow_the_pdf_chi_square() {
        // Pearson's test over (cos θ, φ) bins of the world (not the map's
        // cells, the map being turned), at the 10⁻⁴ level; the pdf
        // integrates to 1 over the sphere (3e-3: the bins' quadrature
        // against the cells' edges); each sample's density is the pdf's
        let map = lumpy();
        let draw = |rng: &mut rand_pcg::Pcg32| {
            let (d, p) = map.sample(Vec2::new(rng.gen(), rng.gen()));
            let q = map.pdf(d);
            assert!((p - q).abs() <= 1e-3 * q, "{d}: {p} vs {q}");
            Some(d)
        };
        let t = directions_chi2(300_000, draw, |d| map.pdf(d) as f64);
        assert!(t.stat < critical(t.dof), "χ² {:.1}, {} dof", t.stat, t.dof);
        assert!((t.mass - 1.0).abs() < 3e-3, "mass {}", t.mass);
    }

    #[test]
    fn the_chi_square_test_sees_a_wrong_density() {
        // The same map's density without the sin θ of the cells (as if v
        // were drawn uniformly and the density taken per unit area of the
        // picture) must fail: the test has the power to find it
        let map = lumpy();
        let draw = |rng: &mut rand_pcg::Pcg32| Some(map.sample(Vec2::new(rng.gen(), rng.gen())).0);
        let wrong = |d: Vec3| {
            // The cell's density spread as if uniform in v, not cos θ
            let (_, v) = map.grid.uv(d);
            let h = map.height as f64;
            let j = ((v as f64 * h) as usize).min(map.height - 1) as f64;
            let dcos = (PI * j / h).cos() - (PI * (j + 1.0) / h).cos();
            let sin = (PI * v as f64).sin().max(1e-9);
            map.pdf(d) as f64 * dcos * h / (PI * sin)
        };
        let t = directions_chi2(300_000, draw, wrong);
        assert!(t.stat > critical(t.dof), "χ² {:.1}, {} dof", t.stat, t.dof);
    }

    #[test]
    fn every_direction_that_gives_light_can_be_drawn() {
        // Where the bilinear radiance is positive the density is too (the
        // cells' weights reach a texel's neighbours), and dark directions
        // far from any light have none
        let map = lumpy();
        let mut rng = rand::thread_rng();
        for _ in 0..20_000 {
            let d = direction(rng.gen::<f64>() * PI, rng.gen::<f64>() * 2.0 * PI);
            if map.eval(d, &wl()).0.max_element() > 0.0 {
                assert!(map.pdf(d) > 0.0, "{d}");
            }
        }
        let down = map.grid.cell_centre(7, 15);
        assert_eq!(map.pdf(down), 0.0);
    }

    #[test]
    fn spectral_texels_interpolate_in_wavelength_and_hold_their_ends() {
        // Two wavelengths, 500 and 600 nm, values 1 and 3: 2 at 550, the
        // end values outside, the same everywhere on a 2 × 1 map; ∫ over
        // 360–830 nm: 140 · 1 + 100 · 2 + 230 · 3 = 1030 per sr
        let values = vec![1.0, 3.0, 1.0, 3.0];
        let map =
            EnvMap::from_spectra(2, 1, vec![500.0, 600.0], values, Mat3::IDENTITY, 2.0).unwrap();
        let wl = SampledWavelengths {
            lambda: Vec4::new(450.0, 550.0, 575.0, 700.0),
            pdf: Vec4::ONE,
        };
        let got = map.eval(Vec3::new(0.3, 0.5, 0.8).normalize(), &wl).0;
        assert!((got - Vec4::new(2.0, 4.0, 5.0, 6.0)).abs().max_element() < 1e-5);
        assert!((map.radiant_integral() / (4.0 * PI * 2.0 * 1030.0) - 1.0).abs() < 1e-6);
        assert!(
            EnvMap::from_spectra(2, 1, vec![600.0, 500.0], vec![0.0; 4], Mat3::IDENTITY, 1.0)
                .is_err()
        );
        assert!(
            EnvMap::from_spectra(2, 1, vec![500.0], vec![0.0; 3], Mat3::IDENTITY, 1.0).is_err()
        );
    }

    #[test]
    fn a_black_map_is_black() {
        let map = EnvMap::from_rgb(4, 2, &[[0.0; 3]; 8], Mat3::IDENTITY, 1.0).unwrap();
        assert!(map.is_black());
        let scaled = EnvMap::from_rgb(4, 2, &[[1.0; 3]; 8], Mat3::IDENTITY, 0.0).unwrap();
        assert!(scaled.is_black());
    }
}
