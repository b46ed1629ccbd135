//! Mueller matrices of reflection and transmission from complex Fresnel
//! amplitudes: bare dielectric and conducting interfaces, and any film or
//! stack of [`thin_film`](crate::optics::thin_film). All in the s/p frames of
//! the [module docs](super): input (−wi, s), output (outgoing direction, s),
//! each wave's y axis p = direction × s.

use super::Mueller;
use crate::optics::complex::Complex64;
use crate::optics::thin_film::{multilayer, FilmResponse};

/// The Mueller matrix of the Jones matrix diag(a_x, a_y) (a non-depolarising
/// element with eigenaxes x and y: an interface in its s/p frame, a
/// diattenuator, a retarder), for amplitudes of fields varying as
/// e^{i(kz − ωt)} and the Stokes vectors of the [module docs](super):
///
/// ```text
///     ⎡ |a_x|²+|a_y|²  |a_x|²−|a_y|²   0    0 ⎤
/// ½ · ⎢ |a_x|²−|a_y|²  |a_x|²+|a_y|²   0    0 ⎥      C + iD = a_x a_y*
///     ⎢      0              0         2C  −2D ⎥
///     ⎣      0              0         2D   2C ⎦
/// ```
///
/// (S2' + iS3' = 2 a'_x a'_y* = (C + iD)(S2 + iS3); Chipman, Lam & Young,
/// *Polarized Light and Optical Systems*, ch. 6: M = U (J ⊗ J*) U⁻¹; Born &
/// Wolf §1.4.2). For amplitudes written for e^{+iωt} (their conjugates), the
/// ±D would swap places, as in Mitsuba 3's `specular_reflection`.
/// atan2(M₃₂, M₂₂) = arg a_x − arg a_y is the retardance.
pub fn from_jones_diagonal(a_x: Complex64, a_y: Complex64) -> Mueller {
    let (p_x, p_y) = (a_x.norm_sqr(), a_y.norm_sqr());
    let (a, b) = (0.5 * (p_x + p_y), 0.5 * (p_x - p_y));
    let c = a_x * a_y.conj();
    Mueller([
        [a, b, 0.0, 0.0],
        [b, a, 0.0, 0.0],
        [0.0, 0.0, c.re, -c.im],
        [0.0, 0.0, c.im, c.re],
    ])
}

/// The Mueller matrix of reflection by an interface, a film or a stack,
/// [`from_jones_diagonal`]`(r_s, r_p)`: from the frame (−wi, s) of the
/// incident light to the frame (wo, s) of the reflected light. M₀₀ is the
/// unpolarised reflectance ([`FilmResponse::reflectance`]), M₀₀ ± M₀₁ are
/// R_s and R_p.
pub fn reflection(response: &FilmResponse) -> Mueller {
    from_jones_diagonal(response.r_s, response.r_p)
}

/// The Mueller matrix of transmission into the substrate of an interface, a
/// film or a stack, from the frame (−wi, s) to the frame (wt, s) of the
/// refracted light: [`from_jones_diagonal`] of (√f_s t_s, √f_p t_p), with the
/// power factors f = Re(n_s cos θ_s) / (n₀ cos θ₀) of
/// [`FilmResponse`] (Born & Wolf §1.5.3), so that M₀₀ is the unpolarised
/// transmittance and M₀₀ ± M₀₁ are T_s and T_p: power through unit area of
/// the interface (newton's BSDFs then carry basic radiance, docs/design.md
/// §3). 0 beyond the critical angle. For an absorbing substrate M₀₀ is the
/// power that enters it; the wave there is inhomogeneous, and only S0 is
/// meaningful.
pub fn transmission(response: &FilmResponse) -> Mueller {
    let t_s = response.t_s.scale(response.power_factor_s.sqrt());
    let t_p = response.t_p.scale(response.power_factor_p.sqrt());
    from_jones_diagonal(t_s, t_p)
}

