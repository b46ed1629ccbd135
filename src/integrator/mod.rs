//! Integrators: turn a scene into a film. The render loop schedules image tiles
//! on rayon's thread pool; the ray tree of one sample is in [`whitted`].

pub mod camera_path;
pub mod caustics;
pub mod curved;
pub mod lensed;
pub mod media;
pub mod path;
pub mod render;
pub mod whitted;

pub use render::{render, render_spectral, RenderStats, TILE_SIZE};
