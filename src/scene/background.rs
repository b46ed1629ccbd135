//! The background: the radiance that a ray leaving the scene sees.
//!
//! Either a constant spectrum, or a simple sky: above the horizon the radiance
//! blends from `horizon` to `zenith` with the sine of the elevation, below it
//! is `ground` (the sky model of the lecture's "realistic termination colour");
//! or a procedural star field ([`StarField`]).

use super::stars::StarField;
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use glam::Vec3;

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
    },
    /// Stars on a black sky.
    Stars(StarField),
}

impl Background {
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
            } => {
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
    fn sky_blends_by_elevation() {
        let sky = Background::Sky {
            zenith: Spectrum::constant(1.0).unwrap(),
            horizon: Spectrum::constant(3.0).unwrap(),
            ground: Spectrum::constant(0.25).unwrap(),
        };
        let wl = SampledWavelengths::sample_visible(0.4);
        assert_eq!(sky.eval(Vec3::Y, &wl).0.x, 1.0);
        assert_eq!(sky.eval(Vec3::X, &wl).0.x, 3.0);
        let up30 = Vec3::new(30f32.to_radians().cos(), 0.5, 0.0);
        assert!((sky.eval(up30, &wl).0.x - 2.0).abs() < 1e-6);
        assert_eq!(sky.eval(-Vec3::Y, &wl).0.x, 0.25);
    }
}
