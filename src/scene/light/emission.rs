//! Photons leaving the lights: where a light emits from, in which directions,
//! and how much power it sends (pbrt-v4 §12.2–12.5, `SampleLe` and `Phi`).
//!
//! Every light's emitted spectral power is its spectrum times a geometric
//! factor G (m²·sr, sr or m² depending on the light):
//!
//! Φ(λ) = G · S(λ)  W·nm⁻¹,
//!
//! with S the `spectrum` of the scene file (intensity, irradiance or radiance,
//! see the table in [`super`]). [`Light::sample_emission`] samples a ray from
//! the light and returns its weight W = (emitted distribution)/(sampling
//! density), whose mean over the samples is G: a photon then carries
//! W · S(λ) / (the density of its wavelength) per photon traced.

use super::{smoothstep, Light};
use crate::geometry::sampling::{cone_direction, cosine_hemisphere, uniform_disc, uniform_sphere};
use crate::geometry::{Aabb, Frame};
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// A ray leaving a light.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Emission {
    /// Where the photon starts, m: on the light (or, for a directional
    /// light, on a disc outside the scene facing it).
    pub origin: Vec3,
    /// Unit direction of travel.
    pub dir: Vec3,
    /// The surface normal at `origin` for a light with a surface (sphere
    /// lights), to move the photon off it; `None` for the others.
    pub normal: Option<Vec3>,
    /// Emitted distribution over the sampling density, in the units of G
    /// (m²·sr for a sphere, sr for point and spot lights, m² for beams and
    /// directional lights); its mean is [`Light::power_factor`].
    pub weight: f32,
}

/// The sphere bounding the scene, which a directional light's photons are
/// aimed across: centre and radius, m.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SceneSphere {
    /// Centre, m.
    pub center: Vec3,
    /// Radius, m (> 0).
    pub radius: f32,
}

impl SceneSphere {
    /// The sphere around `bounds` (a unit sphere at the origin for an empty
    /// scene).
    pub fn around(bounds: &Aabb) -> SceneSphere {
        if bounds.is_empty() {
            return SceneSphere {
                center: Vec3::ZERO,
                radius: 1.0,
            };
        }
        SceneSphere {
            center: bounds.centroid(),
            radius: (0.5 * bounds.diagonal().length()).max(1e-3),
        }
    }
}

impl Light {
    /// G, the emitted power per unit of the light's spectrum: Φ(λ) = G · S(λ).
    /// Zero for ambient light, which emits no photons.
    ///
    /// - point: 4π sr;
    /// - spot: 2π [(1 − cos θ_start) + (cos θ_start − cos θ_total)/2] sr, the
    ///   solid angle of the cone with the smoothstep falloff integrated
    ///   (pbrt-v4 §12.2.1, `SpotLight::Phi`);
    /// - beam: π r² m²;
    /// - directional: π R² m² for the scene's bounding sphere of radius R
    ///   (pbrt-v4 §12.4, `DistantLight::Phi`);
    /// - sphere: 4π r² · π m²·sr (uniform radiance leaving the outside of
    ///   the sphere: its area times π sr, pbrt-v4 §12.5 `DiffuseAreaLight::Phi`).
    pub fn power_factor(&self, scene: &SceneSphere) -> f32 {
        match self {
            Light::Point { .. } => 4.0 * PI,
            Light::Spot {
                cos_total,
                cos_falloff_start,
                ..
            } => 2.0 * PI * ((1.0 - cos_falloff_start) + 0.5 * (cos_falloff_start - cos_total)),
            Light::Beam { radius, .. } => PI * radius * radius,
            Light::Directional { .. } => PI * scene.radius * scene.radius,
            Light::Sphere { radius, .. } => 4.0 * PI * radius * radius * PI,
            Light::Ambient { .. } => 0.0,
        }
    }

