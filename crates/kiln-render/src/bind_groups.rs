//! Fixed bind groups of the built-in passes: the layout and the group come from one list,
//! so an entry's binding is its position and the two cannot disagree.

pub const UNIFORM_BUFFER: wgpu::BindingType = wgpu::BindingType::Buffer {
    ty: wgpu::BufferBindingType::Uniform,
    has_dynamic_offset: false,
    min_binding_size: None,
};

/// A filterable float 2D texture.
/// A read-only storage buffer of any size.
pub const READ_ONLY_STORAGE_BUFFER: wgpu::BindingType = wgpu::BindingType::Buffer {
    ty: wgpu::BufferBindingType::Storage { read_only: true },
    has_dynamic_offset: false,
    min_binding_size: None,
};

pub const FLOAT_TEXTURE_2D: wgpu::BindingType = wgpu::BindingType::Texture {
    sample_type: wgpu::TextureSampleType::Float { filterable: true },
    view_dimension: wgpu::TextureViewDimension::D2,
    multisampled: false,
};

pub const FILTERING_SAMPLER: wgpu::BindingType =
    wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering);

/// A layout whose binding i is the i-th type.
pub fn layout_for(
    device: &wgpu::Device,
    label: &str,
    visibility: wgpu::ShaderStages,
    types: impl IntoIterator<Item = wgpu::BindingType>,
) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &types
            .into_iter()
            .enumerate()
            .map(|(i, ty)| wgpu::BindGroupLayoutEntry {
                binding: i as u32,
                visibility,
                ty,
                count: None,
            })
            .collect::<Vec<_>>(),
    })
}

/// A group for a layout from `layout_for`, binding i being the i-th resource.
pub fn group_for<'a>(
    device: &wgpu::Device,
    label: &str,
    layout: &wgpu::BindGroupLayout,
    resources: impl IntoIterator<Item = wgpu::BindingResource<'a>>,
) -> wgpu::BindGroup {
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &resources
            .into_iter()
            .enumerate()
            .map(|(i, resource)| wgpu::BindGroupEntry {
                binding: i as u32,
                resource,
            })
            .collect::<Vec<_>>(),
    })
}

/// A layout and a group for `entries`, binding i being the i-th entry.
pub fn layout_and_group<'a>(
    device: &wgpu::Device,
    label: &str,
    visibility: wgpu::ShaderStages,
    entries: impl IntoIterator<Item = (wgpu::BindingType, wgpu::BindingResource<'a>)>,
) -> (wgpu::BindGroupLayout, wgpu::BindGroup) {
    let (types, resources): (Vec<_>, Vec<_>) = entries.into_iter().unzip();
    let layout = layout_for(device, label, visibility, types);
    let group = group_for(device, label, &layout, resources);
    (layout, group)
}
