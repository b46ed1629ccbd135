//! Materials (`[materials.<name>]`), their thin-film layers and thickness
//! fields, and the `ior` key of dielectrics and films.

use super::{NumberOrTable, SpectrumDef, Vec3Def, WrapDef, NUMBER_OR_TABLE};
use serde::de::{self, SeqAccess, Visitor};
use serde::{Deserialize, Deserializer};
use std::fmt;

/// `[materials.<name>]`.
// Parsed once per scene: the size difference between variants costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[serde(expecting = "a material table with a type, e.g. { type = \"diffuse\", reflectance = 0.5 }")]
pub enum MaterialDef {
    /// Lambertian.
    Diffuse {
        /// ρ(λ).
        reflectance: Option<SpectrumDef>,
        /// A checkerboard of a second reflectance.
        checker: Option<CheckerDef>,
        /// Tilts the shading normal by a picture of normals.
        normal_map: Option<NormalMapDef>,
        /// Tilts the shading normal by a height field.
        bump_map: Option<BumpMapDef>,
    },
    /// Phong / Whitted.
    Phong {
        /// ρ_d(λ).
        diffuse: Option<SpectrumDef>,
        /// ρ_s(λ).
        specular: Option<SpectrumDef>,
        /// ρ_r(λ).
        mirror: Option<SpectrumDef>,
        /// k_a.
        ka: Option<f64>,
        /// k_d.
        kd: Option<f64>,
        /// k_s.
        ks: Option<f64>,
        /// k_r.
        kr: Option<f64>,
        /// Phong exponent.
        shininess: Option<f64>,
        /// ρ_t(λ).
        transmission: Option<SpectrumDef>,
        /// k_t.
        kt: Option<f64>,
        /// Index behind the surface, if the transmitted ray refracts.
        ior: Option<f64>,
        /// A checkerboard of a second diffuse colour.
        checker: Option<CheckerDef>,
        /// Tilts the shading normal by a picture of normals.
        normal_map: Option<NormalMapDef>,
        /// Tilts the shading normal by a height field.
        bump_map: Option<BumpMapDef>,
    },
    /// Perfect mirror.
    Mirror {
        /// ρ(λ).
        reflectance: Option<SpectrumDef>,
        /// Tilts the shading normal by a picture of normals.
        normal_map: Option<NormalMapDef>,
        /// Tilts the shading normal by a height field.
        bump_map: Option<BumpMapDef>,
    },
    /// Fresnel interface to a transparent medium.
    Dielectric {
        /// Index of refraction n(λ).
        ior: Option<IorDef>,
        /// Absorption coefficient, 1/m.
        sigma_a_per_m: Option<SpectrumDef>,
        /// `"exact"` or `"schlick"`.
        fresnel: Option<FresnelDef>,
        /// GGX α; 0 (the default) is smooth.
        roughness: Option<RoughnessDef>,
        /// Compensate the energy lost between microfacets; false by default.
        multiple_scattering: Option<bool>,
        /// Tilts the shading normal by a picture of normals.
        normal_map: Option<NormalMapDef>,
        /// Tilts the shading normal by a height field.
        bump_map: Option<BumpMapDef>,
    },
    /// Metal with a complex index.
    Conductor {
        /// A named metal.
        metal: Option<String>,
        /// η(λ).
        eta: Option<SpectrumDef>,
        /// k(λ).
        k: Option<SpectrumDef>,
        /// GGX α; 0 (the default) is smooth.
        roughness: Option<RoughnessDef>,
        /// Compensate the energy lost between microfacets; false by default.
        multiple_scattering: Option<bool>,
        /// Tilts the shading normal by a picture of normals.
        normal_map: Option<NormalMapDef>,
        /// Tilts the shading normal by a height field.
        bump_map: Option<BumpMapDef>,
    },
    /// A free-standing thin film (a soap bubble's wall).
    SoapFilm {
        /// Index n(λ) of the film; water by default.
        ior: Option<IorDef>,
        /// Extinction coefficient k(λ) of the film; 0 by default.
        k: Option<SpectrumDef>,
        /// Thickness d(p), nm.
        thickness: ThicknessDef,
        /// GGX α of a crumpled film; 0 (the default) is smooth.
        roughness: Option<RoughnessDef>,
        /// Tilts the shading normal by a picture of normals.
        normal_map: Option<NormalMapDef>,
        /// Tilts the shading normal by a height field.
        bump_map: Option<BumpMapDef>,
    },
    /// Thin-film layers on a dielectric or conductor base.
    Coated {
        /// The base material: a `dielectric` or `conductor` table.
        base: Box<MaterialDef>,
        /// The layers, outermost first.
        layers: Vec<LayerDef>,
        /// GGX α of the coated surface; 0 (the default) is smooth.
        roughness: Option<RoughnessDef>,
        /// Compensate the energy lost between microfacets; false by default.
        multiple_scattering: Option<bool>,
        /// Tilts the shading normal by a picture of normals.
        normal_map: Option<NormalMapDef>,
        /// Tilts the shading normal by a height field.
        bump_map: Option<BumpMapDef>,
    },
    /// A dielectric coat over a diffuse or metal base, by a random walk.
    Layered {
        /// The coat: a `dielectric` or a `coated` table with a dielectric base.
        coat: Box<MaterialDef>,
        /// The base: a `diffuse` or `conductor` table.
        base: Box<MaterialDef>,
        /// The coat's thickness, µm; 0 by default.
        thickness_um: Option<f64>,
        /// Random walks per evaluation; 1 by default.
        samples: Option<u32>,
        /// Interface events per walk at most; 64 by default.
        max_depth: Option<u32>,
        /// Tilts the shading normal by a picture of normals.
        normal_map: Option<NormalMapDef>,
        /// Tilts the shading normal by a height field.
        bump_map: Option<BumpMapDef>,
    },
}

