//! Texture formats by their wgpu-types names, and the byte sizes the memory planner needs.

use wgpu_types::TextureFormat as F;

/// Every format a render graph may declare. Compressed and multi-planar formats are for
/// assets, not render targets, so they are left out.
pub const FORMATS: &[F] = &[
    F::R8Unorm,
    F::R8Snorm,
    F::R8Uint,
    F::R8Sint,
    F::R16Uint,
    F::R16Sint,
    F::R16Unorm,
    F::R16Snorm,
    F::R16Float,
    F::Rg8Unorm,
    F::Rg8Snorm,
    F::Rg8Uint,
    F::Rg8Sint,
    F::R32Uint,
    F::R32Sint,
    F::R32Float,
    F::Rg16Uint,
    F::Rg16Sint,
    F::Rg16Unorm,
    F::Rg16Snorm,
    F::Rg16Float,
    F::Rgba8Unorm,
    F::Rgba8UnormSrgb,
    F::Rgba8Snorm,
    F::Rgba8Uint,
    F::Rgba8Sint,
    F::Bgra8Unorm,
    F::Bgra8UnormSrgb,
    F::Rgb9e5Ufloat,
    F::Rgb10a2Uint,
    F::Rgb10a2Unorm,
    F::Rg11b10Ufloat,
    F::R64Uint,
    F::Rg32Uint,
    F::Rg32Sint,
    F::Rg32Float,
    F::Rgba16Uint,
    F::Rgba16Sint,
    F::Rgba16Unorm,
    F::Rgba16Snorm,
    F::Rgba16Float,
    F::Rgba32Uint,
    F::Rgba32Sint,
    F::Rgba32Float,
    F::Stencil8,
    F::Depth16Unorm,
    F::Depth24Plus,
    F::Depth24PlusStencil8,
    F::Depth32Float,
    F::Depth32FloatStencil8,
];

/// The graph-file name of a format: the wgpu-types variant name.
pub fn format_name(format: F) -> &'static str {
    static NAMES: std::sync::OnceLock<Vec<(F, &'static str)>> = std::sync::OnceLock::new();
    let names = NAMES.get_or_init(|| {
        FORMATS
            .iter()
            .map(|f| (*f, &*Box::leak(format!("{f:?}").into_boxed_str())))
            .collect()
    });
    names
        .iter()
        .find(|(f, _)| *f == format)
        .map_or("Unknown", |(_, n)| n)
}

pub fn parse_format(name: &str) -> Option<F> {
    static BY_NAME: std::sync::OnceLock<std::collections::HashMap<String, F>> =
        std::sync::OnceLock::new();
    BY_NAME
        .get_or_init(|| {
            FORMATS
                .iter()
                .map(|f| (format_name(*f).to_string(), *f))
                .collect()
        })
        .get(name)
        .copied()
}

pub fn format_names() -> Vec<&'static str> {
    FORMATS.iter().map(|f| format_name(*f)).collect()
}

/// Bytes one texel occupies in memory. Depth formats have no copy size in wgpu-types, so
/// they use the size drivers allocate for them.
pub fn texel_bytes(format: F) -> u64 {
    match format {
        F::Stencil8 => 1,
        F::Depth16Unorm => 2,
        F::Depth24Plus | F::Depth24PlusStencil8 | F::Depth32Float => 4,
        F::Depth32FloatStencil8 => 8,
        other => u64::from(other.block_copy_size(None).unwrap_or(4)),
    }
}

pub fn is_depth(format: F) -> bool {
    format.is_depth_stencil_format()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip() {
        for f in FORMATS {
            assert_eq!(parse_format(format_name(*f)), Some(*f));
        }
        assert_eq!(parse_format("Rgba16Float"), Some(F::Rgba16Float));
        assert_eq!(parse_format("rgba16float"), None);
    }

    #[test]
    fn texel_sizes() {
        assert_eq!(texel_bytes(F::Rgba16Float), 8);
        assert_eq!(texel_bytes(F::R8Unorm), 1);
        assert_eq!(texel_bytes(F::Depth32Float), 4);
        assert_eq!(texel_bytes(F::Rgba32Float), 16);
    }
}
