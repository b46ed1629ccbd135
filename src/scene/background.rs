//! The background: the radiance that a ray leaving the scene sees.
//!
//! Either a constant spectrum, or a simple sky: above the horizon the radiance
//! blends from `horizon` to `zenith` with the sine of the elevation, below it
//! is `ground` (the sky model of the lecture's "realistic termination colour"),
//! with a sun disc if the scene gives one; a procedural star field
//! ([`StarField`]); or an environment map ([`EnvMap`]).

use super::envmap::EnvMap;
use super::sky_model::SkyLight;
use super::stars::StarField;
use crate::geometry::sampling::uniform_sphere;
use crate::geometry::Frame;
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use glam::{DVec3, Vec2, Vec3};
use std::f64::consts::PI;
use std::sync::Arc;

/// The solid-angle density of a direction drawn uniformly over the sphere,
/// sr⁻¹.
pub const UNIFORM_SPHERE_PDF: f32 = (1.0 / (4.0 * PI)) as f32;

/// The share of a sunny sky's next-event samples aimed into the sun's disc
/// (the rest go uniformly over the sphere, for the sky around it).
const SUN_SHARE: f32 = 0.5;

/// A disc in the sky: the cone of directions within an angle of its centre.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disc {
    /// Unit direction towards its centre.
    pub direction: DVec3,
    /// cos of its angular radius.
    pub cos_radius: f64,
}

impl Disc {
    /// The disc about the unit `direction` with cos ρ = `cos_radius`.
    pub fn new(direction: DVec3, cos_radius: f64) -> Self {
        Self {
            direction,
            cos_radius,
        }
    }

    /// Whether a ray along the unit vector `dir` looks into the disc; in
    /// f64, since a disc a quarter of a degree wide has 1 − cos ρ ≈ 10⁻⁵,
    /// which f32 resolves only to 3″.
    pub fn covers(&self, dir: Vec3) -> bool {
        dir.as_dvec3().normalize().dot(self.direction) >= self.cos_radius
    }

    /// The disc's solid angle, 2π (1 − cos ρ), sr.
    pub fn solid_angle(&self) -> f64 {
        2.0 * PI * (1.0 - self.cos_radius)
    }

