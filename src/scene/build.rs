//! Building the runtime [`Scene`] from the parsed file: every value is checked
//! here, and every mistake is reported with its key path.
//!
//! This file holds the whole build, `[render]` and the camera; the rest is by
//! section: `numbers.rs` (the checks every number goes through), `spectra.rs`,
//! `lights.rs` (with `[background]`), `shapes.rs` (with transforms),
//! `material.rs`, `atmosphere.rs` and `black_hole.rs`.

use super::error::{BuildError, KeyPath};
use super::format::*;
use super::{
    Background, CausticSettings, Dispersion, Emitters, Integrator, Light, LightSampler,
    PathSettings, RenderSettings, Scene, SceneSphere, StarField, Sun, Surface, WhittedSettings,
    MAX_SPP,
};
use crate::film::{self, MAX_EMISSION};
use crate::geometry::{self, Accel, Camera, Filter, GeometryError, Primitive, Transform};
use crate::material::{CoatedBase, Material};
use crate::optics::IorModel;
use crate::spectrum::csv::{read_table, CsvTable};
use crate::spectrum::{Observer, Spectrum, SpectrumError, LAMBDA_MAX_NM, LAMBDA_MIN_NM};
use glam::Vec3;
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::sync::Arc;

mod atmosphere;
mod black_hole;
mod envmap;
mod lights;
mod material;
mod normal_map;
mod numbers;
mod scalar_map;
mod shapes;
mod spectra;
mod texture;

use lights::*;
use material::material;
use numbers::*;
use shapes::*;
use spectra::*;

type Result<T> = std::result::Result<T, BuildError>;

/// What the builder needs to know about where the scene came from.
pub struct Context<'a> {
    /// Folder that relative paths in the scene are resolved against.
    pub base_dir: &'a Path,
}

