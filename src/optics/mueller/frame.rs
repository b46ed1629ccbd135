//! Reference frames of Stokes vectors: the rotator, changes of basis for
//! Stokes vectors and Mueller matrices, and the s axis of a surface (after
//! Mitsuba 3's `mueller.h`; conventions in the [module docs](super)).

use super::Mueller;
use glam::Vec3;

/// The Mueller matrix that re-expresses a Stokes vector in a basis turned by
/// `theta_rad` counter-clockwise about the propagation direction (right-hand
/// rule; counter-clockwise as the viewer facing the beam sees it):
///
/// ```text
///        ⎡ 1    0      0     0 ⎤
/// R(θ) = ⎢ 0  cos 2θ  sin 2θ 0 ⎥      linear light at α is at α − θ after it
///        ⎢ 0 −sin 2θ  cos 2θ 0 ⎥
///        ⎣ 0    0      0     1 ⎦
/// ```
///
/// (Collett, *Polarized Light*, ch. 5; Chipman, Lam & Young, ch. 6; Mitsuba 3's
/// `rotator`). R(θ)ᵀ = R(−θ) is its inverse, and R(π) = I: a Stokes vector
/// does not change when its basis is reversed.
pub fn rotator(theta_rad: f64) -> Mueller {
    let (s, c) = (2.0 * theta_rad).sin_cos();
    Mueller([
        [1.0, 0.0, 0.0, 0.0],
        [0.0, c, s, 0.0],
        [0.0, -s, c, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ])
}

/// A basis vector for a beam travelling along the unit vector `forward`,
/// where no other is given: the first tangent of Duff et al., "Building an
/// Orthonormal Basis, Revisited", JCGT 6(1), 2017 (the `s` of
/// `geometry::Frame::from_normal(forward)`), unit and ⟂ `forward`.
#[inline]
pub fn stokes_basis(forward: Vec3) -> Vec3 {
    let sign = 1.0_f32.copysign(forward.z);
    let a = -1.0 / (sign + forward.z);
    let b = forward.x * forward.y * a;
    Vec3::new(
        1.0 + sign * forward.x * forward.x * a,
        sign * b,
        -sign * forward.x,
    )
}

/// The Mueller matrix that re-expresses a Stokes vector travelling along
/// `forward`, given in the basis `from`, in the basis `to` (both ⟂
/// `forward`; their lengths do not matter): [`rotator`]`(θ)` with θ the angle
/// from `from` to `to`, positive counter-clockwise about `forward`,
/// θ = atan2(forward · (from × to), from · to), in f64.
///
/// For example horizontal light (1, 1, 0, 0) in the basis x reads
/// (1, 0, −1, 0) (linear at −45°) in the basis x turned by +45° (Mitsuba 3's
/// `rotate_stokes_basis`, its `test_mueller.py`).
pub fn rotate_stokes_basis(forward: Vec3, from: Vec3, to: Vec3) -> Mueller {
    let (f, a, b) = (forward.as_dvec3(), from.as_dvec3(), to.as_dvec3());
    rotator(f.dot(a.cross(b)).atan2(a.dot(b)))
}

/// A Mueller matrix `m` that maps Stokes vectors from the input basis
/// `in_from` (beam along `in_forward`) to the output basis `out_from` (beam
/// along `out_forward`), re-expressed from `in_to` to `out_to`:
/// R_out M R_inᵀ, with the rotations of [`rotate_stokes_basis`].
pub fn rotate_mueller_basis(
    m: &Mueller,
    in_forward: Vec3,
    in_from: Vec3,
    in_to: Vec3,
    out_forward: Vec3,
    out_from: Vec3,
    out_to: Vec3,
) -> Mueller {
    let r_in = rotate_stokes_basis(in_forward, in_from, in_to);
    let r_out = rotate_stokes_basis(out_forward, out_from, out_to);
    r_out * *m * r_in.transpose()
}

/// [`rotate_mueller_basis`] for an element whose input and output beams
/// travel along the same `forward` in the same basis (a filter, a wave
/// plate): R M Rᵀ.
pub fn rotate_mueller_basis_collinear(m: &Mueller, forward: Vec3, from: Vec3, to: Vec3) -> Mueller {
    let r = rotate_stokes_basis(forward, from, to);
    r * *m * r.transpose()
}

/// The s axis of light arriving at a surface of unit normal `n` from the
/// unit direction `wi` (pointing away from the surface, towards where the
/// light comes from): s = (wi × n) / |wi × n|, perpendicular to the plane of
/// incidence and so to the incident (−`wi`), reflected and refracted
/// directions. Each of those waves is then in the frame (its direction, s),
/// the frames of [`reflection`](super::reflection) and
/// [`transmission`](super::transmission).
///
/// At normal incidence (|wi × n| < 1e-5, i.e. within 1e-5 rad of the normal)
/// there is no plane of incidence; any s ⟂ `n` serves, as the Mueller matrices
/// there do not depend on it (up to O(θ²) ≈ 1e-10, below f32 resolution), and
/// [`stokes_basis`]`(n)` is returned.
pub fn s_basis(wi: Vec3, n: Vec3) -> Vec3 {
    let s = wi.cross(n);
    let len2 = s.length_squared();
    if len2 < 1e-10 {
        return stokes_basis(n);
    }
    s / len2.sqrt()
}

#[cfg(test)]
mod tests {
    use super::super::{dielectric_reflection, linear_polariser, rotated_element, Stokes};
    use super::*;
    use glam::Quat;
    use std::f32::consts::FRAC_PI_4;

    /// f32 unit vectors, turned in f32 and measured in f64: the angles carry
    /// ~1e-7 rad, the Stokes entries (≤ 1) 2e-7 after the doubling; 1e-6 is
    /// that with a margin.
    const TOL: f64 = 1e-6;

    fn close(a: Stokes, b: Stokes) -> bool {
        (0..4).all(|k| (a.0[k] - b.0[k]).abs() < TOL)
    }

    /// `v` turned by `angle` counter-clockwise about the unit `axis`.
    fn turn(v: Vec3, axis: Vec3, angle: f32) -> Vec3 {
        Quat::from_axis_angle(axis, angle) * v
    }

    // Mitsuba 3's test_mueller.py, test07: beam along +z, basis x. Turning the
    // basis by 90° makes horizontal light vertical (S1 flips, and S2 with it);
    // by +45° it reads −45°, by −45° it reads +45°.
    #[test]
    fn turning_the_basis_by_90_degrees_flips_s1_and_s2() {
        let w = Vec3::Z;
        let b0 = stokes_basis(w);
        assert_eq!(b0, Vec3::X);
        let b90 = turn(b0, w, 2.0 * FRAC_PI_4);
        assert!((b90 - Vec3::Y).length() < 1e-7);
        let h = Stokes::new(1.0, 1.0, 0.0, 0.0);
        let d = Stokes::new(1.0, 0.0, 1.0, 0.0);
        let r90 = rotate_stokes_basis(w, b0, b90);
        assert!(close(r90 * h, Stokes::new(1.0, -1.0, 0.0, 0.0)));
        assert!(close(r90 * d, Stokes::new(1.0, 0.0, -1.0, 0.0)));
        let plus = rotate_stokes_basis(w, b0, turn(b0, w, FRAC_PI_4));
        assert!(close(plus * h, Stokes::new(1.0, 0.0, -1.0, 0.0)));
        let minus = rotate_stokes_basis(w, b0, turn(b0, w, -FRAC_PI_4));
        assert!(close(minus * h, Stokes::new(1.0, 0.0, 1.0, 0.0)));
        // Circular light has no orientation
        let c = Stokes::right_circular(1.0);
        assert!(close(plus * c, c));
    }

    // The geometric meaning, for beams in any direction: light polarised
    // along a vector e ⟂ forward is linear at the angle of e measured from the
    // basis x towards y = forward × x, in whichever basis it is expressed.
    #[test]
    fn the_rotation_follows_the_field_direction() {
        let angle_in = |e: Vec3, f: Vec3, x: Vec3| {
            let (e, f, x) = (e.as_dvec3(), f.as_dvec3(), x.as_dvec3());
            e.dot(f.cross(x)).atan2(e.dot(x))
        };
        for f in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::new(0.3, -0.8, 0.52).normalize(),
            Vec3::new(-0.9, 0.1, -0.2).normalize(),
        ] {
            let from = stokes_basis(f);
            for (to_deg, e_deg) in [(30.0f32, 10.0f32), (-70.0, 100.0), (135.0, -20.0)] {
                let to = turn(from, f, to_deg.to_radians());
                let e = turn(from, f, e_deg.to_radians());
                let s_from = Stokes::linear(1.0, angle_in(e, f, from));
                let s_to = Stokes::linear(1.0, angle_in(e, f, to));
                assert!(
                    close(rotate_stokes_basis(f, from, to) * s_from, s_to),
                    "{f} {to_deg}"
                );
                // The basis vectors need not be unit
                assert!(close(
                    rotate_stokes_basis(f, 3.0 * from, 0.5 * to) * s_from,
                    s_to
                ));
            }
        }
    }

    // Rotators form the group SO(2) at twice the angle: R(a) R(b) = R(a + b),
    // R(θ)ᵀ = R(−θ), R(π) = I. f64 rounding of sin, cos: 1e-15.
    #[test]
    fn rotators_compose_and_invert() {
        let (a, b) = (0.4f64, -1.3f64);
        assert!((rotator(a) * rotator(b)).max_abs_diff(&rotator(a + b)) < 1e-15);
        assert!(rotator(a).transpose().max_abs_diff(&rotator(-a)) < 1e-15);
        assert!(rotator(std::f64::consts::PI).max_abs_diff(&Mueller::IDENTITY) < 1e-15);
    }

    // Re-expressing a matrix in other bases and back gives it again, for a
    // reflection whose input and output beams differ.
    #[test]
    fn rotating_a_mueller_matrix_forth_and_back_is_the_identity() {
        let m = dielectric_reflection(0.5, 1.5);
        let (f_in, f_out) = (Vec3::new(0.0, -0.6, -0.8), Vec3::new(0.0, 0.6, -0.8));
        let s = Vec3::X;
        let in_to = turn(s, f_in, 0.7);
        let out_to = turn(s, f_out, -1.9);
        let there = rotate_mueller_basis(&m, f_in, s, in_to, f_out, s, out_to);
        assert!(there.max_abs_diff(&m) > 0.01);
        let back = rotate_mueller_basis(&there, f_in, in_to, s, f_out, out_to, s);
        assert!(back.max_abs_diff(&m) < TOL, "{back:?}");
    }

    // A polariser turned by θ is the polariser expressed in a basis turned by
    // θ and brought back to the original one; and (Mitsuba 3's test08) turning
    // both bases by +45° is turning the element by −45°. The closed form of
    // the turned polariser (Collett ch. 5; Mitsuba's test04):
    // ½ [[1, c, s, 0], [c, c², sc, 0], [s, sc, s², 0], [0, 0, 0, 0]],
    // c = cos 2θ, s = sin 2θ.
    #[test]
    fn a_turned_polariser_is_a_polariser_in_a_turned_basis() {
        let w = Vec3::new(0.2, 0.3, -0.9).normalize();
        let b0 = stokes_basis(w);
        let p = linear_polariser();
        for theta in [0.3f32, 33f32.to_radians(), -1.2] {
            let (s, c) = (2.0 * f64::from(theta)).sin_cos();
            let closed = Mueller([
                [1.0, c, s, 0.0],
                [c, c * c, s * c, 0.0],
                [s, s * c, s * s, 0.0],
                [0.0; 4],
            ])
            .scale(0.5);
            let turned = rotated_element(f64::from(theta), &p);
            assert!(turned.max_abs_diff(&closed) < 1e-15);
            let b_theta = turn(b0, w, theta);
            let in_turned_basis = rotate_mueller_basis_collinear(&p, w, b_theta, b0);
            assert!(in_turned_basis.max_abs_diff(&turned) < TOL, "{theta}");
        }
        let b45 = turn(b0, w, FRAC_PI_4);
        let both = rotate_mueller_basis(&p, w, b0, b45, w, b0, b45);
        let by_minus_45 = rotated_element(-std::f64::consts::FRAC_PI_4, &p);
        assert!(both.max_abs_diff(&by_minus_45) < TOL);
    }

    // s is unit and perpendicular to the plane of incidence: to wi, n, the
    // mirror direction and the refracted one; at normal incidence any unit
    // vector ⟂ n. 1e-6: f32 cross products and normalisation of unit vectors.
    #[test]
    fn s_is_perpendicular_to_the_plane_of_incidence() {
        let n = Vec3::new(0.1, 0.9, -0.2).normalize();
        for wi in [
            Vec3::new(0.5, 0.7, 0.1).normalize(),
            Vec3::new(-0.9, 0.05, 0.3).normalize(),
            n,
            -n,
        ] {
            let s = s_basis(wi, n);
            assert!((s.length() - 1.0).abs() < 1e-6);
            let wo = -wi + 2.0 * wi.dot(n) * n;
            let wt = crate::optics::refract(wi, n, 1.5).unwrap_or(-n);
            for v in [wi, n, wo, wt] {
                assert!(s.dot(v).abs() < 1e-6, "{wi}: s {s}, {v}");
            }
        }
        for f in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::new(0.6, 0.0, 0.8),
            Vec3::new(0.0, -1.0, 0.0),
        ] {
            let x = stokes_basis(f);
            assert!(
                (x.length() - 1.0).abs() < 1e-6 && x.dot(f).abs() < 1e-6,
                "{f}"
            );
        }
    }
}
