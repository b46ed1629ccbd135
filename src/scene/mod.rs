//! Scenes: the TOML file format, and the runtime scene built from it.
//!
//! [`load_scene`] reads a file, [`parse_scene`] a string; both return either a
//! [`Scene`] ready to render or a [`SceneError`] whose message names the file,
//! the line and column, the key, and the valid choices. The embedded default
//! scene is [`DEFAULT_SCENE`] (also kept as `scenes/default.toml`). The format
//! is documented key by key in `docs/scene-format.md`.

mod background;
mod build;
mod de;
mod emitters;
mod envmap;
mod error;
pub mod format;
mod latlong;
mod light;
pub mod sky_model;
mod stars;

pub use background::{Background, Sun};
pub use build::check_resolution;
pub use emitters::{Emitter, Emitters};
pub use envmap::EnvMap;
use error::syntax_error;
pub use error::{BuildError, KeyPath, Location, Locator, SceneError, Seg};
pub use light::{Emission, Light, LightSample, SceneSphere};
pub use stars::StarField;

use crate::geometry::{Accel, Camera, Filter, Transform};
use crate::material::Material;
use crate::spectrum::{Observer, SampledSpectrum, SampledWavelengths, Spectrum};
use std::path::Path;

/// The scene rendered when no file is given (`scenes/default.toml`).
pub const DEFAULT_SCENE: &str = include_str!("../../scenes/default.toml");
/// The scenes `newton bench` renders: (name, TOML), embedded like the default.
pub const BENCH_SCENES: [(&str, &str); 3] = [
    ("default", DEFAULT_SCENE),
    (
        "whitted-1980",
        include_str!("../../scenes/whitted-1980.toml"),
    ),
    (
        "soap-bubbles",
        include_str!("../../scenes/soap-bubbles.toml"),
    ),
];

/// The dispersion benchmark's scenes (`scenes/prism.toml` and
/// `scenes/dispersive-spheres.toml`), embedded, with their names.
pub const DISPERSION_BENCH_SCENES: [(&str, &str); 2] = [
    ("prism", include_str!("../../scenes/prism.toml")),
    (
        "dispersive-spheres",
        include_str!("../../scenes/dispersive-spheres.toml"),
    ),
];

/// The scene `newton bench` measures the path tracer on.
pub const PATH_BENCH_SCENE: (&str, &str) = (
    "glass-and-copper (path)",
    include_str!("../../scenes/glass-and-copper.toml"),
);

/// The scene `newton bench` measures rough surfaces in the Whitted tree on.
pub const ROUGH_BENCH_SCENE: (&str, &str) = (
    "rough-metals (Whitted, distribution rays)",
    include_str!("../../scenes/rough-metals.toml"),
);

/// The scene `newton bench` measures curved rays on.
pub const CURVED_BENCH_SCENE: (&str, &str) = (
    "mirage-road (curved rays)",
    include_str!("../../scenes/mirage-road.toml"),
);

/// The other scenes of bent light `newton bench` measures: long ducted
/// rays over the sea, a ray per wavelength through the Earth's atmosphere,
/// and geodesics round a black hole.
pub const BENT_LIGHT_BENCH_SCENES: [(&str, &str); 3] = [
    (
        "mirage-sea (ducted rays)",
        include_str!("../../scenes/mirage-sea.toml"),
    ),
    (
        "green-flash (a curved ray per wavelength)",
        include_str!("../../scenes/green-flash.toml"),
    ),
    (
        "black-hole (geodesics)",
        include_str!("../../scenes/black-hole.toml"),
    ),
];

/// The scene `newton bench` measures photon mapping on.
pub const CAUSTIC_BENCH_SCENE: (&str, &str) = (
    "prism-rainbow",
    include_str!("../../scenes/prism-rainbow.toml"),
);

/// The name errors in [`DEFAULT_SCENE`] are reported under.
pub const DEFAULT_SCENE_NAME: &str = "<embedded default scene>";

/// The largest samples-per-pixel count: sample indices and the stratified
/// wavelength offsets (s + ξ)/spp are exact in f32 up to 2²⁴.
pub const MAX_SPP: u32 = 1 << 24;

