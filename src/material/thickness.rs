//! Thickness fields: the thickness d(p), in nm, of a thin film at a hit point
//! p given in the object's own frame (metres, y up) or, for a map, at its
//! surface coordinates (u, v), for the thin-film
//! materials (`soap_film`, `coated`). A field is evaluated once per hit, so it
//! is an enum and a few arithmetic operations, with no allocation.
//!
//! A field is a base profile, an optional swirl on top of it and an optional
//! black film below a threshold, applied in that order; the result is never
//! negative:
//!
//! 1. base: `constant`; `linear`, a wedge from `from_nm` at one point to
//!    `to_nm` at another, constant beyond its ends (the thin-film wedge that
//!    shows Newton's colour sequence); `drainage`, a vertical film thinnest
//!    at the top, d = top + (bottom − top)·sᵉ with s ∈ [0, 1] the normalised
//!    depth below `y_top_m`; or `image`, a thickness map of the hit's surface
//!    coordinates (u, v), d = black + (white − black)·v of a picture's
//!    channel v (`material::scalar_map`): a drainage simulated elsewhere, or
//!    a part masked and anodised at several voltages.
//! 2. swirl: d ← d + amplitude·fbm(q + warp·fbm3(q)), q = p / scale, fBm of
//!    Perlin's improved noise (Perlin 2002; `material::noise`) with domain
//!    warping (Perlin & Hoffert 1989, "Hypertexture"; Quilez 2002, "Domain
//!    warping"), for the swirls that convection and marginal regeneration
//!    stir into a real soap film; the warping fBm₃ takes at most
//!    [`WARP_OCTAVES`] octaves. d is then clamped at 0.
//! 3. black film: where d < `threshold_nm` the film is a black film of fixed
//!    `thickness_nm`, with a sharp border as observed (draining films thin
//!    continuously to a few tens of nm, then jump to the black equilibrium
//!    film, whose spots spread with a sharp edge).
//!
//! Drainage: a film draining under gravity between rigid (immobile) surfaces
//! carries plane Poiseuille flow of mean speed ρ g h² / 12η, and mass
//! conservation ∂h/∂t + ∂(h ū)/∂x = 0 has the similarity solution
//! h(x, t) = √(4η x / ρ g t) ∝ √x at depth x below the top (the rigid-film
//! drainage of Mysels, Shinoda & Frankel 1959, *Soap Films: Studies of their
//! Thinning and a Bibliography*, Pergamon; Isenberg 1978, *The Science of Soap
//! Films and Soap Bubbles*). Hence the default exponent 0.5. The field is that
//! profile frozen at one instant, offset to `top_nm` at the top and scaled to
//! reach `bottom_nm` at `y_bottom_m`; it ignores the meniscus, marginal
//! regeneration and the faster, less regular drainage of mobile films, whose
//! look the swirl supplies.
//!
//! Black film: common black films are about 7 nm or more, varying with the
//! electrolyte (IUPAC Gold Book, "common black film", from Pure Appl. Chem. 31,
//! 577, 1972), typically 10–30 nm; Newton black films are 4–5 nm (Exerowa &
//! Kruglyakov 1998, *Foam and Foam Films*, Elsevier). The defaults are a
//! threshold of 30 nm, where reflectance has fallen to near zero (the issue's
//! "thinner than ~30 nm"), and 10 nm for the common black film.
//!
//! | key                        | type      | default | unit                              |
//! |----------------------------|-----------|---------|-----------------------------------|
//! | `type`                     | string    | —       | `"constant"`, `"linear"`, `"drainage"`, `"image"` |
//! | `thickness_nm` (constant)  | number    | —       | nm, finite, ≥ 0                   |
//! | `from_nm`, `to_nm` (linear)| number    | —       | nm at the two ends, finite, ≥ 0   |
//! | `origin`, `direction`, `length_m` (linear) | vec3, vec3, number | — | m; direction non-zero, length > 0 |
//! | `from_point`, `to_point` (linear, instead) | vec3 | — | m, distinct                     |
//! | `top_nm`, `bottom_nm` (drainage) | number | —     | nm, finite, ≥ 0                   |
//! | `exponent` (drainage)      | number    | 0.5     | > 0                               |
//! | `y_top_m`, `y_bottom_m` (drainage) | number | —   | m, object frame, top > bottom     |
//! | `path`, `channel`, `encoding`, `uv_*`, `wrap` (image) | | — | a picture's channel over the surface's (u, v) (`scalar_map.rs`, scene-format.md §6.2) |
//! | `black_nm`, `white_nm` (image) | number | —     | nm where the channel is 0 and 1, finite, ≥ 0 |
//! | `swirl.amplitude_nm`       | number    | —       | nm, ≥ 0                           |
//! | `swirl.scale_m`            | number    | —       | m, feature size, > 0              |
//! | `swirl.seed`               | integer   | 0       | any u64                           |
//! | `swirl.octaves`            | integer   | 4       | 1–10                              |
//! | `swirl.warp`               | number    | 4.0     | ≥ 0, in units of `scale_m`        |
//! | `black_film.threshold_nm`  | number    | 30      | nm, ≥ 0                           |
//! | `black_film.thickness_nm`  | number    | 10      | nm, 0 ≤ thickness ≤ threshold     |
//!
//! ```toml
//! [materials.bubble]
//! type = "soap_film"
//! ior = 1.33
//!
//! [materials.bubble.thickness]
//! type = "drainage"
//! top_nm = 40
//! bottom_nm = 900
//! y_top_m = 0.5
//! y_bottom_m = -0.5
//! swirl = { amplitude_nm = 120, scale_m = 0.15, seed = 3 }
//! black_film = { threshold_nm = 30, thickness_nm = 10 }
//!
//! [materials.wedge]
//! type = "soap_film"
//! ior = 1.33
//! thickness = { type = "linear", from_nm = 0, to_nm = 1500, from_point = [-1, 0, 0], to_point = [1, 0, 0] }
//! ```

