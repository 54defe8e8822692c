//! The specular chain prefiltered on the GPU: the same method as `ibl::specular_chain`
//! (`shaders/scene/prefilter.wgsl`), one compute dispatch per level, written straight into
//! the mip levels of the texture the forward pass samples.

use super::ibl::{ChainShape, MipLevel, PrefilterSamples, chain_shape};
use super::prefilter_timer::PrefilterTimer;
use super::textures::half_texels;
use wgpu::util::DeviceExt;

/// The specular chain on the GPU.
pub struct PrefilteredChain {
    /// Rgba16Float, one mip per level.
    pub texture: wgpu::Texture,
    pub levels: u32,
    /// The GPU time of its dispatches, on a device with timestamp queries and when there
    /// was anything to prefilter.
    pub timer: Option<PrefilterTimer>,
}

/// The specular chain of `boxes` (the map's `mip_chain`), level k prefiltered with
/// `samples[k - 1]` GGX samples per texel. The work is submitted, not waited for.
pub fn specular_chain(
    gpu: (&wgpu::Device, &wgpu::Queue),
    module: &wgpu::ShaderModule,
    boxes: &[MipLevel],
    samples: &PrefilterSamples,
) -> PrefilteredChain {
    let (device, queue) = gpu;
    let ChainShape {
        width,
        height,
        levels,
    } = chain_shape(boxes);
    // The box mips as one filterable Rgba16Float texture with a level per mip.
    let source_view = super::textures::environment(device, queue, boxes);
    let chain = device.create_texture(&wgpu::TextureDescriptor {
        label: Some("environment"),
        size: wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
        mip_level_count: levels as u32,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format: wgpu::TextureFormat::Rgba16Float,
        usage: wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::STORAGE_BINDING
            | wgpu::TextureUsages::COPY_DST
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    // Wrap in u, clamp in v, trilinear: as the CPU chain reads the box mips.
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("environment box mips"),
        address_mode_u: wgpu::AddressMode::Repeat,
        address_mode_v: wgpu::AddressMode::ClampToEdge,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        mipmap_filter: wgpu::MipmapFilterMode::Linear,
        ..Default::default()
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("specular prefilter"),
        layout: None,
        module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let layout = pipeline.get_bind_group_layout(0);
    let texel_solid_angle =
        4.0 * std::f32::consts::PI / (boxes[0].width as f32 * boxes[0].height as f32);
    let enlarged = (width, height) != (boxes[0].width, boxes[0].height);
    if !enlarged {
        queue.write_texture(
            chain.as_image_copy(),
            &half_texels(&boxes[0]),
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(width * 8),
                rows_per_image: Some(height),
            },
            wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
        );
    }
    let mut encoder = device.create_command_encoder(&Default::default());
    // Uniforms and groups live until the encoder is submitted.
    let mut keep = Vec::new();
    let dispatched: Vec<usize> = (0..levels).filter(|&k| k > 0 || enlarged).collect();
    let timer = if dispatched.is_empty() {
        None
    } else {
        PrefilterTimer::new(device)
    };
    for (index, &k) in dispatched.iter().enumerate() {
        let perceptual = k as f32 / (levels - 1).max(1) as f32;
        let mut b = super::bytes::Bytes::default();
        b.f32s(&[perceptual * perceptual])
            .u32s(&[if k == 0 { 0 } else { samples[k - 1] }])
            .f32s(&[texel_solid_angle, (boxes.len() - 1) as f32])
            .u32s(&[u32::from(k > 0), 0, 0, 0]);
        let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("prefilter"),
            contents: &b.0,
            usage: wgpu::BufferUsages::UNIFORM,
        });
        let target = chain.create_view(&wgpu::TextureViewDescriptor {
            base_mip_level: k as u32,
            mip_level_count: Some(1),
            ..Default::default()
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("prefilter"),
            layout: &layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&source_view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::TextureView(&target),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: uniform.as_entire_binding(),
                },
            ],
        });
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("specular prefilter"),
                timestamp_writes: timer
                    .as_ref()
                    .and_then(|t| t.writes(index, dispatched.len())),
            });
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &group, &[]);
            let (w, h) = ((width >> k).max(1), (height >> k).max(1));
            pass.dispatch_workgroups(w.div_ceil(8), h.div_ceil(8), 1);
        }
        keep.push((uniform, group));
    }
    if let Some(t) = &timer {
        t.resolve(&mut encoder);
    }
    queue.submit([encoder.finish()]);
    PrefilteredChain {
        texture: chain,
        levels: levels as u32,
        timer,
    }
}
