//! The view group of generic passes (`@group(3)`, `shaders/common/view.wgsl`): the frame's
//! matrices, viewport, jitter, time, sun, exposure and fog in a uniform written every frame,
//! the scene's light list, and the sun's shadow cascades in a second uniform
//! (`shaders/common/cascades.wgsl`), and the cloud noise textures
//! (`shaders/common/clouds.wgsl`, generated once per device by `crate::cloud_noise` when a
//! scene first has clouds; a 1³ placeholder until then). With it a screen-space technique
//! or a post effect is one WGSL file and one graph entry.

use crate::scene_gpu::GpuScene;
use crate::scene_gpu::bytes::Bytes;
use crate::view::ViewState;
use kiln_shader::check::{CASCADES_UNIFORM_BYTES, LIGHT_BYTES, VIEW_UNIFORM_BYTES};

/// The group's layout: the same descriptor everywhere, so wgpu gives every pipeline and
/// group one layout.
pub fn layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let visibility = wgpu::ShaderStages::COMPUTE | wgpu::ShaderStages::FRAGMENT;
    let buffer = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    };
    let noise = |binding| wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D3,
            multisampled: false,
        },
        count: None,
    };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("generic view"),
        entries: &[
            buffer(0, wgpu::BufferBindingType::Uniform),
            buffer(1, wgpu::BufferBindingType::Storage { read_only: true }),
            buffer(2, wgpu::BufferBindingType::Uniform),
            noise(3),
            noise(4),
        ],
    })
}

/// The `View` uniform for a frame; the scene gives the sun and the light count.
pub fn uniform(view: &ViewState, scene: Option<&GpuScene>) -> Bytes {
    let m = &view.matrices;
    let clip_from_view = view.jittered_clip_from_world * m.view_from_world.inverse();
    let size = view.view.viewport.as_vec2().max(glam::Vec2::ONE);
    let mut b = Bytes::default();
    b.mat4(view.jittered_clip_from_world)
        .mat4(view.jittered_clip_from_world.inverse())
        .mat4(m.view_from_world)
        .mat4(view.view.world_from_view)
        .mat4(clip_from_view)
        .mat4(clip_from_view.inverse())
        .mat4(m.clip_from_world)
        .mat4(view.previous.clip_from_world)
        .mat4(view.previous.view_from_world);
    b.f32s(&[view.position.x, view.position.y, view.position.z, 1.0]);
    b.f32s(&[size.x, size.y, 1.0 / size.x, 1.0 / size.y]);
    b.f32s(&[view.view.jitter.x, view.view.jitter.y, 0.0, 0.0]);
    match scene.and_then(|s| s.sun) {
        Some(s) => b.f32s(&[s.to_sun.x, s.to_sun.y, s.to_sun.z, 1.0]).f32s(&[
            s.illuminance.x,
            s.illuminance.y,
            s.illuminance.z,
            0.0,
        ]),
        None => b.f32s(&[0.0, 1.0, 0.0, 0.0]).f32s(&[0.0; 4]),
    };
    b.f32s(&[view.view.exposure, view.view.time]);
    b.u32s(&[
        view.view.frame_index as u32,
        scene.map_or(0, |s| s.light_count),
    ]);
    match scene.and_then(|s| s.fog) {
        Some(f) => b
            .f32s(&[f.density, f.height_falloff, f.base_height, 1.0])
            .f32s(&[f.albedo.x, f.albedo.y, f.albedo.z, 0.0]),
        None => b.f32s(&[0.0; 4]).f32s(&[0.0; 4]),
    };
    match scene.and_then(|s| s.clouds) {
        Some(c) => b.f32s(&[c.bottom, c.top, c.coverage, c.density]).f32s(&[
            c.shape_scale,
            c.detail_scale,
            0.0,
            1.0,
        ]),
        None => b.f32s(&[0.0; 4]).f32s(&[0.0; 4]),
    };
    debug_assert_eq!(b.0.len(), VIEW_UNIFORM_BYTES as usize);
    b
}