use super::noise::{PerlinNoise, MAX_OCTAVES};
use super::scalar_map::ScalarTexture;
use glam::{Vec2, Vec3};
use std::sync::Arc;
use thiserror::Error;

/// Default drainage exponent: h ∝ √x for rigid surfaces (Mysels, Shinoda &
/// Frankel 1959).
pub const DRAINAGE_EXPONENT: f32 = 0.5;
/// Default thickness below which the film is black, nm.
pub const BLACK_FILM_THRESHOLD_NM: f32 = 30.0;
/// Default thickness of the common black film, nm (IUPAC Gold Book: ≳ 7 nm;
/// Exerowa & Kruglyakov 1998).
pub const BLACK_FILM_THICKNESS_NM: f32 = 10.0;
/// Default number of fBm octaves in a swirl.
pub const SWIRL_OCTAVES: u32 = 4;
/// The most octaves of the warping vector fBm: the warp is the film's
/// large-scale flow, so its fine octaves hardly show, and three noise
/// evaluations per octave make it the field's dominant cost.
pub const WARP_OCTAVES: u32 = 2;
/// Default domain-warp strength, in units of the swirl's scale (Quilez's
/// example warps by 4·fbm).
pub const SWIRL_WARP: f32 = 4.0;

/// An invalid thickness-field parameter. `key` names the parameter as the
/// scene file spells it, so the scene layer can put the file, line and table
/// in front.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{key} must be {expected}, got {got}")]
pub struct ThicknessError {
    /// The parameter, e.g. `"length_m"` or `"swirl.scale_m"`.
    pub key: &'static str,
    /// The valid range, in words.
    pub expected: String,
    /// The value given.
    pub got: String,
}

impl ThicknessError {
    fn new(key: &'static str, expected: impl Into<String>, got: impl std::fmt::Display) -> Self {
        ThicknessError {
            key,
            expected: expected.into(),
            got: got.to_string(),
        }
    }
}

/// A thickness in nm: finite and ≥ 0.
fn check_nm(key: &'static str, nm: f32) -> Result<f32, ThicknessError> {
    if nm.is_finite() && nm >= 0.0 {
        Ok(nm)
    } else {
        Err(ThicknessError::new(key, "a finite thickness ≥ 0 nm", nm))
    }
}

/// A finite number > 0.
fn check_positive(key: &'static str, expected: &str, x: f32) -> Result<f32, ThicknessError> {
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(ThicknessError::new(key, expected, x))
    }
}

/// A point with finite coordinates.
fn check_point(key: &'static str, p: Vec3) -> Result<Vec3, ThicknessError> {
    if p.is_finite() {
        Ok(p)
    } else {
        Err(ThicknessError::new(
            key,
            "a point with finite coordinates (m)",
            p,
        ))
    }
}