impl MaterialDef {
    /// The material's normal map and bump map keys.
    pub fn shading_maps(&self) -> (&Option<NormalMapDef>, &Option<BumpMapDef>) {
        match self {
            MaterialDef::Diffuse {
                normal_map,
                bump_map,
                ..
            }
            | MaterialDef::Phong {
                normal_map,
                bump_map,
                ..
            }
            | MaterialDef::Mirror {
                normal_map,
                bump_map,
                ..
            }
            | MaterialDef::Dielectric {
                normal_map,
                bump_map,
                ..
            }
            | MaterialDef::Conductor {
                normal_map,
                bump_map,
                ..
            }
            | MaterialDef::SoapFilm {
                normal_map,
                bump_map,
                ..
            }
            | MaterialDef::Coated {
                normal_map,
                bump_map,
                ..
            }
            | MaterialDef::Layered {
                normal_map,
                bump_map,
                ..
            } => (normal_map, bump_map),
        }
    }
}

/// `normal_map = { path = "…" }`: tangent-space normals, (R, G, B) = (x, y,
/// z)/2 + ½ (`material::normal_map`).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(expecting = "a normal map table { path, uv_scale, uv_offset, uv_rotate_deg, wrap }")]
pub struct NormalMapDef {
    /// An RGB PNG (8 or 16 bit, values linear) or OpenEXR, relative to the
    /// scene file.
    pub path: String,
    /// Multipliers of (u, v).
    pub uv_scale: Option<[f64; 2]>,
    /// Added to (u, v) after scaling and rotating.
    pub uv_offset: Option<[f64; 2]>,
    /// Rotation of (u, v), degrees counter-clockwise.
    pub uv_rotate_deg: Option<f64>,
    /// Beyond the picture: repeat (the default) or clamp.
    pub wrap: Option<WrapDef>,
}