    /// Samples a photon's starting point and direction from the uniform
    /// numbers `u_pos` and `u_dir`; `None` for ambient light or a direction
    /// the light sends nothing in.
    pub fn sample_emission(
        &self,
        u_pos: Vec2,
        u_dir: Vec2,
        scene: &SceneSphere,
    ) -> Option<Emission> {
        match self {
            Light::Point { position, .. } => Some(Emission {
                origin: *position,
                dir: uniform_sphere(u_dir),
                normal: None,
                weight: 4.0 * PI,
            }),
            Light::Spot {
                position,
                axis,
                cos_total,
                cos_falloff_start,
                ..
            } => {
                // Uniform in the cone of half-angle θ_total, weighted by the
                // falloff: pdf = 1 / (2π (1 − cos θ_total))
                let cos_theta = 1.0 - u_dir.x * (1.0 - cos_total);
                let falloff = smoothstep(*cos_total, *cos_falloff_start, cos_theta);
                if falloff == 0.0 {
                    return None;
                }
                let local = cone_direction(cos_theta, u_dir.y);
                Some(Emission {
                    origin: *position,
                    dir: Frame::from_normal(*axis).to_world(local),
                    normal: None,
                    weight: falloff * 2.0 * PI * (1.0 - cos_total),
                })
            }
            Light::Beam {
                center,
                direction,
                radius,
                ..
            } => {
                let d = uniform_disc(u_pos) * *radius;
                let frame = Frame::from_normal(*direction);
                Some(Emission {
                    origin: *center + frame.s * d.x + frame.t * d.y,
                    dir: *direction,
                    normal: None,
                    weight: PI * radius * radius,
                })
            }
            Light::Directional { to_light, .. } => {
                // A disc of the scene's radius, outside the scene, facing it
                let d = uniform_disc(u_pos) * scene.radius;
                let frame = Frame::from_normal(*to_light);
                Some(Emission {
                    origin: scene.center + *to_light * scene.radius + frame.s * d.x + frame.t * d.y,
                    dir: -*to_light,
                    normal: None,
                    weight: PI * scene.radius * scene.radius,
                })
            }
            Light::Sphere { center, radius, .. } => {
                // A uniform point on the sphere, a cosine-weighted direction
                // about its outward normal: pdf = cos θ / (π · 4π r²)
                let n = uniform_sphere(u_pos);
                let local = cosine_hemisphere(u_dir);
                Some(Emission {
                    origin: *center + n * *radius,
                    dir: Frame::from_normal(n).to_world(local),
                    normal: Some(n),
                    weight: 4.0 * PI * radius * radius * PI,
                })
            }
            Light::Ambient { .. } => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectrum::Spectrum;

    /// The mean weight of n × n stratified emission samples.
    fn mean_weight(light: &Light, n: u32) -> f64 {
        let scene = SceneSphere {
            center: Vec3::ZERO,
            radius: 2.0,
        };
        let mut sum = 0.0;
        for i in 0..n {
            for j in 0..n {
                let u = Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
                if let Some(e) = light.sample_emission(u, Vec2::new(u.y, u.x), &scene) {
                    assert!((e.dir.length() - 1.0).abs() < 1e-5);
                    sum += e.weight as f64;
                }
            }
        }
        sum / (n * n) as f64
    }

    #[test]
    fn the_mean_emission_weight_is_the_power_factor() {
        // The spot's G is the smoothstep falloff integrated over the sphere
        // (pbrt-v4's closed form); the stratified mean of the sampled
        // weights must reproduce it, and G itself for the other lights.
        let s = || Spectrum::constant(1.0).unwrap();
        let scene = SceneSphere {
            center: Vec3::ZERO,
            radius: 2.0,
        };
        let lights = [
            Light::Point {
                position: Vec3::ZERO,
                intensity: s(),
            },
            Light::Spot {
                position: Vec3::ZERO,
                axis: Vec3::new(0.0, -1.0, 0.0),
                cos_total: 40f32.to_radians().cos(),
                cos_falloff_start: 25f32.to_radians().cos(),
                intensity: s(),
            },
            Light::Beam {
                center: Vec3::ZERO,
                direction: Vec3::X,
                radius: 0.3,
                irradiance: s(),
            },
            Light::Directional {
                to_light: Vec3::Y,
                irradiance: s(),
            },
            Light::Sphere {
                center: Vec3::ZERO,
                radius: 0.5,
                radiance: s(),
            },
        ];
        for light in &lights {
            let g = light.power_factor(&scene) as f64;
            let mean = mean_weight(light, 256);
            // 256² strata of a function with one smooth edge: 1e-3 relative.
            assert!((mean / g - 1.0).abs() < 1e-3, "{light:?}: {mean} vs {g}");
        }
        // The spot's factor between its inner and outer cones.
        let (inner, outer) = (
            2.0 * PI * (1.0 - 25f32.to_radians().cos()),
            2.0 * PI * (1.0 - 40f32.to_radians().cos()),
        );
        let spot = lights[1].power_factor(&scene);
        assert!(spot > inner && spot < outer);
    }

    #[test]
    fn beam_photons_start_on_its_disc_and_directional_ones_outside_the_scene() {
        let beam = Light::Beam {
            center: Vec3::new(1.0, 2.0, 3.0),
            direction: Vec3::new(0.0, 0.0, 1.0),
            radius: 0.25,
            irradiance: Spectrum::constant(1.0).unwrap(),
        };
        let scene = SceneSphere {
            center: Vec3::ZERO,
            radius: 3.0,
        };
        let sun = Light::Directional {
            to_light: Vec3::new(0.0, 1.0, 0.0),
            irradiance: Spectrum::constant(1.0).unwrap(),
        };
        for k in 0..100 {
            let u = Vec2::new((k as f32 * 0.618).fract(), (k as f32 * 0.377).fract());
            let e = beam.sample_emission(u, u, &scene).unwrap();
            let d = e.origin - Vec3::new(1.0, 2.0, 3.0);
            assert!(d.z.abs() < 1e-6 && d.length() <= 0.25 + 1e-6);
            assert_eq!(e.dir, Vec3::Z);
            let e = sun.sample_emission(u, u, &scene).unwrap();
            assert!((e.origin.y - 3.0).abs() < 1e-5);
            assert!(e.origin.length() <= 3.0 * 2f32.sqrt() + 1e-4);
            assert_eq!(e.dir, -Vec3::Y);
        }
    }
}
