//! The emitters that the path tracer's next-event estimation samples: every
//! light but the ambient ones, and the background unless it is black; and
//! the probability with which each light sampler picks each of them.
//!
//! A light's power is Φ = G ∫ S(λ) dλ ([`Light::power_factor`] G times its
//! spectrum's integral over 360–830 nm), the background's
//! π R² ∫∫ L(ω, λ) dω dλ for the scene's bounding sphere of radius R (pbrt-v4
//! §12.5, `UniformInfiniteLight::Phi`). The powers only steer the choice:
//! any choice with a non-zero probability for every emitter that gives
//! light leaves the estimate unbiased, since it is divided by that
//! probability.

use super::{Background, Light, LightSampler, SceneSphere};

/// One emitter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Emitter {
    /// The light of this index in [`super::Scene::lights`].
    Light(u32),
    /// The background.
    Background,
}

/// The emitters of a scene, derived from its lights and background when it
/// is built.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Emitters {
    /// Indices in [`super::Scene::lights`] of every light but the ambient
    /// ones.
    pub lights: Vec<u32>,
    /// Whether the background gives any light (it is not black everywhere).
    pub background: bool,
    /// Per emitter (the lights in the order of `lights`, then the
    /// background), its share of the emitted power; uniform if no emitter
    /// has a finite, positive power.
    power_pmf: Vec<f32>,
    /// The running sums of `power_pmf`, the last exactly 1.
    power_cdf: Vec<f32>,
    /// Per light of the scene, its place in `lights` (`u32::MAX` for an
    /// ambient light).
    slot: Vec<u32>,
}

impl Emitters {
    /// The emitters among `lights` and `background`, with their powers for a
    /// scene in the bounding sphere `sphere`.
    pub fn new(lights: &[Light], background: &Background, sphere: &SceneSphere) -> Emitters {
        let mut emitters = Emitters {
            background: !background.is_black(),
            slot: vec![u32::MAX; lights.len()],
            ..Emitters::default()
        };
        let mut power = Vec::new();
        for (k, light) in lights.iter().enumerate() {
            if let Some(spectrum) = light.emission_spectrum() {
                emitters.slot[k] = emitters.lights.len() as u32;
                emitters.lights.push(k as u32);
                power.push(light.power_factor(sphere) as f64 * spectrum.integral());
            }
        }
        if emitters.background {
            let r = sphere.radius as f64;
            power.push(std::f64::consts::PI * r * r * background.radiant_integral());
        }
        let power: Vec<f64> = power
            .into_iter()
            .map(|p| if p.is_finite() && p > 0.0 { p } else { 0.0 })
            .collect();
        let total: f64 = power.iter().sum();
        let n = power.len();
        emitters.power_pmf = if total.is_finite() && total > 0.0 {
            power.iter().map(|p| (p / total) as f32).collect()
        } else {
            vec![1.0 / n.max(1) as f32; n]
        };
        let mut sum = 0.0f32;
        emitters.power_cdf = emitters
            .power_pmf
            .iter()
            .map(|p| {
                sum += p;
                sum
            })
            .collect();
        if let Some(last) = emitters.power_cdf.last_mut() {
            *last = 1.0;
        }
        emitters
    }

    /// How many emitters there are.
    pub fn count(&self) -> usize {
        self.lights.len() + self.background as usize
    }

    /// The emitter that `sampler` picks from u ∈ [0, 1), and the
    /// probability it had; `None` without emitters, or for
    /// [`LightSampler::All`], which picks them all.
    pub fn choose(&self, sampler: LightSampler, u: f32) -> Option<(Emitter, f32)> {
        let n = self.count();
        if n == 0 {
            return None;
        }
        let i = match sampler {
            LightSampler::All => return None,
            LightSampler::Uniform => ((u * n as f32) as usize).min(n - 1),
            // The first emitter whose running sum passes u: one of non-zero
            // probability, since a zero one repeats the sum before it
            LightSampler::Power => self.power_cdf.partition_point(|&c| c <= u).min(n - 1),
        };
        let emitter = match self.lights.get(i) {
            Some(&k) => Emitter::Light(k),
            None => Emitter::Background,
        };
        Some((emitter, self.probability(sampler, emitter)))
    }

