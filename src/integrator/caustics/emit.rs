//! Where photons come from: a light chosen in proportion to its power, a
//! wavelength from that light's spectrum, and a ray from
//! [`Light::sample_emission`]; or a background that is a light of its own
//! (an environment map, the sky model), a light at infinity whose photons
//! come from its importance-sampled directions (the classic backgrounds
//! emit none: they light nothing in the ray tree).

use super::super::media::{media_at, MediumStack};
use crate::geometry::sampling::uniform_disc;
use crate::geometry::Frame;
use crate::scene::{Background, Emission, Light, Scene, SceneSphere};
use crate::spectrum::{SampledWavelengths, Spectrum, LAMBDA_MAX_NM, LAMBDA_MIN_NM};
use glam::{Vec2, Vec3, Vec4};
use std::f32::consts::PI;

/// Number of 1 nm intervals of the wavelength tables, 360–830 nm.
const BINS: usize = (LAMBDA_MAX_NM - LAMBDA_MIN_NM) as usize;

/// Samples wavelengths in proportion to a spectrum: piecewise constant on
/// 1 nm intervals, each interval's value the spectrum at its centre.
#[derive(Clone, Debug)]
struct WavelengthTable {
    /// cdf[i] = Σ_{j<i} value_j / Σ value; BINS + 1 entries, the last 1.
    cdf: Vec<f32>,
    /// Σ value_j · 1 nm: the spectrum's integral over 360–830 nm.
    integral: f64,
}

impl WavelengthTable {
    fn new(s: &Spectrum) -> WavelengthTable {
        let values: Vec<f64> = (0..BINS)
            .map(|i| (s.eval(LAMBDA_MIN_NM + i as f32 + 0.5) as f64).max(0.0))
            .collect();
        let integral: f64 = values.iter().sum();
        let mut cdf = Vec::with_capacity(BINS + 1);
        let mut acc = 0.0;
        cdf.push(0.0);
        for v in &values {
            acc += v;
            cdf.push(if integral > 0.0 {
                (acc / integral) as f32
            } else {
                0.0
            });
        }
        cdf[BINS] = 1.0;
        WavelengthTable { cdf, integral }
    }

    /// A wavelength (nm) and its density (nm⁻¹) from u ∈ [0, 1).
    fn sample(&self, u: f32) -> (f32, f32) {
        // The interval whose cdf range holds u (zero-width intervals are
        // never chosen)
        let i = self.cdf.partition_point(|&c| c <= u).clamp(1, BINS) - 1;
        let (c0, c1) = (self.cdf[i], self.cdf[i + 1]);
        let width = c1 - c0;
        let f = if width > 0.0 {
            ((u - c0) / width).clamp(0.0, 1.0)
        } else {
            0.5
        };
        (LAMBDA_MIN_NM + i as f32 + f, width)
    }
}

/// What a photon leaves from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Source {
    /// The light of this index in the scene.
    Light(u32),
    /// The background.
    Background,
}

/// One light that emits photons.
#[derive(Clone, Debug)]
struct Emitter {
    source: Source,
    wavelengths: WavelengthTable,
    /// The media its photons start in.
    media: MediumStack,
}

/// The scene's photon-emitting lights and how to choose among them.
#[derive(Clone, Debug)]
pub struct PhotonSource {
    emitters: Vec<Emitter>,
    /// cdf over `emitters` by power; `cdf.len() == emitters.len() + 1`.
    cdf: Vec<f64>,
    /// Total emitted power over 360–830 nm, W.
    power: f64,
    scene: SceneSphere,
}

/// A photon as it leaves its light.
#[derive(Clone, Copy, Debug)]
pub struct Launch {
    /// Starting point, m.
    pub origin: Vec3,
    /// Unit direction.
    pub dir: Vec3,
    /// The light's surface normal at `origin`, if it has a surface.
    pub normal: Option<Vec3>,
    /// The wavelength, nm.
    pub lambda_nm: f32,
    /// Power, W, for one photon of a pass of one photon (divide by the
    /// photons per pass).
    pub power: f32,
    /// The media it starts in.
    pub media: MediumStack,
}

impl PhotonSource {
    /// The emitters of `scene`: every light but ambient ones, with a
    /// non-zero power.
    pub fn new(scene: &Scene) -> PhotonSource {
        let sphere = SceneSphere::around(&scene.accel.bounds());
        let mut emitters = Vec::new();
        let mut cdf = vec![0.0];
        let mut power = 0.0;
        for (i, light) in scene.lights.iter().enumerate() {
            let Some(spectrum) = light.emission_spectrum() else {
                continue;
            };
            let g = light.power_factor(&sphere);
            let wavelengths = WavelengthTable::new(spectrum);
            let p = g as f64 * wavelengths.integral;
            if p.is_nan() || p <= 0.0 {
                continue;
            }
            // Photons start where the light is; a directional light's start
            // outside the scene, and a sphere light's just outside itself
            let media = match light {
                Light::Point { position, .. } | Light::Spot { position, .. } => {
                    media_at(scene, *position)
                }
                Light::Beam { center, .. } => media_at(scene, *center),
                _ => MediumStack::EMPTY,
            };
            power += p;
            cdf.push(power);
            emitters.push(Emitter {
                source: Source::Light(i as u32),
                wavelengths,
                media,
            });
        }
        if let Some(guide) = scene.background.photon_wavelengths() {
            // Φ = π R² ∫∫ L dω dλ, as for the light sampler (pbrt-v4 §12.5)
            let p = std::f64::consts::PI
                * (sphere.radius as f64).powi(2)
                * scene.background.radiant_integral();
            if p > 0.0 && p.is_finite() {
                power += p;
                cdf.push(power);
                emitters.push(Emitter {
                    source: Source::Background,
                    wavelengths: WavelengthTable::new(&guide),
                    media: MediumStack::EMPTY,
                });
            }
        }
        for c in &mut cdf {
            *c /= power.max(f64::MIN_POSITIVE);
        }
        PhotonSource {
            emitters,
            cdf,
            power,
            scene: sphere,
        }
    }

