//! The one step every integrator takes where a ray meets a surface: what
//! pbrt-v4's `SurfaceInteraction` and its `GetBSDF` (`interaction.h`) are to
//! its `Li` loops.
//!
//! [`SurfaceInteraction::new`] turns a ray and its [`Hit`] on an object
//! (a primitive that is not a light's surface: each integrator handles
//! those as it counts emission) into a [`SurfaceInteraction`]: the side the
//! ray arrived on, the geometric and shading normals turned to that side,
//! the material and what its textures are looked up with (the surface
//! coordinates for a checkerboard; the point in the object's frame for
//! noise and film thickness maps, found when a material asks for it), and
//! the media on both sides ([`Crossing`]). Everything the integrators then
//! ask of the surface goes through it: the material's BSDF at the hit
//! ([`SurfaceInteraction::shading`], the contract of `material::bsdf`),
//! the split between the mirror and the refracted ray
//! ([`SurfaceInteraction::split`]), the refracted direction, the
//! Beer–Lambert transmittance of the segment that reached the hit, and the
//! offset origins of new rays ([`SurfaceInteraction::spawn`],
//! docs/design.md §3).
//!
//! The Whitted tree, the path tracer and the photon tracer each take this
//! step once per hit; the integrators differ only in what they do with it.
//! It allocates nothing and is inlined into each of them.

use super::media::{crossing, medium_sigma_a, Crossing};
use super::media::{Medium, MediumStack};
use crate::geometry::{offset_origin, Frame, Hit, Ray, Transform};
use crate::material::{adapt_to_view, NormalMap};
use crate::material::{BsdfFlags, Interface, Material, Shading, Split, TexCoord};
use crate::optics::{beer_transmittance, refract};
use crate::scene::Scene;
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::Vec3;

/// A ray's hit on an object, set up for scattering.
#[derive(Clone, Copy, Debug)]
pub struct SurfaceInteraction<'s> {
    /// The hit point, world space, m.
    pub p: Vec3,
    /// The hit's surface coordinates (see [`Hit::uv`]), with the camera
    /// pixel's footprint on them where the material has a texture.
    pub tex: TexCoord,
    /// The unit tangent ∂p/∂u (see [`Hit::dpdu`]).
    pub dpdu: Vec3,
    /// The length of the segment that reached the hit, m.
    pub t: f32,
    /// Unit direction towards where the ray came from.
    pub wo: Vec3,
    /// True if the ray arrived on the side the geometric normal points to
    /// (from outside a closed object, on the front of a sheet).
    pub entering: bool,
    /// Unit geometric normal on the side of `wo`.
    pub n_geom: Vec3,
    /// Unit shading normal on the side of `wo` (the geometric one where the
    /// shading normal faces away from `wo`).
    pub n: Vec3,
    /// The material, an index into [`Scene::materials`].
    pub material: u32,
    /// The object hit, an index into the scene's `[[objects]]`.
    pub object: u32,
    /// The material itself.
    pub mat: &'s Material,
    /// True if the surface bounds a medium (light entering it refracts);
    /// false for a thin sheet that light crosses straight on.
    pub interface: bool,
    /// The media on both sides and their indices.
    pub cross: Crossing,
    /// The object's placement, to find the point its textures are looked
    /// up at (computed where a material asks for it).
    frame: &'s Transform,
    /// The scene's `eps_scale`, for the origins of new rays.
    eps_scale: f32,
}

/// The side a ray arriving from `wo` (unit, towards where it came from) meets
/// a surface at `hit` on: true if it is the side the geometric normal points
/// to, then the geometric and shading normals turned towards `wo` (the
/// shading normal falls back to the geometric one where it faces away).
#[inline]
pub fn facing(hit: &Hit, wo: Vec3) -> (bool, Vec3, Vec3) {
    let entering = hit.n_geom.dot(wo) > 0.0;
    let flip = if entering { 1.0 } else { -1.0 };
    let n_geom = hit.n_geom * flip;
    let mut n = hit.n_shading * flip;
    if n.dot(wo) <= 0.0 {
        n = n_geom;
    }
    (entering, n_geom, n)
}

/// The shading normal at `hit` tilted by `map`, on the side of `wo` (the
/// side `entering` says), adapted to the view so that `wo` is above it and
/// its mirror direction above the surface (`material::normal_map`).
#[inline(never)]
fn mapped_normal(map: &NormalMap, hit: &Hit, entering: bool, n_geom: Vec3, wo: Vec3) -> Vec3 {
    let front = map.normal(hit.n_shading, hit.dpdu, hit.dpduv, hit.uv);
    let n = if entering { front } else { -front };
    adapt_to_view(n, n_geom, wo)
}

