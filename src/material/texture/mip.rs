//! MIP pyramids of image textures and their trilinear lookup (Williams
//! 1983, "Pyramidal Parametrics"; pbrt-v4 §10.4.3, `MIPMap::Filter` with
//! its default `Trilinear` filter).
//!
//! Level 0 is the picture; each next level halves both sides, rounding up,
//! every texel the box-filtered mean of the 2 × 2 texels it covers (at an
//! odd side's end, the texels beyond it wrap or clamp as the texture does),
//! down to one texel: the picture's mean. The pyramid adds about a third to
//! the texture's memory.
//!
//! A lookup with a footprint of width w in texture coordinates (twice the
//! largest of |∂s/∂x|, |∂t/∂x|, |∂s/∂y|, |∂t/∂y|, as pbrt-v4 takes it) reads
//! the continuous level ℓ = log₂(w · max(W, H)), W × H level 0's texels:
//! the level whose texels are about as wide as the footprint. Below 0 (a
//! magnified texture) it is level 0's bilinear lookup, unchanged; between
//! two levels the bilinear lookups of both, blended linearly in ℓ; beyond
//! the last, the last.

use super::Wrap;
use glam::{Vec2, Vec4};

/// One level of a pyramid: its size and its texels (`T` holds them in a
/// texture's own form).
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Level<T> {
    /// Width, texels.
    pub width: usize,
    /// Height, texels.
    pub height: usize,
    /// The texels, row-major from the top.
    pub texels: T,
}

/// Texel `i` of a row or column of `n`, wrapped or clamped.
#[inline]
pub(super) fn wrap_index(wrap: Wrap, i: i64, n: usize) -> usize {
    match wrap {
        Wrap::Repeat => i.rem_euclid(n as i64) as usize,
        Wrap::Clamp => i.clamp(0, n as i64 - 1) as usize,
    }
}

/// The levels of the pyramid of a `width` × `height` picture given as
/// planes (one per channel, each row-major from the top), each level's
/// planes made into texels by `make(width, height, planes)`.
pub(super) fn pyramid<T, E>(
    (width, height): (usize, usize),
    planes: &[&[f32]],
    wrap: Wrap,
    mut make: impl FnMut(usize, usize, &[&[f32]]) -> Result<T, E>,
) -> Result<Vec<Level<T>>, E> {
    let mut levels = vec![Level {
        width,
        height,
        texels: make(width, height, planes)?,
    }];
    let (mut w, mut h) = (width, height);
    // Each level's planes are made from the previous level's, in f32
    let mut previous: Option<Vec<Vec<f32>>> = None;
    while w > 1 || h > 1 {
        let next: Vec<Vec<f32>> = match &previous {
            None => planes.iter().map(|p| halve(w, h, p, wrap)).collect(),
            Some(source) => source.iter().map(|p| halve(w, h, p, wrap)).collect(),
        };
        (w, h) = (w.div_ceil(2), h.div_ceil(2));
        let refs: Vec<&[f32]> = next.iter().map(Vec::as_slice).collect();
        levels.push(Level {
            width: w,
            height: h,
            texels: make(w, h, &refs)?,
        });
        previous = Some(next);
    }
    Ok(levels)
}

/// A plane of `width` × `height` box-filtered to ⌈width/2⌉ × ⌈height/2⌉:
/// each texel the mean of the 2 × 2 it covers.
fn halve(width: usize, height: usize, plane: &[f32], wrap: Wrap) -> Vec<f32> {
    let (w, h) = (width.div_ceil(2), height.div_ceil(2));
    let at = |i: usize, j: usize| {
        let i = wrap_index(wrap, i as i64, width);
        let j = wrap_index(wrap, j as i64, height);
        plane[j * width + i]
    };
    let mut out = Vec::with_capacity(w * h);
    for j in 0..h {
        for i in 0..w {
            let (x, y) = (2 * i, 2 * j);
            let sum = at(x, y) + at(x + 1, y) + at(x, y + 1) + at(x + 1, y + 1);
            out.push(0.25 * sum);
        }
    }
    out
}

/// The continuous level for a footprint whose texture-coordinate
/// derivatives are `dst` (per pixel in x and in y), on a pyramid whose
/// level 0 is `size` texels on its longer side: log₂ of the footprint's
/// width in level-0 texels (−∞ for a point).
#[inline]
pub(super) fn level_for(dst: [Vec2; 2], size: usize) -> f32 {
    let width = 2.0 * dst[0].abs().max(dst[1].abs()).max_element();
    (width * size as f32).log2()
}

