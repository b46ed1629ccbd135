//! Polarised light as pure optics: Stokes vectors, Mueller matrices, their
//! reference frames, ideal elements, and the Mueller matrices of interfaces,
//! conductors and thin-film stacks from their complex Fresnel amplitudes
//! (issue 21's first step; no material or integrator uses it yet).
//!
//! # Stokes vectors and their frames
//!
//! A Stokes vector S = (S0, S1, S2, S3) describes a beam only together with a
//! **frame**: its propagation direction `forward` (unit) and a **basis vector**
//! x ⟂ `forward` (unit), with y = `forward` × x, so (x, y, `forward`) is
//! right-handed. A viewer facing the oncoming beam (`forward` pointing at
//! them) sees x to the right and y up. With the complex field amplitudes
//! E_x, E_y of fields varying as e^{i(kz − ωt)} (newton's convention,
//! [`complex`](super::complex); Born & Wolf, *Principles of Optics*, §1.4.2):
//!
//! ```text
//! S0 = |E_x|² + |E_y|²        S2 = 2 Re(E_x E_y*)
//! S1 = |E_x|² − |E_y|²        S3 = 2 Im(E_x E_y*)
//! ```
//!
//! - **S1 > 0**: linear polarisation along x (the basis vector).
//! - **S2 > 0**: linear polarisation at +45°, between x and y; angles of
//!   polarisation grow from x towards y, counter-clockwise as the viewer
//!   facing the beam sees it.
//! - **S3 > 0**: right-handed circular polarisation, the field turning
//!   *clockwise* as the viewer facing the oncoming beam sees it (Born & Wolf
//!   §1.4.2; Hecht, *Optics*, 5th ed., §8.1.2). For E_x = 1, E_y = −i: E = (cos ωt, −sin ωt), x then −y.
//!
//! These are Mitsuba 3's conventions (`include/mitsuba/render/mueller.h`:
//! Stokes vectors "observed from the view of the sensor, looking back along the
//! propagation direction"; its quarter-wave `linear_retarder` turns +45°
//! light into S3 = −1 through a horizontal fast axis, as [`linear_retarder`]
//! does). Its `fresnel_polarized` writes amplitudes for e^{+iωt} (the conjugates of
//! newton's), so its `specular_reflection` has the opposite signs on the
//! Im(r_s r_p*) terms and yields the same matrices as [`reflection`].
//!
//! # Mueller matrices
//!
//! A [`Mueller`] matrix maps a Stokes vector in its *input* frame to one in its
//! *output* frame, S' = M S (row-major, `.0[row][column]`). Products compose
//! right to left: light meeting M₁ then M₂ is M₂ M₁. An element whose matrix
//! is known in one pair of frames is re-expressed in others by
//! [`rotate_mueller_basis`]; [`rotator`] is the change of basis:
//!
//! - [`rotator`]`(θ)` re-expresses a Stokes vector in the basis x' obtained by
//!   turning x by **θ counter-clockwise about `forward`** (the right-hand rule
//!   about `forward`; counter-clockwise as the viewer facing the beam sees
//!   it). Linear light at angle α is at α − θ in the new basis.
//! - [`rotated_element`]`(θ, M)` = R(−θ) M R(θ) is the element M turned by θ
//!   in the same sense (a polariser's axis from x to θ).
//!
//! Elements: [`linear_polariser`], [`diattenuator`], [`linear_retarder`]
//! (quarter wave: π/2, half wave: π), [`depolariser`].
//!
//! # Interfaces: the s/p frames
//!
//! At a surface, s = [`s_basis`]`(wi, n)` is perpendicular to the plane of
//! incidence. Every wave there (incident, reflected, transmitted) is expressed
//! in the frame (its direction of travel, x = s), so its y axis is
//! p = `forward` × s. These are Born & Wolf's orientations (§1.5.2), in which
//! the amplitudes r_s, r_p, t_s, t_p of [`thin_film`](super::thin_film) hold
//! (r_p = −r_s at normal incidence), and the Jones matrix is diag(r_s, r_p).
//! Its Mueller matrix ([`from_jones_diagonal`]; Chipman, Lam & Young,
//! *Polarized Light and Optical Systems*, ch. 6; Born & Wolf §1.4.2) is
//!
//! ```text
//!       ⎡ |r_s|²+|r_p|²  |r_s|²−|r_p|²    0     0  ⎤
//! M = ½ ⎢ |r_s|²−|r_p|²  |r_s|²+|r_p|²    0     0  ⎥      C + iD = r_s r_p*
//!       ⎢       0              0         2C   −2D  ⎥
//!       ⎣       0              0         2D    2C  ⎦
//! ```
//!
//! from the input frame (−`wi`, s) to the output frame (`wo`, s) for
//! reflection, (refracted direction, s) for transmission (with the power
//! factor that makes M₀₀ the transmittance). The phase difference
//! δ = arg r_s − arg r_p is atan2(M₃₂, M₂₂): a retarder of δ (total internal
//! reflection) or an elliptical polariser (metals). [`reflection`] and
//! [`transmission`] take any [`FilmResponse`](super::thin_film::FilmResponse)
//! (an interface, a film, a stack); [`dielectric_reflection`],
//! [`dielectric_transmission`] and [`conductor_reflection`] evaluate the bare
//! interface.
//!
//! # Precision and the 4-wavelength layout
//!
//! [`Stokes`] and [`Mueller`] are f64 at one wavelength, as
//! [`FilmResponse`](super::thin_film::FilmResponse) is: phases of films need
//! it, and the tests compare with independent f64 computations to 1e-12.
//! Rays carry [`Stokes4`] and interactions [`Mueller4`]: f32, one `glam::Vec4`
//! per component holding the component at the ray's four wavelengths
//! (structure of arrays). S0 of a [`Stokes4`] is then the `Vec4` of the
//! unpolarised mode's [`SampledSpectrum`](crate::spectrum::SampledSpectrum), and M S is 16 four-wide multiply-adds, the four wavelengths in one
//! SIMD register, as the unpolarised mode's spectra are. They are built from
//! four f64 lanes ([`Mueller4::from_lanes`], rounded once, like
//! [`thin_film4`](super::thin_film::thin_film4)) or from one matrix that does
//! not depend on wavelength ([`Mueller4::splat`]: rotators, ideal elements).
//!
//! Frames are geometry (`glam::Vec3`, f32), the angles between them computed in
//! f64. docs/polarisation.md gathers the conventions.