/// `bump_map = { path = "…", height_m = … }`: a height field, white
/// `height_m` metres above black.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(expecting = "a bump map table { path, height_m, channel, encoding, uv_scale, … }")]
pub struct BumpMapDef {
    /// A PNG (8 or 16 bit) or OpenEXR file, relative to the scene file.
    pub path: String,
    /// The height where the channel is 1, m (0 where it is 0).
    pub height_m: f64,
    /// Which channel; the grey of a grey image by default.
    pub channel: Option<ChannelDef>,
    /// How a PNG's values are encoded; linear by default.
    pub encoding: Option<EncodingDef>,
    /// Multipliers of (u, v).
    pub uv_scale: Option<[f64; 2]>,
    /// Added to (u, v) after scaling and rotating.
    pub uv_offset: Option<[f64; 2]>,
    /// Rotation of (u, v), degrees counter-clockwise.
    pub uv_rotate_deg: Option<f64>,
    /// Beyond the picture: repeat (the default) or clamp.
    pub wrap: Option<WrapDef>,
}

/// One layer of a `coated` material's stack.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(expecting = "a layer table { ior, k, thickness }")]
pub struct LayerDef {
    /// Index n(λ) of the layer.
    pub ior: IorDef,
    /// Extinction coefficient k(λ); 0 by default.
    pub k: Option<SpectrumDef>,
    /// Thickness d(p), nm.
    pub thickness: ThicknessDef,
}

/// A film thickness in nm: a number (constant) or a field table.
// Parsed once per scene: the size difference between variants costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug)]
pub enum ThicknessDef {
    /// A constant thickness, nm.
    Number(f64),
    /// A field with a `type`.
    Table(ThicknessTable),
}

/// A thickness field (`material::thickness`): a base profile, each with an
/// optional `swirl` and `black_film`.
#[derive(Debug, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[serde(expecting = "a thickness table with a type")]
pub enum ThicknessTable {
    /// `{ type = "constant", thickness_nm = 300 }`.
    Constant {
        /// nm.
        thickness_nm: f64,
        /// Swirling variation added to the base.
        swirl: Option<SwirlDef>,
        /// The black film below a threshold.
        black_film: Option<BlackFilmDef>,
    },
    /// A wedge: `from_nm` to `to_nm` along a line.
    Linear {
        /// Thickness at the start, nm.
        from_nm: f64,
        /// Thickness at the end, nm.
        to_nm: f64,
        /// Start point, m (with `direction` and `length_m`).
        origin: Option<Vec3Def>,
        /// Direction of growth.
        direction: Option<Vec3Def>,
        /// Length of the wedge, m.
        length_m: Option<f64>,
        /// Start point, m (with `to_point`).
        from_point: Option<Vec3Def>,
        /// End point, m.
        to_point: Option<Vec3Def>,
        /// Swirling variation added to the base.
        swirl: Option<SwirlDef>,
        /// The black film below a threshold.
        black_film: Option<BlackFilmDef>,
    },
    /// Vertical drainage, thinnest at the top.
    Drainage {
        /// Thickness at the top, nm.
        top_nm: f64,
        /// Thickness at the bottom, nm.
        bottom_nm: f64,
        /// Power-law exponent; 0.5 by default.
        exponent: Option<f64>,
        /// Height of the top, m, object frame.
        y_top_m: f64,
        /// Height of the bottom, m, object frame.
        y_bottom_m: f64,
        /// Swirling variation added to the base.
        swirl: Option<SwirlDef>,
        /// The black film below a threshold.
        black_film: Option<BlackFilmDef>,
    },
    /// A thickness map: an image whose black is `black_nm` and white
    /// `white_nm` (`material::scalar_map`).
    Image {
        /// A PNG (8 or 16 bit) or OpenEXR file, relative to the scene file.
        path: String,
        /// Which channel; the grey of a grey image by default.
        channel: Option<ChannelDef>,
        /// How a PNG's values are encoded; linear by default.
        encoding: Option<EncodingDef>,
        /// Thickness where the channel is 0, nm.
        black_nm: f64,
        /// Thickness where the channel is 1, nm.
        white_nm: f64,
        /// Multipliers of (u, v).
        uv_scale: Option<[f64; 2]>,
        /// Added to (u, v) after scaling and rotating.
        uv_offset: Option<[f64; 2]>,
        /// Rotation of (u, v), degrees counter-clockwise.
        uv_rotate_deg: Option<f64>,
        /// Beyond the picture: repeat (the default) or clamp.
        wrap: Option<WrapDef>,
        /// Swirling variation added to the base.
        swirl: Option<SwirlDef>,
        /// The black film below a threshold.
        black_film: Option<BlackFilmDef>,
    },
}

