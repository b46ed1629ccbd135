//! What lights the scene: `[background]` (what rays that leave it see) and
//! `[[lights]]`.

use super::{RotateDef, SpectrumDef, Vec3Def};
use serde::Deserialize;

/// `[background]`: a constant spectrum, a simple sky, stars or an
/// environment map.
#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
#[serde(expecting = "a [background] table")]
pub struct BackgroundDef {
    /// `"constant"` (the default), `"sky"`, `"stars"`, `"envmap"` or
    /// `"sky_model"`.
    #[serde(rename = "type", default)]
    pub kind: BackgroundKind,
    /// Radiance of a constant background.
    pub spectrum: Option<SpectrumDef>,
    /// Sky radiance straight up.
    pub zenith: Option<SpectrumDef>,
    /// Sky radiance at the horizon.
    pub horizon: Option<SpectrumDef>,
    /// Radiance of the ground below the horizon.
    pub ground: Option<SpectrumDef>,
    /// Sky: a sun disc.
    pub sun: Option<SunDef>,
    /// Stars: about how many over the whole sky.
    pub count: Option<i64>,
    /// Stars: angular radius of a star, degrees.
    pub radius_deg: Option<f64>,
    /// Stars: radiance of the faintest star at 555 nm.
    pub brightness: Option<f64>,
    /// Stars: seed of their places, colours and fluxes.
    pub seed: Option<i64>,
    /// Envmap: the picture, an OpenEXR (RGB or spectral) or Radiance HDR
    /// file, relative to the scene file.
    pub path: Option<String>,
    /// Envmap: multiplier of every texel (default 1).
    pub scale: Option<f64>,
    /// Envmap: a rotation of the map about the world's origin.
    pub rotate: Option<RotateDef>,
    /// Sky model: the sun's elevation above the horizon, degrees.
    pub sun_elevation_deg: Option<f64>,
    /// Sky model: the sun's azimuth, degrees from +x towards +z.
    pub sun_azimuth_deg: Option<f64>,
    /// Sky model: the atmosphere's turbidity, 1 to 10.
    pub turbidity: Option<f64>,
    /// Sky model: the ground's albedo, 0 to 1.
    pub ground_albedo: Option<f64>,
    /// Sky model: the sun's angular radius, degrees.
    pub sun_radius_deg: Option<f64>,
}

/// `sun = { ... }` of a sky: a disc of uniform radiance.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(expecting = "a sun table { direction, radius_deg, spectrum }")]
pub struct SunDef {
    /// Direction towards the sun's centre.
    pub direction: Vec3Def,
    /// Angular radius, degrees (default 0.26645, the Sun's from 1 au).
    pub radius_deg: Option<f64>,
    /// Radiance of the disc.
    pub spectrum: SpectrumDef,
}

/// The kind of background.
#[derive(Debug, Deserialize, Default, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum BackgroundKind {
    /// One spectrum in every direction.
    #[default]
    Constant,
    /// Zenith/horizon blend above the horizon, ground below.
    Sky,
    /// A procedural star field.
    Stars,
    /// An equirectangular environment map.
    Envmap,
    /// The Hošek–Wilkie spectral sky and sun.
    SkyModel,
}

impl BackgroundKind {
    /// The name the scene file gives it.
    pub fn name(self) -> &'static str {
        match self {
            BackgroundKind::Constant => "constant",
            BackgroundKind::Sky => "sky",
            BackgroundKind::Stars => "stars",
            BackgroundKind::Envmap => "envmap",
            BackgroundKind::SkyModel => "sky_model",
        }
    }
}

/// `[[lights]]`.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[serde(
    expecting = "a light table with a type, e.g. { type = \"point\", position = [0, 4, 0], spectrum = 10 }"
)]
pub enum LightDef {
    /// Isotropic point light; `spectrum` is radiant intensity, W·sr⁻¹·nm⁻¹.
    Point {
        /// Position, m.
        position: Vec3Def,
        /// Intensity I(λ).
        spectrum: SpectrumDef,
    },
    /// A point light shining into a cone; `spectrum` is the radiant
    /// intensity on its axis, W·sr⁻¹·nm⁻¹.
    Spot {
        /// Position, m.
        position: Vec3Def,
        /// Direction the light shines in.
        direction: Vec3Def,
        /// Half-angle of the cone, degrees (default 30).
        cone_angle_deg: Option<f64>,
        /// Width of the soft edge inside the cone, degrees (default 5).
        falloff_deg: Option<f64>,
        /// Intensity I(λ).
        spectrum: SpectrumDef,
    },
    /// A collimated beam from a disc; `spectrum` is the irradiance on a
    /// surface facing it, W·m⁻²·nm⁻¹.
    Beam {
        /// Centre of the emitting disc, m.
        center: Vec3Def,
        /// Direction the beam travels in.
        direction: Vec3Def,
        /// Radius of the disc, m.
        radius: f64,
        /// Irradiance E(λ).
        spectrum: SpectrumDef,
    },
    /// Distant light; `spectrum` is irradiance on a surface facing it, W·m⁻²·nm⁻¹.
    Directional {
        /// Direction the light travels in (from the light into the scene).
        direction: Vec3Def,
        /// Irradiance E(λ).
        spectrum: SpectrumDef,
    },
    /// Spherical area light; `spectrum` is emitted radiance, W·m⁻²·sr⁻¹·nm⁻¹.
    Sphere {
        /// Centre, m.
        center: Vec3Def,
        /// Radius, m.
        radius: f64,
        /// Radiance L(λ).
        spectrum: SpectrumDef,
    },
    /// Ambient radiance for the Phong/Whitted ambient term, W·m⁻²·sr⁻¹·nm⁻¹.
    Ambient {
        /// Radiance L_a(λ).
        spectrum: SpectrumDef,
    },
}
