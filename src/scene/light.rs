//! Lights: point, spot, directional (sun), collimated beam, spherical area and
//! ambient. All spectral.
//!
//! | type          | `spectrum` means                   | unit             |
//! |---------------|------------------------------------|------------------|
//! | `point`       | radiant intensity I(λ)             | W·sr⁻¹·nm⁻¹      |
//! | `spot`        | radiant intensity I(λ) on its axis | W·sr⁻¹·nm⁻¹      |
//! | `directional` | irradiance E(λ) facing the light   | W·m⁻²·nm⁻¹       |
//! | `beam`        | irradiance E(λ) across the beam    | W·m⁻²·nm⁻¹       |
//! | `sphere`      | emitted radiance L(λ) (both sides) | W·m⁻²·sr⁻¹·nm⁻¹  |
//! | `ambient`     | ambient radiance L_a(λ)            | W·m⁻²·sr⁻¹·nm⁻¹  |
//!
//! [`Light::sample_li`] gives, for a shading point, a direction towards the light,
//! the distance a shadow ray must cover, and the incident radiance already divided
//! by the sampling density, so that the reflected radiance is
//! f_r · `li` · |cos θi| whatever the light (pbrt-v4 §12.2–12.3).

mod emission;

pub use emission::{Emission, SceneSphere};

use crate::geometry::Frame;
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use glam::{Vec2, Vec3};
use std::f32::consts::PI;

/// A light source.
#[derive(Clone, Debug, PartialEq)]
pub enum Light {
    /// An isotropic point light.
    Point {
        /// Position, m.
        position: Vec3,
        /// Radiant intensity I(λ), W·sr⁻¹·nm⁻¹.
        intensity: Spectrum,
    },
    /// A point light that shines into a cone (pbrt-v4 §12.2.1, `SpotLight`):
    /// I(θ) = I · smoothstep(cos θ_total, cos θ_start, cos θ) for the angle θ
    /// from the axis, full inside θ_start = θ_total − falloff, zero outside the
    /// half-angle θ_total, with the smooth Hermite step between.
    Spot {
        /// Position, m.
        position: Vec3,
        /// Unit axis, the direction the light shines in.
        axis: Vec3,
        /// cos θ_total: outside this cone the light sends nothing.
        cos_total: f32,
        /// cos θ_start: inside this cone the light has its full intensity.
        cos_falloff_start: f32,
        /// Radiant intensity I(λ) on the axis, W·sr⁻¹·nm⁻¹.
        intensity: Spectrum,
    },
    /// A collimated beam: a disc of radius `radius` that sends irradiance
    /// E(λ) along `direction` only, lighting the cylinder in front of it (a
    /// laser or a slit-collimated sunbeam).
    Beam {
        /// Centre of the emitting disc, m.
        center: Vec3,
        /// Unit direction the beam travels in (the disc's normal).
        direction: Vec3,
        /// Radius of the disc and of the beam, m.
        radius: f32,
        /// Irradiance E(λ) on a surface facing the beam, W·m⁻²·nm⁻¹.
        irradiance: Spectrum,
    },
    /// A light at infinity (the sun).
    Directional {
        /// Unit direction towards the light (the opposite of the travel direction).
        to_light: Vec3,
        /// Irradiance E(λ) on a surface facing the light, W·m⁻²·nm⁻¹.
        irradiance: Spectrum,
    },
    /// A sphere that emits radiance L(λ) from its surface; it is also an object
    /// that camera and shadow rays hit.
    Sphere {
        /// Centre, m.
        center: Vec3,
        /// Radius, m.
        radius: f32,
        /// Radiance L(λ), W·m⁻²·sr⁻¹·nm⁻¹.
        radiance: Spectrum,
    },
    /// Ambient radiance L_a(λ) for the Phong/Whitted ambient term (not sampled).
    Ambient {
        /// Radiance, W·m⁻²·sr⁻¹·nm⁻¹.
        radiance: Spectrum,
    },
}

