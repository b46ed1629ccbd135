//! The background: the radiance that a ray leaving the scene sees.
//!
//! Either a constant spectrum, or a simple sky: above the horizon the radiance
//! blends from `horizon` to `zenith` with the sine of the elevation, below it
//! is `ground` (the sky model of the lecture's "realistic termination colour"),
//! with a sun disc if the scene gives one; or a procedural star field
//! ([`StarField`]).

use super::stars::StarField;
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use glam::{DVec3, Vec3};

/// A sun in the sky: a disc of uniform radiance (no limb darkening).
#[derive(Clone, Debug, PartialEq)]
pub struct Sun {
    /// Unit direction towards its centre.
    pub direction: DVec3,
    /// cos of its angular radius.
    pub cos_radius: f64,
    /// Radiance of the disc.
    pub radiance: Spectrum,
}

impl Sun {
    /// Whether a ray along the unit vector `dir` looks into the disc; in
    /// f64, since a disc a quarter of a degree wide has 1 − cos ρ ≈ 10⁻⁵,
    /// which f32 resolves only to 3″.
    fn covers(&self, dir: Vec3) -> bool {
        dir.as_dvec3().normalize().dot(self.direction) >= self.cos_radius
    }
}

/// Radiance seen by escaping rays, W·m⁻²·sr⁻¹·nm⁻¹.
#[derive(Clone, Debug, PartialEq)]
pub enum Background {
    /// The same radiance in every direction.
    Constant(Spectrum),
    /// A sky over a ground.
    Sky {
        /// Radiance straight up.
        zenith: Spectrum,
        /// Radiance at the horizon.
        horizon: Spectrum,
        /// Radiance of every direction below the horizon.
        ground: Spectrum,
        /// A sun disc, in front of the sky.
        sun: Option<Sun>,
    },
    /// Stars on a black sky.
    Stars(StarField),
}

impl Background {
    /// Whether no direction gives any light: then escaping rays add
    /// nothing and the path tracer sends no shadow ray to it.
    pub fn is_black(&self) -> bool {
        let black = |s: &Spectrum| s.max_value() <= 0.0;
        match self {
            Background::Constant(s) => black(s),
            Background::Sky {
                zenith,
                horizon,
                ground,
                sun,
            } => {
                black(zenith)
                    && black(horizon)
                    && black(ground)
                    && sun.as_ref().is_none_or(|s| black(&s.radiance))
            }
            Background::Stars(_) => false,
        }
    }

    /// The radiance arriving from direction `-dir` for a ray travelling along
    /// the unit vector `dir`: L = (1 − t) horizon + t zenith, t = dir.y, above
    /// the horizon; ground below.
    pub fn eval(&self, dir: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        match self {
            Background::Constant(s) => s.sample(wl),
            Background::Sky {
                zenith,
                horizon,
                ground,
                sun,
            } => {
                if let Some(sun) = sun.as_ref().filter(|s| s.covers(dir)) {
                    return sun.radiance.sample(wl);
                }
                if dir.y < 0.0 {
                    ground.sample(wl)
                } else {
                    let t = dir.y.min(1.0);
                    horizon.sample(wl) * (1.0 - t) + zenith.sample(wl) * t
                }
            }
            Background::Stars(field) => field.eval(dir.as_dvec3().normalize(), wl),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_background_black_everywhere_is_black() {
        let c = |v: f32| Spectrum::constant(v).unwrap();
        assert!(Background::Constant(c(0.0)).is_black());
        assert!(!Background::Constant(c(0.05)).is_black());
        let sky = |ground: f32, sun: Option<f32>| Background::Sky {
            zenith: c(0.0),
            horizon: c(0.0),
            ground: c(ground),
            sun: sun.map(|l| Sun {
                direction: DVec3::Y,
                cos_radius: 0.9999,
                radiance: c(l),
            }),
        };
        assert!(sky(0.0, None).is_black());
        assert!(sky(0.0, Some(0.0)).is_black());
        // Light from below the horizon only, or from the sun's disc only
        assert!(!sky(0.1, None).is_black());
        assert!(!sky(0.0, Some(1e3)).is_black());
    }

    #[test]
    fn sky_blends_by_elevation() {
        let sky = Background::Sky {
            zenith: Spectrum::constant(1.0).unwrap(),
            horizon: Spectrum::constant(3.0).unwrap(),
            ground: Spectrum::constant(0.25).unwrap(),
            sun: None,
        };
        let wl = SampledWavelengths::sample_visible(0.4);
        assert_eq!(sky.eval(Vec3::Y, &wl).0.x, 1.0);
        assert_eq!(sky.eval(Vec3::X, &wl).0.x, 3.0);
        let up30 = Vec3::new(30f32.to_radians().cos(), 0.5, 0.0);
        assert!((sky.eval(up30, &wl).0.x - 2.0).abs() < 1e-6);
        assert_eq!(sky.eval(-Vec3::Y, &wl).0.x, 0.25);
    }

    #[test]
    fn the_sun_is_a_disc_of_its_angular_radius() {
        // 0.2665° from its centre in and out by 0.1″ (f64 resolves it)
        let radius = 0.2665f64.to_radians();
        let sky = Background::Sky {
            zenith: Spectrum::constant(1.0).unwrap(),
            horizon: Spectrum::constant(1.0).unwrap(),
            ground: Spectrum::constant(0.0).unwrap(),
            sun: Some(Sun {
                direction: DVec3::Z,
                cos_radius: radius.cos(),
                radiance: Spectrum::constant(1e4).unwrap(),
            }),
        };
        let wl = SampledWavelengths::sample_visible(0.4);
        let arcsec = 1f64.to_radians() / 3600.0;
        let at = |a: f64| Vec3::new(a.sin() as f32, 0.0, a.cos() as f32);
        assert_eq!(sky.eval(at(radius - 0.1 * arcsec), &wl).0.x, 1e4);
        assert_eq!(sky.eval(at(radius + 0.1 * arcsec), &wl).0.x, 1.0);
    }
}
