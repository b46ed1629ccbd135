//! The scene accelerator: a bounding volume hierarchy over the bounded
//! primitives, plus a short list of unbounded ones (planes) tested linearly.
//!
//! Build ([`build`]): a binary tree by binned surface-area-heuristic splits,
//! large subtrees in parallel, then collapsed into a 4-wide tree (Wald,
//! Benthin & Boulos 2008, "Getting rid of packets"; Dammertz et al. 2008,
//! "Shallow bounding volume hierarchies"): each node keeps the boxes of up to
//! four children, found by opening the binary child of largest surface area
//! until there are four, as Embree's BVH4 does.
//!
//! Layout: nodes in one `Vec`, depth-first; a node holds its four child boxes
//! as structure-of-arrays `Vec4`s (128 bytes, two cache lines), so one SIMD
//! slab test meets all four; leaves are ranges of a list of slots, each a
//! primitive's index and, for a triangle, a copy of its vertices.
//!
//! Traversal: iterative, with a fixed-size stack on the program stack (no
//! allocation per ray), the ray's inverse direction and per-axis signs
//! precomputed for the slab tests, the children met pushed far to near so that
//! the closest hit shrinks `t_far` early, and stacked entries beyond `t_far`
//! skipped without a box test.

mod build;

use build::{BuildItem, SAH_MAX_DEPTH};
use glam::{Vec3, Vec4};
use rayon::prelude::*;

use super::{watertight, Aabb, Hit, Primitive, Ray, WatertightRay};

/// `1 + 2·γ(3)`, the factor by which the slab test widens its exit distance so
/// that rounding never rejects a box the ray touches (pbrt-v4 §6.8.2, with
/// `γ(n) = n·u / (1 − n·u)` and `u = 2⁻²⁴` the unit roundoff of `f32`).
const SLAB_EXIT_WIDEN: f32 = 1.0 + 2.0 * (3.0 * 5.960_464_5e-8) / (1.0 - 3.0 * 5.960_464_5e-8);

/// Largest number of primitives in a leaf.
const MAX_LEAF_PRIMS: usize = 4;

/// Depth bound of the binary tree: SAH trees are not balanced, so the build
/// bounds the depth: below [`SAH_MAX_DEPTH`] it splits at the median, which
/// ends a subtree within ⌈log₂ n⌉ ≤ 32 more levels.
const MAX_BINARY_DEPTH: usize = SAH_MAX_DEPTH + 33;

/// Traversal stack size for any tree. A 4-wide node stacks at most three
/// deferred children beside the one taken, so a tree of depth d needs at most
/// 3d + 1 entries, and every level of the 4-wide tree spans at least one level
/// of the binary tree it was collapsed from.
const STACK_SIZE: usize = 3 * MAX_BINARY_DEPTH + 1;

/// Traversal stack size for trees of depth up to 21 (4²¹ leaves, far more
/// than a scene has), so that the stack a ray clears is 768 bytes, not the
/// 3.5 KB of [`STACK_SIZE`].
const SHORT_STACK_SIZE: usize = 64;

/// Traversal stack size for trees of depth up to 5 (up to 1024 leaves, a
/// scene of a few dozen shapes), whose 192 bytes are cleared without a
/// `memset` call.
const TINY_STACK_SIZE: usize = 16;

/// A node of the binary tree the build makes (32 bytes); collapsed into
/// [`Node4`]s before traversal.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Node {
    bounds: Aabb,
    /// Leaf: first slot in `Accel::slots`; interior: index of the second child.
    offset: u32,
    /// Number of primitives; 0 marks an interior node.
    count: u16,
}

/// [`Node4::count`] of a child that is itself a node.
const INTERIOR: u32 = u32::MAX;

/// A node of the 4-wide tree (128 bytes).
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
struct Node4 {
    /// Lower corners of the four child boxes, per axis (x, y, z); an unused
    /// slot holds the empty box, which no ray meets.
    lo: [Vec4; 3],
    /// Upper corners, per axis.
    hi: [Vec4; 3],
    /// Per child: the index of its node, or a leaf's first slot in
    /// `Accel::slots`.
    child: [u32; 4],
    /// Per child: [`INTERIOR`], or the number of primitives in the leaf
    /// (0 for an unused slot).
    count: [u32; 4],
}

/// A deferred child on the traversal stack: the distance where the ray
/// enters its box, and the child.
#[derive(Debug, Clone, Copy)]
struct Entry {
    t: f32,
    child: u32,
    count: u32,
}

/// A ray prepared for the 4-wide slab test: origin and inverse direction
/// splatted per axis, and for each axis whether the direction is negative
/// (the slab is entered at the box's upper side).
struct SlabRay {
    origin: [Vec4; 3],
    inv_dir: [Vec4; 3],
    negative: [bool; 3],
}