/// The complex amplitudes of a bare dielectric interface, with the sign and η
/// conventions of [`fr_dielectric_sp`](crate::optics::fresnel::fr_dielectric_sp):
/// η = `eta_it` = n_t / n_i > 0 for light arriving on the side the normal
/// points to (`cos_theta_i` > 0); `cos_theta_i` < 0 negates the cosine and
/// inverts η. Born & Wolf §1.5.2's amplitudes
///
/// ```text
/// r_s = (cos θi − η cos θt) / (cos θi + η cos θt)     t_s = 2 cos θi / (cos θi + η cos θt)
/// r_p = (η cos θi − cos θt) / (η cos θi + cos θt)     t_p = 2 cos θi / (η cos θi + cos θt)
/// ```
///
/// evaluated as [`multilayer`] with no layers, in f64. Beyond the critical
/// angle η cos θt = i√(sin²θi − η²) (the evanescent wave decays), |r_s| =
/// |r_p| = 1 with the phases of total internal reflection, and the power
/// factors are 0. At grazing incidence r_s = r_p = −1.
pub fn dielectric_response(cos_theta_i: f64, eta_it: f64) -> FilmResponse {
    // Arriving from the back of the normal: swap the two media
    let (cos_i, eta) = if cos_theta_i < 0.0 {
        (-cos_theta_i, 1.0 / eta_it)
    } else {
        (cos_theta_i, eta_it)
    };
    bare_interface(cos_i, Complex64::real(eta))
}

/// The complex amplitudes of a conductor, or any absorbing medium, of index
/// η + ik relative to the incident medium (k ≥ 0), for light arriving from
/// outside: `cos_theta_i` is clamped to [0, 1], as in
/// [`fr_conductor_sp`](crate::optics::fresnel::fr_conductor_sp), whose
/// reflectances are |r_s|², |r_p|². The amplitudes of
/// [`dielectric_response`] with the complex index (Born & Wolf §14.2), in f64.
pub fn conductor_response(cos_theta_i: f64, eta: f64, k: f64) -> FilmResponse {
    bare_interface(cos_theta_i.clamp(0.0, 1.0), Complex64::new(eta, k))
}

/// The interface from a medium of index 1 into one of index `n`, at
/// incidence cosine `cos_i` ≥ 0: a stack of no layers, in which the
/// wavelength does not enter.
fn bare_interface(cos_i: f64, n: Complex64) -> FilmResponse {
    multilayer(1.0, &[], n, cos_i, 550.0)
}

/// The Mueller matrix of reflection at a dielectric interface (conventions of
/// [`dielectric_response`]), from (−wi, s) to (wo, s). Beyond the critical
/// angle it is a pure retarder: the identity on S0, S1 and a rotation by
/// δ = arg r_s − arg r_p in (S2, S3), tan(δ/2) = cos θ √(sin²θ − η²) / sin²θ
/// (Born & Wolf §1.5.4).
pub fn dielectric_reflection(cos_theta_i: f64, eta_it: f64) -> Mueller {
    reflection(&dielectric_response(cos_theta_i, eta_it))
}

/// The Mueller matrix of transmission through a dielectric interface
/// (conventions of [`dielectric_response`]), from (−wi, s) to (wt, s), M₀₀ the
/// transmittance; zero beyond the critical angle. For a lossless interface
/// the first rows of this and [`dielectric_reflection`] add up to (1, 0, 0, 0).
pub fn dielectric_transmission(cos_theta_i: f64, eta_it: f64) -> Mueller {
    transmission(&dielectric_response(cos_theta_i, eta_it))
}

/// The Mueller matrix of reflection by a conductor of index η + ik
/// (conventions of [`conductor_response`]), from (−wi, s) to (wo, s): a
/// diattenuator and retarder at once, so linear light at an angle to the
/// plane of incidence leaves elliptical.
pub fn conductor_reflection(cos_theta_i: f64, eta: f64, k: f64) -> Mueller {
    reflection(&conductor_response(cos_theta_i, eta, k))
}

#[cfg(test)]
mod tests;