/// The channel of an image a scalar map reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChannelDef {
    /// Red.
    R,
    /// Green.
    G,
    /// Blue.
    B,
    /// Alpha.
    A,
    /// Luminance Y of the linear values (a grey image's grey, an OpenEXR's
    /// `Y` channel).
    Y,
}

/// How a PNG's values encode a scalar map's.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EncodingDef {
    /// The stored value over its maximum, as it is.
    Linear,
    /// Decoded by the sRGB curve (IEC 61966-2-1) first.
    Srgb,
}

/// `swirl = { amplitude_nm, scale_m, seed, octaves, warp }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(expecting = "a swirl table")]
pub struct SwirlDef {
    /// Peak deviation, nm.
    pub amplitude_nm: f64,
    /// Feature size, m.
    pub scale_m: f64,
    /// Noise seed.
    pub seed: Option<i64>,
    /// fBm octaves.
    pub octaves: Option<i64>,
    /// Domain-warp strength, in units of `scale_m`.
    pub warp: Option<f64>,
}

/// `black_film = { threshold_nm, thickness_nm }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(expecting = "a black-film table")]
pub struct BlackFilmDef {
    /// Below this thickness the film is black, nm.
    pub threshold_nm: Option<f64>,
    /// The black film's thickness, nm.
    pub thickness_nm: Option<f64>,
}

impl<'de> Deserialize<'de> for ThicknessDef {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        NumberOrTable {
            expecting: "a thickness in nm or a thickness table with type = \"constant\", \
                        \"linear\", \"drainage\" or \"image\"",
            number: ThicknessDef::Number,
            table: ThicknessDef::Table,
            word: None,
        }
        .deserialize(deserializer)
    }
}

/// `checker = { size = 1.0, reflectance = 0.1 }`.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(expecting = "a checker table { reflectance, size }")]
pub struct CheckerDef {
    /// Side of a square in (u, v) units (metres on planes).
    pub size: Option<f64>,
    /// Colour of the odd squares.
    pub reflectance: Option<SpectrumDef>,
}

/// An index of refraction n(λ): a number, or a table with a `type`.
#[derive(Debug, Clone)]
pub enum IorDef {
    /// A constant index.
    Number(f64),
    /// One of the dispersion models.
    Table(IorTable),
}

/// The dispersion models of an `ior` key (`optics::dispersion`).
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[serde(expecting = "an index table with a type, e.g. { type = \"named\", name = \"N-BK7\" }")]
pub enum IorTable {
    /// `{ type = "constant", value = 1.5 }`.
    Constant {
        /// n.
        value: f64,
    },
    /// `{ type = "cauchy", coefficients = [A, B, C] }`, λ in µm.
    Cauchy {
        /// A, B (µm²), C (µm⁴), …
        coefficients: Vec<f64>,
    },
    /// `{ type = "sellmeier", b = [..], c = [..] }` (C in µm²) or
    /// `{ type = "sellmeier", preset = "N-BK7" }`.
    Sellmeier {
        /// B1–B3.
        b: Option<[f64; 3]>,
        /// C1–C3, µm².
        c: Option<[f64; 3]>,
        /// A named glass instead of coefficients.
        preset: Option<String>,
    },
    /// `{ type = "abbe", n_d = 1.5168, v_d = 64.17 }`.
    Abbe {
        /// n at the d line (587.56 nm).
        n_d: f64,
        /// Abbe number V_d.
        v_d: f64,
    },
    /// `{ type = "tabulated", wavelengths_nm = [..], values = [..] }`.
    Tabulated {
        /// Wavelengths, nm.
        wavelengths_nm: Vec<f64>,
        /// n at those wavelengths.
        values: Vec<f64>,
    },
    /// `{ type = "file", path = "..." }`: CSV `wavelength_nm,n` or `wavelength_nm,n,k`.
    File {
        /// Path, relative to the scene file.
        path: String,
    },
    /// `{ type = "named", name = "N-BK7" }`.
    Named {
        /// A named glass or medium.
        name: String,
    },
}

