//! Building the BVH: binned surface-area-heuristic splits (Wald 2007, "On
//! fast construction of SAH-based bounding volume hierarchies"; pbrt-v4
//! §7.3.2, `SplitMethod::SAH`), subtrees above [`PARALLEL_ITEMS`] primitives
//! built in parallel.
//!
//! At each node the centroids are binned into [`SAH_BINS`] buckets along the
//! axis where they spread widest, and of the `SAH_BINS − 1` planes between
//! buckets the one of least expected cost
//!
//! C = C_trav + (A_left N_left + A_right N_right) / A
//!
//! is taken (A: surface areas, N: primitive counts, C_trav = ½ the cost of a
//! primitive test, as in pbrt-v4). A node becomes a leaf when that cost is no
//! better than testing its N primitives and N ≤ [`MAX_LEAF_PRIMS`]. Where all
//! centroids coincide, the primitives are halved by count.
//!
//! Each bucket also keeps the bounds of its primitives' centroids, so the
//! binning pass yields both children's bounds and centroid bounds: a level
//! of the tree costs two passes over its primitives (binning, partition), and
//! the primitives are 32-byte SIMD boxes (as Embree's `PrimRef`).
//!
//! The tree does not depend on the number of threads: the parallel build
//! makes the same splits and lays the nodes out in the same depth-first
//! order as the sequential one.

use super::{Node, MAX_LEAF_PRIMS};
use crate::geometry::Aabb;
use glam::Vec4;

/// Buckets per split search.
pub const SAH_BINS: usize = 12;

/// Cost of a node's box test relative to a primitive test.
pub const TRAVERSAL_COST: f32 = 0.5;

/// Levels below which splits are chosen by the SAH; deeper ones split at
/// the median centroid, so no input can make the tree deeper than
/// `SAH_MAX_DEPTH + 32`.
pub const SAH_MAX_DEPTH: usize = 64;

/// Subtrees over more primitives than this build their two children in
/// parallel (rayon); below, one thread builds the whole subtree.
pub const PARALLEL_ITEMS: usize = 1 << 14;

/// A primitive's bounds during the build, as two SIMD vectors (32 bytes).
/// The `w` lane of `lo` carries the primitive's index (its bits, not its
/// value); `w` lanes are never read as numbers.
#[derive(Clone, Copy, Debug)]
pub struct BuildItem {
    lo: Vec4,
    hi: Vec4,
}

impl BuildItem {
    /// The item of primitive `index`, bounded by `bounds`.
    pub fn new(index: u32, bounds: &Aabb) -> BuildItem {
        BuildItem {
            lo: bounds.min.extend(f32::from_bits(index)),
            hi: bounds.max.extend(0.0),
        }
    }

    /// Index of the primitive.
    fn index(&self) -> u32 {
        self.lo.w.to_bits()
    }

    /// Twice the centre of the bounds (`lo + hi`; the factor 2 is exact and
    /// cancels in the binning).
    fn centroid2(&self) -> Vec4 {
        self.lo + self.hi
    }
}

/// A box in SIMD form (`w` lanes ignored): the bounds of a set of boxes or of
/// a set of doubled centroids.
#[derive(Clone, Copy, Debug)]
struct Box4 {
    lo: Vec4,
    hi: Vec4,
}

impl Box4 {
    const EMPTY: Box4 = Box4 {
        lo: Vec4::INFINITY,
        hi: Vec4::NEG_INFINITY,
    };

    fn grow(&mut self, lo: Vec4, hi: Vec4) {
        self.lo = self.lo.min(lo);
        self.hi = self.hi.max(hi);
    }