/// Settings of the `[render]` table, after command-line overrides.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderSettings {
    /// Image width, pixels (≥ 1).
    pub width: u32,
    /// Image height, pixels (≥ 1).
    pub height: u32,
    /// Samples per pixel, 1 to [`MAX_SPP`].
    pub spp: u32,
    /// Maximum depth of the ray tree; 0 traces camera rays only.
    pub max_depth: u32,
    /// Seed of every random sequence.
    pub seed: u64,
    /// PNG exposure, stops.
    pub exposure: f32,
    /// Relative self-intersection offset (`geometry::offset_origin`).
    pub eps_scale: f32,
    /// Pixel reconstruction filter.
    pub filter: Filter,
    /// Colour-matching functions.
    pub observer: Observer,
    /// Which algorithm renders the scene.
    pub integrator: Integrator,
    /// The ray tree's global scales and rules.
    pub whitted: WhittedSettings,
    /// Photon mapping of caustics; `None` when off.
    pub caustics: Option<CausticSettings>,
    /// The path tracer's light sampling and roulette.
    pub path: PathSettings,
}

/// The `[render.path]` table: the path tracer's choices.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PathSettings {
    /// Which emitters each vertex's next-event estimation samples.
    pub light_sampler: LightSampler,
    /// Russian roulette decides after the `rr_depth`-th surface vertex
    /// (≥ 1; 1: already at the surface the camera ray meets), as Mitsuba 3's
    /// `rr_depth` counts.
    pub rr_depth: u32,
}

impl Default for PathSettings {
    fn default() -> Self {
        Self {
            light_sampler: LightSampler::All,
            rr_depth: 4,
        }
    }
}

/// How next-event estimation chooses among the emitters (the scene's
/// non-ambient lights and, unless black, its background).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LightSampler {
    /// A shadow ray to every emitter at every vertex (the Whitted lecture's
    /// rule, and the least noise per sample for a few lights).
    #[default]
    All,
    /// One emitter per vertex, each with probability 1/n, its estimate
    /// divided by that (Mitsuba 3's `path`, pbrt-v4's `uniform` light
    /// sampler): one shadow ray per vertex, however many lights.
    Uniform,
    /// One emitter per vertex, with probability in proportion to its
    /// emitted power (pbrt-v4's `power` light sampler): one shadow ray per
    /// vertex, aimed at the brighter emitters more often.
    Power,
}

/// The algorithm that turns the scene into an image.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Integrator {
    /// The recursive Whitted ray tree (`integrator::whitted`), with the
    /// `[render.whitted]` rules and, if on, photon-mapped caustics.
    #[default]
    Whitted,
    /// Unidirectional spectral path tracing with next-event estimation and
    /// multiple importance sampling (`integrator::path`).
    Path,
}

/// The `[render.caustics]` table when caustics are on: progressive photon
/// mapping (Hachisuka, Ogaki & Jensen 2008) with the radius schedule of Knaus
/// & Zwicker 2011, one photon pass per sample per pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CausticSettings {
    /// Photons emitted per pass (≥ 1).
    pub photons: u32,
    /// Gather radius of the first pass, m (> 0).
    pub radius: f32,
    /// α in (0, 1): pass k gathers with r_k² = r_1² Π_{j<k} (j + α)/(j + 1).
    pub alpha: f32,
    /// Half-width of the wavelength window of the first pass, nm (> 0),
    /// shrinking with the radius; used by camera branches that carry a single
    /// wavelength after a dispersive refraction.
    pub bandwidth_nm: f32,
}

/// The `[render.whitted]` table: global multipliers on the terms of the
/// Whitted sum and the rules of the ray tree.
#[derive(Clone, Debug, PartialEq)]
pub struct WhittedSettings {
    /// Scale on every k_a (ambient) term.
    pub ka: f32,
    /// Scale on every k_d (diffuse) term.
    pub kd: f32,
    /// Scale on every k_s (specular) term.
    pub ks: f32,
    /// Scale on every k_r (reflected ray) term, Fresnel R included.
    pub kr: f32,
    /// Scale on every k_t (transmitted ray) term, Fresnel T included.
    pub kt: f32,
    /// Add the ambient term at every hit, not only where all lights are blocked.
    pub ambient_always: bool,
    /// Transparent objects block shadow rays instead of attenuating them.
    pub opaque_shadows: bool,
    /// A branch whose largest spectral weight on the pixel falls below this is
    /// not traced and returns the termination radiance.
    pub min_throughput: f32,
    /// The radiance of an untraced branch: `None` for the background in its
    /// direction, or a constant spectrum.
    pub termination: Option<Spectrum>,
    /// What a 4-wide ray does at a refraction whose index varies with λ.
    pub dispersion: Dispersion,
    /// The number of rays drawn from a rough surface's BSDF where a branch
    /// meets its first rough surface (one at later rough hits).
    pub glossy_samples: u32,
    /// Shadow rays to the background from a surface with lobes, at a
    /// branch's first such surface (one below a rough surface).
    pub env_samples: u32,
}