    /// The probability that `sampler` picks `emitter` at a vertex: 1 for
    /// [`LightSampler::All`], 0 for what is not an emitter.
    pub fn probability(&self, sampler: LightSampler, emitter: Emitter) -> f32 {
        let slot = match emitter {
            Emitter::Light(k) => self.slot.get(k as usize).copied().unwrap_or(u32::MAX),
            Emitter::Background if self.background => self.lights.len() as u32,
            Emitter::Background => u32::MAX,
        };
        if slot == u32::MAX {
            return 0.0;
        }
        match sampler {
            LightSampler::All => 1.0,
            LightSampler::Uniform => 1.0 / self.count() as f32,
            LightSampler::Power => self.power_pmf[slot as usize],
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::Spectrum;
    use glam::Vec3;

    fn sphere_light(radius: f32, radiance: f32) -> Light {
        Light::Sphere {
            center: Vec3::ZERO,
            radius,
            radiance: Spectrum::constant(radiance).unwrap(),
        }
    }

    #[test]
    fn the_power_sampler_picks_emitters_by_their_power() {
        // Two sphere lights of radiance 1, Φ = 4π r² · π · 470 nm: 1 : 4 for
        // r = 1 and 2; an ambient light is no emitter; a sky of radiance 1 in
        // a scene of radius R = 1 has Φ = π R² · 4π · 470 nm, the first
        // light's. So the shares are 1/6, 4/6 and 1/6.
        let lights = [
            sphere_light(1.0, 1.0),
            Light::Ambient {
                radiance: Spectrum::constant(1.0).unwrap(),
            },
            sphere_light(2.0, 1.0),
        ];
        let sky = Background::Constant(Spectrum::constant(1.0).unwrap());
        let sphere = SceneSphere {
            center: Vec3::ZERO,
            radius: 1.0,
        };
        let e = Emitters::new(&lights, &sky, &sphere);
        assert_eq!(e.lights, [0, 2]);
        assert_eq!(e.count(), 3);
        let p = |em| e.probability(LightSampler::Power, em);
        let (p0, p2, pb) = (
            p(Emitter::Light(0)),
            p(Emitter::Light(2)),
            p(Emitter::Background),
        );
        for (got, want) in [(p0, 1.0 / 6.0), (p2, 4.0 / 6.0), (pb, 1.0 / 6.0)] {
            assert!((got - want).abs() < 1e-5, "{got} against {want}");
        }
        assert_eq!(p(Emitter::Light(1)), 0.0);
        assert_eq!(
            e.probability(LightSampler::Uniform, Emitter::Light(2)),
            1.0 / 3.0
        );
        assert_eq!(e.probability(LightSampler::All, Emitter::Background), 1.0);
        // The choice follows the running sums, and u just below 1 still
        // picks an emitter
        assert_eq!(
            e.choose(LightSampler::Power, 0.1).unwrap().0,
            Emitter::Light(0)
        );
        assert_eq!(
            e.choose(LightSampler::Power, 0.5).unwrap().0,
            Emitter::Light(2)
        );
        let last = e.choose(LightSampler::Power, 1.0 - f32::EPSILON).unwrap();
        assert_eq!(last.0, Emitter::Background);
        assert!((last.1 - pb).abs() < 1e-7);
        assert!(e.choose(LightSampler::All, 0.5).is_none());
    }

    #[test]
    fn a_black_emitter_is_never_picked_and_no_power_falls_back_to_uniform() {
        let sphere = SceneSphere {
            center: Vec3::ZERO,
            radius: 1.0,
        };
        let black = Background::Constant(Spectrum::constant(0.0).unwrap());
        let e = Emitters::new(
            &[sphere_light(1.0, 0.0), sphere_light(1.0, 2.0)],
            &black,
            &sphere,
        );
        assert!(!e.background);
        assert_eq!(e.probability(LightSampler::Power, Emitter::Light(0)), 0.0);
        for i in 0..100 {
            let (em, p) = e.choose(LightSampler::Power, i as f32 / 100.0).unwrap();
            assert_eq!((em, p), (Emitter::Light(1), 1.0));
        }
        let e = Emitters::new(&[sphere_light(1.0, 0.0)], &black, &sphere);
        assert_eq!(e.probability(LightSampler::Power, Emitter::Light(0)), 1.0);
        let none = Emitters::new(&[], &black, &sphere);
        assert!(none.choose(LightSampler::Power, 0.5).is_none());
    }
}