/// The surface coordinates at `hit` with the footprint of a camera pixel
/// there: the camera's estimate for every ray (`Camera::dp_dxy`), narrowed
/// by max(1/8, 1/√spp) since the pixel's samples already spread over it
/// (pbrt-v4's `Approximate_dp_dxy`), in (u, v) by `TexCoord::from_footprint`.
#[inline]
fn footprint(scene: &Scene, hit: &Hit) -> TexCoord {
    let s = &scene.settings;
    let (dpdx, dpdy) = scene.camera.dp_dxy(hit.p, hit.n_geom, s.height);
    let narrow = (1.0 / (s.spp.max(1) as f32).sqrt()).max(0.125);
    TexCoord::from_footprint(hit.uv, hit.dpduv, dpdx * narrow, dpdy * narrow)
}

impl<'s> SurfaceInteraction<'s> {
    /// The step at a hit: `hit` of `ray`, which travelled in `media`, on
    /// object `object` of material `material` (what [`Scene::surfaces`]
    /// says of a primitive that is not a light), at the wavelengths `wl`
    /// (for the indices of the media on both sides).
    #[inline(always)]
    pub fn new(
        scene: &'s Scene,
        ray: &Ray,
        hit: &Hit,
        material: u32,
        object: u32,
        media: &MediumStack,
        wl: &SampledWavelengths,
    ) -> Self {
        let mat = &scene.materials[material as usize];
        // Turn the normals to the side the ray arrived from
        let wo = -ray.dir;
        let (entering, n_geom, n) = facing(hit, wo);
        let n = match &scene.normal_maps[material as usize] {
            None => n,
            Some(map) => mapped_normal(map, hit, entering, n_geom, wo),
        };
        // The medium the ray crossed, and the one behind the surface (a
        // surface without a medium behind it is a thin sheet)
        let interface = mat.has_medium();
        let cross = if interface {
            crossing(scene, media, object, material, entering, wl)
        } else {
            Crossing::sheet(scene, media, wl)
        };
        SurfaceInteraction {
            p: hit.p,
            tex: if mat.uses_uv() {
                footprint(scene, hit)
            } else {
                TexCoord::at(hit.uv)
            },
            dpdu: hit.dpdu,
            t: hit.t,
            wo,
            entering,
            n_geom,
            n,
            material,
            object,
            mat,
            interface,
            cross,
            frame: &scene.object_frames[object as usize],
            eps_scale: scene.settings.eps_scale,
        }
    }
}