/// Builds the scene; `file` is already deserialised.
pub fn build(file: &SceneFile, ctx: &Context) -> Result<Scene> {
    let root = KeyPath::root();
    let mut settings = render_settings(&file.render, ctx, &root.key("render"))?;
    let camera = camera(&file.camera, &root.key("camera"))?;
    let background = background(&file.background, ctx, &root.key("background"))?;
    if let Some(n) = default_env_samples(&file.render.whitted, &background) {
        settings.whitted.env_samples = n;
    }
    let atmosphere = file
        .atmosphere
        .as_ref()
        .map(|a| atmosphere::atmosphere(a, &settings, ctx, &root.key("atmosphere")))
        .transpose()?;
    let black_hole = file
        .black_hole
        .as_ref()
        .map(|h| black_hole::black_hole(file, h, &settings, &root.key("black_hole")))
        .transpose()?;

    // Materials, in name order; objects refer to them by index.
    let mut materials = Vec::with_capacity(file.materials.len());
    let mut normal_maps = Vec::with_capacity(file.materials.len());
    let mut material_index = BTreeMap::new();
    let mut warnings = Vec::new();
    for (name, def) in &file.materials {
        let path = root.key("materials").key(name);
        material_index.insert(name.as_str(), materials.len() as u32);
        let m = material(def, ctx, &path)?;
        normal_maps.push(normal_map::normal_map(def, ctx, &path)?);
        // Every index the material uses, with the key it came from
        let mut indices: Vec<(KeyPath, &IorModel)> = Vec::new();
        match &m {
            Material::Dielectric(d) => indices.push((path.key("ior"), &d.ior)),
            Material::SoapFilm(f) => indices.push((path.key("ior"), &f.ior)),
            Material::Coated(c) => {
                if let CoatedBase::Dielectric(d) = &c.base {
                    indices.push((path.key("base").key("ior"), &d.ior));
                }
                for (i, layer) in c.layers.iter().enumerate() {
                    indices.push((path.key("layers").index(i).key("ior"), &layer.ior));
                }
            }
            _ => {}
        }
        for (key, ior) in indices {
            if let Some(w) =
                ior.extrapolation_warning(LAMBDA_MIN_NM, LAMBDA_MAX_NM, settings.observer)
            {
                warnings.push(format!("{key}: {w}"));
            }
        }
        materials.push(m);
    }

    let mut lights = Vec::with_capacity(file.lights.len());
    // A sphere light is also a surface that rays can hit; those surfaces go
    // after the objects' (so that the first object's primitives, often a
    // big mesh, are moved into the list rather than copied)
    let mut light_spheres = Vec::new();
    for (i, def) in file.lights.iter().enumerate() {
        let path = root.key("lights").index(i);
        let light = light(def, ctx, &path)?;
        if let Light::Sphere { center, radius, .. } = &light {
            let sphere = geometry::Sphere::new(*center, *radius, &Transform::IDENTITY)
                .map_err(|e| BuildError::new(&path.key("radius"), e.to_string()))?;
            light_spheres.push((lights.len(), Primitive::from(sphere.without_uv())));
        }
        lights.push(light);
    }

    let mut prims: Vec<Primitive> = Vec::new();
    let mut surfaces: Vec<Surface> = Vec::new();
    let shapes = named_shapes(file, ctx, &root.key("shapes"))?;
    let mut object_frames = Vec::with_capacity(file.objects.len());
    for (i, obj) in file.objects.iter().enumerate() {
        let path = root.key("objects").index(i);
        let m = *material_index.get(obj.material.as_str()).ok_or_else(|| {
            unknown_name(
                &path.key("material"),
                "material",
                &obj.material,
                material_index.keys().copied(),
            )
        })?;
        let xf = match &obj.transform {
            Some(t) => transform(t, &path.key("transform"))?,
            None => Transform::IDENTITY,
        };
        let mut shape_prims = match &obj.shape {
            ShapeDef::Instance { of } => {
                let shared = shapes.get(of.as_str()).ok_or_else(|| {
                    unknown_name(
                        &path.key("shape").key("of"),
                        "shape",
                        of,
                        shapes.keys().copied(),
                    )
                })?;
                vec![geometry::Instance::new(shared.clone(), xf).into()]
            }
            s => shape(s, &xf, ctx, &path.key("shape"))?,
        };
        if !materials[m as usize].uses_uv() && normal_maps[m as usize].is_none() {
            for p in &mut shape_prims {
                if let Primitive::Sphere(s) = p {
                    **s = s.as_ref().clone().without_uv();
                }
            }
        }
        let surface = Surface::Object {
            material: m,
            object: i as u32,
        };
        surfaces.extend(std::iter::repeat_n(surface, shape_prims.len()));
        if prims.is_empty() {
            prims = shape_prims;
        } else {
            prims.extend(shape_prims);
        }
        object_frames.push(xf);
    }
    let mut light_primitives = vec![None; lights.len()];
    for (k, sphere) in light_spheres {
        light_primitives[k] = Some(prims.len() as u32);
        prims.push(sphere);
        surfaces.push(Surface::Emitter(k as u32));
    }

    let accel_start = std::time::Instant::now();
    let accel = Accel::new(prims);
    let accel_seconds = accel_start.elapsed().as_secs_f64();
    if let Some(c) = settings.caustics.as_mut() {
        if c.radius == 0.0 {
            c.radius = auto_caustic_radius(&accel);
        }
    }
    let emitters = Emitters::new(&lights, &background, &SceneSphere::around(&accel.bounds()));
    Ok(Scene {
        settings,
        camera,
        accel,
        accel_seconds,
        surfaces,
        object_frames,
        materials,
        normal_maps,
        lights,
        light_primitives,
        background,
        emitters,
        atmosphere,
        black_hole,
        warnings,
    })
}

/// The first pass's gather radius when the scene gives none: 1/500 of the
/// diameter of the sphere around the bounded objects (planes are unbounded),
/// e.g. 4 mm for a scene 2 m across.
fn auto_caustic_radius(accel: &Accel) -> f32 {
    2.0 * SceneSphere::around(&accel.bounds()).radius / 500.0
}

/// The error for a reference to a `[<kind>s.<name>]` table that does not
/// exist, listing the names that do.
fn unknown_name<'a>(
    path: &KeyPath,
    kind: &str,
    name: &str,
    valid: impl Iterator<Item = &'a str>,
) -> BuildError {
    let valid: Vec<&str> = valid.collect();
    BuildError::new(
        path,
        format!(
            "unknown {kind} \"{name}\"; valid: {}",
            if valid.is_empty() {
                format!("(none: define one in a [{kind}s.<name>] table)")
            } else {
                valid.join(", ")
            }
        ),
    )
}

/// An error at `path` unless the scene renders with the Whitted tree and
/// without caustics; `what` begins the message ("… needs integrator =
/// \"whitted\" and [render.caustics] off").
fn whitted_only(settings: &RenderSettings, path: &KeyPath, what: &str) -> Result<()> {
    if settings.integrator != Integrator::Whitted || settings.caustics.is_some() {
        return Err(BuildError::new(
            path,
            format!("{what} needs integrator = \"whitted\" and [render.caustics] off"),
        ));
    }
    Ok(())
}