/// A sampled connection from a shading point to a light.
#[derive(Clone, Copy, Debug)]
pub struct LightSample {
    /// Unit direction from the shading point towards the light.
    pub wi: Vec3,
    /// Distance to the sampled point on the light, m (∞ for a directional light).
    pub distance: f32,
    /// Incident radiance divided by the sampling pdf (for delta lights, the
    /// irradiance at normal incidence): multiply by f_r |cos θi|.
    pub li: SampledSpectrum,
    /// The solid-angle density `wi` was drawn with, for multiple importance
    /// sampling; `None` for a delta light (point, spot, beam, directional),
    /// which no other strategy can find.
    pub pdf: Option<f32>,
}

impl Light {
    /// True for the ambient pseudo-light, which casts no shadow rays.
    pub fn is_ambient(&self) -> bool {
        matches!(self, Light::Ambient { .. })
    }

    /// Samples the light as seen from point `p` with the uniform numbers `u`.
    /// `None` if the light sends nothing towards `p` (e.g. `p` inside a sphere
    /// light, or an ambient light).
    pub fn sample_li(&self, p: Vec3, u: Vec2, wl: &SampledWavelengths) -> Option<LightSample> {
        match self {
            Light::Point {
                position,
                intensity,
            } => {
                // E = I / r² (inverse-square law).
                let (wi, r, r2) = toward(*position, p)?;
                Some(LightSample {
                    wi,
                    distance: r,
                    li: intensity.sample(wl) / r2,
                    pdf: None,
                })
            }
            Light::Spot {
                position,
                axis,
                cos_total,
                cos_falloff_start,
                intensity,
            } => {
                let (wi, r, r2) = toward(*position, p)?;
                // The angle from the axis of the light's ray towards p
                let falloff = smoothstep(*cos_total, *cos_falloff_start, -wi.dot(*axis));
                if falloff == 0.0 {
                    return None;
                }
                Some(LightSample {
                    wi,
                    distance: r,
                    li: intensity.sample(wl) * (falloff / r2),
                    pdf: None,
                })
            }
            Light::Beam {
                center,
                direction,
                radius,
                irradiance,
            } => {
                // Inside the beam: in front of the disc and within its radius
                // of the axis; the shadow ray runs back to the disc
                let v = p - *center;
                let along = v.dot(*direction);
                if along <= 0.0 || (v - along * *direction).length_squared() > radius * radius {
                    return None;
                }
                Some(LightSample {
                    wi: -*direction,
                    distance: along,
                    li: irradiance.sample(wl),
                    pdf: None,
                })
            }
            Light::Directional {
                to_light,
                irradiance,
            } => Some(LightSample {
                wi: *to_light,
                distance: f32::INFINITY,
                li: irradiance.sample(wl),
                pdf: None,
            }),
            Light::Sphere {
                center,
                radius,
                radiance,
            } => {
                sample_sphere_cone(*center, *radius, p, u).map(|(wi, distance, pdf)| LightSample {
                    wi,
                    distance,
                    li: radiance.sample(wl) / pdf,
                    pdf: Some(pdf),
                })
            }
            Light::Ambient { .. } => None,
        }
    }

    /// The light's spectrum S(λ) (intensity, irradiance or radiance, see the
    /// table above); `None` for ambient light, which is not a source of
    /// photons.
    pub fn emission_spectrum(&self) -> Option<&Spectrum> {
        match self {
            Light::Point { intensity, .. } | Light::Spot { intensity, .. } => Some(intensity),
            Light::Beam { irradiance, .. } | Light::Directional { irradiance, .. } => {
                Some(irradiance)
            }
            Light::Sphere { radiance, .. } => Some(radiance),
            Light::Ambient { .. } => None,
        }
    }

    /// The solid-angle density with which [`Light::sample_li`] from `p` draws
    /// a direction that hits the light: for a sphere light seen from outside,
    /// 1/(2π(1 − cos θ_max)) over the cone it subtends; `None` for the others.
    pub fn pdf_li(&self, p: Vec3) -> Option<f32> {
        match self {
            Light::Sphere { center, radius, .. } => {
                let dc2 = (*center - p).length_squared();
                if dc2 <= radius * radius {
                    return None;
                }
                let sin2 = radius * radius / dc2;
                let cos_max = (1.0 - sin2).max(0.0).sqrt();
                Some(1.0 / (2.0 * PI * (sin2 / (1.0 + cos_max))))
            }
            _ => None,
        }
    }

