//! `coated`: thin-film layers on a `dielectric` or `conductor` base —
//! iridescent glass, oil on water, an anti-reflection coated lens, anodised
//! titanium.
//!
//! The layers and the base's interface act as one stack between the medium
//! the ray travels in and the base. Its reflectance R and transmittance T come
//! from the characteristic-matrix product of the layers
//! ([`crate::optics::thin_film::multilayer4`]; Born & Wolf §1.6.2, Macleod,
//! *Thin-Film Optical Filters*, ch. 2), per polarisation and averaged, at the
//! ray's own four wavelengths and at each layer's thickness d(p) evaluated at
//! the hit point in the object's frame. R weighs the mirror ray; T weighs the
//! ray refracted into the base, which then continues exactly as for the
//! uncoated base (Snell's law with the base's n(λ), dispersion and Beer–Lambert
//! absorption included: the layers are far thinner than a pixel, so they do
//! not displace it). Where Snell's law has no refracted direction into the
//! base, T is 0 and the stack's R is what reflects.
//!
//! A ray leaving a coated dielectric from inside meets the same stack in the
//! opposite order (base | last layer … first layer | outside medium). On a
//! conductor nothing is transmitted: the metal's complex index η + ik is the
//! substrate, and the light that is not reflected is absorbed (a thin oxide on
//! titanium gives its anodised colours this way). The base's `fresnel` setting
//! does not apply: the stack is always evaluated exactly.
//!
//! | key      | type   | default | unit |
//! |----------|--------|---------|------|
//! | `type`   | string | —       | `"coated"` |
//! | `base`   | table  | —       | a `dielectric` or `conductor` material table |
//! | `layers` | array of tables | — | 1 to [`MAX_LAYERS`] layers, outermost first: `{ ior, k, thickness }` with `ior` an index (number or table), `k` an extinction spectrum (default 0) and `thickness` in nm (number or thickness table, a map included) |
//! | `roughness` | number, two or map | 0 | GGX α of the coated surface, dimensionless, [0, 1]; 0 is smooth; a map (`scalar_map.rs`) |
//! | `multiple_scattering` | bool | false | compensate the energy lost between microfacets |
//!
//! ```toml
//! [materials.coated_lens]
//! type = "coated"
//! base = { type = "dielectric", ior = { type = "named", name = "N-BK7" } }
//! layers = [{ ior = { type = "named", name = "MgF2" }, thickness = 99.75 }]   # λ/4 at 550 nm
//! ```

use super::bsdf::{BsdfFlags, Shading};
use super::microfacet::{RoughInterface, TrowbridgeReitz};
use super::multiple_scattering::{conductor_factor, dielectric_factor};
use super::scalar_map::{microfacets_at, Roughness};
use super::{Conductor, Dielectric, Interface, Split, ThicknessField};
use crate::optics::thin_film::{multilayer4, ComplexIor4, Layer4};
use crate::optics::IorModel;
use crate::spectrum::{SampledSpectrum, SampledWavelengths, Spectrum};
use glam::{Vec2, Vec3, Vec4};

/// The most layers a coating may have: enough for quarter-wave Bragg mirrors
/// and the 10–20 chitin/air pairs of a Morpho scale, and small enough that
/// the stack of one evaluation lives on the stack.
pub const MAX_LAYERS: usize = 64;

/// One layer of the coating.
#[derive(Clone, Debug, PartialEq)]
pub struct CoatingLayer {
    /// Index of refraction n(λ).
    pub ior: IorModel,
    /// Extinction coefficient k(λ) (0: lossless).
    pub k: Spectrum,
    /// Thickness d(p), nm.
    pub thickness: ThicknessField,
}

/// What the layers sit on.
#[derive(Clone, Debug, PartialEq)]
pub enum CoatedBase {
    /// A transparent medium, entered by the refracted ray.
    Dielectric(Dielectric),
    /// A metal: reflects or absorbs.
    Conductor(Conductor),
}