impl SlabRay {
    fn new(ray: &Ray) -> SlabRay {
        let inv = ray.dir.recip();
        SlabRay {
            origin: [0, 1, 2].map(|a| Vec4::splat(ray.origin[a])),
            inv_dir: [0, 1, 2].map(|a| Vec4::splat(inv[a])),
            negative: [0, 1, 2].map(|a| inv[a] < 0.0),
        }
    }
}

impl Node4 {
    /// The slab test (Kay & Kajiya 1986) of all four children: the entry
    /// distances, and a bit mask of the children met in `[t_min, t_max]`.
    ///
    /// A zero direction component makes the inverse ±∞, and with an origin
    /// exactly on that slab's plane the product is NaN. Every product is the
    /// first operand of a `max`/`min` whose second operand is never NaN, and
    /// both `_mm_max_ps` and `f32::max` then return the second: a NaN never
    /// narrows the interval, so the test may report a touch, never miss one.
    /// The exit is widened by `1 + 2γ(3)` so that rounding cannot cull a
    /// grazed box (pbrt-v4 §6.8.2).
    #[inline(always)]
    fn slab(&self, ray: &SlabRay, t_min: f32, t_max: f32) -> (Vec4, u32) {
        let mut t_near = Vec4::splat(t_min);
        let mut t_far = Vec4::splat(t_max);
        for axis in 0..3 {
            let (near, far) = if ray.negative[axis] {
                (self.hi[axis], self.lo[axis])
            } else {
                (self.lo[axis], self.hi[axis])
            };
            let o = ray.origin[axis];
            let inv = ray.inv_dir[axis];
            t_near = ((near - o) * inv).max(t_near);
            t_far = ((far - o) * inv * SLAB_EXIT_WIDEN).min(t_far);
        }
        (t_near, t_near.cmple(t_far).bitmask())
    }
}

/// A primitive in a leaf, in leaf order. A triangle's vertices are copied
/// here, so that the leaf's triangles are tested from one contiguous run of
/// memory, with the ray's watertight set-up done once per ray; only the
/// closest one's [`Primitive`] is read, to make its [`Hit`].
#[derive(Debug, Clone, Copy, PartialEq)]
struct Slot {
    /// World-space vertices, if the primitive is a triangle.
    triangle: Option<[Vec3; 3]>,
    /// Index of the primitive in `Accel::prims`.
    index: u32,
}

/// Closest-hit and any-hit queries over a list of primitives: a BVH over the
/// bounded ones and a linear list of planes.
#[derive(Debug, Clone)]
pub struct Accel {
    prims: Vec<Primitive>,
    nodes: Vec<Node4>,
    /// The leaves' primitives, in leaf order.
    slots: Vec<Slot>,
    /// Indices of the unbounded primitives (planes).
    unbounded: Vec<u32>,
    bounds: Aabb,
    /// Stack entries a traversal can need: 3 × depth + 1.
    stack_need: usize,
}

/// The build's input for `prims`: an item per bounded primitive, and the
/// indices of the unbounded ones.
fn build_items(prims: &[Primitive]) -> (Vec<BuildItem>, Vec<u32>) {
    let mut items = Vec::with_capacity(prims.len());
    let mut unbounded = Vec::new();
    for (i, prim) in prims.iter().enumerate() {
        let index = i as u32;
        match prim.bounds() {
            Some(b) => items.push(BuildItem::new(index, &b)),
            None => unbounded.push(index),
        }
    }
    (items, unbounded)
}

impl Accel {
    /// Builds the accelerator. [`Hit::prim`] of every query result is the
    /// index of the primitive in `prims`; planes are routed to the unbounded
    /// list automatically. (Indices are `u32`; 2³² primitives would need
    /// hundreds of gigabytes, far past any scene newton accepts.)
    pub fn new(prims: Vec<Primitive>) -> Accel {
        Accel::with_sah_levels(prims, SAH_MAX_DEPTH)
    }

    /// [`Accel::new`] with SAH splits in the top `sah_levels` levels only.
    fn with_sah_levels(prims: Vec<Primitive>, sah_levels: usize) -> Accel {
        let (mut items, unbounded) = build_items(&prims);
        let (nodes, slots, depth, bounds) = if items.is_empty() {
            (Vec::new(), Vec::new(), 0, Aabb::EMPTY)
        } else {
            let tree = build::build(&mut items, sah_levels);
            drop(items);
            let slot = |&index: &u32| Slot {
                triangle: match &prims[index as usize] {
                    Primitive::Triangle(tri) => Some(tri.vertices()),
                    _ => None,
                },
                index,
            };
            let slots = tree.order.par_iter().map(slot).collect();
            let (nodes, depth) = collapse(&tree.nodes);
            // The binary root's box is the bounded primitives' bounds
            (nodes, slots, depth, tree.nodes[0].bounds)
        };
        let stack_need = 3 * depth + 1;
        Accel {
            prims,
            nodes,
            slots,
            unbounded,
            bounds,
            stack_need,
        }
    }