    /// The total power of the lights, W (over 360–830 nm).
    pub fn power(&self) -> f64 {
        self.power
    }

    /// True when no light emits photons.
    pub fn is_empty(&self) -> bool {
        self.emitters.is_empty()
    }

    /// A photon from the uniform numbers `u_light`, `u_lambda`, `u_pos` and
    /// `u_dir`: its power is the light's emitted distribution over the
    /// density of the light choice, the wavelength and the ray, so that the
    /// mean over photons of power × (any function of the photon) is the
    /// emitted power's integral of that function.
    pub fn sample(
        &self,
        scene: &Scene,
        u_light: f32,
        u_lambda: f32,
        u_pos: Vec2,
        u_dir: Vec2,
    ) -> Option<Launch> {
        let k = self
            .cdf
            .partition_point(|&c| c <= u_light as f64)
            .clamp(1, self.emitters.len())
            - 1;
        let e = &self.emitters[k];
        let p_light = self.cdf[k + 1] - self.cdf[k];
        let (lambda_nm, p_lambda) = e.wavelengths.sample(u_lambda);
        // The ray and the emitted radiance (or intensity) at λ
        let (em, s) = match e.source {
            Source::Light(i) => {
                let light = &scene.lights[i as usize];
                let s = light.emission_spectrum()?.eval(lambda_nm);
                (light.sample_emission(u_pos, u_dir, &self.scene)?, s)
            }
            Source::Background => {
                from_background(&scene.background, lambda_nm, u_pos, u_dir, &self.scene)?
            }
        };
        let power = em.weight as f64 * s as f64 / (p_lambda as f64 * p_light);
        if !(power > 0.0 && power.is_finite()) {
            return None;
        }
        Some(Launch {
            origin: em.origin,
            dir: em.dir,
            normal: em.normal,
            lambda_nm,
            power: power as f32,
            media: e.media,
        })
    }
}

/// A photon of wavelength `lambda_nm` from the background: a direction ω
/// towards it drawn by its importance sampling, a start on the disc of the scene's
/// radius R facing it outside the scene (as a directional light's), the
/// weight π R² / p(ω) and the radiance L(ω, λ).
fn from_background(
    background: &Background,
    lambda_nm: f32,
    u_pos: Vec2,
    u_dir: Vec2,
    scene: &SceneSphere,
) -> Option<(Emission, f32)> {
    let (to_map, pdf) = background.sample_direction(u_dir);
    if pdf <= 0.0 {
        return None;
    }
    let wl = SampledWavelengths {
        lambda: Vec4::splat(lambda_nm),
        pdf: Vec4::ONE,
    };
    let radiance = background.eval(to_map, &wl).0.x;
    let d = uniform_disc(u_pos) * scene.radius;
    let frame = Frame::from_normal(to_map);
    let em = Emission {
        origin: scene.center + to_map * scene.radius + frame.s * d.x + frame.t * d.y,
        dir: -to_map,
        normal: None,
        weight: PI * scene.radius * scene.radius / pdf,
    };
    Some((em, radiance))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wavelengths_follow_the_spectrum() {
        // A spectrum that is zero below 500 nm and rises linearly after:
        // no sample below 500 nm, and the samples' mean matches the
        // spectrum's mean wavelength over 500–830 nm, (2/3)·330 + 500 nm
        let s = Spectrum::tabulated(vec![360.0, 500.0, 830.0], vec![0.0, 0.0, 1.0]).unwrap();
        let t = WavelengthTable::new(&s);
        let n = 10_000;
        let mut mean = 0.0;
        for i in 0..n {
            let (l, pdf) = t.sample((i as f32 + 0.5) / n as f32);
            assert!(l >= 500.0, "{l}");
            assert!(pdf > 0.0);
            mean += l as f64 / n as f64;
        }
        let expected = 500.0 + 2.0 / 3.0 * 330.0;
        // Piecewise-constant 1 nm bins shift the mean by under 0.1 nm.
        assert!((mean - expected).abs() < 0.2, "{mean} vs {expected}");
        assert!((t.integral - 165.0).abs() < 0.01, "{}", t.integral);
    }
}