/// The profile under the swirl and the black film.
#[derive(Clone, Debug, PartialEq)]
pub enum BaseField {
    /// The same thickness everywhere.
    Constant {
        /// Thickness, nm.
        nm: f32,
    },
    /// A wedge: `from_nm` on the plane through `origin_m` normal to
    /// `direction`, `to_nm` at `length_m` along it, linear in between and
    /// constant beyond.
    Linear {
        /// Thickness at the start, nm.
        from_nm: f32,
        /// Thickness at the end, nm.
        to_nm: f32,
        /// A point of the start plane, m.
        origin_m: Vec3,
        /// The unit direction in which the thickness changes.
        direction: Vec3,
        /// Distance from the start plane to the end plane, m.
        length_m: f32,
    },
    /// Vertical drainage: d = top + (bottom − top)·sᵉ, with
    /// s = (y_top − y) / (y_top − y_bottom) clamped to [0, 1].
    Drainage {
        /// Thickness at and above `y_top_m`, nm.
        top_nm: f32,
        /// Thickness at and below `y_bottom_m`, nm.
        bottom_nm: f32,
        /// The power-law exponent e (0.5 for rigid-surface drainage).
        exponent: f32,
        /// Height of the top of the film in the object frame, m.
        y_top_m: f32,
        /// Height of the bottom of the film in the object frame, m.
        y_bottom_m: f32,
    },
    /// A map over the surface's (u, v) whose texels are thicknesses, nm
    /// (`material::scalar_map`).
    Image(Arc<ScalarTexture>),
}

impl BaseField {
    /// The base thickness at `p` (object frame, m) and surface coordinates
    /// `uv`, nm.
    #[inline]
    fn eval(&self, p: Vec3, uv: Vec2) -> f32 {
        match *self {
            BaseField::Constant { nm } => nm,
            BaseField::Image(ref map) => map.sample(uv),
            BaseField::Linear {
                from_nm,
                to_nm,
                origin_m,
                direction,
                length_m,
            } => {
                let s = ((p - origin_m).dot(direction) / length_m).clamp(0.0, 1.0);
                from_nm + (to_nm - from_nm) * s
            }
            BaseField::Drainage {
                top_nm,
                bottom_nm,
                exponent,
                y_top_m,
                y_bottom_m,
            } => {
                let s = ((y_top_m - p.y) / (y_top_m - y_bottom_m)).clamp(0.0, 1.0);
                // √ is several times cheaper than powf for the default
                let shape = if exponent == 0.5 {
                    s.sqrt()
                } else {
                    s.powf(exponent)
                };
                top_nm + (bottom_nm - top_nm) * shape
            }
        }
    }
}

/// Swirling variation: amplitude_nm · fbm(q + warp·fbm3(q)), q = p / scale_m,
/// in [−amplitude·NOISE_BOUND, +amplitude·NOISE_BOUND] (NOISE_BOUND = 1.037).
#[derive(Clone, Debug, PartialEq)]
pub struct Swirl {
    noise: PerlinNoise,
    amplitude_nm: f32,
    scale_m: f32,
    inv_scale_per_m: f32,
    octaves: u32,
    warp: f32,
}

impl Swirl {
    /// A swirl of peak deviation about `amplitude_nm` (≥ 0), feature size
    /// `scale_m` (> 0, m), `octaves` of fBm (1–10) and domain warp `warp`
    /// (≥ 0, in units of `scale_m`); the noise table is shuffled from `seed`.
    pub fn new(
        amplitude_nm: f32,
        scale_m: f32,
        seed: u64,
        octaves: u32,
        warp: f32,
    ) -> Result<Self, ThicknessError> {
        check_nm("swirl.amplitude_nm", amplitude_nm)?;
        check_positive("swirl.scale_m", "a finite length > 0 m", scale_m)?;
        if !(1..=MAX_OCTAVES).contains(&octaves) {
            return Err(ThicknessError::new(
                "swirl.octaves",
                format!("an integer from 1 to {MAX_OCTAVES}"),
                octaves,
            ));
        }
        if !(warp.is_finite() && warp >= 0.0) {
            return Err(ThicknessError::new(
                "swirl.warp",
                "a finite number ≥ 0",
                warp,
            ));
        }
        Ok(Swirl {
            noise: PerlinNoise::new(seed),
            amplitude_nm,
            scale_m,
            inv_scale_per_m: 1.0 / scale_m,
            octaves,
            warp,
        })
    }