fn render_settings(r: &RenderDef, ctx: &Context, path: &KeyPath) -> Result<RenderSettings> {
    let width = int_in(r.width, 1, u32::MAX as i64, &path.key("width"))?;
    let height = int_in(r.height, 1, u32::MAX as i64, &path.key("height"))?;
    check_resolution(width, height).map_err(|m| BuildError::new(&path.key("width"), m))?;
    if r.spp > MAX_SPP as i64 {
        return Err(BuildError::new(
            &path.key("spp"),
            format!(
                "must be at most {MAX_SPP} (2^24, the most samples per pixel the sample \
                 indices count exactly), got {}",
                r.spp
            ),
        ));
    }
    let spp = int_in(r.spp, 1, MAX_SPP as i64, &path.key("spp"))?;
    let max_depth = int_in(r.max_depth, 0, 1024, &path.key("max_depth"))?;
    let seed = u64::try_from(r.seed)
        .map_err(|_| BuildError::new(&path.key("seed"), format!("must be >= 0, got {}", r.seed)))?;
    let exposure = finite(r.exposure, &path.key("exposure"))?;
    let eps_scale = positive(r.eps_scale, &path.key("eps_scale"))?;
    let fpath = path.key("filter");
    let filter = match &r.filter {
        FilterDef::Box { radius_px } => {
            Filter::new_box(positive(*radius_px, &fpath.key("radius_px"))?)
        }
        FilterDef::Gaussian {
            radius_px,
            sigma_px,
        } => Filter::new_gaussian(
            positive(*radius_px, &fpath.key("radius_px"))?,
            positive(*sigma_px, &fpath.key("sigma_px"))?,
        ),
    }
    .map_err(geometry_error(&fpath))?;
    let observer = match r.observer {
        ObserverDef::Cie1931 => Observer::Cie1931,
        ObserverDef::Cie1964 => Observer::Cie1964,
    };
    let whitted = whitted_settings(&r.whitted, ctx, &path.key("whitted"))?;
    let caustics = caustic_settings(&r.caustics, &path.key("caustics"))?;
    let integrator = match r.integrator {
        IntegratorDef::Whitted => Integrator::Whitted,
        IntegratorDef::Path => Integrator::Path,
    };
    if integrator == Integrator::Path && caustics.is_some() {
        return Err(BuildError::new(
            &path.key("caustics").key("enabled"),
            "photon-mapped caustics belong to the Whitted tree; the path tracer \
             (integrator = \"path\") finds caustics by its own paths: set enabled = false \
             or integrator = \"whitted\""
                .to_string(),
        ));
    }
    let light_sampler = match r.path.light_sampler {
        LightSamplerDef::All => LightSampler::All,
        LightSamplerDef::Uniform => LightSampler::Uniform,
        LightSamplerDef::Power => LightSampler::Power,
    };
    let rr_depth = int_in(r.path.rr_depth, 1, 1024, &path.key("path").key("rr_depth"))?;
    Ok(RenderSettings {
        whitted,
        integrator,
        caustics,
        path: PathSettings {
            light_sampler,
            rr_depth,
        },
        width,
        height,
        spp,
        max_depth,
        seed,
        exposure,
        eps_scale,
        filter,
        observer,
    })
}

/// Most photons one pass may emit: the photon map of a pass holds 44 bytes
/// per photon stored, so 2^26 of them take about 3 GiB.
pub const MAX_PHOTONS_PER_PASS: i64 = 1 << 26;

/// The `[render.caustics]` table. The automatic radius needs the scene's
/// bounds, so it is left at 0 here and set by [`build`] once the objects are.
fn caustic_settings(c: &CausticsDef, path: &KeyPath) -> Result<Option<CausticSettings>> {
    let photons = int_in(c.photons, 1, MAX_PHOTONS_PER_PASS, &path.key("photons"))?;
    let radius = c
        .radius
        .map(|r| positive(r, &path.key("radius")))
        .transpose()?
        .unwrap_or(0.0);
    if !(c.alpha > 0.0 && c.alpha < 1.0) {
        return Err(BuildError::new(
            &path.key("alpha"),
            format!("must be between 0 and 1 (exclusive), got {}", c.alpha),
        ));
    }
    let bandwidth_nm = positive(c.bandwidth_nm, &path.key("bandwidth_nm"))?;
    Ok(c.enabled.then_some(CausticSettings {
        photons,
        radius,
        alpha: c.alpha as f32,
        bandwidth_nm,
    }))
}