/// Thin-film layers on a base.
#[derive(Clone, Debug, PartialEq)]
pub struct Coated {
    /// The base.
    pub base: CoatedBase,
    /// The layers, outermost first; 1 to [`MAX_LAYERS`].
    pub layers: Vec<CoatingLayer>,
    /// The microfacet distribution of a rough coated surface (the layers
    /// follow the microfacets); `None` for a smooth one.
    pub roughness: Option<Roughness>,
    /// Whether the rough stack gives back the light lost between its
    /// microfacets (`multiple_scattering.rs`).
    pub multiple_scattering: bool,
}

impl Coated {
    /// The index n(λ) of the base's medium, if light can enter it.
    #[inline]
    pub fn ior(&self, wl: &SampledWavelengths) -> Option<SampledSpectrum> {
        match &self.base {
            CoatedBase::Dielectric(d) => Some(d.ior(wl)),
            CoatedBase::Conductor(_) => None,
        }
    }

    /// σ_a(λ) of the base's medium, 1/m.
    #[inline]
    pub fn sigma_a(&self, wl: &SampledWavelengths) -> SampledSpectrum {
        match &self.base {
            CoatedBase::Dielectric(d) => d.sigma_a(wl),
            CoatedBase::Conductor(_) => SampledSpectrum::ZERO,
        }
    }

    /// True if a layer's thickness varies with the surface coordinates (a
    /// map).
    pub fn uses_uv(&self) -> bool {
        self.layers.iter().any(|l| l.thickness.uses_uv())
    }

    /// True for a dielectric base, which light can enter.
    #[inline]
    pub fn is_transmissive(&self) -> bool {
        matches!(self.base, CoatedBase::Dielectric(_))
    }

    /// The stack's R and T at the interface `at` (T = 0 on a conductor and
    /// under total internal reflection).
    #[inline]
    pub fn split(&self, at: &Interface, wl: &SampledWavelengths) -> Split {
        let n0 = at.n_incident.0;
        let (substrate, transmits) = match &self.base {
            CoatedBase::Dielectric(_) => (ComplexIor4::real(at.n_transmitted.0), !at.tir),
            CoatedBase::Conductor(c) => (
                ComplexIor4::new(c.eta.sample(wl).0, c.k.sample(wl).0),
                false,
            ),
        };
        // The layers in the order the ray meets them: outermost first from
        // outside, reversed from inside the base
        let mut stack = [Layer4 {
            ior: ComplexIor4::real(Vec4::ONE),
            thickness_nm: 0.0,
        }; MAX_LAYERS];
        let count = self.layers.len().min(MAX_LAYERS);
        for (slot, layer) in stack.iter_mut().zip(&self.layers[..count]) {
            *slot = Layer4 {
                ior: ComplexIor4::new(layer.ior.sample(wl).0, layer.k.sample(wl).0),
                thickness_nm: layer.thickness.thickness_nm(at.p_object, at.tex.uv),
            };
        }
        let stack = &mut stack[..count];
        if !at.from_outside {
            stack.reverse();
        }
        let response = multilayer4(n0, stack, substrate, at.cos_theta_i, wl.lambda);
        let reflect = SampledSpectrum(response.reflectance());
        if transmits {
            Split {
                reflect,
                transmit: SampledSpectrum(response.transmittance()),
            }
        } else {
            Split {
                reflect,
                transmit: SampledSpectrum::ZERO,
            }
        }
    }