    fn union(&self, other: &Box4) -> Box4 {
        Box4 {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    fn aabb(&self) -> Aabb {
        Aabb {
            min: self.lo.truncate(),
            max: self.hi.truncate(),
        }
    }
}

/// The bounds of a set of items and of their doubled centroids.
#[derive(Clone, Copy, Debug)]
struct Extent {
    bounds: Box4,
    centroids: Box4,
}

impl Extent {
    const EMPTY: Extent = Extent {
        bounds: Box4::EMPTY,
        centroids: Box4::EMPTY,
    };

    fn of(items: &[BuildItem]) -> Extent {
        let mut e = Extent::EMPTY;
        for it in items {
            e.add(it);
        }
        e
    }

    fn add(&mut self, it: &BuildItem) {
        self.bounds.grow(it.lo, it.hi);
        let c = it.centroid2();
        self.centroids.grow(c, c);
    }

    fn union(&self, other: &Extent) -> Extent {
        Extent {
            bounds: self.bounds.union(&other.bounds),
            centroids: self.centroids.union(&other.centroids),
        }
    }
}

/// How a node splits: the count of the left part, and both parts' extents.
struct Split {
    mid: usize,
    left: Extent,
    right: Extent,
}

/// A subtree: its nodes depth-first (node 0 its root) and its primitives in
/// leaf order, with node and primitive offsets relative to the subtree.
pub struct Subtree {
    pub nodes: Vec<Node>,
    pub order: Vec<u32>,
}

/// Builds the tree over `items` (at least one), choosing splits by the SAH
/// for the top `sah_levels` levels and at the median below.
pub fn build(items: &mut [BuildItem], sah_levels: usize) -> Subtree {
    let extent = Extent::of(items);
    let top = build_parallel(items, &extent, sah_levels);
    let mut tree = Subtree {
        nodes: Vec::with_capacity(2 * items.len() / MAX_LEAF_PRIMS + 1),
        order: Vec::with_capacity(items.len()),
    };
    top.flatten_into(&mut tree);
    tree
}

/// The top of a tree built in parallel: splits down to subtrees built by one
/// thread each, which [`Part::flatten_into`] then lays out depth-first, each
/// node moved once.
enum Part {
    Split {
        root: Node,
        children: Box<[Part; 2]>,
    },
    Subtree(Subtree),
}

impl Part {
    /// Appends this part to `tree`, depth-first, offsets made absolute.
    fn flatten_into(self, tree: &mut Subtree) {
        match self {
            Part::Split { root, children } => {
                let here = tree.nodes.len();
                tree.nodes.push(root);
                let [left, right] = *children;
                left.flatten_into(tree);
                tree.nodes[here].offset = tree.nodes.len() as u32;
                right.flatten_into(tree);
            }
            Part::Subtree(sub) => {
                let (node_base, order_base) = (tree.nodes.len() as u32, tree.order.len() as u32);
                tree.nodes.extend(sub.nodes.iter().map(|n| Node {
                    offset: n.offset + if n.count > 0 { order_base } else { node_base },
                    ..*n
                }));
                tree.order.extend_from_slice(&sub.order);
            }
        }
    }
}

fn build_parallel(items: &mut [BuildItem], extent: &Extent, sah_levels: usize) -> Part {
    let split = if items.len() > PARALLEL_ITEMS {
        split(items, extent, sah_levels)
    } else {
        None
    };
    // Small sets, and leaves (only sets of at most MAX_LEAF_PRIMS become
    // leaves, so a large one is not): one thread
    let Some(split) = split else {
        let mut sub = Subtree {
            nodes: Vec::with_capacity(2 * items.len() / MAX_LEAF_PRIMS + 1),
            order: Vec::with_capacity(items.len()),
        };
        build_into(items, extent, sah_levels, &mut sub.nodes, &mut sub.order);
        return Part::Subtree(sub);
    };
    let (left, right) = items.split_at_mut(split.mid);
    let below = sah_levels.saturating_sub(1);
    let (l, r) = rayon::join(
        || build_parallel(left, &split.left, below),
        || build_parallel(right, &split.right, below),
    );
    Part::Split {
        root: Node {
            bounds: extent.bounds.aabb(),
            offset: 0,
            count: 0,
        },
        children: Box::new([l, r]),
    }
}

/// Appends the subtree over `items` (with extent `extent`) to `nodes`
/// depth-first, one thread.
fn build_into(
    items: &mut [BuildItem],
    extent: &Extent,
    sah_levels: usize,
    nodes: &mut Vec<Node>,
    order: &mut Vec<u32>,
) {
    let bounds = extent.bounds.aabb();
    let Some(split) = split(items, extent, sah_levels) else {
        nodes.push(Node {
            bounds,
            offset: order.len() as u32,
            count: items.len() as u16,
        });
        order.extend(items.iter().map(|it| it.index()));
        return;
    };
    let here = nodes.len();
    nodes.push(Node {
        bounds,
        offset: 0,
        count: 0,
    });
    let (left, right) = items.split_at_mut(split.mid);
    let below = sah_levels.saturating_sub(1);
    build_into(left, &split.left, below, nodes, order);
    nodes[here].offset = nodes.len() as u32;
    build_into(right, &split.right, below, nodes, order);
}

/// A split at `mid` of items already in order, the parts' extents measured.
fn split_at(items: &[BuildItem], mid: usize) -> Split {
    Split {
        mid,
        left: Extent::of(&items[..mid]),
        right: Extent::of(&items[mid..]),
    }
}

/// Chooses how to split `items` (whose extent is `extent`; by the SAH if
/// `sah_levels > 0`, else at the median): `None` for a leaf, else the split,
/// with `items` reordered so that the left part comes first.
fn split(items: &mut [BuildItem], extent: &Extent, sah_levels: usize) -> Option<Split> {
    let n = items.len();
    if n == 1 {
        return None;
    }
    let axis = extent.centroids.aabb().longest_axis();
    if sah_levels == 0 {
        if n <= MAX_LEAF_PRIMS {
            return None;
        }
        items.select_nth_unstable_by(n / 2, |a, b| {
            a.centroid2()[axis].total_cmp(&b.centroid2()[axis])
        });
        return Some(split_at(items, n / 2));
    }
    let lo = extent.centroids.lo[axis];
    let span = extent.centroids.hi[axis] - lo;
    if span.is_nan() || span <= 0.0 {
        // Coincident centroids: no plane separates them
        if n <= MAX_LEAF_PRIMS {
            return None;
        }
        return Some(split_at(items, n / 2));
    }
    // A multiplication per item, not a division (the binning is most of a
    // big mesh's build time)
    let scale = SAH_BINS as f32 / span;
    let bucket =
        |it: &BuildItem| (((it.centroid2()[axis] - lo) * scale) as usize).min(SAH_BINS - 1);
    let mut counts = [0usize; SAH_BINS];
    let mut bins = [Extent::EMPTY; SAH_BINS];
    for it in items.iter() {
        let b = bucket(it);
        counts[b] += 1;
        bins[b].add(it);
    }
    // Sweep from the right for the right-hand areas, then from the left
    let mut right_area = [0.0f32; SAH_BINS];
    let mut right_count = [0usize; SAH_BINS];
    let (mut acc, mut cnt) = (Box4::EMPTY, 0);
    for b in (1..SAH_BINS).rev() {
        acc = acc.union(&bins[b].bounds);
        cnt += counts[b];
        right_area[b] = acc.aabb().surface_area();
        right_count[b] = cnt;
    }
    let (mut best, mut best_cost) = (0, f32::INFINITY);
    let (mut acc, mut cnt) = (Box4::EMPTY, 0);
    for b in 0..SAH_BINS - 1 {
        acc = acc.union(&bins[b].bounds);
        cnt += counts[b];
        if cnt == 0 || right_count[b + 1] == 0 {
            continue;
        }
        let cost =
            acc.aabb().surface_area() * cnt as f32 + right_area[b + 1] * right_count[b + 1] as f32;
        if cost < best_cost {
            (best, best_cost) = (b, cost);
        }
    }
    let area = extent.bounds.aabb().surface_area();
    let split_cost = TRAVERSAL_COST + best_cost / area;
    if n <= MAX_LEAF_PRIMS && (split_cost >= n as f32 || area.is_nan() || area <= 0.0) {
        return None;
    }
    if !best_cost.is_finite() {
        // Every centroid in one bucket (rounding at the edge): halve by count
        return Some(split_at(items, n / 2));
    }
    let mid = partition(items, |it| bucket(it) <= best);
    let merged = |bins: &[Extent]| bins.iter().fold(Extent::EMPTY, |a, b| a.union(b));
    Some(Split {
        mid,
        left: merged(&bins[..=best]),
        right: merged(&bins[best + 1..]),
    })
}

/// Reorders `items` so that those for which `left` holds come first (keeping
/// no particular order within the parts, but a deterministic one); returns
/// how many do.
fn partition(items: &mut [BuildItem], left: impl Fn(&BuildItem) -> bool) -> usize {
    let mut i = 0;
    for j in 0..items.len() {
        if left(&items[j]) {
            items.swap(i, j);
            i += 1;
        }
    }
    i
}
