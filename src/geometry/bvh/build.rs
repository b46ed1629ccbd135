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
//! The tree does not depend on the number of threads: the parallel build
//! makes the same splits and lays the nodes out in the same depth-first
//! order as the sequential one.

use super::{Node, MAX_LEAF_PRIMS};
use crate::geometry::Aabb;
use glam::Vec3;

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

/// A primitive's bounds and centroid, used during the build only.
#[derive(Clone, Copy, Debug)]
pub struct BuildItem {
    /// Index of the primitive.
    pub index: u32,
    /// Its bounds.
    pub bounds: Aabb,
    /// The centre of its bounds.
    pub centroid: Vec3,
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
    if items.len() <= PARALLEL_ITEMS {
        let mut tree = Subtree {
            nodes: Vec::with_capacity(2 * items.len() / MAX_LEAF_PRIMS + 1),
            order: Vec::with_capacity(items.len()),
        };
        build_into(items, sah_levels, &mut tree.nodes, &mut tree.order);
        return tree;
    }
    let bounds = union_bounds(items);
    let Some((axis, mid)) = split(items, &bounds, sah_levels) else {
        // Only sets of at most MAX_LEAF_PRIMS become leaves, so this is not
        // reached; building the leaf is still right
        let mut tree = Subtree {
            nodes: Vec::new(),
            order: Vec::new(),
        };
        build_into(items, sah_levels, &mut tree.nodes, &mut tree.order);
        return tree;
    };
    let (left, right) = items.split_at_mut(mid);
    let below = sah_levels.saturating_sub(1);
    let (l, r) = rayon::join(|| build(left, below), || build(right, below));
    // Root, then the left subtree, then the right one, offsets shifted
    let mut nodes = Vec::with_capacity(1 + l.nodes.len() + r.nodes.len());
    nodes.push(Node {
        bounds,
        offset: 1 + l.nodes.len() as u32,
        count: 0,
        axis,
    });
    let shift = |n: &Node, node_base: u32, order_base: u32| Node {
        offset: n.offset + if n.count > 0 { order_base } else { node_base },
        ..*n
    };
    nodes.extend(l.nodes.iter().map(|n| shift(n, 1, 0)));
    let (node_base, order_base) = (1 + l.nodes.len() as u32, l.order.len() as u32);
    nodes.extend(r.nodes.iter().map(|n| shift(n, node_base, order_base)));
    let mut order = l.order;
    order.extend_from_slice(&r.order);
    Subtree { nodes, order }
}

/// Appends the subtree over `items` to `nodes` depth-first, one thread.
fn build_into(
    items: &mut [BuildItem],
    sah_levels: usize,
    nodes: &mut Vec<Node>,
    order: &mut Vec<u32>,
) {
    let bounds = union_bounds(items);
    let Some((axis, mid)) = split(items, &bounds, sah_levels) else {
        nodes.push(Node {
            bounds,
            offset: order.len() as u32,
            count: items.len() as u16,
            axis: 0,
        });
        order.extend(items.iter().map(|it| it.index));
        return;
    };
    let here = nodes.len();
    nodes.push(Node {
        bounds,
        offset: 0,
        count: 0,
        axis,
    });
    let (left, right) = items.split_at_mut(mid);
    let below = sah_levels.saturating_sub(1);
    build_into(left, below, nodes, order);
    nodes[here].offset = nodes.len() as u32;
    build_into(right, below, nodes, order);
}

fn union_bounds(items: &[BuildItem]) -> Aabb {
    items.iter().fold(Aabb::EMPTY, |b, it| b.union(&it.bounds))
}

/// Chooses how to split `items` (whose bounds are `bounds`; by the SAH if
/// `sah_levels > 0`, else at the median): `None` for a leaf, else the axis
/// and the count of the left part, with `items` reordered so that the left
/// part comes first.
fn split(items: &mut [BuildItem], bounds: &Aabb, sah_levels: usize) -> Option<(u8, usize)> {
    let n = items.len();
    if n == 1 {
        return None;
    }
    let centroids = items
        .iter()
        .fold(Aabb::EMPTY, |b, it| b.union_point(it.centroid));
    let axis = centroids.longest_axis();
    if sah_levels == 0 {
        if n <= MAX_LEAF_PRIMS {
            return None;
        }
        items.select_nth_unstable_by(n / 2, |a, b| a.centroid[axis].total_cmp(&b.centroid[axis]));
        return Some((axis as u8, n / 2));
    }
    let (lo, extent) = (
        centroids.min[axis],
        centroids.max[axis] - centroids.min[axis],
    );
    if extent.is_nan() || extent <= 0.0 {
        // Coincident centroids: no plane separates them
        if n <= MAX_LEAF_PRIMS {
            return None;
        }
        return Some((axis as u8, n / 2));
    }
    // A multiplication per item, not a division (the binning is most of a
    // big mesh's build time)
    let scale = SAH_BINS as f32 / extent;
    let bucket = |c: Vec3| (((c[axis] - lo) * scale) as usize).min(SAH_BINS - 1);
    let mut counts = [0usize; SAH_BINS];
    let mut boxes = [Aabb::EMPTY; SAH_BINS];
    for it in items.iter() {
        let b = bucket(it.centroid);
        counts[b] += 1;
        boxes[b] = boxes[b].union(&it.bounds);
    }
    // Sweep from the right for the right-hand areas, then from the left
    let mut right_area = [0.0f32; SAH_BINS];
    let mut right_count = [0usize; SAH_BINS];
    let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
    for b in (1..SAH_BINS).rev() {
        acc = acc.union(&boxes[b]);
        cnt += counts[b];
        right_area[b] = acc.surface_area();
        right_count[b] = cnt;
    }
    let (mut best, mut best_cost) = (0, f32::INFINITY);
    let (mut acc, mut cnt) = (Aabb::EMPTY, 0);
    for b in 0..SAH_BINS - 1 {
        acc = acc.union(&boxes[b]);
        cnt += counts[b];
        if cnt == 0 || right_count[b + 1] == 0 {
            continue;
        }
        let cost = acc.surface_area() * cnt as f32 + right_area[b + 1] * right_count[b + 1] as f32;
        if cost < best_cost {
            (best, best_cost) = (b, cost);
        }
    }
    let area = bounds.surface_area();
    let split_cost = TRAVERSAL_COST + best_cost / area;
    if n <= MAX_LEAF_PRIMS && (split_cost >= n as f32 || area.is_nan() || area <= 0.0) {
        return None;
    }
    if !best_cost.is_finite() {
        // Every centroid in one bucket (rounding at the edge): halve by count
        return Some((axis as u8, n / 2));
    }
    let mid = partition(items, |it| bucket(it.centroid) <= best);
    Some((axis as u8, mid))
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