    /// A direction uniform over the disc's cone from `u` ∈ [0, 1)², about
    /// its [`Frame`]. The polar angle is found in f64, where
    /// 1 − cos θ = u.x (1 − cos ρ) keeps its digits (1 − cos ρ is 10⁻⁵ for
    /// the real Sun); the tangential components that carry it are then
    /// exact to f32's relative precision.
    pub fn sample(&self, u: Vec2) -> Vec3 {
        let one_minus_cos = u.x as f64 * (1.0 - self.cos_radius);
        let sin_theta = (one_minus_cos * (2.0 - one_minus_cos)).max(0.0).sqrt();
        let phi = 2.0 * PI * u.y as f64;
        let local = DVec3::new(
            sin_theta * phi.cos(),
            sin_theta * phi.sin(),
            1.0 - one_minus_cos,
        );
        Frame::from_normal(self.direction.as_vec3()).to_world(local.as_vec3())
    }
}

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
    fn disc(&self) -> Disc {
        Disc::new(self.direction, self.cos_radius)
    }

    fn covers(&self, dir: Vec3) -> bool {
        self.disc().covers(dir)
    }

    fn solid_angle(&self) -> f64 {
        self.disc().solid_angle()
    }

    fn sample(&self, u: Vec2) -> Vec3 {
        self.disc().sample(u)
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
    /// An equirectangular picture of the radiance from every direction.
    EnvMap(Arc<EnvMap>),
    /// The Hošek–Wilkie sky and sun.
    SkyModel(Arc<SkyLight>),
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
            Background::EnvMap(map) => map.is_black(),
            Background::SkyModel(sky) => sky.radiant_integral() <= 0.0,
        }
    }

    /// ∫∫ L(ω, λ) dω dλ over the sphere and 360–830 nm, W·m⁻²·nm⁻¹·sr⁻¹
    /// times sr·nm: with the sky's blend, π (I_horizon + I_zenith) above the
    /// horizon (∫ dω = 2π and ∫ d_y dω = π over the upper half), 2π I_ground
    /// below, and the sun's disc Ω I_sun in front of the sky (the sky
    /// behind it, a part in 10⁵, is not taken out); for stars an estimate
    /// ([`StarField::radiant_integral`]). For the power light sampler.
    pub fn radiant_integral(&self) -> f64 {
        match self {
            Background::Constant(s) => 4.0 * PI * s.integral(),
            Background::Sky {
                zenith,
                horizon,
                ground,
                sun,
            } => {
                PI * (horizon.integral() + zenith.integral())
                    + 2.0 * PI * ground.integral()
                    + sun
                        .as_ref()
                        .map_or(0.0, |s| s.solid_angle() * s.radiance.integral())
            }
            Background::Stars(field) => field.radiant_integral(),
            Background::EnvMap(map) => map.radiant_integral(),
            Background::SkyModel(sky) => sky.radiant_integral(),
        }
    }

    /// For a background that is a light of its own (an environment map, the
    /// sky model), a spectrum that its photons' wavelengths may follow (any
    /// that is positive where the background emits); `None` for the
    /// classic backgrounds, which emit no photons.
    pub fn photon_wavelengths(&self) -> Option<Spectrum> {
        match self {
            Background::EnvMap(map) => map.wavelength_guide(),
            Background::SkyModel(sky) => sky.wavelength_guide(),
            Background::Constant(_) | Background::Sky { .. } | Background::Stars(_) => None,
        }
    }

    /// A direction for next-event estimation towards the background, from
    /// `u` ∈ [0, 1)², and its solid-angle density (sr⁻¹,
    /// [`Background::direction_pdf`]): uniform over the sphere, except under
    /// a sky with a sun, where half the samples go uniformly into the sun's
    /// disc, a light far brighter than the rest of the sky and too small
    /// (6.8·10⁻⁵ sr for the real Sun) for uniform samples to find; and an
    /// environment map, which draws by its radiance ([`EnvMap::sample`]).
    pub fn sample_direction(&self, u: Vec2) -> (Vec3, f32) {
        match self {
            Background::EnvMap(map) => map.sample(u),
            Background::SkyModel(sky) => sky.sample(u),
            Background::Sky { sun: Some(sun), .. } => {
                let dir = if u.x < SUN_SHARE {
                    sun.sample(Vec2::new(u.x / SUN_SHARE, u.y))
                } else {
                    uniform_sphere(Vec2::new((u.x - SUN_SHARE) / (1.0 - SUN_SHARE), u.y))
                };
                (dir, self.direction_pdf(dir))
            }
            _ => (uniform_sphere(u), UNIFORM_SPHERE_PDF),
        }
    }

    /// The density with which [`Background::sample_direction`] draws the
    /// unit direction `dir`, sr⁻¹: for a sunny sky the mixture of the
    /// uniform density and, inside the disc, the disc's.
    pub fn direction_pdf(&self, dir: Vec3) -> f32 {
        match self {
            Background::EnvMap(map) => map.pdf(dir),
            Background::SkyModel(sky) => sky.pdf(dir),
            Background::Sky { sun: Some(sun), .. } => {
                let in_disc = if sun.covers(dir) {
                    SUN_SHARE / sun.solid_angle() as f32
                } else {
                    0.0
                };
                (1.0 - SUN_SHARE) * UNIFORM_SPHERE_PDF + in_disc
            }
            _ => UNIFORM_SPHERE_PDF,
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
            Background::EnvMap(map) => map.eval(dir, wl),
            Background::SkyModel(sky) => sky.eval(dir, wl),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sun_samples_fall_in_the_disc_and_the_mixture_density_integrates_to_one() {
        // A 10° sun, so that uniform directions meet it often enough to
        // integrate the density by Monte Carlo: E[4π p(d)] over uniform d is
        // ∫ p dω = 1. 4π p is 0.5 outside the disc and 66 inside, which
        // takes 0.76 % of the sphere, so 2·10⁶ uniform samples estimate the
        // integral with a standard error of 0.4 %: 2 % is five of them.
        let sky = Background::Sky {
            zenith: Spectrum::constant(1.0).unwrap(),
            horizon: Spectrum::constant(1.0).unwrap(),
            ground: Spectrum::constant(0.0).unwrap(),
            sun: Some(Sun {
                direction: DVec3::new(0.3, 0.8, -0.2).normalize(),
                cos_radius: 10f64.to_radians().cos(),
                radiance: Spectrum::constant(50.0).unwrap(),
            }),
        };
        let n = 2_000_000;
        let mut rng = rand_pcg::Pcg32::new(7, 11);
        let mut u = || Vec2::new(rand::Rng::gen(&mut rng), rand::Rng::gen(&mut rng));
        let mut integral = 0.0f64;
        for _ in 0..n {
            let d = uniform_sphere(u());
            integral += (4.0 * PI) * sky.direction_pdf(d) as f64;
        }
        integral /= n as f64;
        assert!((integral - 1.0).abs() < 0.02, "∫ p dω = {integral}");
        // Samples with u.x below the sun's share are in the disc, and report
        // the mixture's density there
        for _ in 0..1000 {
            let v = u() * Vec2::new(SUN_SHARE, 1.0);
            let (d, pdf) = sky.sample_direction(v);
            let Background::Sky { sun: Some(sun), .. } = &sky else {
                unreachable!()
            };
            assert!(sun.covers(d), "{d}");
            assert_eq!(pdf, sky.direction_pdf(d));
            assert!((d.length() - 1.0).abs() < 1e-6);
        }
    }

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
