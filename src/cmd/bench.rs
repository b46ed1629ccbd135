//! `newton bench`: render speed on named scenes, the colour noise of the two
//! dispersion modes, the photon mapper's speed and convergence, and the BVH
//! on meshes of 10³ to 10⁶ triangles (docs/design.md §8). Every line it
//! prints starts with `bench: `; the README explains each.
//!
//! This file holds the options, the order of the benchmarks and the render
//! speed of the scenes; [`convergence`] measures error against time, and
//! [`meshes`] the mesh scaling and instancing.

mod convergence;
mod meshes;

use clap::Args;
use newton::integrator::{render, RenderStats};
use newton::material::{
    Dielectric, FresnelModel, ImageTexture, Material, Textured, TrowbridgeReitz, UvTransform, Wrap,
};
use newton::optics::Ior;
use newton::scene::sky_model::{SkyLight, SkyModel};
use newton::scene::{self, Background, Emitters, Scene, SceneSphere};
use newton::spectrum::rgb::RgbToSpectrumTable;
use newton::spectrum::Spectrum;
use newton::util::hash::mix64;
use std::path::Path;
use std::sync::Arc;
use std::time::Instant;

use super::{summary, with_threads, Failure};

/// The options of `newton bench`: the size and samples of the renders, how
/// many times each is timed, and the threads.
#[derive(Args)]
pub struct BenchArgs {
    /// Image width, pixels.
    #[arg(long, allow_negative_numbers = true, default_value_t = 320, value_parser = clap::value_parser!(u32).range(1..=4096))]
    width: u32,
    /// Image height, pixels.
    #[arg(long, allow_negative_numbers = true, default_value_t = 200, value_parser = clap::value_parser!(u32).range(1..=4096))]
    height: u32,
    /// Samples per pixel.
    #[arg(long, allow_negative_numbers = true, default_value_t = 16, value_parser = clap::value_parser!(u32).range(1..=4096))]
    spp: u32,
    /// Timed runs; the median is reported.
    #[arg(long, allow_negative_numbers = true, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100))]
    runs: u32,
    /// Worker threads (default: one per core).
    #[arg(long, allow_negative_numbers = true, value_parser = clap::value_parser!(u32).range(1..=1024))]
    threads: Option<u32>,
}

/// Runs every benchmark, in the order the README describes.
pub fn run(args: BenchArgs) -> Result<(), Failure> {
    for (name, source) in scene::BENCH_SCENES {
        bench_scene(&args, name, parse(name, source)?)?;
    }
    soap_bubble_variants(&args)?;
    textured_floor(&args)?;
    let (name, source) = scene::PATH_BENCH_SCENE;
    bench_scene(&args, name, parse(name, source)?)?;
    rough_and_smooth(&args)?;
    curved_and_straight(&args)?;
    bent_light(&args)?;
    convergence::dispersion(&args)?;
    convergence::caustics(&args)?;
    meshes::run(&args)
}

/// The bench scene `name` from its `source`; a scene error is a usage error.
fn parse(name: &str, source: &str) -> Result<Scene, Failure> {
    scene::parse_scene(source, name, Path::new(".")).map_err(Failure::usage)
}

/// The bubbles again, first with smooth films (no swirl texture), then with
/// every film made a solid water sphere: what the thin-film evaluation and
/// its noise texture cost against a plain dielectric.
fn soap_bubble_variants(args: &BenchArgs) -> Result<(), Failure> {
    let bubbles = || parse("soap-bubbles", scene::BENCH_SCENES[2].1);
    let mut smooth = bubbles()?;
    for m in &mut smooth.materials {
        if let Material::SoapFilm(f) = m {
            f.thickness = f.thickness.clone().without_swirl();
        }
    }
    bench_scene(args, "soap-bubbles without swirls", smooth)?;
    let mut glass = bubbles()?;
    for m in &mut glass.materials {
        if matches!(m, Material::SoapFilm(_)) {
            *m = Material::Dielectric(Dielectric {
                ior: Ior::constant(1.333).map_err(Failure::runtime)?.into(),
                sigma_a_per_m: Spectrum::constant(0.0).map_err(Failure::runtime)?,
                fresnel: FresnelModel::Exact,
                roughness: None,
                multiple_scattering: false,
            });
        }
    }
    bench_scene(args, "soap-bubbles as water spheres", glass)
}

/// What an image texture costs: the default scene with its floor's
/// checkerboard replaced by a 1024 × 1024 picture of random colours, one
/// picture per 3 m, so that neighbouring lookups rarely share a cache line;
/// then the same floor lit by the world, the sky model, through the
/// Whitted tree's shadow rays to the background.
fn textured_floor(args: &BenchArgs) -> Result<(), Failure> {
    let (name, source) = scene::BENCH_SCENES[0];
    let size = 1024;
    let table = RgbToSpectrumTable::srgb();
    let rgb: Vec<[f32; 3]> = (0..size * size)
        .map(|i| {
            let h = mix64(i as u64);
            let channel = |k: u32| ((h >> (16 * k)) & 0xffff) as f32 / 65535.0;
            [channel(0), channel(1), channel(2)]
        })
        .collect();
    let transform = UvTransform {
        scale: glam::Vec2::splat(1.0 / 3.0),
        ..UvTransform::IDENTITY
    };
    let texture = ImageTexture::rgb((size, size), &rgb, table, Wrap::Repeat, transform)
        .ok_or_else(|| Failure::runtime("the bench texture has no texels"))?;
    let texture = Arc::new(texture);
    let textured = || -> Result<Scene, Failure> {
        let mut scene = parse(name, source)?;
        for m in &mut scene.materials {
            if let Material::Diffuse(d) = m {
                if matches!(d.reflectance, Textured::Checker(_)) {
                    d.reflectance = Textured::Image(texture.clone());
                }
            }
        }
        Ok(scene)
    };
    bench_scene(
        args,
        "default with a 1024² image texture on the floor",
        textured()?,
    )?;
    // The same lit by the world: the Hošek–Wilkie sky, its sun 30° high,
    // drawn by importance sampling from every diffuse hit of the tree
    let model = SkyModel::new(30f64.to_radians(), 3.0, 0.3).map_err(Failure::runtime)?;
    let sky = SkyLight::new(model).map_err(Failure::runtime)?;
    let mut scene = textured()?;
    scene.background = Background::SkyModel(Arc::new(sky));
    scene.settings.whitted.env_samples = 4;
    let sphere = SceneSphere::around(&scene.accel.bounds());
    scene.emitters = Emitters::new(&scene.lights, &scene.background, &sphere);
    bench_scene(args, "the textured floor lit by the sky model", scene)
}