    /// The closest intersection with `t` in `(t_min, t_max)`, with
    /// [`Hit::prim`] set to the primitive's index in the list given to
    /// [`Accel::new`].
    ///
    /// Never inlined: the traversal stack lives in this function's frame,
    /// not in the frame of a recursive caller (the Whitted tree).
    #[inline(never)]
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let mut closest: Option<Hit> = None;
        let mut t_far = t_max;
        for &index in &self.unbounded {
            if let Some(hit) = self.prims[index as usize].intersect(ray, t_min, t_far) {
                t_far = hit.t;
                closest = Some(Hit { prim: index, ..hit });
            }
        }
        // The closest triangle is kept as (index, t, barycentrics) and made
        // into a hit once, at the end
        let mut triangle: Option<(u32, f32, [f32; 3])> = None;
        // The ray's set-up for triangles, made at the first one met
        let mut w: Option<WatertightRay> = None;
        self.traverse(ray, t_min, &mut t_far, |slot, t_far| {
            if let Some(p) = &slot.triangle {
                let w = w.get_or_insert_with(|| WatertightRay::new(ray));
                if let Some((t, b)) = watertight(w, p, t_min, *t_far) {
                    *t_far = t;
                    triangle = Some((slot.index, t, b));
                }
            } else if let Some(hit) = self.prims[slot.index as usize].intersect(ray, t_min, *t_far)
            {
                *t_far = hit.t;
                triangle = None;
                closest = Some(Hit {
                    prim: slot.index,
                    ..hit
                });
            }
            false
        });
        if let Some((index, t, b)) = triangle {
            if let Primitive::Triangle(tri) = &self.prims[index as usize] {
                closest = Some(Hit {
                    prim: index,
                    ..tri.hit_at(t, b)
                });
            }
        }
        closest
    }

    /// Whether anything is hit with `t` in `(t_min, t_max)` (shadow rays);
    /// returns at the first hit found.
    pub fn occluded(&self, ray: &Ray, t_min: f32, t_max: f32) -> bool {
        self.occluded_except(ray, t_min, t_max, None)
    }

    /// Whether anything but the primitive with index `skip` is hit with `t`
    /// in `(t_min, t_max)`: a shadow ray towards a light that is itself a
    /// primitive looks a little past the point it aims at, and the light
    /// does not block itself. Never inlined, as [`Accel::intersect`].
    #[inline(never)]
    pub fn occluded_except(&self, ray: &Ray, t_min: f32, t_max: f32, skip: Option<u32>) -> bool {
        let blocks = |index: u32, t_far: f32| {
            Some(index) != skip && self.prims[index as usize].occluded(ray, t_min, t_far)
        };
        if self.unbounded.iter().any(|&index| blocks(index, t_max)) {
            return true;
        }
        let mut w: Option<WatertightRay> = None;
        let mut t_far = t_max;
        self.traverse(ray, t_min, &mut t_far, |slot, t_far| match &slot.triangle {
            Some(p) => {
                let w = w.get_or_insert_with(|| WatertightRay::new(ray));
                Some(slot.index) != skip && watertight(w, p, t_min, *t_far).is_some()
            }
            None => blocks(slot.index, *t_far),
        })
    }

    /// The primitive with index `idx` in the list given to [`Accel::new`],
    /// e.g. `hit.prim`.
    ///
    /// # Panics
    /// If `idx` is not an index of that list (a programming error: indices
    /// come from [`Hit::prim`]).
    pub fn primitive(&self, idx: u32) -> &Primitive {
        &self.prims[idx as usize]
    }

    /// All primitives, in the order given to [`Accel::new`].
    pub fn primitives(&self) -> &[Primitive] {
        &self.prims
    }

    /// Bounds of the bounded primitives ([`Aabb::EMPTY`] if there are none).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// Bytes of the accelerator's primitives (without what boxed shapes
    /// own), nodes, leaf slots and plane list: the memory it keeps in use
    /// (reserved capacity beyond it is never touched, so never resident).
    /// For `newton bench`'s memory per triangle.
    pub fn heap_bytes(&self) -> usize {
        fn bytes<T>(v: &[T]) -> usize {
            std::mem::size_of_val(v)
        }
        bytes(&self.prims) + bytes(&self.nodes) + bytes(&self.slots) + bytes(&self.unbounded)
    }

    /// Walks the BVH, calling `visit(slot, &mut t_far)` for each primitive
    /// in a leaf the ray reaches within `[t_min, t_far]`; `visit`
    /// may shrink `t_far`, and returning `true` stops the walk (and makes
    /// `traverse` return `true`).
    #[inline]
    fn traverse<F>(&self, ray: &Ray, t_min: f32, t_far: &mut f32, visit: F) -> bool
    where
        F: FnMut(&Slot, &mut f32) -> bool,
    {
        if self.nodes.is_empty() {
            false
        } else if self.stack_need <= TINY_STACK_SIZE {
            self.walk::<TINY_STACK_SIZE, F>(ray, t_min, t_far, visit)
        } else if self.stack_need <= SHORT_STACK_SIZE {
            self.walk::<SHORT_STACK_SIZE, F>(ray, t_min, t_far, visit)
        } else {
            self.walk::<STACK_SIZE, F>(ray, t_min, t_far, visit)
        }
    }

    /// [`Accel::traverse`] with a stack of `N` entries (at least
    /// `self.stack_need`).
    #[inline]
    fn walk<const N: usize, F>(&self, ray: &Ray, t_min: f32, t_far: &mut f32, mut visit: F) -> bool
    where
        F: FnMut(&Slot, &mut f32) -> bool,
    {
        let slab_ray = SlabRay::new(ray);
        let mut stack = [Entry {
            t: 0.0,
            child: 0,
            count: 0,
        }; N];
        stack[0] = Entry {
            t: t_min,
            child: 0,
            count: INTERIOR,
        };
        let mut depth = 1usize;
        while depth > 0 {
            depth -= 1;
            let entry = stack[depth];
            if entry.t > *t_far {
                // A closer hit was found since this child was stacked
                continue;
            }
            if entry.count != INTERIOR {
                let first = entry.child as usize;
                for slot in &self.slots[first..first + entry.count as usize] {
                    if visit(slot, t_far) {
                        return true;
                    }
                }
                continue;
            }
            let node = &self.nodes[entry.child as usize];
            let (t_near, mut mask) = node.slab(&slab_ray, t_min, *t_far);
            // Stack the children met, the nearest last (popped first): an
            // insertion sort of at most four, by entry distance, descending
            let base = depth;
            while mask != 0 {
                let i = mask.trailing_zeros() as usize;
                mask &= mask - 1;
                let new = Entry {
                    t: t_near[i],
                    child: node.child[i],
                    count: node.count[i],
                };
                let mut slot = depth;
                while slot > base && stack[slot - 1].t < new.t {
                    stack[slot] = stack[slot - 1];
                    slot -= 1;
                }
                stack[slot] = new;
                depth += 1;
            }
        }
        false
    }
}