impl SurfaceInteraction<'_> {
    /// A ray leaving the hit in the unit direction `dir`, from the hit point
    /// moved by ε to the side `dir` leaves towards ([`offset_origin`]).
    #[inline]
    pub fn spawn(&self, dir: Vec3) -> Ray {
        Ray::new(offset_origin(self.p, self.n_geom, dir, self.eps_scale), dir)
    }

    /// The hit point in the object's own frame (before its `transform`), m:
    /// where noise and film-thickness textures are looked up.
    #[inline]
    pub fn p_object(&self) -> Vec3 {
        self.frame.inv_point(self.p)
    }

    /// The medium of the segment that reached the hit (`None`: vacuum).
    #[inline]
    pub fn medium_before(&self) -> Option<Medium> {
        self.cross.before
    }

    /// σ_a(λ) (1/m) of the medium the segment that reached the hit crossed.
    #[inline]
    pub fn sigma_a_before(&self, scene: &Scene, wl: &SampledWavelengths) -> SampledSpectrum {
        medium_sigma_a(scene, self.cross.before, wl)
    }

    /// The Beer–Lambert transmittance exp(−σ_a(λ) t) of that segment.
    #[inline]
    pub fn segment_transmittance(&self, scene: &Scene, wl: &SampledWavelengths) -> SampledSpectrum {
        beer_transmittance(self.sigma_a_before(scene, wl), self.t)
    }

    /// η = n_transmitted / n_incident per wavelength.
    #[inline]
    pub fn eta_it(&self) -> SampledSpectrum {
        self.cross.eta_it()
    }

    /// The transmitted direction for an index ratio `eta` (one of
    /// [`Self::eta_it`]'s): Snell's refraction at an interface (`None` under
    /// total internal reflection), straight on through a thin sheet.
    #[inline]
    pub fn refracted(&self, eta: f32) -> Option<Vec3> {
        if self.interface {
            refract(self.wo, self.n, eta)
        } else {
            Some(-self.wo)
        }
    }

    /// What the material is told about the crossing: the angle to the
    /// shading normal, the indices, the side, total internal reflection
    /// (`tir`) and the object-frame point its textures are looked up at.
    #[inline]
    pub fn interface_at(&self, tir: bool) -> Interface {
        Interface {
            cos_theta_i: self.wo.dot(self.n),
            n_incident: self.cross.n_incident,
            n_transmitted: self.cross.n_transmitted,
            from_outside: self.entering,
            tir,
            p_object: self.p_object(),
            tex: self.tex,
        }
    }

    /// The weights of the mirror and the transmitted rays (k_r and k_t, or
    /// Fresnel's or the thin film's R and T), with the interface they were
    /// evaluated at.
    #[inline]
    pub fn split(&self, tir: bool, wl: &SampledWavelengths) -> (Interface, Split) {
        let at = self.interface_at(tir);
        (at, self.mat.split(&at, wl))
    }

    /// Where the material's BSDF is evaluated: `wo`, the shading frame
    /// about `n` (its first axis along ∂p/∂u for anisotropic roughness),
    /// the surface coordinates, the indices, the side and the object-frame
    /// point.
    #[inline]
    pub fn shading(&self) -> Shading {
        // Anisotropic roughness is measured along the surface's tangent;
        // any frame about the normal serves the other materials
        let frame = if self.mat.is_anisotropic() {
            Frame::from_normal_tangent(self.n, self.dpdu)
        } else {
            Frame::from_normal(self.n)
        };
        Shading {
            wo: self.wo,
            frame,
            tex: self.tex,
            n_incident: self.cross.n_incident,
            eta: self.cross.eta_it(),
            from_outside: self.entering,
            p_object: self.p_object(),
        }
    }

    /// True if the surface is a rough interface whose index differs between
    /// the ray's wavelengths, so that each would refract its own way: the
    /// integrators first reduce the ray to one wavelength (the sampled
    /// direction follows the first).
    #[inline]
    pub fn rough_dispersive(&self) -> bool {
        let eta = self.eta_it().0;
        self.interface && self.mat.is_rough() && eta != glam::Vec4::splat(eta.x)
    }

    /// The media a ray leaving the hit along `wi` travels in: those behind
    /// the surface if `wi` crosses it, else the ray's own.
    #[inline]
    pub fn media_towards(&self, wi: Vec3, own: MediumStack) -> MediumStack {
        if wi.dot(self.n_geom) < 0.0 {
            self.cross.after
        } else {
            own
        }
    }

    /// True if light arriving from `wi` can reach the viewer through the
    /// material's lobes: from above the surface (by the geometric and the
    /// shading normal alike), or from below through a rough interface.
    #[inline]
    pub fn lit_from(&self, wi: Vec3) -> bool {
        wi.dot(self.n_geom) > 0.0 || self.transmits_from(wi)
    }

    /// True if a direction `wi` sampled from the material's lobes may be
    /// followed: if the shading and the geometric normal put it on the same
    /// side of the surface. A reflection that would pass below an opaque
    /// surface, or a transmission that would stay above it, is light the
    /// tilted shading normal invents; it is dropped, not leaked
    /// (`material::normal_map`).
    #[inline]
    pub fn keeps(&self, wi: Vec3) -> bool {
        (wi.dot(self.n) > 0.0) == (wi.dot(self.n_geom) > 0.0)
    }

    /// True if `wi` lies below the surface (by the geometric and the
    /// shading normal alike) and the surface is a rough interface, whose
    /// lobe transmits light from there.
    #[inline]
    pub fn transmits_from(&self, wi: Vec3) -> bool {
        self.mat.is_rough() && self.interface && wi.dot(self.n_geom) < 0.0 && wi.dot(self.n) < 0.0
    }

    /// σ_a(λ) (1/m) of the medium a ray leaving along `wi` travels in: the
    /// one the hit was reached through, or the one behind the surface if
    /// `wi` crosses it.
    #[inline]
    pub fn sigma_a_towards(
        &self,
        scene: &Scene,
        wi: Vec3,
        wl: &SampledWavelengths,
    ) -> SampledSpectrum {
        if wi.dot(self.n_geom) < 0.0 {
            medium_sigma_a(scene, self.cross.after.top(), wl)
        } else {
            self.sigma_a_before(scene, wl)
        }
    }

    /// The material's components ([`Material::flags`]).
    #[inline]
    pub fn flags(&self) -> BsdfFlags {
        self.mat.flags()
    }

    /// True if the material has lobes that lights illuminate (shadow rays
    /// and photon gathers are needed).
    #[inline]
    pub fn has_lobes(&self) -> bool {
        self.mat.flags().has_lobes()
    }

    /// The lobes f(wo, wi), diffuse and glossy (sr⁻¹), for light from `wi`
    /// ([`Material::f`]).
    #[inline]
    pub fn f(&self, wi: Vec3, wl: &SampledWavelengths) -> (SampledSpectrum, SampledSpectrum) {
        self.mat.f(&self.shading(), wi, wl)
    }

    /// The weight k_a ρ_d on the ambient radiance ([`Material::ambient`]).
    #[inline]
    pub fn ambient(&self, wl: &SampledWavelengths) -> SampledSpectrum {
        self.mat.ambient(self.tex, wl)
    }
}
