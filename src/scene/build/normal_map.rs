//! The `normal_map` and `bump_map` keys of a material
//! (`material::normal_map`): the picture read once, its values mapped to
//! what they stand for, and checked here.
//!
//! A normal map's PNG values are linear (as pbrt-v4 and Mitsuba 3 read
//! normal maps, and as painting tools write them): stored value over its
//! maximum, then x = 2v − 1. An OpenEXR's values are taken the same way.
//! A bump map's channel is read as a roughness map's (`scalar_map.rs`),
//! 0 to 1 mapped to 0 to `height_m` metres.

use super::scalar_map::{rgb_maps, scalar_map, MapImage};
use super::*;
use crate::material::NormalMap;

/// The normal or bump map of the material `def` at `path`, if it has one.
pub(super) fn normal_map(
    def: &MaterialDef,
    ctx: &Context,
    path: &KeyPath,
) -> Result<Option<NormalMap>> {
    match def.shading_maps() {
        (None, None) => Ok(None),
        (Some(_), Some(_)) => Err(BuildError::new(
            &path.key("bump_map"),
            "a material takes a normal_map or a bump_map, not both",
        )),
        (Some(n), None) => normals(n, ctx, &path.key("normal_map")).map(Some),
        (None, Some(b)) => bumps(b, ctx, &path.key("bump_map")).map(Some),
    }
}

/// Refuses a normal or bump map on the material `def` at `path` inside
/// another (a coated material's base, a layered material's coat or base):
/// the outer material's map tilts the whole surface.
pub(super) fn refuse_inside(def: &MaterialDef, path: &KeyPath) -> Result<()> {
    let key = match def.shading_maps() {
        (None, None) => return Ok(()),
        (Some(_), _) => "normal_map",
        (None, Some(_)) => "bump_map",
    };
    Err(BuildError::new(
        &path.key(key),
        "a material inside another takes no normal or bump map: give it to the outer material",
    ))
}

/// A normal map: each channel's v ∈ [0, 1] as the component 2v − 1 (a
/// texel that gives no direction, (0, 0, 0), leaves the normal as it is).
fn normals(def: &NormalMapDef, ctx: &Context, path: &KeyPath) -> Result<NormalMap> {
    let image = MapImage {
        file: &def.path,
        channel: None,
        encoding: None,
        uv: (def.uv_scale, def.uv_offset, def.uv_rotate_deg),
        wrap: def.wrap,
    };
    let xyz = rgb_maps(&image, (-1.0, 1.0), ctx, path)?;
    Ok(NormalMap::Normals(Arc::new(xyz)))
}

/// A bump map: the channel's v ∈ [0, 1] as a height of `height_m`·v metres.
fn bumps(def: &BumpMapDef, ctx: &Context, path: &KeyPath) -> Result<NormalMap> {
    let key = path.key("height_m");
    let height = finite_f64(def.height_m, &key)?;
    if height <= 0.0 {
        return Err(BuildError::new(
            &key,
            format!(
                "must be a height > 0 m (what white stands for), got {}",
                shown(height)
            ),
        ));
    }
    let image = MapImage {
        file: &def.path,
        channel: def.channel,
        encoding: def.encoding,
        uv: (def.uv_scale, def.uv_offset, def.uv_rotate_deg),
        wrap: def.wrap,
    };
    let map = scalar_map(&image, (0.0, height), ctx, path)?;
    Ok(NormalMap::Bump(Arc::new(map)))
}