fn whitted_settings(w: &WhittedDef, ctx: &Context, path: &KeyPath) -> Result<WhittedSettings> {
    let termination = match &w.termination {
        TerminationDef::Background => None,
        TerminationDef::Spectrum(s) => {
            Some(spectrum(s, Role::Emission, ctx, &path.key("termination"))?)
        }
    };
    let min_throughput = non_negative(w.min_throughput, &path.key("min_throughput"))?;
    Ok(WhittedSettings {
        ka: non_negative(w.ka, &path.key("ka"))?,
        kd: non_negative(w.kd, &path.key("kd"))?,
        ks: non_negative(w.ks, &path.key("ks"))?,
        kr: non_negative(w.kr, &path.key("kr"))?,
        kt: non_negative(w.kt, &path.key("kt"))?,
        ambient_always: w.ambient == AmbientRule::Always,
        opaque_shadows: w.shadows == ShadowRule::Opaque,
        min_throughput,
        termination,
        dispersion: match w.dispersion {
            DispersionDef::Split => Dispersion::Split,
            DispersionDef::Terminate => Dispersion::Terminate,
        },
        glossy_samples: int_in(w.glossy_samples, 1, 1024, &path.key("glossy_samples"))?,
        env_samples: match w.env_samples {
            Some(n) => int_in(n, 0, 1024, &path.key("env_samples"))?,
            None => 0,
        },
    })
}

/// The Whitted tree's shadow rays to the background when the scene does
/// not say: [`ENV_SAMPLES`] for a background that is a light of its own
/// (an environment map, the sky model), none for the classic backgrounds, which the tree
/// sees only as the colour of the rays that leave.
fn default_env_samples(w: &WhittedDef, background: &Background) -> Option<u32> {
    match (w.env_samples, background) {
        (None, Background::EnvMap(_) | Background::SkyModel(_)) => Some(ENV_SAMPLES),
        _ => None,
    }
}

/// `env_samples` for an environment map when the scene gives none.
const ENV_SAMPLES: u32 = 4;

/// Refuses a film whose pixels would not fit in memory without a spectral
/// film ([`film::check_film_memory`], docs/design.md §7); the command line
/// checks again with the bins of its spectral output.
pub fn check_resolution(width: u32, height: u32) -> std::result::Result<(), String> {
    film::check_film_memory(width, height, 0).map_err(|e| e.to_string())
}

fn camera(c: &CameraDef, path: &KeyPath) -> Result<Camera> {
    let (CameraDef::Perspective {
        position, look_at, ..
    }
    | CameraDef::Orthographic {
        position, look_at, ..
    }) = c;
    view_distance(position, look_at, path)?;
    match c {
        CameraDef::Perspective {
            position,
            look_at,
            up,
            fov_deg,
        } => Camera::perspective(
            vec3(position, &path.key("position"))?,
            vec3(look_at, &path.key("look_at"))?,
            vec3(up, &path.key("up"))?,
            fov(*fov_deg, &path.key("fov_deg"))?,
        ),
        CameraDef::Orthographic {
            position,
            look_at,
            up,
            height_m,
        } => Camera::orthographic(
            vec3(position, &path.key("position"))?,
            vec3(look_at, &path.key("look_at"))?,
            vec3(up, &path.key("up"))?,
            positive(*height_m, &path.key("height_m"))?,
        ),
    }
    .map_err(|e| {
        // Point at the key the camera refused.
        let key = match e {
            GeometryError::CameraLookAtIsPosition { .. } => "look_at",
            GeometryError::CameraUpParallel { .. } => "up",
            GeometryError::CameraFov { .. } => "fov_deg",
            GeometryError::CameraHeight { .. } => "height_m",
            _ => "position",
        };
        BuildError::new(&path.key(key), e.to_string())
    })
}

/// A perspective camera's vertical field of view, degrees, in (0, 180).
fn fov(v: f64, path: &KeyPath) -> Result<f32> {
    let deg = finite(v, path)?;
    if deg > 0.0 && deg < 180.0 {
        Ok(deg)
    } else {
        Err(BuildError::new(
            path,
            format!(
                "must be a field of view in (0, 180) degrees, got {}",
                shown(v)
            ),
        ))
    }
}

/// Checks that the camera's view direction, look_at − position, can be
/// normalised in f32: its squared length must be finite. The error names
/// whichever of the two points lies farther out.
fn view_distance(position: &Vec3Def, look_at: &Vec3Def, path: &KeyPath) -> Result<()> {
    let p = vec3(position, &path.key("position"))?;
    let l = vec3(look_at, &path.key("look_at"))?;
    if (l - p).length_squared().is_finite() {
        return Ok(());
    }
    let key = if p.as_dvec3().length() >= l.as_dvec3().length() {
        "position"
    } else {
        "look_at"
    };
    let d = [0, 1, 2].map(|k| look_at[k] - position[k]);
    let distance = d.iter().map(|x| x * x).sum::<f64>().sqrt();
    Err(BuildError::new(
        &path.key(key),
        format!(
            "puts look_at {} m from position; at most {} m, so that its square fits in 32 bits",
            short(distance),
            short((f32::MAX as f64).sqrt())
        ),
    ))
}