    /// Radiance emitted towards a camera or reflected ray that hits the light's
    /// surface (sphere lights only).
    pub fn emitted(&self, wl: &SampledWavelengths) -> SampledSpectrum {
        match self {
            Light::Sphere { radiance, .. } => radiance.sample(wl),
            _ => SampledSpectrum::ZERO,
        }
    }
}

/// The unit direction from `p` to a point light at `position`, the distance
/// and its square; `None` at the light itself.
#[inline]
fn toward(position: Vec3, p: Vec3) -> Option<(Vec3, f32, f32)> {
    let d = position - p;
    let r2 = d.length_squared();
    if r2 == 0.0 {
        return None;
    }
    let r = r2.sqrt();
    Some((d / r, r, r2))
}

/// The smooth Hermite step from 0 at `x = lo` to 1 at `x = hi` (clamped
/// outside); a step function at `lo` when `lo == hi`.
#[inline]
fn smoothstep(lo: f32, hi: f32, x: f32) -> f32 {
    if lo == hi {
        return if x >= lo { 1.0 } else { 0.0 };
    }
    let t = ((x - lo) / (hi - lo)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Samples a direction uniformly inside the cone that a sphere (centre `c`,
/// radius `r`) subtends from `p` (pbrt-v4 §6.2.4, "Sampling the sphere"):
/// pdf = 1 / (2π (1 − cos θ_max)) per steradian, sin θ_max = r / |c − p|.
///
/// Returns the direction, the distance to the sphere's surface along it, and the
/// pdf; `None` if `p` is inside the sphere.
fn sample_sphere_cone(c: Vec3, r: f32, p: Vec3, u: Vec2) -> Option<(Vec3, f32, f32)> {
    let to_c = c - p;
    let dc2 = to_c.length_squared();
    if dc2 <= r * r {
        return None;
    }
    let dc = dc2.sqrt();
    let sin2_theta_max = r * r / dc2;
    let cos_theta_max = (1.0 - sin2_theta_max).max(0.0).sqrt();
    let one_minus_cos_max = sin2_theta_max / (1.0 + cos_theta_max);
    // Sample cos θ uniformly in [cos θ_max, 1] (written to keep precision for
    // small cones: 1 − cos θ = u (1 − cos θ_max)).
    let one_minus_cos = u.x * one_minus_cos_max;
    let cos_theta = 1.0 - one_minus_cos;
    let sin_theta = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    let frame = Frame::from_normal(to_c / dc);
    let wi = frame.to_world(Vec3::new(
        sin_theta * phi.cos(),
        sin_theta * phi.sin(),
        cos_theta,
    ));
    // Distance to the near intersection with the sphere along wi.
    let b = dc * cos_theta;
    let disc = (r * r - dc2 * sin_theta * sin_theta).max(0.0);
    let distance = b - disc.sqrt();
    let pdf = 1.0 / (2.0 * PI * one_minus_cos_max);
    Some((wi, distance, pdf))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sphere_light_irradiance_matches_the_analytic_value() {
        // A sphere of radiance L seen from distance d, on the axis of a surface
        // facing it: E = π L (r/d)² (pbrt-v4 §4.3, a uniform disc/sphere source).
        let (c, r, d) = (Vec3::new(0.0, 0.0, 4.0), 1.0, 4.0);
        let light = Light::Sphere {
            center: c,
            radius: r,
            radiance: Spectrum::constant(2.0).unwrap(),
        };
        let wl = SampledWavelengths::sample_visible(0.5);
        let n = 64;
        let mut e = 0.0;
        for i in 0..n {
            for j in 0..n {
                let u = Vec2::new((i as f32 + 0.5) / n as f32, (j as f32 + 0.5) / n as f32);
                let s = light.sample_li(Vec3::ZERO, u, &wl).unwrap();
                e += s.li.0.x * s.wi.z;
                // Every sampled point lies on the sphere.
                let q = s.wi * s.distance;
                assert!(((q - c).length() - r).abs() < 1e-4);
            }
        }
        e /= (n * n) as f32;
        let expected = PI * 2.0 * (r / d) * (r / d);
        // Stratified 64×64 quadrature of a smooth integrand: 1e-3 relative.
        assert!((e / expected - 1.0).abs() < 1e-3, "{e} vs {expected}");
    }

    #[test]
    fn spot_light_is_full_inside_its_cone_smooth_at_the_edge_and_dark_outside() {
        // A spot at the origin shining down −y, half-angle 30°, falloff 10°:
        // full intensity within 20° of the axis, I·smoothstep between 20° and
        // 30° (pbrt-v4 §12.2.1), nothing beyond; inverse-square with distance
        let light = Light::Spot {
            position: Vec3::ZERO,
            axis: -Vec3::Y,
            cos_total: 30f32.to_radians().cos(),
            cos_falloff_start: 20f32.to_radians().cos(),
            intensity: Spectrum::constant(8.0).unwrap(),
        };
        let wl = SampledWavelengths::sample_visible(0.3);
        let at = |deg: f32, r: f32| {
            let t = deg.to_radians();
            light
                .sample_li(Vec3::new(t.sin(), -t.cos(), 0.0) * r, Vec2::ZERO, &wl)
                .map(|s| s.li.0.x)
        };
        assert!((at(0.0, 2.0).unwrap() - 2.0).abs() < 1e-6);
        assert!((at(15.0, 1.0).unwrap() - 8.0).abs() < 1e-5);
        assert_eq!(at(31.0, 1.0), None);
        // Halfway through the falloff in cos θ the smoothstep is ½
        let mid = 0.5 * (30f32.to_radians().cos() + 20f32.to_radians().cos());
        let s = light
            .sample_li(
                Vec3::new((1.0 - mid * mid).sqrt(), -mid, 0.0),
                Vec2::ZERO,
                &wl,
            )
            .unwrap();
        assert!((s.li.0.x - 4.0).abs() < 1e-4, "{}", s.li.0.x);
        // Monotonic through the edge
        let edge: Vec<f32> = (20..=30)
            .map(|d| at(d as f32, 1.0).unwrap_or(0.0))
            .collect();
        assert!(edge.windows(2).all(|w| w[1] <= w[0]), "{edge:?}");
    }

    #[test]
    fn beam_lights_only_its_cylinder() {
        // A beam of radius 0.5 m from a disc at x = −2, travelling +x: points
        // in front of the disc within 0.5 m of the axis get E from −x; behind
        // the disc or off the beam, nothing
        let light = Light::Beam {
            center: Vec3::new(-2.0, 0.0, 0.0),
            direction: Vec3::X,
            radius: 0.5,
            irradiance: Spectrum::constant(3.0).unwrap(),
        };
        let wl = SampledWavelengths::sample_visible(0.7);
        let s = light
            .sample_li(Vec3::new(5.0, 0.3, -0.3), Vec2::ZERO, &wl)
            .unwrap();
        assert_eq!(s.wi, -Vec3::X);
        assert!((s.distance - 7.0).abs() < 1e-6);
        assert_eq!(s.li.0.x, 3.0);
        assert!(light
            .sample_li(Vec3::new(5.0, 0.4, 0.4), Vec2::ZERO, &wl)
            .is_none());
        assert!(light
            .sample_li(Vec3::new(-2.5, 0.0, 0.0), Vec2::ZERO, &wl)
            .is_none());
    }

    #[test]
    fn point_light_falls_off_with_the_square_of_distance() {
        let light = Light::Point {
            position: Vec3::new(0.0, 3.0, 0.0),
            intensity: Spectrum::constant(9.0).unwrap(),
        };
        let wl = SampledWavelengths::sample_visible(0.1);
        let s = light.sample_li(Vec3::ZERO, Vec2::ZERO, &wl).unwrap();
        assert_eq!(s.distance, 3.0);
        assert!((s.li.0.x - 1.0).abs() < 1e-6);
        assert_eq!(s.wi, Vec3::Y);
    }
}