/// What a rough surface costs against a smooth one: the path tracer's
/// scene with its copper roughened to α = 0.25, and the rough metals (the
/// Whitted tree with distribution rays) against the same spheres smooth.
fn rough_and_smooth(args: &BenchArgs) -> Result<(), Failure> {
    let (name, source) = scene::PATH_BENCH_SCENE;
    let mut path = parse(name, source)?;
    for m in &mut path.materials {
        if let Material::Conductor(c) = m {
            c.roughness = Some(TrowbridgeReitz::new(0.25, 0.25).into());
        }
    }
    bench_scene(
        args,
        "glass-and-copper (path) with rough copper, α = 0.25",
        path,
    )?;
    let (name, source) = scene::ROUGH_BENCH_SCENE;
    let rough = parse(name, source)?;
    let mut smooth = parse(name, source)?;
    for m in &mut smooth.materials {
        if let Material::Conductor(c) = m {
            c.roughness = None;
        }
    }
    bench_scene(args, name, rough)?;
    bench_scene(args, "rough-metals with every metal smooth", smooth)
}

/// Curved rays cost more: the same view with and without its atmosphere.
fn curved_and_straight(args: &BenchArgs) -> Result<(), Failure> {
    let (name, source) = scene::CURVED_BENCH_SCENE;
    let curved = parse(name, source)?;
    let mut straight = parse(name, source)?;
    straight.atmosphere = None;
    bench_scene(args, name, curved)?;
    bench_scene(
        args,
        "mirage-road without its atmosphere (straight rays)",
        straight,
    )
}

/// Bent light at a quarter of the bench's size in each direction: a
/// green-flash sample takes four rays of up to 2000 km each.
fn bent_light(args: &BenchArgs) -> Result<(), Failure> {
    let quarter = BenchArgs {
        width: (args.width / 4).max(1),
        height: (args.height / 4).max(1),
        ..*args
    };
    for (name, source) in scene::BENT_LIGHT_BENCH_SCENES {
        bench_scene(&quarter, name, parse(name, source)?)?;
    }
    Ok(())
}

/// Renders `scene` `args.runs` times at the bench settings and prints the
/// median speed.
fn bench_scene(args: &BenchArgs, name: &str, mut scene: Scene) -> Result<(), Failure> {
    scene.settings.width = args.width;
    scene.settings.height = args.height;
    scene.settings.spp = args.spp;
    let mut times = Vec::with_capacity(args.runs as usize);
    let mut stats = RenderStats::default();
    for _ in 0..args.runs {
        let start = Instant::now();
        let (_, st) =
            with_threads(args.threads, || render(&scene, &|_| {}))?.map_err(Failure::runtime)?;
        times.push(start.elapsed().as_secs_f64());
        stats = st;
    }
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    outln!(
        "bench: {name}, {}, {:.2} µs per ray (median of {} runs; threads: {})",
        summary(&scene.settings, &stats, median),
        median / stats.rays.max(1) as f64 * 1e6,
        args.runs,
        threads_label(args.threads, |n| n.to_string())
    );
    Ok(())
}

/// `all cores` when no thread count was given, else `count(n)`.
fn threads_label(threads: Option<u32>, count: impl Fn(u32) -> String) -> String {
    threads.map_or("all cores".to_string(), count)
}

/// A bench scene from its source, at half the bench width and the scene's
/// own aspect ratio.
fn half_width_scene(args: &BenchArgs, name: &str, source: &str) -> Result<Scene, Failure> {
    let mut s = parse(name, source)?;
    let (w, h) = (s.settings.width, s.settings.height);
    s.settings.width = (args.width / 2).max(1);
    s.settings.height = (args.width / 2 * h / w).max(1);
    Ok(s)
}

/// Renders `scene` with the bench's threads: its linear-sRGB image and the
/// seconds it took.
fn timed_srgb(args: &BenchArgs, scene: &Scene) -> Result<(Vec<[f32; 3]>, f64), Failure> {
    let start = Instant::now();
    let (film, _) =
        with_threads(args.threads, || render(scene, &|_| {}))?.map_err(Failure::runtime)?;
    Ok((film.to_linear_srgb(), start.elapsed().as_secs_f64()))
}

/// The RMS over pixels of the Euclidean linear-sRGB difference of two images.
fn rms_difference(image: &[[f32; 3]], reference: &[[f32; 3]]) -> f64 {
    let sum: f64 = image
        .iter()
        .zip(reference)
        .map(|(a, b)| (0..3).map(|c| ((a[c] - b[c]) as f64).powi(2)).sum::<f64>())
        .sum();
    (sum / image.len() as f64).sqrt()
}
