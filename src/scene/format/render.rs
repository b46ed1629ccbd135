//! `[render]` and its sub-tables (the integrators' settings, the filter,
//! the observer), and `[camera]`.

use super::{NumberOrTable, SpectrumDef, Vec3Def};
use serde::de::{self, Deserializer, Visitor};
use serde::Deserialize;
use std::fmt;

/// `[render]`. Integers are read wide and range-checked when the scene is built.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[serde(expecting = "a [render] table")]
pub struct RenderDef {
    /// Image width, pixels.
    pub width: i64,
    /// Image height, pixels.
    pub height: i64,
    /// Samples per pixel.
    pub spp: i64,
    /// Maximum recursion depth of the ray tree (camera ray = depth 0).
    pub max_depth: i64,
    /// Seed of the random sequences.
    pub seed: i64,
    /// Exposure applied to the PNG, stops.
    pub exposure: f64,
    /// Relative self-intersection offset ε (see `geometry::offset_origin`).
    pub eps_scale: f64,
    /// Pixel reconstruction filter.
    pub filter: FilterDef,
    /// Colour-matching functions: `"1931"` (2°) or `"1964"` (10°).
    pub observer: ObserverDef,
    /// `"whitted"` (the recursive ray tree) or `"path"` (path tracing).
    pub integrator: IntegratorDef,
    /// `[render.whitted]`: the ray tree's global scales and rules.
    pub whitted: WhittedDef,
    /// `[render.caustics]`: photon mapping of caustics.
    pub caustics: CausticsDef,
    /// `[render.path]`: the path tracer's light sampling and roulette.
    pub path: PathDef,
}

/// `[render.path]`: how the path tracer (`integrator = "path"`) picks the
/// emitters of its next-event estimation, and where its Russian roulette
/// starts.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[serde(expecting = "a [render.path] table")]
pub struct PathDef {
    /// `"all"`: a shadow ray to every light and the background at each
    /// vertex; `"uniform"`: to one of them, chosen uniformly; `"power"`:
    /// to one, chosen in proportion to its power.
    pub light_sampler: LightSamplerDef,
    /// Russian roulette from the `rr_depth`-th surface vertex on (Mitsuba
    /// 3's `rr_depth`).
    pub rr_depth: i64,
}

impl Default for PathDef {
    fn default() -> Self {
        Self {
            light_sampler: LightSamplerDef::All,
            rr_depth: 4,
        }
    }
}

/// `light_sampler = "all" | "uniform" | "power"`.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum LightSamplerDef {
    /// Every light and the background at every vertex.
    #[default]
    All,
    /// One of them per vertex, each with probability 1/n.
    Uniform,
    /// One of them per vertex, in proportion to its emitted power.
    Power,
}

/// `[render.caustics]`: light that reaches diffuse surfaces through specular
/// ones, by progressive photon mapping (one photon pass per sample).
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[serde(expecting = "a [render.caustics] table")]
pub struct CausticsDef {
    /// Turns the photon passes on.
    pub enabled: bool,
    /// Photons emitted per pass.
    pub photons: i64,
    /// Gather radius of the first pass, m; absent: 1/500 of the diameter of
    /// the bounded objects' bounding sphere.
    pub radius: Option<f64>,
    /// Knaus & Zwicker's α in (0, 1): how fast the radius shrinks.
    pub alpha: f64,
    /// Half-width of the wavelength window of the first pass, nm, for camera
    /// rays that carry one wavelength after a dispersive refraction.
    pub bandwidth_nm: f64,
}

impl Default for CausticsDef {
    fn default() -> Self {
        Self {
            enabled: false,
            photons: 100_000,
            radius: None,
            alpha: 2.0 / 3.0,
            bandwidth_nm: 10.0,
        }
    }
}

/// `[render.whitted]`: global multipliers on the Whitted sum's terms, the
/// ambient rule, shadows through transparent objects and termination.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields, default)]
#[serde(expecting = "a [render.whitted] table")]
pub struct WhittedDef {
    /// Scale on every k_a term.
    pub ka: f64,
    /// Scale on every k_d term.
    pub kd: f64,
    /// Scale on every k_s term.
    pub ks: f64,
    /// Scale on every k_r term (and Fresnel R).
    pub kr: f64,
    /// Scale on every k_t term (and Fresnel T).
    pub kt: f64,
    /// `"shadowed"`: ambient where every light is blocked; `"always"`.
    pub ambient: AmbientRule,
    /// `"attenuated"`: shadow rays cross transparent objects; `"opaque"`.
    pub shadows: ShadowRule,
    /// A branch whose weight on the pixel falls below this is not traced.
    pub min_throughput: f64,
    /// What an untraced branch returns: `"background"` or a spectrum.
    pub termination: TerminationDef,
    /// `"split"` or `"terminate"` at a dispersive refraction.
    pub dispersion: DispersionDef,
    /// Rays drawn from a rough surface's BSDF at its first rough hit.
    pub glossy_samples: i64,
    /// Shadow rays to the background from a surface with lobes (default 4
    /// under an environment map, else 0).
    pub env_samples: Option<i64>,
}

/// `dispersion = "split" | "terminate"`.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum DispersionDef {
    /// Four single-wavelength branches.
    #[default]
    Split,
    /// Keep the hero wavelength only (pbrt-v4).
    Terminate,
}

