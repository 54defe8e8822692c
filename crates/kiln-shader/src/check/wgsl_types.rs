//! WGSL spellings of the declarations a graph access calls for, for hints that say exactly
//! what to write.

use crate::reflect::{SampleType, StorageTextureAccess, TextureDimension};

pub(super) fn sampled_texture(
    sample: SampleType,
    dimension: TextureDimension,
    multisampled: bool,
) -> String {
    let dim = dimension_suffix(dimension);
    match (sample, multisampled) {
        (SampleType::Depth, false) => format!("texture_depth_{dim}"),
        (SampleType::Depth, true) => format!("texture_depth_multisampled_{dim}"),
        (s, ms) => {
            let scalar = match s {
                SampleType::Uint => "u32",
                SampleType::Sint => "i32",
                _ => "f32",
            };
            let ms = if ms { "multisampled_" } else { "" };
            format!("texture_{ms}{dim}<{scalar}>")
        }
    }
}

pub(super) fn storage_texture(
    wgsl_format: &str,
    access: StorageTextureAccess,
    dimension: TextureDimension,
) -> String {
    format!(
        "texture_storage_{}<{wgsl_format}, {}>",
        dimension_suffix(dimension),
        access.wgsl()
    )
}

fn dimension_suffix(d: TextureDimension) -> &'static str {
    match d {
        TextureDimension::D1 => "1d",
        TextureDimension::D2 => "2d",
        TextureDimension::D2Array => "2d_array",
        TextureDimension::D3 => "3d",
        TextureDimension::Cube => "cube",
        TextureDimension::CubeArray => "cube_array",
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spells_wgsl_texture_types() {
        assert_eq!(
            sampled_texture(SampleType::Depth, TextureDimension::D2Array, false),
            "texture_depth_2d_array"
        );
        assert_eq!(
            sampled_texture(SampleType::Float, TextureDimension::D2, true),
            "texture_multisampled_2d<f32>"
        );
        assert_eq!(
            storage_texture(
                "r32float",
                StorageTextureAccess::Write,
                TextureDimension::D3
            ),
            "texture_storage_3d<r32float, write>"
        );
    }
}