mod elements;
mod frame;
mod interface;
mod lanes;

pub use elements::{depolariser, diattenuator, linear_polariser, linear_retarder, rotated_element};
pub use frame::{
    rotate_mueller_basis, rotate_mueller_basis_collinear, rotate_stokes_basis, rotator, s_basis,
    stokes_basis,
};
pub use interface::{
    conductor_reflection, conductor_response, dielectric_reflection, dielectric_response,
    dielectric_transmission, from_jones_diagonal, reflection, transmission,
};
pub use lanes::{Mueller4, Stokes4};

use std::ops::{Add, Mul};

/// A Stokes vector (S0, S1, S2, S3) at one wavelength, in a frame given
/// alongside it (conventions in the [module docs](self)). S0 is the
/// intensity, in the radiometric unit of the quantity carried (radiance,
/// power…); S1–S3 are in the same unit, with S1² + S2² + S3² ≤ S0².
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Stokes(pub [f64; 4]);

impl Stokes {
    /// (S0, S1, S2, S3).
    #[inline]
    pub fn new(s0: f64, s1: f64, s2: f64, s3: f64) -> Self {
        Self([s0, s1, s2, s3])
    }

    /// Unpolarised light of intensity `s0`: (s0, 0, 0, 0).
    #[inline]
    pub fn unpolarised(s0: f64) -> Self {
        Self([s0, 0.0, 0.0, 0.0])
    }

    /// Linear polarisation of intensity `s0` at `angle_rad` from the basis
    /// vector towards y: s0 (1, cos 2α, sin 2α, 0).
    #[inline]
    pub fn linear(s0: f64, angle_rad: f64) -> Self {
        let (s, c) = (2.0 * angle_rad).sin_cos();
        Self([s0, s0 * c, s0 * s, 0.0])
    }

    /// Right-handed circular polarisation (clockwise as the viewer facing
    /// the beam sees it) of intensity `s0`: (s0, 0, 0, s0).
    #[inline]
    pub fn right_circular(s0: f64) -> Self {
        Self([s0, 0.0, 0.0, s0])
    }

    /// S0, the intensity.
    #[inline]
    pub fn intensity(&self) -> f64 {
        self.0[0]
    }

    /// Degree of polarisation √(S1² + S2² + S3²) / S0 (0 where S0 = 0).
    pub fn degree_of_polarisation(&self) -> f64 {
        let [s0, s1, s2, s3] = self.0;
        if s0 == 0.0 {
            return 0.0;
        }
        (s1 * s1 + s2 * s2 + s3 * s3).sqrt() / s0
    }

    /// Degree of linear polarisation √(S1² + S2²) / S0 (0 where S0 = 0).
    pub fn degree_of_linear_polarisation(&self) -> f64 {
        let [s0, s1, s2, _] = self.0;
        if s0 == 0.0 {
            return 0.0;
        }
        s1.hypot(s2) / s0
    }

    /// Angle of linear polarisation ½ atan2(S2, S1), radians in (−π/2, π/2],
    /// from the basis vector towards y.
    #[inline]
    pub fn angle_of_linear_polarisation_rad(&self) -> f64 {
        0.5 * self.0[2].atan2(self.0[1])
    }
}

