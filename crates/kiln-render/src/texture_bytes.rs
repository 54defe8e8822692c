//! Bytes a created texture occupies, computed from the wgpu texture itself, so that what
//! the executor allocated can be checked against what the plan promised.

use kiln_graph::compile::heap::{HEAP_ALIGNMENT, align_up};

pub fn texture_bytes(t: &wgpu::Texture) -> u64 {
    let format = t.format();
    let (bw, bh) = format.block_dimensions();
    let texel = u64::from(match format {
        wgpu::TextureFormat::Stencil8 => 1,
        wgpu::TextureFormat::Depth16Unorm => 2,
        wgpu::TextureFormat::Depth24Plus
        | wgpu::TextureFormat::Depth24PlusStencil8
        | wgpu::TextureFormat::Depth32Float => 4,
        wgpu::TextureFormat::Depth32FloatStencil8 => 8,
        other => other.block_copy_size(None).unwrap_or(4),
    });
    let size = t.size();
    let is_3d = t.dimension() == wgpu::TextureDimension::D3;
    let mut total = 0u64;
    for level in 0..t.mip_level_count() {
        let w = u64::from((size.width >> level).max(1)).div_ceil(u64::from(bw));
        let h = u64::from((size.height >> level).max(1)).div_ceil(u64::from(bh));
        let d = if is_3d {
            u64::from((size.depth_or_array_layers >> level).max(1))
        } else {
            u64::from(size.depth_or_array_layers)
        };
        total += w * h * d * texel;
    }
    align_up(total * u64::from(t.sample_count()), HEAP_ALIGNMENT)
}