    /// Peak deviation scale, nm.
    pub fn amplitude_nm(&self) -> f32 {
        self.amplitude_nm
    }

    /// Feature size, m.
    pub fn scale_m(&self) -> f32 {
        self.scale_m
    }

    /// Seed of the noise table.
    pub fn seed(&self) -> u64 {
        self.noise.seed()
    }

    /// Number of fBm octaves.
    pub fn octaves(&self) -> u32 {
        self.octaves
    }

    /// Domain-warp strength, in units of the scale.
    pub fn warp(&self) -> f32 {
        self.warp
    }

    /// The thickness offset at `p` (object frame, m), nm.
    #[inline]
    pub fn offset_nm(&self, p: Vec3) -> f32 {
        let q = p * self.inv_scale_per_m;
        // Warp the domain by a vector fBm, unless the warp is off
        let q = if self.warp > 0.0 {
            q + self.warp * self.noise.fbm3(q, self.octaves.min(WARP_OCTAVES))
        } else {
            q
        };
        self.amplitude_nm * self.noise.fbm(q, self.octaves)
    }
}

/// The black film: below `threshold_nm` the film has the fixed thickness
/// `thickness_nm` instead.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BlackFilm {
    threshold_nm: f32,
    thickness_nm: f32,
}

impl Default for BlackFilm {
    /// A common black film of 10 nm below 30 nm.
    fn default() -> Self {
        BlackFilm {
            threshold_nm: BLACK_FILM_THRESHOLD_NM,
            thickness_nm: BLACK_FILM_THICKNESS_NM,
        }
    }
}

impl BlackFilm {
    /// A black film of `thickness_nm` wherever the film is thinner than
    /// `threshold_nm`; both finite and ≥ 0, with thickness ≤ threshold.
    pub fn new(threshold_nm: f32, thickness_nm: f32) -> Result<Self, ThicknessError> {
        check_nm("black_film.threshold_nm", threshold_nm)?;
        check_nm("black_film.thickness_nm", thickness_nm)?;
        if thickness_nm > threshold_nm {
            return Err(ThicknessError::new(
                "black_film.thickness_nm",
                format!("at most black_film.threshold_nm ({threshold_nm} nm)"),
                thickness_nm,
            ));
        }
        Ok(BlackFilm {
            threshold_nm,
            thickness_nm,
        })
    }

    /// Thickness below which the film is black, nm.
    pub fn threshold_nm(&self) -> f32 {
        self.threshold_nm
    }

    /// Thickness of the black film, nm.
    pub fn thickness_nm(&self) -> f32 {
        self.thickness_nm
    }
}

/// A film's thickness over its object: a base profile, an optional swirl and
/// an optional black film.
#[derive(Clone, Debug, PartialEq)]
pub struct ThicknessField {
    base: BaseField,
    swirl: Option<Swirl>,
    black_film: Option<BlackFilm>,
}

impl ThicknessField {
    fn from_base(base: BaseField) -> Self {
        ThicknessField {
            base,
            swirl: None,
            black_film: None,
        }
    }

    /// The same `thickness_nm` (finite, ≥ 0) everywhere.
    pub fn constant(thickness_nm: f32) -> Result<Self, ThicknessError> {
        let nm = check_nm("thickness_nm", thickness_nm)?;
        Ok(Self::from_base(BaseField::Constant { nm }))
    }

    /// A wedge from `from_nm` on the plane through `origin_m` normal to
    /// `direction` (any non-zero vector) to `to_nm` at `length_m` (> 0) along
    /// it; constant beyond both ends.
    pub fn linear(
        from_nm: f32,
        to_nm: f32,
        origin_m: Vec3,
        direction: Vec3,
        length_m: f32,
    ) -> Result<Self, ThicknessError> {
        let from_nm = check_nm("from_nm", from_nm)?;
        let to_nm = check_nm("to_nm", to_nm)?;
        let origin_m = check_point("origin", origin_m)?;
        let direction = direction.try_normalize().ok_or_else(|| {
            ThicknessError::new("direction", "a finite non-zero vector", direction)
        })?;
        let length_m = check_positive("length_m", "a finite length > 0 m", length_m)?;
        Ok(Self::from_base(BaseField::Linear {
            from_nm,
            to_nm,
            origin_m,
            direction,
            length_m,
        }))
    }

