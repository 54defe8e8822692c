//! Texture formats as the graph names them (wgpu-types) and as WGSL spells storage formats
//! (naga), and what a shader sees when it reads or writes each.

use naga::StorageFormat as S;
use wgpu_types::{TextureAspect, TextureFormat as F, TextureSampleType};

/// The texture format a WGSL storage format names. Every naga storage format has one.
pub fn storage_to_texture(format: S) -> F {
    match format {
        S::R8Unorm => F::R8Unorm,
        S::R8Snorm => F::R8Snorm,
        S::R8Uint => F::R8Uint,
        S::R8Sint => F::R8Sint,
        S::R16Uint => F::R16Uint,
        S::R16Sint => F::R16Sint,
        S::R16Float => F::R16Float,
        S::Rg8Unorm => F::Rg8Unorm,
        S::Rg8Snorm => F::Rg8Snorm,
        S::Rg8Uint => F::Rg8Uint,
        S::Rg8Sint => F::Rg8Sint,
        S::R32Uint => F::R32Uint,
        S::R32Sint => F::R32Sint,
        S::R32Float => F::R32Float,
        S::Rg16Uint => F::Rg16Uint,
        S::Rg16Sint => F::Rg16Sint,
        S::Rg16Float => F::Rg16Float,
        S::Rgba8Unorm => F::Rgba8Unorm,
        S::Rgba8Snorm => F::Rgba8Snorm,
        S::Rgba8Uint => F::Rgba8Uint,
        S::Rgba8Sint => F::Rgba8Sint,
        S::Bgra8Unorm => F::Bgra8Unorm,
        S::Rgb10a2Uint => F::Rgb10a2Uint,
        S::Rgb10a2Unorm => F::Rgb10a2Unorm,
        S::Rg11b10Ufloat => F::Rg11b10Ufloat,
        S::R64Uint => F::R64Uint,
        S::Rg32Uint => F::Rg32Uint,
        S::Rg32Sint => F::Rg32Sint,
        S::Rg32Float => F::Rg32Float,
        S::Rgba16Uint => F::Rgba16Uint,
        S::Rgba16Sint => F::Rgba16Sint,
        S::Rgba16Float => F::Rgba16Float,
        S::Rgba32Uint => F::Rgba32Uint,
        S::Rgba32Sint => F::Rgba32Sint,
        S::Rgba32Float => F::Rgba32Float,
        S::R16Unorm => F::R16Unorm,
        S::R16Snorm => F::R16Snorm,
        S::Rg16Unorm => F::Rg16Unorm,
        S::Rg16Snorm => F::Rg16Snorm,
        S::Rgba16Unorm => F::Rgba16Unorm,
        S::Rgba16Snorm => F::Rgba16Snorm,
    }
}

/// How WGSL spells a texture format in `texture_storage_2d<...>`, if it has a spelling.
pub fn wgsl_storage_name(format: F) -> Option<&'static str> {
    const ALL: &[(S, &str)] = &[
        (S::R8Unorm, "r8unorm"),
        (S::R8Snorm, "r8snorm"),
        (S::R8Uint, "r8uint"),
        (S::R8Sint, "r8sint"),
        (S::R16Uint, "r16uint"),
        (S::R16Sint, "r16sint"),
        (S::R16Float, "r16float"),
        (S::Rg8Unorm, "rg8unorm"),
        (S::Rg8Snorm, "rg8snorm"),
        (S::Rg8Uint, "rg8uint"),
        (S::Rg8Sint, "rg8sint"),
        (S::R32Uint, "r32uint"),
        (S::R32Sint, "r32sint"),
        (S::R32Float, "r32float"),
        (S::Rg16Uint, "rg16uint"),
        (S::Rg16Sint, "rg16sint"),
        (S::Rg16Float, "rg16float"),
        (S::Rgba8Unorm, "rgba8unorm"),
        (S::Rgba8Snorm, "rgba8snorm"),
        (S::Rgba8Uint, "rgba8uint"),
        (S::Rgba8Sint, "rgba8sint"),
        (S::Bgra8Unorm, "bgra8unorm"),
        (S::Rgb10a2Uint, "rgb10a2uint"),
        (S::Rgb10a2Unorm, "rgb10a2unorm"),
        (S::Rg11b10Ufloat, "rg11b10ufloat"),
        (S::R64Uint, "r64uint"),
        (S::Rg32Uint, "rg32uint"),
        (S::Rg32Sint, "rg32sint"),
        (S::Rg32Float, "rg32float"),
        (S::Rgba16Uint, "rgba16uint"),
        (S::Rgba16Sint, "rgba16sint"),
        (S::Rgba16Float, "rgba16float"),
        (S::Rgba32Uint, "rgba32uint"),
        (S::Rgba32Sint, "rgba32sint"),
        (S::Rgba32Float, "rgba32float"),
        (S::R16Unorm, "r16unorm"),
        (S::R16Snorm, "r16snorm"),
        (S::Rg16Unorm, "rg16unorm"),
        (S::Rg16Snorm, "rg16snorm"),
        (S::Rgba16Unorm, "rgba16unorm"),
        (S::Rgba16Snorm, "rgba16snorm"),
    ];
    ALL.iter()
        .find(|(s, _)| storage_to_texture(*s) == format)
        .map(|(_, name)| *name)
}

pub fn wgsl_storage_name_of(format: S) -> &'static str {
    wgsl_storage_name(storage_to_texture(format)).unwrap_or("?")
}

/// What a shader reads from a texture of this format, or writes to it as a color target.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TexelKind {
    /// Depth formats: `texture_depth_*`.
    Depth,
    Float {
        filterable: bool,
    },
    Uint,
    Sint,
}

/// The sample type of a format, depth aspect for depth formats. `None` when the format
/// cannot be read at all.
pub fn texel_kind(format: F) -> Option<TexelKind> {
    let aspect = format
        .is_depth_stencil_format()
        .then_some(TextureAspect::DepthOnly);
    Some(match format.sample_type(aspect, None)? {
        TextureSampleType::Depth => TexelKind::Depth,
        TextureSampleType::Float { filterable } => TexelKind::Float { filterable },
        TextureSampleType::Uint => TexelKind::Uint,
        TextureSampleType::Sint => TexelKind::Sint,
    })
}

/// How many components a color format stores; a fragment output must have at least as many.
pub fn component_count(format: F) -> u32 {
    format.components() as u32
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn storage_formats_round_trip_through_their_wgsl_names() {
        assert_eq!(storage_to_texture(S::Rgba16Float), F::Rgba16Float);
        assert_eq!(wgsl_storage_name(F::R32Float), Some("r32float"));
        assert_eq!(wgsl_storage_name(F::Rgba8UnormSrgb), None);
        assert_eq!(wgsl_storage_name_of(S::Rg11b10Ufloat), "rg11b10ufloat");
    }

    #[test]
    fn texel_kinds_follow_the_format() {
        assert_eq!(texel_kind(F::Depth32Float), Some(TexelKind::Depth));
        assert_eq!(
            texel_kind(F::R32Float),
            Some(TexelKind::Float { filterable: false })
        );
        assert_eq!(texel_kind(F::Rgba8Uint), Some(TexelKind::Uint));
        assert_eq!(component_count(F::Rg16Float), 2);
    }
}