/// What a ray carrying four wavelengths does at a dispersive refraction.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Dispersion {
    /// Split into four single-wavelength branches, one per wavelength, each on
    /// its own refracted direction: no wavelength sample is discarded.
    #[default]
    Split,
    /// pbrt-v4's rule: only the hero wavelength continues (with 4× weight).
    Terminate,
}

/// What a primitive is made of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Surface {
    /// Object number `object` (its index in `[[objects]]`), made of material
    /// `material` (an index into [`Scene::materials`]).
    Object {
        /// Index into [`Scene::materials`].
        material: u32,
        /// Index of the object in the scene file, which identifies the medium
        /// a ray is inside.
        object: u32,
    },
    /// The surface of the light with this index into [`Scene::lights`].
    Emitter(u32),
}

/// A scene ready to render.
pub struct Scene {
    /// Render settings.
    pub settings: RenderSettings,
    /// The camera.
    pub camera: Camera,
    /// All primitives (objects and sphere lights) in a BVH.
    pub accel: Accel,
    /// Wall-clock seconds that building `accel` took (the render summary
    /// reports it apart from reading the scene and its meshes).
    pub accel_seconds: f64,
    /// Per primitive (same index as in `accel`), what it is made of.
    pub surfaces: Vec<Surface>,
    /// Per object (index in `[[objects]]`), its object-to-world transform:
    /// materials whose look varies over the surface (a thin film's
    /// thickness) evaluate it at the hit point in the object's own frame.
    pub object_frames: Vec<Transform>,
    /// Materials.
    pub materials: Vec<Material>,
    /// Per material (same index as in `materials`), the map that tilts its
    /// shading normal, if it has one.
    pub normal_maps: Vec<Option<crate::material::NormalMap>>,
    /// Lights.
    pub lights: Vec<Light>,
    /// Per light (same index as in `lights`), the index of its surface in
    /// `accel`: `Some` for sphere lights, `None` for lights without one.
    pub light_primitives: Vec<Option<u32>>,
    /// What escaping rays see.
    pub background: Background,
    /// The lights and background that next-event estimation samples.
    pub emitters: Emitters,
    /// Air of varying index around the objects, if the scene has one: rays
    /// outside objects follow curves through it.
    pub atmosphere: Option<crate::optics::gradient::Atmosphere>,
    /// A black hole that bends the camera's rays, if the scene has one.
    pub black_hole: Option<crate::optics::black_hole::BlackHole>,
    /// Things the user should know that do not stop the render, one per
    /// material at most (e.g. an index formula used outside its published
    /// validity range); the command line prints them.
    pub warnings: Vec<String>,
}

impl Scene {
    /// The summed radiance of the `ambient` lights at `wl`.
    pub fn ambient_radiance(&self, wl: &SampledWavelengths) -> SampledSpectrum {
        let mut l = SampledSpectrum::ZERO;
        for light in &self.lights {
            if let Light::Ambient { radiance } = light {
                l += radiance.sample(wl);
            }
        }
        l
    }
}

/// Parses and builds a scene from TOML `source`. `name` is what errors call the
/// file; relative paths inside it are resolved against `base_dir`.
pub fn parse_scene(source: &str, name: &str, base_dir: &Path) -> Result<Scene, SceneError> {
    let doc = toml_edit::ImDocument::parse(source)
        .map_err(|e| syntax_error(source, name, e.span(), e.message()))?;
    let locator = Locator::from_document(source, doc);
    let file: format::SceneFile = locator.read().map_err(|e| locator.de_error(name, e))?;
    build::build(&file, &build::Context { base_dir }).map_err(|e| locator.error(name, e))
}

/// Reads, parses and builds the scene file at `path`.
pub fn load_scene(path: &Path) -> Result<Scene, SceneError> {
    let source = std::fs::read_to_string(path).map_err(|e| SceneError::Read {
        file: path.display().to_string(),
        message: e.to_string(),
    })?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse_scene(&source, &path.display().to_string(), base)
}

/// The embedded default scene.
pub fn default_scene() -> Result<Scene, SceneError> {
    parse_scene(DEFAULT_SCENE, DEFAULT_SCENE_NAME, Path::new("."))
}