    /// A wedge from `from_nm` at `from_point_m` to `to_nm` at `to_point_m`
    /// (distinct points), varying along the line between them and constant on
    /// the planes normal to it.
    pub fn linear_between(
        from_nm: f32,
        to_nm: f32,
        from_point_m: Vec3,
        to_point_m: Vec3,
    ) -> Result<Self, ThicknessError> {
        let a = check_point("from_point", from_point_m)?;
        let b = check_point("to_point", to_point_m)?;
        let length_m = (b - a).length();
        if !(length_m > 0.0 && length_m.is_finite()) {
            return Err(ThicknessError::new(
                "to_point",
                format!("a point different from from_point {a} (a wedge of non-zero length)"),
                b,
            ));
        }
        Self::linear(from_nm, to_nm, a, b - a, length_m)
    }

    /// Vertical drainage: `top_nm` at and above `y_top_m`, `bottom_nm` at and
    /// below `y_bottom_m` (< `y_top_m`, object frame, m), and
    /// top + (bottom − top)·s^`exponent` between, s the normalised depth below
    /// the top ([`DRAINAGE_EXPONENT`] = 0.5 for rigid-surface drainage).
    pub fn drainage(
        top_nm: f32,
        bottom_nm: f32,
        exponent: f32,
        y_top_m: f32,
        y_bottom_m: f32,
    ) -> Result<Self, ThicknessError> {
        let top_nm = check_nm("top_nm", top_nm)?;
        let bottom_nm = check_nm("bottom_nm", bottom_nm)?;
        let exponent = check_positive("exponent", "a finite number > 0", exponent)?;
        if !y_top_m.is_finite() {
            return Err(ThicknessError::new(
                "y_top_m",
                "a finite height (m)",
                y_top_m,
            ));
        }
        if !y_bottom_m.is_finite() {
            return Err(ThicknessError::new(
                "y_bottom_m",
                "a finite height (m)",
                y_bottom_m,
            ));
        }
        if y_top_m <= y_bottom_m {
            return Err(ThicknessError::new(
                "y_top_m",
                format!("above y_bottom_m ({y_bottom_m} m)"),
                y_top_m,
            ));
        }
        Ok(Self::from_base(BaseField::Drainage {
            top_nm,
            bottom_nm,
            exponent,
            y_top_m,
            y_bottom_m,
        }))
    }

    /// A thickness map: `map`'s texels in nm, each finite and ≥ 0.
    pub fn image(map: ScalarTexture) -> Result<Self, ThicknessError> {
        let (min, max) = map.range();
        if min < 0.0 {
            return Err(ThicknessError::new(
                "path",
                "a map of thicknesses ≥ 0 nm",
                format!("texels from {min} to {max} nm"),
            ));
        }
        Ok(Self::from_base(BaseField::Image(Arc::new(map))))
    }

    /// True if the thickness varies with the surface coordinates (a map).
    pub fn uses_uv(&self) -> bool {
        matches!(self.base, BaseField::Image(_))
    }

    /// This field with `swirl` added on top of the base.
    pub fn with_swirl(mut self, swirl: Swirl) -> Self {
        self.swirl = Some(swirl);
        self
    }

    /// This field without its swirl (the base and black film only).
    pub fn without_swirl(mut self) -> Self {
        self.swirl = None;
        self
    }

    /// This field with a black film where it is thinner than the threshold.
    pub fn with_black_film(mut self, black_film: BlackFilm) -> Self {
        self.black_film = Some(black_film);
        self
    }

    /// The base profile.
    pub fn base(&self) -> &BaseField {
        &self.base
    }

    /// The swirl, if any.
    pub fn swirl(&self) -> Option<&Swirl> {
        self.swirl.as_ref()
    }

    /// The black film, if any.
    pub fn black_film(&self) -> Option<&BlackFilm> {
        self.black_film.as_ref()
    }

    /// The film thickness at `p` (object frame, m) and surface coordinates
    /// `uv` (which only a map reads), nm, ≥ 0.
    #[inline]
    pub fn thickness_nm(&self, p: Vec3, uv: Vec2) -> f32 {
        let mut d = self.base.eval(p, uv);
        if let Some(swirl) = &self.swirl {
            d += swirl.offset_nm(p);
        }
        // A swirl can push the film below zero; f32::max also maps NaN to 0
        let d = d.max(0.0);
        match &self.black_film {
            Some(black) if d < black.threshold_nm => black.thickness_nm,
            _ => d,
        }
    }
}

#[cfg(test)]
mod tests;
