//! Rays near a scene's `[black_hole]`: each camera ray is followed along its
//! null geodesic ([`crate::optics::black_hole`]) to the horizon (black), the
//! accretion disk (its blackbody, shifted per wavelength) or infinity (the
//! background, looked up in the ray's bent direction). Gravity bends every
//! wavelength alike, so one geodesic serves the ray's four wavelengths; only
//! the disk's frequency shift acts on each wavelength separately.

use crate::geometry::Ray;
use crate::optics::black_hole::{BlackHole, Lensed};
use crate::scene::Scene;
use crate::spectrum::{SampledSpectrum, SampledWavelengths};

/// The radiance arriving at the camera along `ray`.
pub fn radiance(
    scene: &Scene,
    hole: &BlackHole,
    ray: &Ray,
    wl: &SampledWavelengths,
) -> SampledSpectrum {
    match hole.trace(ray.origin.as_dvec3(), ray.dir.as_dvec3().normalize()) {
        Lensed::Captured => SampledSpectrum::ZERO,
        Lensed::Escaped(dir) => scene.background.eval(dir.as_vec3(), wl),
        Lensed::Disk { r, g } => match &hole.disk {
            Some(disk) => disk.radiance(r, g, wl),
            None => SampledSpectrum::ZERO,
        },
    }
}
