//! Geometry: rays, frames, bounds, transforms, shapes, the BVH, cameras and
//! pixel reconstruction filters.
//!
//! This module sits at the bottom of newton's layering, beside `spectrum`
//! (see docs/design.md §1): it depends on `glam`, `rayon`, `tobj` and
//! `thiserror`, never on another newton module. Conventions
//! (docs/design.md §3):
//!
//! - right-handed world, y up, lengths in metres, angles in degrees at the API
//!   (radians inside);
//! - ray directions are unit vectors by convention; every intersection routine
//!   still works for any non-zero direction, with `t` then measured in units of
//!   `|dir|`;
//! - normals of closed shapes (sphere, box) point outwards; triangles and planes
//!   have a front face, given by the counter-clockwise winding `v0 → v1 → v2`
//!   for triangles and by the stated normal for planes;
//! - secondary rays start at [`offset_origin`], the hit point moved by a small
//!   ε along the normal to the side the new ray leaves towards.
//!
//! The entry points are [`Primitive`] (one enum over all shapes), [`Accel`]
//! (the BVH plus a list of unbounded planes), [`Camera`] and [`Filter`].

mod bounds;
mod bvh;
mod camera;
#[cfg(test)]
pub(crate) mod chi2;
mod cuboid;
pub mod distribution;
mod error;
mod filter;
mod frame;
mod instance;
mod lens;
mod mesh;
mod obj;
mod plane;
mod ply;
mod ray;
pub mod sampling;
mod shape;
mod sphere;
mod transform;
mod triangle;

pub use bounds::Aabb;
pub use bvh::Accel;
pub use camera::{Camera, OrthographicCamera, PerspectiveCamera};
pub use cuboid::Cuboid;
pub use error::GeometryError;
pub use filter::Filter;
pub use frame::Frame;
pub use instance::Instance;
pub use lens::Lens;
pub use mesh::{mesh_triangles, mesh_triangles_with_uvs, IndexedMesh};
pub use obj::{load_obj, ObjMesh};
pub use plane::Plane;
pub use ply::{load_ply, parse_ply, PlyMesh};
pub use ray::{offset_origin, Ray, DEFAULT_EPS_SCALE};
pub use shape::{Hit, Primitive, INSIDE_PROBE};
pub use sphere::Sphere;
pub use transform::Transform;
pub use triangle::{watertight, Triangle, WatertightRay};
