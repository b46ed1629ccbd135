//! The media a ray is inside: a small stack of the transparent objects it has
//! entered and not yet left, so that nested media (a glass sphere in water, a
//! bubble in glass) refract with the right pair of indices and absorb with the
//! right σ_a (pbrt-v4 and Mitsuba track one medium per ray; nested dielectrics
//! need the stack, as in Schmidt & Budge 2002, "Simple nested dielectrics in
//! ray traced images").
//!
//! Entering an object (hitting it from the side its normal points to) pushes it;
//! leaving it removes it wherever it is in the stack, so overlapping objects do
//! not corrupt the order. The stack is a fixed array, copied into each branch
//! of the ray tree: no allocation per ray.

use crate::geometry::{Ray, INSIDE_PROBE};
use crate::material::{Interface, Material, TexCoord};
use crate::scene::{Scene, Surface};
use crate::spectrum::{SampledSpectrum, SampledWavelengths};
use glam::{Vec2, Vec3};

/// Deepest nesting tracked; an object entered beyond it is ignored (its
/// interface still refracts, but the medium inside is taken as the one outside).
pub const MAX_NESTED_MEDIA: usize = 8;

/// One entered object: its index in `[[objects]]` and its material.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Medium {
    /// Index of the object in the scene file.
    pub object: u32,
    /// Index into [`Scene::materials`].
    pub material: u32,
}

/// The media a ray is inside, innermost last.
#[derive(Clone, Copy, Debug)]
pub struct MediumStack {
    len: u8,
    entries: [Medium; MAX_NESTED_MEDIA],
}

impl PartialEq for MediumStack {
    /// Two stacks are equal when they hold the same media in the same order
    /// (the unused slots do not count).
    fn eq(&self, other: &Self) -> bool {
        self.entries[..self.len as usize] == other.entries[..other.len as usize]
    }
}

impl Eq for MediumStack {}

impl Default for MediumStack {
    fn default() -> Self {
        Self::EMPTY
    }
}

impl MediumStack {
    /// Outside every object (the scene's vacuum, n = 1).
    pub const EMPTY: MediumStack = MediumStack {
        len: 0,
        entries: [Medium {
            object: u32::MAX,
            material: u32::MAX,
        }; MAX_NESTED_MEDIA],
    };

    /// The innermost medium, if any.
    #[inline]
    pub fn top(&self) -> Option<Medium> {
        (self.len > 0).then(|| self.entries[self.len as usize - 1])
    }

    /// True if `object` has been entered.
    #[inline]
    pub fn contains(&self, object: u32) -> bool {
        self.entries[..self.len as usize]
            .iter()
            .any(|m| m.object == object)
    }

    /// The stack after entering `m`.
    #[inline]
    pub fn entered(mut self, m: Medium) -> MediumStack {
        if (self.len as usize) < MAX_NESTED_MEDIA && !self.contains(m.object) {
            self.entries[self.len as usize] = m;
            self.len += 1;
        }
        self
    }

    /// The stack after leaving `object` (wherever it is in the stack).
    #[inline]
    pub fn left(mut self, object: u32) -> MediumStack {
        let n = self.len as usize;
        if let Some(i) = self.entries[..n].iter().position(|m| m.object == object) {
            self.entries.copy_within(i + 1..n, i);
            self.len -= 1;
        }
        self
    }
}

/// The media that contain the point `p` (the camera's position): every object
/// with an index of refraction whose inside holds `p`, in the order of the
/// scene file. Spheres, boxes and planes answer directly; a triangle mesh
/// contains `p` if a ray from `p` crosses its triangles an odd number of times
/// (the Jordan curve theorem, for a closed mesh).
pub fn media_at(scene: &Scene, p: Vec3) -> MediumStack {
    let probe = Ray::new(p, INSIDE_PROBE.normalize());
    let mut inside: Vec<(u32, u32, bool, u32)> = Vec::new();
    for (i, prim) in scene.accel.primitives().iter().enumerate() {
        let Surface::Object { material, object } = scene.surfaces[i] else {
            continue;
        };
        if !scene.materials[material as usize].has_medium() {
            continue;
        }
        let (solid, crossings) = match prim.contains(p) {
            Some(c) => (Some(c), 0),
            None => (
                None,
                prim.intersect(&probe, 0.0, f32::INFINITY).is_some() as u32,
            ),
        };
        match inside.iter_mut().find(|e| e.0 == object) {
            Some(e) => {
                e.2 |= solid == Some(true);
                e.3 += crossings;
            }
            None => inside.push((object, material, solid == Some(true), crossings)),
        }
    }
    inside
        .into_iter()
        .filter(|&(_, _, solid, crossings)| solid || crossings % 2 == 1)
        .fold(MediumStack::EMPTY, |stack, (object, material, _, _)| {
            stack.entered(Medium { object, material })
        })
}

/// The index of refraction n(λ) of a medium (1 for none or for an opaque
/// material, which no ray enters).
#[inline]
pub fn medium_ior(scene: &Scene, m: Option<Medium>, wl: &SampledWavelengths) -> SampledSpectrum {
    m.and_then(|m| scene.materials[m.material as usize].ior(wl))
        .unwrap_or(SampledSpectrum::ONE)
}

