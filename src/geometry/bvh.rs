//! The scene accelerator: a bounding volume hierarchy over the bounded
//! primitives, plus a short list of unbounded ones (planes) tested linearly.
//!
//! Build ([`build`]): binned surface-area-heuristic splits, large subtrees
//! in parallel.
//!
//! Layout (pbrt-v4 §7.3.4): nodes are flattened depth-first into one `Vec`, so
//! an interior node's first child follows it directly and the node stores the
//! index of its second child; leaves store a range of an index list.
//!
//! Traversal (pbrt-v4 §7.3.5): iterative, with a fixed-size stack on the
//! program stack (no allocation per ray), the ray's inverse direction
//! precomputed for the slab tests, and the child on the near side of the split
//! axis visited first so that the closest hit shrinks `t_max` early.

mod build;

use build::{BuildItem, SAH_MAX_DEPTH};

use super::{Aabb, Hit, Primitive, Ray};

/// Largest number of primitives in a leaf.
const MAX_LEAF_PRIMS: usize = 4;

/// Traversal stack size: the stack holds at most one deferred child per
/// level. SAH trees are not balanced, so the build bounds the depth: below
/// [`SAH_MAX_DEPTH`] it splits at the median, which ends a subtree within
/// ⌈log₂ n⌉ ≤ 32 more levels.
const STACK_SIZE: usize = SAH_MAX_DEPTH + 33;

/// A flattened BVH node (32 bytes).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Node {
    bounds: Aabb,
    /// Leaf: first slot in `Accel::order`; interior: index of the second child.
    offset: u32,
    /// Number of primitives; 0 marks an interior node.
    count: u16,
    /// Split axis of an interior node (0 = x, 1 = y, 2 = z).
    axis: u8,
}

/// Closest-hit and any-hit queries over a list of primitives: a BVH over the
/// bounded ones and a linear list of planes.
#[derive(Debug, Clone)]
pub struct Accel {
    prims: Vec<Primitive>,
    nodes: Vec<Node>,
    /// Indices into `prims`, in leaf order.
    order: Vec<u32>,
    /// Indices of the unbounded primitives (planes).
    unbounded: Vec<u32>,
    bounds: Aabb,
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
        let mut items = Vec::with_capacity(prims.len());
        let mut unbounded = Vec::new();
        for (i, prim) in prims.iter().enumerate() {
            let index = i as u32;
            match prim.bounds() {
                Some(bounds) => items.push(BuildItem {
                    index,
                    bounds,
                    centroid: bounds.centroid(),
                }),
                None => unbounded.push(index),
            }
        }
        let bounds = items.iter().fold(Aabb::EMPTY, |b, it| b.union(&it.bounds));
        let (nodes, order) = if items.is_empty() {
            (Vec::new(), Vec::new())
        } else {
            let tree = build::build(&mut items, sah_levels);
            (tree.nodes, tree.order)
        };
        Accel {
            prims,
            nodes,
            order,
            unbounded,
            bounds,
        }
    }

    /// The closest intersection with `t` in `(t_min, t_max)`, with
    /// [`Hit::prim`] set to the primitive's index in the list given to
    /// [`Accel::new`].
    pub fn intersect(&self, ray: &Ray, t_min: f32, t_max: f32) -> Option<Hit> {
        let mut closest: Option<Hit> = None;
        let mut t_far = t_max;
        let mut test = |index: u32, t_far: &mut f32| {
            if let Some(mut hit) = self.prims[index as usize].intersect(ray, t_min, *t_far) {
                hit.prim = index;
                *t_far = hit.t;
                closest = Some(hit);
            }
        };
        for &index in &self.unbounded {
            test(index, &mut t_far);
        }
        self.traverse(ray, t_min, &mut t_far, |index, t_far| {
            test(index, t_far);
            false
        });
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
    /// does not block itself.
    pub fn occluded_except(&self, ray: &Ray, t_min: f32, t_max: f32, skip: Option<u32>) -> bool {
        let blocks = |index: u32, t_far: f32| {
            Some(index) != skip && self.prims[index as usize].occluded(ray, t_min, t_far)
        };
        let mut t_far = t_max;
        self.unbounded.iter().any(|&index| blocks(index, t_max))
            || self.traverse(ray, t_min, &mut t_far, |index, t_far| blocks(index, *t_far))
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

    /// Walks the BVH, calling `visit(prim_index, &mut t_far)` for each
    /// primitive in a leaf the ray reaches within `[t_min, t_far]`; `visit`
    /// may shrink `t_far`, and returning `true` stops the walk (and makes
    /// `traverse` return `true`).
    #[inline]
    fn traverse<F>(&self, ray: &Ray, t_min: f32, t_far: &mut f32, mut visit: F) -> bool
    where
        F: FnMut(u32, &mut f32) -> bool,
    {
        if self.nodes.is_empty() {
            return false;
        }
        let inv_dir = ray.dir.recip();
        let dir_is_neg = [inv_dir.x < 0.0, inv_dir.y < 0.0, inv_dir.z < 0.0];
        let mut stack = [0u32; STACK_SIZE];
        let mut depth = 0usize;
        let mut current = 0usize;
        loop {
            let node = &self.nodes[current];
            if node.bounds.intersects(ray.origin, inv_dir, t_min, *t_far) {
                if node.count > 0 {
                    // Leaf: test its primitives
                    let first = node.offset as usize;
                    for &index in &self.order[first..first + node.count as usize] {
                        if visit(index, t_far) {
                            return true;
                        }
                    }
                } else {
                    // Interior: descend into the near child, defer the far one
                    let (near, far) = if dir_is_neg[node.axis as usize] {
                        (node.offset as usize, current + 1)
                    } else {
                        (current + 1, node.offset as usize)
                    };
                    stack[depth] = far as u32;
                    depth += 1;
                    current = near;
                    continue;
                }
            }
            if depth == 0 {
                return false;
            }
            depth -= 1;
            current = stack[depth] as usize;
        }
    }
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
        let accel = Accel::new(prims);
        let root = accel.nodes[0];
        let (a, b) = (
            accel.nodes[1].bounds,
            accel.nodes[root.offset as usize].bounds,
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
        let a = one.install(|| Accel::new(prims.clone()));
        let b = many.install(|| Accel::new(prims));
        assert_eq!(a.nodes, b.nodes);
        assert_eq!(a.order, b.order);
        // Every primitive is in exactly one leaf
        let mut seen = a.order.clone();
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
        let accel = Accel::with_sah_levels(prims.clone(), 3);
        let d = depth(&accel.nodes, 0);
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
        let median = Accel::with_sah_levels(prims, 0);
        assert!(depth(&median.nodes, 0) <= 11 + 1);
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