impl Default for WhittedDef {
    fn default() -> Self {
        Self {
            ka: 1.0,
            kd: 1.0,
            ks: 1.0,
            kr: 1.0,
            kt: 1.0,
            ambient: AmbientRule::Shadowed,
            shadows: ShadowRule::Attenuated,
            min_throughput: 1e-3,
            termination: TerminationDef::Background,
            dispersion: DispersionDef::Split,
            glossy_samples: 4,
            env_samples: None,
        }
    }
}

/// When the ambient term is added.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum AmbientRule {
    /// Only where every light is blocked (the lecture's rule).
    #[default]
    Shadowed,
    /// At every hit.
    Always,
}

/// What transparent objects do to shadow rays.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum ShadowRule {
    /// Shadow rays cross them, attenuated by their transmittance and Beer's law.
    #[default]
    Attenuated,
    /// They block shadow rays like opaque objects (black shadows).
    Opaque,
}

/// `termination = "background"` or a spectrum.
#[derive(Debug, Clone)]
pub enum TerminationDef {
    /// The background radiance in the untraced ray's direction.
    Background,
    /// A constant spectrum.
    Spectrum(SpectrumDef),
}

impl<'de> Deserialize<'de> for TerminationDef {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        NumberOrTable {
            expecting: "\"background\" or a spectrum (a number or a spectrum table)",
            number: |v| TerminationDef::Spectrum(SpectrumDef::Number(v)),
            table: |t| TerminationDef::Spectrum(SpectrumDef::Table(t)),
            word: Some(("background", TerminationDef::Background)),
        }
        .deserialize(deserializer)
    }
}

impl Default for RenderDef {
    fn default() -> Self {
        Self {
            width: 640,
            height: 480,
            spp: 16,
            max_depth: 16,
            seed: 0,
            exposure: 0.0,
            eps_scale: crate::geometry::DEFAULT_EPS_SCALE as f64,
            filter: FilterDef::default(),
            observer: ObserverDef::Cie1931,
            integrator: IntegratorDef::Whitted,
            whitted: WhittedDef::default(),
            caustics: CausticsDef::default(),
            path: PathDef::default(),
        }
    }
}

/// `integrator = "whitted" | "path"`.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq, Default)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorDef {
    /// The recursive Whitted ray tree.
    #[default]
    Whitted,
    /// Unidirectional path tracing with next-event estimation.
    Path,
}

/// The CIE observer: `"1931"` or `"1964"` (also written as a number).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObserverDef {
    /// CIE 1931 2°.
    Cie1931,
    /// CIE 1964 10°.
    Cie1964,
}

impl<'de> Deserialize<'de> for ObserverDef {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct ObserverVisitor;

        impl Visitor<'_> for ObserverVisitor {
            type Value = ObserverDef;

            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("an observer; valid: \"1931\" (CIE 1931 2°), \"1964\" (CIE 1964 10°)")
            }

            fn visit_str<E: de::Error>(self, v: &str) -> Result<ObserverDef, E> {
                match v {
                    "1931" => Ok(ObserverDef::Cie1931),
                    "1964" => Ok(ObserverDef::Cie1964),
                    _ => Err(E::custom(format!(
                        "unknown observer \"{v}\"; valid: \"1931\", \"1964\""
                    ))),
                }
            }

            fn visit_i64<E: de::Error>(self, v: i64) -> Result<ObserverDef, E> {
                self.visit_str(&v.to_string())
            }
        }

        deserializer.deserialize_any(ObserverVisitor)
    }
}

/// `filter = { type = ... }`.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[serde(expecting = "a filter table with a type, e.g. { type = \"gaussian\", sigma_px = 0.5 }")]
pub enum FilterDef {
    /// Box filter of half-width `radius_px` pixels.
    Box {
        /// Half-width, pixels.
        #[serde(default = "half")]
        radius_px: f64,
    },
    /// Truncated Gaussian.
    Gaussian {
        /// Half-width, pixels.
        #[serde(default = "one_and_a_half")]
        radius_px: f64,
        /// Standard deviation, pixels.
        #[serde(default = "half")]
        sigma_px: f64,
    },
}

impl Default for FilterDef {
    fn default() -> Self {
        FilterDef::Gaussian {
            radius_px: 1.5,
            sigma_px: 0.5,
        }
    }
}

fn half() -> f64 {
    0.5
}
fn one_and_a_half() -> f64 {
    1.5
}
fn y_up() -> Vec3Def {
    [0.0, 1.0, 0.0]
}

/// `[camera]`.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[serde(
    expecting = "a camera table with a type, e.g. { type = \"perspective\", position = [0, 1, 5], look_at = [0, 0, 0], fov_deg = 40 }"
)]
pub enum CameraDef {
    /// A pinhole camera.
    Perspective {
        /// Eye position, m.
        position: Vec3Def,
        /// Point looked at, m.
        look_at: Vec3Def,
        /// Up direction.
        #[serde(default = "y_up")]
        up: Vec3Def,
        /// Vertical field of view, degrees.
        fov_deg: f64,
    },
    /// Parallel projection.
    Orthographic {
        /// Centre of the view plane, m.
        position: Vec3Def,
        /// Point looked at, m.
        look_at: Vec3Def,
        /// Up direction.
        #[serde(default = "y_up")]
        up: Vec3Def,
        /// Height of the view, m.
        height_m: f64,
    },
}