/// The absorption coefficient σ_a(λ) (1/m) of a medium (0 for none).
#[inline]
pub fn medium_sigma_a(
    scene: &Scene,
    m: Option<Medium>,
    wl: &SampledWavelengths,
) -> SampledSpectrum {
    m.map_or(SampledSpectrum::ZERO, |m| {
        scene.materials[m.material as usize].sigma_a(wl)
    })
}

/// What happens at the interface of a transmissive object hit by a ray.
#[derive(Clone, Copy, Debug)]
pub struct Crossing {
    /// The medium the ray travelled in to reach the interface.
    pub before: Option<Medium>,
    /// The media on the other side.
    pub after: MediumStack,
    /// The medium whose index is `n_incident` (`None`: vacuum).
    pub incident: Option<Medium>,
    /// The medium whose index is `n_transmitted`.
    pub transmitted: Option<Medium>,
    /// The index of refraction on the side the ray arrives from.
    pub n_incident: SampledSpectrum,
    /// The index on the other side.
    pub n_transmitted: SampledSpectrum,
}

impl Crossing {
    /// The crossing of a thin transmitting sheet (a surface without a medium
    /// behind it, such as a soap film) by a ray in `media`: it stays in the
    /// same medium, whose index is on both sides.
    pub fn sheet(scene: &Scene, media: &MediumStack, wl: &SampledWavelengths) -> Crossing {
        let n = medium_ior(scene, media.top(), wl);
        Crossing {
            before: media.top(),
            after: *media,
            incident: media.top(),
            transmitted: media.top(),
            n_incident: n,
            n_transmitted: n,
        }
    }

    /// η = n_transmitted / n_incident per wavelength.
    #[inline]
    pub fn eta_it(&self) -> SampledSpectrum {
        SampledSpectrum(self.n_transmitted.0 / self.n_incident.0)
    }

    /// What the material at the hit `p` (surface coordinates `uv`) of
    /// object `object` is told about this crossing by a ray at
    /// `cos_theta_i` to the normal on its side, arriving `from_outside` or
    /// not, with or without total internal reflection (`tir`).
    #[inline]
    pub fn interface(
        &self,
        scene: &Scene,
        object: u32,
        (p, uv): (Vec3, Vec2),
        cos_theta_i: f32,
        from_outside: bool,
        tir: bool,
    ) -> Interface {
        Interface {
            cos_theta_i,
            n_incident: self.n_incident,
            n_transmitted: self.n_transmitted,
            from_outside,
            tir,
            p_object: scene.object_frames[object as usize].inv_point(p),
            tex: TexCoord::at(uv),
        }
    }
}

/// The crossing of the surface of `object` (made of `material`) by a ray in
/// `media`; `entering` says the ray arrives on the side the surface normal
/// points to. A ray that leaves an object it was not known to be inside (a
/// camera placed inside it) is taken to have travelled inside it.
pub fn crossing(
    scene: &Scene,
    media: &MediumStack,
    object: u32,
    material: u32,
    entering: bool,
    wl: &SampledWavelengths,
) -> Crossing {
    let this = Medium { object, material };
    let mat: &Material = &scene.materials[material as usize];
    let n_this = mat.ior(wl).unwrap_or(SampledSpectrum::ONE);
    if entering {
        let before = media.top();
        Crossing {
            before,
            after: media.entered(this),
            incident: before,
            transmitted: Some(this),
            n_incident: medium_ior(scene, before, wl),
            n_transmitted: n_this,
        }
    } else {
        let after = media.left(object);
        let before = if media.contains(object) {
            media.top()
        } else {
            Some(this)
        };
        Crossing {
            before,
            after,
            incident: Some(this),
            transmitted: after.top(),
            n_incident: n_this,
            n_transmitted: medium_ior(scene, after.top(), wl),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(object: u32) -> Medium {
        Medium {
            object,
            material: object,
        }
    }

    #[test]
    fn nested_objects_enter_and_leave_in_any_order() {
        let s = MediumStack::EMPTY.entered(m(1)).entered(m(2));
        assert_eq!(s.top(), Some(m(2)));
        // Leaving the inner object returns to the outer one.
        assert_eq!(s.left(2).top(), Some(m(1)));
        // Overlapping objects: leaving the outer one first keeps the inner.
        assert_eq!(s.left(1).top(), Some(m(2)));
        assert_eq!(s.left(1).left(2), MediumStack::EMPTY);
        // Entering twice does not duplicate; leaving an unknown object is a no-op.
        assert_eq!(s.entered(m(2)), s);
        assert_eq!(s.left(7), s);
    }

    #[test]
    fn the_stack_is_bounded() {
        let mut s = MediumStack::EMPTY;
        for i in 0..20 {
            s = s.entered(m(i));
        }
        assert_eq!(s.top(), Some(m(MAX_NESTED_MEDIA as u32 - 1)));
    }
}