    /// The rough stack at `at`: at each microfacet the layers' R and T at
    /// its own angle, exactly as at a smooth coated surface (any number of
    /// layers, absorbing ones, a metal base; s and p averaged), with the
    /// base's index ratio for the refraction into it.
    #[inline]
    fn rough<'a>(
        &'a self,
        d: &'a TrowbridgeReitz,
        at: &'a Shading,
        wl: &'a SampledWavelengths,
    ) -> RoughInterface<'a, impl Fn(f32) -> Split + 'a> {
        let eta = at.eta.0.x;
        RoughInterface {
            d,
            eta,
            split: move |cos_m| {
                // No refracted direction into the base at this microfacet
                let tir = 1.0 - cos_m * cos_m > eta * eta;
                let interface = Interface {
                    cos_theta_i: cos_m,
                    n_incident: at.n_incident,
                    n_transmitted: at.n_incident * at.eta,
                    from_outside: at.from_outside,
                    tir,
                    p_object: at.p_object,
                    tex: at.tex,
                };
                self.split(&interface, wl)
            },
            transmits: self.is_transmissive(),
        }
    }

    /// The rough stack's f(wo, wi), sr⁻¹ (zero for a smooth one).
    #[inline]
    pub fn f(&self, at: &Shading, wi: Vec3, wl: &SampledWavelengths) -> SampledSpectrum {
        let Some(d) = microfacets_at(&self.roughness, at.tex.uv) else {
            return SampledSpectrum::ZERO;
        };
        let (wo, wi) = (at.frame.to_local(at.wo), at.frame.to_local(wi));
        if wo.z <= 0.0 || wi.z == 0.0 {
            return SampledSpectrum::ZERO;
        }
        let single = self.rough(&d, at, wl).f(wo, wi);
        if !self.multiple_scattering {
            return single;
        }
        match self.base {
            // The whole stack's reflectance at normal incidence for F₀
            CoatedBase::Conductor(_) => {
                let normal = Interface {
                    cos_theta_i: 1.0,
                    n_incident: at.n_incident,
                    n_transmitted: at.n_incident * at.eta,
                    from_outside: at.from_outside,
                    tir: false,
                    p_object: at.p_object,
                    tex: at.tex,
                };
                single * conductor_factor(&d, wo, self.split(&normal, wl).reflect)
            }
            // The bare base's albedo: a lossless stack also sends all the
            // light on, only split differently between R and T
            CoatedBase::Dielectric(_) => single * dielectric_factor(&d, wo, at.eta),
        }
    }

    /// The density of [`Self::sample`] drawing `wi`, per steradian.
    pub fn pdf(&self, at: &Shading, wi: Vec3, wl: &SampledWavelengths) -> f32 {
        let Some(d) = microfacets_at(&self.roughness, at.tex.uv) else {
            return 0.0;
        };
        let (wo, wi) = (at.frame.to_local(at.wo), at.frame.to_local(wi));
        if wo.z <= 0.0 {
            return 0.0;
        }
        let rough = self.rough(&d, at, wl);
        rough.pdf(wo, wi)
    }

    /// A direction drawn from the rough stack, with whether it was
    /// reflected or transmitted; `None` where it is lost.
    pub fn sample(
        &self,
        at: &Shading,
        wl: &SampledWavelengths,
        u_choice: f32,
        u: Vec2,
    ) -> Option<(Vec3, BsdfFlags)> {
        let d = microfacets_at(&self.roughness, at.tex.uv)?;
        let wo = at.frame.to_local(at.wo);
        if wo.z <= 0.0 {
            return None;
        }
        let (wi, transmitted) = self.rough(&d, at, wl).sample(wo, u_choice, u)?;
        let side = if transmitted {
            BsdfFlags::TRANSMISSION
        } else {
            BsdfFlags::REFLECTION
        };
        Some((at.frame.to_world(wi), side))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::material::{FresnelModel, TexCoord};
    use crate::optics::{fr_dielectric, Ior};
    use crate::spectrum::metals::named_conductor;
    use glam::Vec3;

    fn glass(n: f32) -> CoatedBase {
        CoatedBase::Dielectric(Dielectric {
            roughness: None,
            multiple_scattering: false,
            ior: Ior::constant(n).unwrap().into(),
            sigma_a_per_m: Spectrum::constant(0.0).unwrap(),
            fresnel: FresnelModel::Exact,
        })
    }

    fn layer(n: f32, d_nm: f32) -> CoatingLayer {
        CoatingLayer {
            ior: Ior::constant(n).unwrap().into(),
            k: Spectrum::constant(0.0).unwrap(),
            thickness: ThicknessField::constant(d_nm).unwrap(),
        }
    }

    fn at(cos_theta_i: f32, n_i: f32, n_t: f32, from_outside: bool) -> Interface {
        Interface {
            cos_theta_i,
            n_incident: SampledSpectrum(Vec4::splat(n_i)),
            n_transmitted: SampledSpectrum(Vec4::splat(n_t)),
            from_outside,
            tir: false,
            p_object: Vec3::ZERO,
            tex: TexCoord::default(),
        }
    }

    fn wl(lambda: Vec4) -> SampledWavelengths {
        SampledWavelengths {
            lambda,
            pdf: Vec4::ONE,
        }
    }

    #[test]
    fn quarter_wave_coating_cancels_reflection_where_it_is_designed_to() {
        // A quarter-wave layer of n₁ = √(n₀ n₂) on glass reflects
        // R = ((n₀ n₂ − n₁²)/(n₀ n₂ + n₁²))² = 0 at its design wavelength
        // (Hecht §9.7.2); an uncoated face reflects ((n₂ − 1)/(n₂ + 1))².
        let n2 = 1.52f32;
        let n1 = n2.sqrt();
        let lambda = 550.0;
        let c = Coated {
            base: glass(n2),
            layers: vec![layer(n1, lambda / (4.0 * n1))],
            roughness: None,
            multiple_scattering: false,
        };
        let s = c.split(&at(1.0, 1.0, n2, true), &wl(Vec4::splat(lambda)));
        assert!(s.reflect.0.x < 1e-7, "{}", s.reflect.0.x);
        assert!((s.transmit.0.x - 1.0).abs() < 1e-6);
        // From inside the glass the stack is reversed, and still cancels
        let s = c.split(&at(1.0, n2, 1.0, false), &wl(Vec4::splat(lambda)));
        assert!(s.reflect.0.x < 1e-7, "{}", s.reflect.0.x);
    }

    #[test]
    fn a_zero_thickness_layer_leaves_the_bare_interface() {
        // d = 0: the layer vanishes and the Fresnel reflectance of the base
        // remains (f32 Fresnel against the f64 stack: 1e-6)
        let c = Coated {
            base: glass(1.5),
            layers: vec![layer(2.3, 0.0)],
            roughness: None,
            multiple_scattering: false,
        };
        for cos in [1.0f32, 0.7, 0.3] {
            let s = c.split(&at(cos, 1.0, 1.5, true), &wl(Vec4::splat(500.0)));
            let r = fr_dielectric(cos, 1.5);
            assert!((s.reflect.0.x - r).abs() < 1e-6, "{} vs {r}", s.reflect.0.x);
        }
    }

    #[test]
    fn an_oxide_on_a_metal_reflects_and_transmits_nothing() {
        let (eta, k) = named_conductor("Ti").unwrap();
        let c = Coated {
            base: CoatedBase::Conductor(Conductor::smooth(eta, k)),
            layers: vec![layer(2.4, 60.0)],
            roughness: None,
            multiple_scattering: false,
        };
        let s = c.split(
            &at(0.9, 1.0, 1.0, true),
            &wl(Vec4::new(420.0, 500.0, 580.0, 660.0)),
        );
        assert_eq!(s.transmit, SampledSpectrum::ZERO);
        assert!(s.reflect.0.min_element() > 0.0 && s.reflect.0.max_element() < 1.0);
        // The film colours it: the reflectance varies across the spectrum
        // far more than bare titanium's
        let spread = s.reflect.0.max_element() - s.reflect.0.min_element();
        assert!(spread > 0.1, "{}", s.reflect.0);
    }

    #[test]
    fn total_internal_reflection_transmits_nothing() {
        let c = Coated {
            base: glass(1.5),
            layers: vec![layer(1.38, 100.0)],
            roughness: None,
            multiple_scattering: false,
        };
        let mut a = at(0.3, 1.5, 1.0, false);
        a.tir = true;
        let s = c.split(&a, &wl(Vec4::splat(550.0)));
        assert_eq!(s.transmit, SampledSpectrum::ZERO);
        // A lossless stack beyond the critical angle reflects everything
        assert!((s.reflect.0.x - 1.0).abs() < 1e-6, "{}", s.reflect.0.x);
    }
}
