//! How the plan's wgpu-types values are written in the JSON plan: by the names graph files
//! use (`Rgba16Float`, `D3`), so the JSON schema stays what it was when the plan held
//! strings.

use serde::Serializer;
use wgpu_types::{TextureDimension, TextureFormat};

pub fn format<S: Serializer>(f: &TextureFormat, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(crate::formats::format_name(*f))
}

pub fn dimension<S: Serializer>(d: &TextureDimension, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(dimension_name(*d))
}

pub fn dimension_name(d: TextureDimension) -> &'static str {
    match d {
        TextureDimension::D1 => "D1",
        TextureDimension::D2 => "D2",
        TextureDimension::D3 => "D3",
    }
}
