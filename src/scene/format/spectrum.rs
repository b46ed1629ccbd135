//! Spectrum-valued keys (docs/design.md §4), and the one reader of every key
//! that takes a number or a table with a `type` (spectra, indices,
//! thicknesses, the termination radiance).

use super::Vec3Def;
use serde::de::{self, Deserializer, Unexpected, Visitor};
use serde::Deserialize;
use std::fmt;
use std::marker::PhantomData;

/// The name under which a key that takes a number or a table asks the
/// scene's deserializer (`scene::de`) for its value: a number or a string is
/// then visited as itself, a table as an enum tagged by its `type`.
pub const NUMBER_OR_TABLE: &str = "$newton::number_or_table";

/// The forms of a key that takes a number or a table with a `type` (and
/// perhaps one word): how each becomes the key's value `V`, with `T` the
/// enum of the table forms.
pub(crate) struct NumberOrTable<V, T> {
    /// What the key takes, in words, for the message on anything else.
    pub expecting: &'static str,
    /// The number form.
    pub number: fn(f64) -> V,
    /// The table forms.
    pub table: fn(T) -> V,
    /// A word the key also takes, e.g. `"background"`, and its value.
    pub word: Option<(&'static str, V)>,
}

impl<V, T> NumberOrTable<V, T> {
    /// Reads the key's value from `deserializer`.
    pub fn deserialize<'de, D>(self, deserializer: D) -> Result<V, D::Error>
    where
        D: Deserializer<'de>,
        T: Deserialize<'de>,
    {
        let visitor = FormsVisitor(self, PhantomData);
        deserializer.deserialize_enum(NUMBER_OR_TABLE, &[], visitor)
    }
}

struct FormsVisitor<V, T>(NumberOrTable<V, T>, PhantomData<T>);

impl<'de, V, T: Deserialize<'de>> Visitor<'de> for FormsVisitor<V, T> {
    type Value = V;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str(self.0.expecting)
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<V, E> {
        Ok((self.0.number)(v as f64))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<V, E> {
        Ok((self.0.number)(v as f64))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<V, E> {
        Ok((self.0.number)(v))
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<V, E> {
        match self.0.word {
            Some((word, value)) if word == v => Ok(value),
            Some(_) => Err(E::invalid_value(Unexpected::Str(v), &self)),
            None => Err(E::invalid_type(Unexpected::Str(v), &self)),
        }
    }

    fn visit_enum<A: de::EnumAccess<'de>>(self, data: A) -> Result<V, A::Error> {
        T::deserialize(de::value::EnumAccessDeserializer::new(data)).map(self.0.table)
    }
}

/// A spectrum-valued key: a number (constant spectrum) or a table with a `type`.
#[derive(Debug, Clone)]
pub enum SpectrumDef {
    /// A constant spectrum.
    Number(f64),
    /// One of the table forms.
    Table(SpectrumTable),
}

/// The table forms of a spectrum (docs/design.md §4), each with an optional `scale`.
#[derive(Debug, Clone, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
#[serde(
    expecting = "a spectrum table with a type, e.g. { type = \"blackbody\", temperature_k = 5500 }"
)]
pub enum SpectrumTable {
    /// `{ type = "constant", value = 0.5 }`.
    Constant {
        /// The value.
        value: f64,
        /// Multiplier.
        scale: Option<f64>,
    },
    /// `{ type = "rgb", rgb = [r, g, b] }`, linear sRGB.
    Rgb {
        /// Linear sRGB triple.
        rgb: Vec3Def,
        /// Multiplier.
        scale: Option<f64>,
    },
    /// `{ type = "named", name = "D65" }`.
    Named {
        /// Illuminant name.
        name: String,
        /// Multiplier.
        scale: Option<f64>,
    },
    /// `{ type = "tabulated", wavelengths_nm = [...], values = [...] }`.
    Tabulated {
        /// Strictly increasing wavelengths, nm.
        wavelengths_nm: Vec<f64>,
        /// Values at those wavelengths.
        values: Vec<f64>,
        /// Multiplier.
        scale: Option<f64>,
    },
    /// `{ type = "file", path = "..." }`: CSV `wavelength_nm,value`.
    File {
        /// Path, relative to the scene file, then to `spectra/`.
        path: String,
        /// Multiplier.
        scale: Option<f64>,
    },
    /// `{ type = "blackbody", temperature_k = 6500 }`.
    Blackbody {
        /// Temperature, K.
        temperature_k: f64,
        /// Multiplier.
        scale: Option<f64>,
    },
    /// `{ type = "image", path = "wood.png" }`: an image texture, for a
    /// material's colour keys only (`material::texture`).
    Image {
        /// A PNG (8 or 16 bit, sRGB), an OpenEXR (linear RGB) or a
        /// spectral OpenEXR (reflectance channels `T.<λ>`, Fichet et al.
        /// 2021) file, relative to the scene file.
        path: String,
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

/// What an image texture does beyond its picture.
#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WrapDef {
    /// Tile the plane.
    Repeat,
    /// Extend the edge texels.
    Clamp,
}

impl<'de> Deserialize<'de> for SpectrumDef {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        NumberOrTable {
            expecting: "a number or a spectrum table with type = \"constant\", \"rgb\", \
                        \"named\", \"tabulated\", \"file\", \"blackbody\" or \"image\"",
            number: SpectrumDef::Number,
            table: SpectrumDef::Table,
            word: None,
        }
        .deserialize(deserializer)
    }
}