/// The blend of the four texels of `level` around `st`, each texel `k`
/// (row-major) evaluated by `texel`.
#[inline]
pub(super) fn bilinear<T>(
    level: &Level<T>,
    wrap: Wrap,
    st: Vec2,
    texel: &impl Fn(&T, usize) -> Vec4,
) -> Vec4 {
    let (width, height) = (level.width, level.height);
    // Texel centres at (i + ½)/W across and (j + ½)/H down from the top
    let x = st.x * width as f32 - 0.5;
    let y = (1.0 - st.y) * height as f32 - 0.5;
    let (x0, y0) = (x.floor(), y.floor());
    let (fx, fy) = (x - x0, y - y0);
    let (i0, j0) = (x0 as i64, y0 as i64);
    let (i1, j1) = (i0.saturating_add(1), j0.saturating_add(1));
    let at = |i: i64, j: i64| {
        let (i, j) = (wrap_index(wrap, i, width), wrap_index(wrap, j, height));
        texel(&level.texels, j * width + i)
    };
    let top = at(i0, j0) * (1.0 - fx) + at(i1, j0) * fx;
    let bottom = at(i0, j1) * (1.0 - fx) + at(i1, j1) * fx;
    top * (1.0 - fy) + bottom * fy
}

/// The trilinear lookup at `st` and continuous level `level` (module
/// docs): level 0 below 0 or for NaN, the last level beyond it.
#[inline]
pub(super) fn trilinear<T>(
    levels: &[Level<T>],
    wrap: Wrap,
    st: Vec2,
    level: f32,
    texel: impl Fn(&T, usize) -> Vec4,
) -> Vec4 {
    let last = levels.len() - 1;
    if level.is_nan() || level <= 0.0 {
        return bilinear(&levels[0], wrap, st, &texel);
    }
    if level >= last as f32 {
        return bilinear(&levels[last], wrap, st, &texel);
    }
    let lower = level.floor();
    let i = lower as usize;
    let delta = level - lower;
    let fine = bilinear(&levels[i], wrap, st, &texel);
    let coarse = bilinear(&levels[i + 1], wrap, st, &texel);
    fine * (1.0 - delta) + coarse * delta
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pyramid of plain numbers: each level's texels are its one plane.
    fn numbers(width: usize, height: usize, plane: &[f32], wrap: Wrap) -> Vec<Level<Vec<f32>>> {
        pyramid::<_, ()>((width, height), &[plane], wrap, |_, _, p| Ok(p[0].to_vec())).unwrap()
    }

    #[test]
    fn levels_halve_down_to_the_mean() {
        // 4 × 2 → 2 × 1 → 1 × 1; the box filter keeps the mean exactly
        // (sums of quarters of small integers are exact in f32)
        let plane = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0];
        let levels = numbers(4, 2, &plane, Wrap::Repeat);
        let sizes: Vec<(usize, usize)> = levels.iter().map(|l| (l.width, l.height)).collect();
        assert_eq!(sizes, [(4, 2), (2, 1), (1, 1)]);
        assert_eq!(levels[1].texels, [3.5, 5.5]);
        assert_eq!(levels[2].texels, [4.5]);
    }

    #[test]
    fn an_odd_side_wraps_or_clamps_at_its_end() {
        // Three texels: the second level's last texel covers the third and,
        // beyond the end, the first (repeat) or the third again (clamp)
        let plane = [0.0, 4.0, 8.0];
        let repeat = numbers(3, 1, &plane, Wrap::Repeat);
        let clamp = numbers(3, 1, &plane, Wrap::Clamp);
        assert_eq!(repeat[1].texels, [2.0, 4.0]);
        assert_eq!(clamp[1].texels, [2.0, 8.0]);
        assert_eq!(repeat.len(), 3);
    }

    #[test]
    fn the_level_follows_the_footprint() {
        // A footprint of ±½ texel of a 256-texel side is 1 texel wide:
        // level 0; 8 texels: level 3; a point: below 0
        let texel = 1.0 / 256.0;
        let level = |d: f32| level_for([Vec2::new(d, 0.0), Vec2::new(0.0, -d)], 256);
        assert_eq!(level(0.5 * texel), 0.0);
        assert_eq!(level(4.0 * texel), 3.0);
        assert!(level(0.0) < 0.0);
    }

    #[test]
    fn trilinear_blends_the_two_nearest_levels() {
        // Level 0 alternates 0 and 1 (mean ½), level 1 is ½ everywhere:
        // at level 0.25 a texel centre of value 1 reads 0.75·1 + 0.25·½
        let plane = [0.0, 1.0, 0.0, 1.0];
        let levels = numbers(4, 1, &plane, Wrap::Repeat);
        let value = |t: &Vec<f32>, k: usize| Vec4::splat(t[k]);
        let st = Vec2::new(0.375, 0.5);
        let at = |level: f32| trilinear(&levels, Wrap::Repeat, st, level, value).x;
        assert_eq!(at(-3.0), 1.0);
        assert_eq!(at(f32::NAN), 1.0);
        assert_eq!(at(0.25), 0.875);
        assert_eq!(at(7.0), 0.5);
    }
}
