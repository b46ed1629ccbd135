//! Axis-aligned bounding boxes and the slab ray test (pbrt-v4 §3.7).

use glam::Vec3;

/// `1 + 2·γ(3)`, the factor by which the slab test widens its exit distance so
/// that rounding never rejects a box the ray touches (pbrt-v4 §6.8.2, with
/// `γ(n) = n·u / (1 − n·u)` and `u = 2⁻²⁴` the unit roundoff of `f32`).
pub(crate) const SLAB_EXIT_WIDEN: f32 =
    1.0 + 2.0 * (3.0 * 5.960_464_5e-8) / (1.0 - 3.0 * 5.960_464_5e-8);

/// An axis-aligned box `[min, max]` in metres. The empty box has
/// `min = +∞`, `max = −∞`, so that a union with it changes nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb {
    /// Minimum corner.
    pub min: Vec3,
    /// Maximum corner.
    pub max: Vec3,
}

impl Aabb {
    /// The empty box, neutral for [`Aabb::union`].
    pub const EMPTY: Aabb = Aabb {
        min: Vec3::INFINITY,
        max: Vec3::NEG_INFINITY,
    };

    /// The smallest box holding the points `a` and `b`.
    pub fn new(a: Vec3, b: Vec3) -> Aabb {
        Aabb {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// The box holding the single point `p`.
    pub fn from_point(p: Vec3) -> Aabb {
        Aabb { min: p, max: p }
    }

    /// Whether the box holds no point (some `min` component exceeds `max`).
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// The smallest box holding both boxes.
    pub fn union(&self, other: &Aabb) -> Aabb {
        Aabb {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The smallest box holding this box and the point `p`.
    pub fn union_point(&self, p: Vec3) -> Aabb {
        Aabb {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// The centre `(min + max) / 2`, in metres.
    pub fn centroid(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    /// The vector `max − min` (zero for the empty box), in metres.
    pub fn diagonal(&self) -> Vec3 {
        if self.is_empty() {
            Vec3::ZERO
        } else {
            self.max - self.min
        }
    }

    /// Surface area `2(dx·dy + dy·dz + dz·dx)` in m² (0 for the empty box).
    pub fn surface_area(&self) -> f32 {
        let d = self.diagonal();
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }

    /// The axis (0 = x, 1 = y, 2 = z) along which the box is longest.
    pub fn longest_axis(&self) -> usize {
        let d = self.diagonal();
        if d.x >= d.y && d.x >= d.z {
            0
        } else if d.y >= d.z {
            1
        } else {
            2
        }
    }

    /// Slab test (Kay & Kajiya 1986; pbrt-v4 §6.1.2): whether the ray
    /// `origin + t·dir` meets the box for some `t` in `[t_min, t_max]`.
    ///
    /// `inv_dir` is `1 / dir` per component, computed once per ray; a zero
    /// direction component gives ±∞ there. When a zero component meets an
    /// origin exactly on that slab's plane the product is NaN; the comparisons
    /// below are ordered so that a NaN never narrows the interval, so the test
    /// stays conservative (it may report a touch, never miss one).
    #[inline]
    pub fn intersects(&self, origin: Vec3, inv_dir: Vec3, t_min: f32, t_max: f32) -> bool {
        let mut t0 = t_min;
        let mut t1 = t_max;
        for axis in 0..3 {
            let mut t_near = (self.min[axis] - origin[axis]) * inv_dir[axis];
            let mut t_far = (self.max[axis] - origin[axis]) * inv_dir[axis];
            if t_near > t_far {
                std::mem::swap(&mut t_near, &mut t_far);
            }
            // Widen the exit so that rounding cannot cull a grazed box
            t_far *= SLAB_EXIT_WIDEN;
            if t_near > t0 {
                t0 = t_near;
            }
            if t_far < t1 {
                t1 = t_far;
            }
            if t0 > t1 {
                return false;
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit_box() -> Aabb {
        Aabb::new(Vec3::ZERO, Vec3::ONE)
    }

    #[test]
    fn union_centroid_and_area() {
        let a = unit_box();
        let b = Aabb::new(Vec3::new(2.0, 0.0, 0.0), Vec3::new(3.0, 2.0, 1.0));
        let u = a.union(&b);
        assert_eq!(u.min, Vec3::ZERO);
        assert_eq!(u.max, Vec3::new(3.0, 2.0, 1.0));
        assert_eq!(u.centroid(), Vec3::new(1.5, 1.0, 0.5));
        // 2 (3·2 + 2·1 + 1·3) = 22
        assert_eq!(u.surface_area(), 22.0);
        assert_eq!(u.longest_axis(), 0);
        assert_eq!(Aabb::EMPTY.union(&a), a);
        assert!(Aabb::EMPTY.is_empty());
        assert_eq!(Aabb::EMPTY.surface_area(), 0.0);
        assert_eq!(Aabb::from_point(Vec3::ONE).union_point(Vec3::ZERO), a);
    }

    #[test]
    fn slab_hits_and_misses() {
        let b = unit_box();
        let o = Vec3::new(0.5, 0.5, -1.0);
        let d = Vec3::Z;
        assert!(b.intersects(o, d.recip(), 0.0, f32::INFINITY));
        // The box is beyond t_max
        assert!(!b.intersects(o, d.recip(), 0.0, 0.5));
        // Pointing away
        assert!(!b.intersects(o, (-d).recip(), 0.0, f32::INFINITY));
        // Offset sideways
        let o2 = Vec3::new(1.5, 0.5, -1.0);
        assert!(!b.intersects(o2, d.recip(), 0.0, f32::INFINITY));
        // Origin inside
        assert!(b.intersects(
            Vec3::splat(0.5),
            Vec3::new(1.0, 2.0, 3.0).recip(),
            0.0,
            1e-3
        ));
    }

    #[test]
    fn slab_with_origin_on_a_face_plane_and_zero_direction_is_conservative() {
        // dir.x = 0 and origin.x = min.x gives 0·∞ = NaN on that axis
        let b = unit_box();
        let o = Vec3::new(0.0, 0.5, -1.0);
        assert!(b.intersects(o, Vec3::Z.recip(), 0.0, f32::INFINITY));
        // A flat box (zero thickness in y), hit head-on
        let flat = Aabb::new(Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0));
        assert!(flat.intersects(Vec3::Y, (-Vec3::Y).recip(), 0.0, 10.0));
    }
}