impl<'de> Deserialize<'de> for IorDef {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        NumberOrTable {
            expecting: "a number or an index table with type = \"constant\", \"cauchy\", \
                        \"sellmeier\", \"abbe\", \"tabulated\", \"file\" or \"named\"",
            number: IorDef::Number,
            table: IorDef::Table,
            word: None,
        }
        .deserialize(deserializer)
    }
}

/// `fresnel = "exact" | "schlick"`.
#[derive(Debug, Deserialize, Clone, Copy, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FresnelDef {
    /// The Fresnel equations.
    Exact,
    /// Schlick's approximation.
    Schlick,
}

/// `roughness = α` (isotropic), `[α_u, α_v]` (along the surface's tangent
/// and bitangent) or a roughness map table.
#[derive(Debug, Clone)]
pub enum RoughnessDef {
    /// One GGX α.
    Isotropic(f64),
    /// α_u, α_v.
    Anisotropic([f64; 2]),
    /// α over the surface.
    Map(RoughnessTable),
}

/// The table forms of a roughness.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[serde(expecting = "a roughness table with a type, e.g. { type = \"image\", path = \"…\" }")]
pub enum RoughnessTable {
    /// A roughness map: an image whose black is α = `black` and white
    /// α = `white` (`material::scalar_map`).
    Image {
        /// A PNG (8 or 16 bit) or OpenEXR file, relative to the scene file.
        path: String,
        /// Which channel; the grey of a grey image by default.
        channel: Option<ChannelDef>,
        /// How a PNG's values are encoded; linear by default.
        encoding: Option<EncodingDef>,
        /// α where the channel is 0; 0 by default.
        black: Option<f64>,
        /// α where the channel is 1; 1 by default.
        white: Option<f64>,
        /// Multipliers of (u, v).
        uv_scale: Option<[f64; 2]>,
        /// Added to (u, v) after scaling and rotating.
        uv_offset: Option<[f64; 2]>,
        /// Rotation of (u, v), degrees counter-clockwise.
        uv_rotate_deg: Option<f64>,
        /// Beyond the picture: repeat (the default) or clamp.
        wrap: Option<WrapDef>,
    },
}

impl<'de> Deserialize<'de> for RoughnessDef {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        struct Forms;
        impl<'de> Visitor<'de> for Forms {
            type Value = RoughnessDef;

            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str(
                    "a GGX α (a number), two [α_u, α_v], or a roughness map \
                     { type = \"image\", path = \"…\" }",
                )
            }

            fn visit_i64<E: de::Error>(self, v: i64) -> Result<RoughnessDef, E> {
                Ok(RoughnessDef::Isotropic(v as f64))
            }

            fn visit_u64<E: de::Error>(self, v: u64) -> Result<RoughnessDef, E> {
                Ok(RoughnessDef::Isotropic(v as f64))
            }

            fn visit_f64<E: de::Error>(self, v: f64) -> Result<RoughnessDef, E> {
                Ok(RoughnessDef::Isotropic(v))
            }

            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<RoughnessDef, A::Error> {
                let mut alpha = [0.0; 2];
                for (i, a) in alpha.iter_mut().enumerate() {
                    *a = seq
                        .next_element()?
                        .ok_or_else(|| de::Error::invalid_length(i, &self))?;
                }
                if seq.next_element::<de::IgnoredAny>()?.is_some() {
                    return Err(de::Error::invalid_length(3, &self));
                }
                Ok(RoughnessDef::Anisotropic(alpha))
            }

            fn visit_enum<A: de::EnumAccess<'de>>(self, data: A) -> Result<RoughnessDef, A::Error> {
                RoughnessTable::deserialize(de::value::EnumAccessDeserializer::new(data))
                    .map(RoughnessDef::Map)
            }
        }
        // A number or an array is visited as itself, a table by its `type`
        deserializer.deserialize_enum(NUMBER_OR_TABLE, &[], Forms)
    }
}