/// Collapses the binary tree `binary` (node 0 its root) into a 4-wide one,
/// depth-first; returns it and its depth (1 for a single node of leaves).
fn collapse(binary: &[Node]) -> (Vec<Node4>, usize) {
    let mut nodes = Vec::with_capacity(binary.len() / 2 + 1);
    let root = &binary[0];
    if root.count > 0 {
        // A single leaf: one node with one child
        let mut node = empty_node4();
        set_child(&mut node, 0, root, root.offset, root.count as u32);
        nodes.push(node);
        (nodes, 1)
    } else {
        let (_, depth) = collapse_into(binary, 0, &mut nodes);
        (nodes, depth)
    }
}

/// A node with four unused slots.
fn empty_node4() -> Node4 {
    Node4 {
        lo: [Vec4::INFINITY; 3],
        hi: [Vec4::NEG_INFINITY; 3],
        child: [0; 4],
        count: [0; 4],
    }
}

fn set_child(node: &mut Node4, slot: usize, of: &Node, child: u32, count: u32) {
    for axis in 0..3 {
        node.lo[axis][slot] = of.bounds.min[axis];
        node.hi[axis][slot] = of.bounds.max[axis];
    }
    node.child[slot] = child;
    node.count[slot] = count;
}

/// Appends the 4-wide node for the binary interior node `at`, then its
/// subtrees; returns its index and the depth of its subtree.
fn collapse_into(binary: &[Node], at: usize, nodes: &mut Vec<Node4>) -> (u32, usize) {
    let children_of = |i: usize| [i + 1, binary[i].offset as usize];
    // Open the interior child of largest surface area until there are four
    let mut kids = [0usize; 4];
    kids[..2].copy_from_slice(&children_of(at));
    let mut len = 2;
    while len < 4 {
        let widest = (0..len)
            .filter(|&slot| binary[kids[slot]].count == 0)
            .max_by(|&a, &b| {
                let area = |slot: usize| binary[kids[slot]].bounds.surface_area();
                area(a).total_cmp(&area(b))
            });
        let Some(slot) = widest else { break };
        let [first, second] = children_of(kids[slot]);
        kids.copy_within(slot + 1..len, slot + 2);
        kids[slot] = first;
        kids[slot + 1] = second;
        len += 1;
    }
    let kids = &kids[..len];
    let here = nodes.len();
    nodes.push(empty_node4());
    let mut depth = 1;
    for (slot, &k) in kids.iter().enumerate() {
        let n = &binary[k];
        let (child, count) = if n.count > 0 {
            (n.offset, n.count as u32)
        } else {
            let (child, below) = collapse_into(binary, k, nodes);
            depth = depth.max(1 + below);
            (child, INTERIOR)
        };
        set_child(&mut nodes[here], slot, n, child, count);
    }
    (here as u32, depth)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Cuboid, Plane, Sphere, Transform, Triangle};
    use glam::Vec3;
    use rand::{Rng, SeedableRng};
    use rand_pcg::Pcg64;

    fn random_vec(rng: &mut Pcg64, lo: f32, hi: f32) -> Vec3 {
        Vec3::new(
            rng.gen_range(lo..hi),
            rng.gen_range(lo..hi),
            rng.gen_range(lo..hi),
        )
    }

    fn random_transform(rng: &mut Pcg64) -> Transform {
        Transform::from_scale_rotate_translate(
            random_vec(rng, 0.3, 2.0),
            Some((
                random_vec(rng, -1.0, 1.0) + Vec3::splat(1e-3),
                rng.gen_range(0.0..360.0),
            )),
            random_vec(rng, -10.0, 10.0),
        )
        .unwrap()
    }

    /// A few hundred spheres, ellipsoids, boxes and triangles in a 20 m cube,
    /// and two planes.
    fn random_scene(rng: &mut Pcg64, n: usize) -> Vec<Primitive> {
        let mut prims = Vec::with_capacity(n + 2);
        for i in 0..n {
            let xf = random_transform(rng);
            let prim: Primitive = match i % 3 {
                0 => Sphere::new(Vec3::ZERO, rng.gen_range(0.1..1.0), &xf)
                    .unwrap()
                    .into(),
                1 => Cuboid::new(Vec3::splat(-0.5), random_vec(rng, 0.1, 1.0), &xf)
                    .unwrap()
                    .into(),
                _ => {
                    let p = [
                        random_vec(rng, -1.0, 1.0),
                        random_vec(rng, -1.0, 1.0),
                        random_vec(rng, -1.0, 1.0),
                    ];
                    Triangle::new(p, None, &xf).unwrap().into()
                }
            };
            prims.push(prim);
        }
        let id = Transform::IDENTITY;
        prims.insert(
            n / 2,
            Plane::new(Vec3::new(0.0, -12.0, 0.0), Vec3::Y, &id)
                .unwrap()
                .into(),
        );
        prims.push(
            Plane::new(Vec3::new(0.0, 0.0, -15.0), Vec3::new(0.1, 0.0, 1.0), &id)
                .unwrap()
                .into(),
        );
        prims
    }

    fn brute_force(prims: &[Primitive], ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for (i, prim) in prims.iter().enumerate() {
            let t_far = best.map_or(t_max, |h| h.t);
            if let Some(mut hit) = prim.intersect(ray, t_min, t_far) {
                hit.prim = i as u32;
                best = Some(hit);
            }
        }
        best
    }

    #[test]
    fn agrees_with_brute_force_on_random_rays() {
        let mut rng = Pcg64::seed_from_u64(0x6e65_7774_6f6e);
        let prims = random_scene(&mut rng, 300);
        let accel = Accel::new(prims.clone());
        assert_eq!(accel.primitives().len(), prims.len());
        let mut hits = 0;
        for _ in 0..4000 {
            // Origins inside and around the cluster, directions uniform-ish
            let origin = random_vec(&mut rng, -14.0, 14.0);
            let dir = (random_vec(&mut rng, -1.0, 1.0) + Vec3::splat(1e-4)).normalize();
            let ray = Ray::new(origin, dir);
            let t_max = if rng.gen_bool(0.2) {
                rng.gen_range(0.5..10.0)
            } else {
                f32::INFINITY
            };
            let expected = brute_force(&prims, &ray, 1e-4, t_max);
            let got = accel.intersect(&ray, 1e-4, t_max);
            // Same primitive, bit-identical hit: both call the same shape code
            assert_eq!(got, expected, "ray {ray:?}");
            assert_eq!(accel.occluded(&ray, 1e-4, t_max), expected.is_some());
            if let Some(hit) = got {
                hits += 1;
                assert!(std::ptr::eq(
                    accel.primitive(hit.prim),
                    &accel.primitives()[hit.prim as usize]
                ));
            }
        }
        // The scene is dense enough that most rays hit something
        assert!(hits > 2000, "only {hits} hits");
    }

    #[test]
    fn axis_aligned_rays_agree_with_brute_force() {
        // Zero direction components exercise the infinite inverse directions
        let mut rng = Pcg64::seed_from_u64(7);
        let prims = random_scene(&mut rng, 200);
        let accel = Accel::new(prims.clone());
        for i in 0..1200 {
            let mut dir = Vec3::ZERO;
            dir[i % 3] = if i % 2 == 0 { 1.0 } else { -1.0 };
            let ray = Ray::new(random_vec(&mut rng, -12.0, 12.0), dir);
            assert_eq!(
                accel.intersect(&ray, 0.0, f32::INFINITY),
                brute_force(&prims, &ray, 0.0, f32::INFINITY)
            );
        }
    }

    /// The binary tree the build makes for `prims`, before the collapse.
    fn binary_tree(prims: &[Primitive], sah_levels: usize) -> build::Subtree {
        let (mut items, ..) = build_items(prims);
        build::build(&mut items, sah_levels)
    }

    /// The depth of the subtree at `node`.
    fn depth(nodes: &[Node], node: usize) -> usize {
        if nodes[node].count > 0 {
            1
        } else {
            1 + depth(nodes, node + 1).max(depth(nodes, nodes[node].offset as usize))
        }
    }

    fn tiny_box(p: Vec3) -> Primitive {
        sized_box(p, 0.01)
    }

    fn sized_box(p: Vec3, side: f32) -> Primitive {
        Cuboid::new(p, p + Vec3::splat(side), &Transform::IDENTITY)
            .unwrap()
            .into()
    }

    #[test]
    fn the_sah_splits_off_a_small_far_cluster_that_the_median_would_not() {
        // 190 small boxes in [0, 1], 10 in [10, 11] along x: the median of the
        // centroids lies inside the big cluster, but the cheapest split by
        // surface area separates the two clusters at the root
        let mut rng = Pcg64::seed_from_u64(11);
        let mut prims: Vec<Primitive> = (0..190)
            .map(|_| tiny_box(Vec3::new(rng.gen_range(0.0..1.0), rng.gen(), rng.gen())))
            .collect();
        prims.extend(
            (0..10).map(|_| tiny_box(Vec3::new(rng.gen_range(10.0..11.0), rng.gen(), rng.gen()))),
        );
        let tree = binary_tree(&prims, SAH_MAX_DEPTH);
        let root = tree.nodes[0];
        let (a, b) = (
            tree.nodes[1].bounds,
            tree.nodes[root.offset as usize].bounds,
        );
        let (near, far) = if a.max.x < b.max.x { (a, b) } else { (b, a) };
        assert!(near.max.x < 1.1 && far.min.x > 9.9, "{near:?} {far:?}");
    }

    #[test]
    fn the_parallel_build_makes_the_same_tree_as_one_thread() {
        // More than PARALLEL_ITEMS triangles: the top of the tree is built
        // with rayon::join; the nodes and leaf order must equal a build on
        // one thread (a pool of one) bit for bit
        let mut rng = Pcg64::seed_from_u64(5);
        let prims: Vec<Primitive> = (0..3 * build::PARALLEL_ITEMS)
            .map(|_| {
                let c = random_vec(&mut rng, -10.0, 10.0);
                let p = [
                    c,
                    c + random_vec(&mut rng, 0.0, 0.1),
                    c + random_vec(&mut rng, 0.0, 0.1),
                ];
                Triangle::new(p, None, &Transform::IDENTITY).unwrap().into()
            })
            .collect();
        let one = rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap();
        let many = rayon::ThreadPoolBuilder::new()
            .num_threads(4)
            .build()
            .unwrap();
        let (ta, tb) = (
            one.install(|| binary_tree(&prims, SAH_MAX_DEPTH)),
            many.install(|| binary_tree(&prims, SAH_MAX_DEPTH)),
        );
        assert_eq!(ta.nodes, tb.nodes);
        assert_eq!(ta.order, tb.order);
        let a = one.install(|| Accel::new(prims.clone()));
        let b = many.install(|| Accel::new(prims));
        assert_eq!(a.nodes, b.nodes);
        assert_eq!(a.slots, b.slots);
        // Every primitive is in exactly one leaf
        let mut seen: Vec<u32> = a.slots.iter().map(|s| s.index).collect();
        seen.sort_unstable();
        assert!(seen.iter().enumerate().all(|(i, &k)| i as u32 == k));
    }

    #[test]
    fn below_the_sah_levels_the_build_splits_at_the_median() {
        // With SAH splits in the top 3 levels only, the rest of the tree is
        // split at the median: at most ⌈log₂ n⌉ further levels, as the
        // traversal stack's size assumes; and the tree is still right
        let mut rng = Pcg64::seed_from_u64(9);
        let prims = random_scene(&mut rng, 2000);
        let d = depth(&binary_tree(&prims, 3).nodes, 0);
        let accel = Accel::with_sah_levels(prims.clone(), 3);
        assert!(d <= 3 + 11 + 1, "depth {d}");
        for _ in 0..500 {
            let ray = Ray::new(
                random_vec(&mut rng, -14.0, 14.0),
                (random_vec(&mut rng, -1.0, 1.0) + Vec3::splat(1e-4)).normalize(),
            );
            assert_eq!(
                accel.intersect(&ray, 1e-4, f32::INFINITY),
                brute_force(&prims, &ray, 1e-4, f32::INFINITY)
            );
        }
        // With no SAH level at all it is the balanced median tree
        assert!(depth(&binary_tree(&prims, 0).nodes, 0) <= 11 + 1);
    }

    /// The boxes of a 4-wide subtree, each child's box holding everything
    /// below it; returns the primitives found.
    fn check_subtree(accel: &Accel, node: usize, inside: &Aabb, found: &mut Vec<u32>) {
        let n = &accel.nodes[node];
        for slot in 0..4 {
            let b = Aabb {
                min: Vec3::new(n.lo[0][slot], n.lo[1][slot], n.lo[2][slot]),
                max: Vec3::new(n.hi[0][slot], n.hi[1][slot], n.hi[2][slot]),
            };
            if n.count[slot] == 0 {
                assert!(b.is_empty(), "an unused slot must hold the empty box");
                continue;
            }
            assert!(
                inside.union(&b) == *inside,
                "child box {b:?} outside {inside:?}"
            );
            if n.count[slot] == INTERIOR {
                check_subtree(accel, n.child[slot] as usize, &b, found);
            } else {
                let first = n.child[slot] as usize;
                for s in &accel.slots[first..first + n.count[slot] as usize] {
                    let pb = accel.prims[s.index as usize].bounds().unwrap();
                    assert!(b.union(&pb) == b, "primitive {pb:?} outside its leaf {b:?}");
                    found.push(s.index);
                }
            }
        }
    }

    #[test]
    fn the_four_wide_tree_holds_every_primitive_once_inside_its_boxes() {
        let mut rng = Pcg64::seed_from_u64(21);
        let prims = random_scene(&mut rng, 1000);
        let bounded = prims.iter().filter(|p| p.bounds().is_some()).count();
        let accel = Accel::new(prims.clone());
        let mut found = Vec::new();
        check_subtree(&accel, 0, &accel.bounds(), &mut found);
        found.sort_unstable();
        assert_eq!(found.len(), bounded);
        assert!(
            found.windows(2).all(|w| w[0] < w[1]),
            "a primitive in two leaves"
        );
        // Collapsing shares the binary tree's leaves among fewer nodes:
        // about a third of its interior nodes, as each 4-wide node replaces
        // three binary ones where the tree is full
        let binary_interior = binary_tree(&prims, SAH_MAX_DEPTH)
            .nodes
            .iter()
            .filter(|n| n.count == 0)
            .count();
        assert!(
            accel.nodes.len() * 2 < binary_interior,
            "{} 4-wide nodes for {binary_interior} binary ones",
            accel.nodes.len()
        );
        // The depth the collapse reports is the tree's
        fn depth4(nodes: &[Node4], node: usize) -> usize {
            let n = &nodes[node];
            1 + (0..4)
                .filter(|&i| n.count[i] == INTERIOR)
                .map(|i| depth4(nodes, n.child[i] as usize))
                .max()
                .unwrap_or(0)
        }
        assert_eq!(accel.stack_need, 3 * depth4(&accel.nodes, 0) + 1);
        assert!(accel.stack_need <= SHORT_STACK_SIZE);
        // A single primitive: one node with one leaf
        let one = Accel::new(vec![tiny_box(Vec3::ONE)]);
        assert_eq!(one.nodes.len(), 1);
        assert_eq!(one.nodes[0].count, [1, 0, 0, 0]);
    }

    /// A node whose only child, in slot 2, is the box `b`.
    fn node_of(b: Aabb) -> Node4 {
        let mut node = empty_node4();
        let leaf = Node {
            bounds: b,
            offset: 0,
            count: 1,
        };
        set_child(&mut node, 2, &leaf, 0, 1);
        node
    }

    /// Whether the ray from `o` along `d` meets the box `b` in `[t_min, t_max]`.
    fn meets(b: Aabb, o: Vec3, d: Vec3, t_min: f32, t_max: f32) -> bool {
        let (_, mask) = node_of(b).slab(&SlabRay::new(&Ray::new(o, d)), t_min, t_max);
        mask == 0b100
    }

    #[test]
    fn slab_hits_and_misses() {
        let b = Aabb::new(Vec3::ZERO, Vec3::ONE);
        let o = Vec3::new(0.5, 0.5, -1.0);
        let d = Vec3::Z;
        assert!(meets(b, o, d, 0.0, f32::INFINITY));
        // The box is beyond t_max
        assert!(!meets(b, o, d, 0.0, 0.5));
        // Pointing away
        assert!(!meets(b, o, -d, 0.0, f32::INFINITY));
        // Offset sideways
        assert!(!meets(b, Vec3::new(1.5, 0.5, -1.0), d, 0.0, f32::INFINITY));
        // Origin inside
        assert!(meets(
            b,
            Vec3::splat(0.5),
            Vec3::new(1.0, 2.0, 3.0),
            0.0,
            1e-3
        ));
        // A flat box (zero thickness in y), hit head-on
        let flat = Aabb::new(Vec3::new(-1.0, 0.0, -1.0), Vec3::new(1.0, 0.0, 1.0));
        assert!(meets(flat, Vec3::Y, -Vec3::Y, 0.0, 10.0));
        // dir.x = 0 and origin.x = min.x gives 0·∞ = NaN on that axis
        assert!(meets(
            b,
            Vec3::new(0.0, 0.5, -1.0),
            Vec3::Z,
            0.0,
            f32::INFINITY
        ));
    }

    #[test]
    fn a_ray_in_the_plane_of_a_box_face_meets_the_box() {
        // Direction component 0 and origin on the slab's plane: the product
        // (bound − origin) · ∞ is NaN there, which must not narrow the
        // interval (for either face, and either sign of zero)
        let node = node_of(Aabb::new(Vec3::ZERO, Vec3::ONE));
        for y in [0.0, 1.0] {
            for dy in [0.0f32, -0.0] {
                let ray = Ray::new(Vec3::new(-1.0, y, 0.5), Vec3::new(1.0, dy, 0.0));
                let (t, mask) = node.slab(&SlabRay::new(&ray), 0.0, f32::INFINITY);
                assert_eq!(mask, 0b100, "y = {y}, dy = {dy}");
                assert_eq!(t[2], 1.0);
            }
        }
        // Just outside the face, and a box beyond t_max: missed
        let above = Ray::new(Vec3::new(-1.0, 1.0 + 1e-6, 0.5), Vec3::X);
        assert_eq!(node.slab(&SlabRay::new(&above), 0.0, f32::INFINITY).1, 0);
        let short = Ray::new(Vec3::new(-1.0, 0.5, 0.5), Vec3::X);
        assert_eq!(node.slab(&SlabRay::new(&short), 0.0, 0.5).1, 0);
    }

    #[test]
    fn zero_and_nan_directions_miss_without_panicking() {
        let mut rng = Pcg64::seed_from_u64(3);
        let accel = Accel::new(random_scene(&mut rng, 50));
        for dir in [Vec3::ZERO, Vec3::NAN, Vec3::new(f32::NAN, 1.0, 0.0)] {
            let ray = Ray::new(Vec3::new(0.5, 0.5, 0.5), dir);
            assert!(accel.intersect(&ray, 0.0, f32::INFINITY).is_none());
            assert!(!accel.occluded(&ray, 0.0, f32::INFINITY));
        }
    }

    #[test]
    fn a_skipped_primitive_does_not_block_whether_triangle_or_sphere() {
        // A triangle and a sphere on the line from the origin along +z: each
        // blocks the shadow ray unless it is the one skipped
        let id = Transform::IDENTITY;
        let tri = Triangle::new(
            [
                Vec3::new(-1.0, -1.0, 2.0),
                Vec3::new(1.0, -1.0, 2.0),
                Vec3::new(0.0, 1.0, 2.0),
            ],
            None,
            &id,
        )
        .unwrap();
        let ball = Sphere::new(Vec3::new(0.0, 0.0, 5.0), 0.5, &id).unwrap();
        let ray = Ray::new(Vec3::ZERO, Vec3::Z);
        let accel = Accel::new(vec![tri.clone().into(), ball.into()]);
        assert!(accel.occluded_except(&ray, 0.0, 10.0, None));
        assert!(accel.occluded_except(&ray, 0.0, 10.0, Some(0)));
        assert!(accel.occluded_except(&ray, 0.0, 10.0, Some(1)));
        let only_triangle = Accel::new(vec![tri.into()]);
        assert!(!only_triangle.occluded_except(&ray, 0.0, 10.0, Some(0)));
        assert!(!only_triangle.occluded_except(&ray, 0.0, 1.5, None));
        // The closest hit is the triangle, at t = 2, made from its slot
        let hit = accel.intersect(&ray, 0.0, f32::INFINITY).unwrap();
        assert_eq!((hit.prim, hit.t), (0, 2.0));
        assert_eq!(
            hit,
            Hit {
                prim: 0,
                ..accel
                    .primitive(0)
                    .intersect(&ray, 0.0, f32::INFINITY)
                    .unwrap()
            }
        );
    }

    #[test]
    fn bounds_empty_scene_and_planes_only() {
        let empty = Accel::new(Vec::new());
        assert!(empty.bounds().is_empty());
        assert!(empty
            .intersect(&Ray::new(Vec3::ZERO, Vec3::X), 0.0, f32::INFINITY)
            .is_none());
        let floor = Plane::new(Vec3::ZERO, Vec3::Y, &Transform::IDENTITY).unwrap();
        let only_planes = Accel::new(vec![floor.clone().into()]);
        assert!(only_planes.bounds().is_empty());
        let hit = only_planes.intersect(&Ray::new(Vec3::Y, -Vec3::Y), 0.0, f32::INFINITY);
        assert_eq!(hit.map(|h| h.prim), Some(0));
        let s = Sphere::new(Vec3::new(1.0, 2.0, 3.0), 0.5, &Transform::IDENTITY).unwrap();
        let accel = Accel::new(vec![floor.into(), s.into()]);
        assert_eq!(
            accel.bounds(),
            Aabb::new(Vec3::new(0.5, 1.5, 2.5), Vec3::new(1.5, 2.5, 3.5))
        );
    }
}
