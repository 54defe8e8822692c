//! The cloud noise textures, generated once per device: the 128³ shape texture and the
//! 32³ erosion texture that `shaders/common/clouds.wgsl` samples, written by two compute
//! dispatches of `shaders/scene/cloud_noise.wgsl` from the noise defined in
//! `shaders/common/cloud_noise.wgsl`. Nothing in them depends on the scene (its scales and
//! coverage apply when sampling), so every scene with clouds on the device shares them:
//! `Gpu::cloud_noise` makes them the first time a view group asks, and hands out the same
//! views after that. Frames never regenerate them.

use std::sync::{Arc, Mutex};

/// Texels along each side of the shape texture: its highest noise frequency, 32 cells a
/// tile, gets four texels a cell.
pub const SHAPE_SIZE: u32 = 128;
/// Texels along each side of the erosion texture (8 cells a tile at most).
pub const EROSION_SIZE: u32 = 32;
/// Both are RGBA8: the noise's channels lie in 0 to 1, and 8 bits are what the
/// GPU-against-f64 error was measured with.
pub const FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8Unorm;

pub struct CloudNoise {
    pub shape: wgpu::TextureView,
    pub erosion: wgpu::TextureView,
    /// The textures the views are of, for reading them back.
    pub shape_texture: wgpu::Texture,
    pub erosion_texture: wgpu::Texture,
}

/// The textures made on one device, once.
#[derive(Default)]
pub struct CloudNoiseCache {
    inner: Mutex<Option<Arc<CloudNoise>>>,
    generations: Mutex<u64>,
}

impl CloudNoiseCache {
    /// How many times the textures were generated on this device: 1 once any scene had
    /// clouds, however many frames and executors used them.
    pub fn generations(&self) -> u64 {
        *self.generations.lock().unwrap_or_else(|p| p.into_inner())
    }
}

/// The noise textures on `gpu`'s device, generated now if they were not yet. The work is
/// submitted, not waited for: the frame that first samples them is queued after it.
pub fn noise(gpu: &crate::Gpu) -> Result<Arc<CloudNoise>, String> {
    let mut slot = gpu
        .cloud_noise
        .inner
        .lock()
        .unwrap_or_else(|p| p.into_inner());
    if let Some(noise) = slot.as_ref() {
        return Ok(noise.clone());
    }
    let module = gpu.modules.scene(&gpu.device, "scene/cloud_noise.wgsl")?;
    let mut encoder = gpu.device.create_command_encoder(&Default::default());
    let shape = generate(gpu, &module, &mut encoder, "shape", SHAPE_SIZE);
    let erosion = generate(gpu, &module, &mut encoder, "erosion", EROSION_SIZE);
    gpu.queue.submit([encoder.finish()]);
    let noise = Arc::new(CloudNoise {
        shape: shape.create_view(&Default::default()),
        erosion: erosion.create_view(&Default::default()),
        shape_texture: shape,
        erosion_texture: erosion,
    });
    *gpu.cloud_noise
        .generations
        .lock()
        .unwrap_or_else(|p| p.into_inner()) += 1;
    *slot = Some(noise.clone());
    Ok(noise)
}

/// A `size`³ texture written by entry point `entry`, one invocation a texel.
fn generate(
    gpu: &crate::Gpu,
    module: &wgpu::ShaderModule,
    encoder: &mut wgpu::CommandEncoder,
    entry: &str,
    size: u32,
) -> wgpu::Texture {
    let device = &gpu.device;
    let texture = device.create_texture(&wgpu::TextureDescriptor {
        label: Some(entry),
        size: wgpu::Extent3d {
            width: size,
            height: size,
            depth_or_array_layers: size,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D3,
        format: FORMAT,
        usage: wgpu::TextureUsages::TEXTURE_BINDING
            | wgpu::TextureUsages::STORAGE_BINDING
            | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some(entry),
        layout: None,
        module,
        entry_point: Some(entry),
        compilation_options: Default::default(),
        cache: None,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(entry),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: wgpu::BindingResource::TextureView(&texture.create_view(&Default::default())),
        }],
    });
    let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
        label: Some(entry),
        timestamp_writes: None,
    });
    pass.set_pipeline(&pipeline);
    pass.set_bind_group(0, &group, &[]);
    let groups = size.div_ceil(4);
    pass.dispatch_workgroups(groups, groups, groups);
    drop(pass);
    texture
}