/// A real 4 × 4 Mueller matrix at one wavelength, row-major (`0[row][column]`),
/// mapping a [`Stokes`] vector in its input frame to its output frame
/// (conventions in the [module docs](self)). Dimensionless.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Mueller(pub [[f64; 4]; 4]);

impl Mueller {
    /// The identity: light passes unchanged.
    pub const IDENTITY: Self = Self([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, 1.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ]);

    /// All zero: nothing passes.
    pub const ZERO: Self = Self([[0.0; 4]; 4]);

    /// The transpose Mᵀ (for a rotator, its inverse R(−θ)).
    pub fn transpose(&self) -> Self {
        Self(std::array::from_fn(|i| {
            std::array::from_fn(|j| self.0[j][i])
        }))
    }

    /// Every entry times `s` (an absorber of transmittance `s` applied).
    pub fn scale(&self, s: f64) -> Self {
        Self(self.0.map(|row| row.map(|x| x * s)))
    }

    /// The largest |entry| of `self − other` (for tests and tolerances).
    pub fn max_abs_diff(&self, other: &Self) -> f64 {
        (0..16)
            .map(|k| (self.0[k / 4][k % 4] - other.0[k / 4][k % 4]).abs())
            .fold(0.0, f64::max)
    }
}

/// The product M N: N applied first, then M.
impl Mul for Mueller {
    type Output = Self;
    fn mul(self, n: Self) -> Self {
        Self(std::array::from_fn(|i| {
            std::array::from_fn(|j| (0..4).map(|k| self.0[i][k] * n.0[k][j]).sum())
        }))
    }
}

/// M S: the Stokes vector after the element.
impl Mul<Stokes> for Mueller {
    type Output = Stokes;
    fn mul(self, s: Stokes) -> Stokes {
        Stokes(std::array::from_fn(|i| {
            (0..4).map(|k| self.0[i][k] * s.0[k]).sum()
        }))
    }
}

/// The sum of two matrices (light split into two paths and recombined
/// incoherently: reflected plus transmitted, or a mixture of two elements).
impl Add for Mueller {
    type Output = Self;
    fn add(self, n: Self) -> Self {
        Self(std::array::from_fn(|i| {
            std::array::from_fn(|j| self.0[i][j] + n.0[i][j])
        }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    // Linear light at α has AoLP α and DoLP 1; circular light DoP 1 and
    // DoLP 0; unpolarised DoP 0 (Hecht ch. 8's definitions). Tolerance: a few
    // f64 roundings of values ≤ 1.
    #[test]
    fn stokes_constructors_have_the_stated_state() {
        for alpha_deg in [-80.0f64, -45.0, 0.0, 10.0, 45.0, 89.0] {
            let s = Stokes::linear(2.0, alpha_deg.to_radians());
            assert!((s.angle_of_linear_polarisation_rad() - alpha_deg.to_radians()).abs() < 1e-15);
            assert!((s.degree_of_linear_polarisation() - 1.0).abs() < 1e-15);
            assert_eq!(s.intensity(), 2.0);
        }
        let c = Stokes::right_circular(1.0);
        assert_eq!(
            (
                c.degree_of_polarisation(),
                c.degree_of_linear_polarisation()
            ),
            (1.0, 0.0)
        );
        assert_eq!(Stokes::unpolarised(3.0).degree_of_polarisation(), 0.0);
        assert_eq!(Stokes::default().degree_of_polarisation(), 0.0);
        // ±90° are the same state (the AoLP is defined modulo π)
        let v = Stokes::linear(1.0, PI / 2.0);
        assert!((v.0[1] + 1.0).abs() < 1e-15 && v.0[2].abs() < 1e-15);
    }

    // Matrix algebra on exact small integers: products, identity, transpose
    // and the action on a vector are exact.
    #[test]
    fn products_are_exact_on_small_integers() {
        let a = Mueller(std::array::from_fn(|i| {
            std::array::from_fn(|j| (i * 4 + j) as f64 - 7.0)
        }));
        let b = a.transpose();
        assert_eq!(Mueller::IDENTITY * a, a);
        assert_eq!(a * Mueller::IDENTITY, a);
        assert_eq!((a * b).transpose(), b.transpose() * a.transpose());
        let s = Stokes::new(1.0, -2.0, 3.0, 0.5);
        assert_eq!((a * b) * s, a * (b * s));
        assert_eq!((a + b).0[1][2], a.0[1][2] + a.0[2][1]);
        assert_eq!(a.scale(2.0).0[3][3], 2.0 * a.0[3][3]);
        assert_eq!(a.max_abs_diff(&a.scale(2.0)), 8.0);
        assert_eq!(Mueller::ZERO * s, Stokes::default());
    }
}
