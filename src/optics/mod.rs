//! Pure optics: functions of directions, cosines and indices, knowing nothing of
//! materials or scenes (pbrt-v4's `util/scattering.h` in spirit); it uses only
//! `spectrum` (docs/design.md §1).
//!
//! - At an interface: [`reflect`](mod@reflect), [`refract`](mod@refract),
//!   [`fresnel`] (dielectric and conductor, s and p, Schlick), [`thin_film`]
//!   (films and multilayers), with the [`complex`] arithmetic they share;
//!   [`mueller`] (polarised light: Stokes vectors, Mueller matrices, their
//!   frames, and the matrices of interfaces, metals and films).
//! - In a medium: [`dispersion`] (n(λ) laws and the named glasses),
//!   [`beer`] (Beer–Lambert absorption).
//! - Along curved rays: [`gradient`] (the ray equation in a graded index),
//!   [`air`] (the refractivity and scattering of an atmosphere), and
//!   [`schwarzschild`] and [`black_hole`] (light near a black hole).
//!
//! Directions follow docs/design.md §3: `wo` points from the surface towards the
//! viewer, `wi` towards the light or the sampled direction, both unit vectors.

pub mod air;
pub mod beer;
pub mod black_hole;
pub mod complex;
pub mod dispersion;
pub mod fresnel;
pub mod gradient;
pub mod mueller;
pub mod reflect;
pub mod refract;
pub mod schwarzschild;
pub mod thin_film;

pub use beer::beer_transmittance;
pub use dispersion::{ior_citation, named_ior, Ior, IorModel, GLASS_NAMES};
pub use fresnel::{
    fr_conductor, fr_conductor4, fr_conductor_sp, fr_dielectric, fr_dielectric4, fr_dielectric_sp,
    fr_schlick, fr_schlick4,
};
pub use reflect::{reflect, reflect_incident};
pub use refract::{critical_angle_rad, refract, refract_incident};