/// The `Cascades` uniform (common/cascades.wgsl) of the sun's shadow cascades this frame,
/// or with a count of 0 when no shadow pass drew any.
pub fn cascades_uniform(view: &ViewState, cascades: Option<&crate::cascades::Cascades>) -> Bytes {
    let (matrices, splits) = cascades.map_or((&[][..], &[][..]), |c| {
        let count = c.light_from_world.len().min(8);
        (&c.light_from_world[..count], &c.splits[..count])
    });
    let mut b = Bytes::default();
    crate::cascades::write_matrices_and_splits(&mut b, matrices, splits);
    b.f32s(&[
        matrices.len() as f32,
        view.forward.x,
        view.forward.y,
        view.forward.z,
    ]);
    debug_assert_eq!(b.0.len(), CASCADES_UNIFORM_BYTES as usize);
    b
}

/// The group of one executor: its uniforms, and the scene's lights (or one empty light
/// without a scene).
pub struct GenericView {
    layout: wgpu::BindGroupLayout,
    uniform: wgpu::Buffer,
    cascades: wgpu::Buffer,
    no_lights: wgpu::Buffer,
    /// Bound at the noise bindings until a scene has clouds.
    no_noise: wgpu::TextureView,
    /// The device's cloud noise, once a scene with clouds asked for it.
    noise: Option<std::sync::Arc<crate::cloud_noise::CloudNoise>>,
    /// The group, for the scene buffers it points at (`GpuScene::buffers_id`; 0 without a
    /// scene) and whether it binds the noise.
    group: Option<((u64, bool), wgpu::BindGroup)>,
}

impl GenericView {
    pub fn new(device: &wgpu::Device) -> GenericView {
        GenericView {
            layout: layout(device),
            uniform: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("generic view"),
                size: u64::from(VIEW_UNIFORM_BYTES),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            cascades: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("generic view cascades"),
                size: u64::from(CASCADES_UNIFORM_BYTES),
                usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            }),
            no_lights: device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("no lights"),
                size: u64::from(LIGHT_BYTES),
                usage: wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            }),
            no_noise: device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("no cloud noise"),
                    size: wgpu::Extent3d {
                        width: 1,
                        height: 1,
                        depth_or_array_layers: 1,
                    },
                    mip_level_count: 1,
                    sample_count: 1,
                    dimension: wgpu::TextureDimension::D3,
                    format: crate::cloud_noise::FORMAT,
                    usage: wgpu::TextureUsages::TEXTURE_BINDING,
                    view_formats: &[],
                })
                .create_view(&Default::default()),
            noise: None,
            group: None,
        }
    }

    /// Writes the frame's uniform, and makes the group anew when the scene's buffers
    /// changed or its clouds first need the noise (an error when generating it fails).
    pub fn write(
        &mut self,
        gpu: &crate::Gpu,
        view: &ViewState,
        scene: Option<&GpuScene>,
    ) -> Result<(), String> {
        gpu.queue
            .write_buffer(&self.uniform, 0, &uniform(view, scene).0);
        if self.noise.is_none() && scene.is_some_and(|s| s.clouds.is_some()) {
            self.noise = Some(crate::cloud_noise::noise(gpu)?);
        }
        let id = (scene.map_or(0, |s| s.buffers_id), self.noise.is_some());
        if self.group.as_ref().map(|(i, _)| *i) != Some(id) {
            let (shape, erosion) = self
                .noise
                .as_ref()
                .map_or((&self.no_noise, &self.no_noise), |n| (&n.shape, &n.erosion));
            let lights = scene.map_or(&self.no_lights, |s| s.lights_buffer());
            let group = gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("generic view"),
                layout: &self.layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: self.uniform.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: lights.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: self.cascades.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: wgpu::BindingResource::TextureView(shape),
                    },
                    wgpu::BindGroupEntry {
                        binding: 4,
                        resource: wgpu::BindingResource::TextureView(erosion),
                    },
                ],
            });
            self.group = Some((id, group));
        }
        Ok(())
    }

    /// After the passes' updates, once the shadow pass has fitted this frame's cascades.
    pub fn write_cascades(
        &self,
        gpu: &crate::Gpu,
        view: &ViewState,
        cascades: Option<&crate::cascades::Cascades>,
    ) {
        gpu.queue
            .write_buffer(&self.cascades, 0, &cascades_uniform(view, cascades).0);
    }

    pub fn group(&self) -> Option<&wgpu::BindGroup> {
        self.group.as_ref().map(|(_, g)| g)
    }
}
