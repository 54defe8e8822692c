//! Group 2 of `scene/lighting.wgsl`, which forward shading and deferred lighting both bind:
//! the pass's AO input, the sun's shadow map with its `Shadows` uniform, the scene's
//! environment (map, sampler, `Ibl` uniform, irradiance) and the tiled light grid. One
//! layout and one way of filling it, so the two passes light with the same inputs.

use super::param;
use crate::bind_groups::{
    FILTERING_SAMPLER, FLOAT_TEXTURE_2D, READ_ONLY_STORAGE_BUFFER, UNIFORM_BUFFER, group_for,
    layout_for,
};
use crate::cascades::Cascades;
use crate::pass::{CreateContext, FrameContext};
use crate::resources::Bound;
use crate::scene_gpu::bytes::Bytes;
use crate::scene_gpu::{GpuScene, textures};
use crate::view::ViewState;
use kiln_graph::plan::{Name, PlannedPass};

/// `Shadows` in lighting.wgsl: eight matrices, eight split distances, three vec4s.
const SHADOW_UNIFORM_BYTES: u64 = 8 * 64 + 8 * 4 + 3 * 16;

pub struct ShadingInputs {
    pub layout: wgpu::BindGroupLayout,
    /// Rebuilt when the scene's environment changes (`GpuScene::environment_id`).
    group: Option<(u64, wgpu::BindGroup)>,
    ao: wgpu::TextureView,
    /// The shadow map this pass samples, as a layer array, and its layer count.
    shadow_map: Option<(Name, u32)>,
    shadow_view: wgpu::TextureView,
    compare_sampler: wgpu::Sampler,
    /// The `Shadows` uniform, written each frame from the cascades the shadow pass
    /// published for the map.
    shadows: wgpu::Buffer,
    /// The light grid of the `light_grid` slot (buffer, offset, size), or a stand-in that
    /// the shader does not read when the slot is unbound.
    light_grid: (wgpu::Buffer, u64, u64),
    has_light_grid: bool,
}

/// The resource bound to the pass's slot `name`.
pub fn slot<'a>(ctx: &CreateContext<'a>, pass: &PlannedPass, name: &str) -> Option<Bound<'a>> {
    let (_, resource) = pass.slots.iter().find(|(s, _)| s == name)?;
    ctx.resource(resource)
}

/// The shadow uniform (`Shadows` in lighting.wgsl) for fitted cascades, or with no
/// cascades, which the shader then treats as everywhere lit. It also carries the pass's
/// `min_roughness` and `exposure_ev`, and whether a light grid is bound.
fn shadow_uniform(
    pass: &PlannedPass,
    view: &ViewState,
    cascades: Option<(&Cascades, u32)>,
    has_light_grid: bool,
) -> Vec<u8> {
    let (matrices, splits, texel, normal_bias): (&[glam::Mat4], &[f32], f32, f32) = match cascades {
        Some((c, layers)) => {
            let count = c.light_from_world.len().min(layers as usize).min(8);
            (
                &c.light_from_world[..count],
                &c.splits[..count],
                c.texel_size[0],
                c.normal_bias,
            )
        }
        None => (&[], &[], 0.0, 0.0),
    };
    let mut b = Bytes::default();
    crate::cascades::write_matrices_and_splits(&mut b, matrices, splits);
    // The normal offset is measured in the first cascade's texels; the shader scales it.
    b.f32s(&[
        matrices.len() as f32,
        texel,
        param::number(pass, "pcf_radius"),
        normal_bias,
    ]);
    b.f32s(&[view.forward.x, view.forward.y, view.forward.z, 0.0]);
    b.f32s(&[
        param::number(pass, "min_roughness"),
        param::number(pass, "exposure_ev").exp2(),
        if has_light_grid { 1.0 } else { 0.0 },
        0.0,
    ]);
    debug_assert_eq!(b.0.len() as u64, SHADOW_UNIFORM_BYTES);
    b.0
}

impl ShadingInputs {
    /// The inputs of `pass`: its `ao` slot (white without one), its `shadows` slot
    /// (everywhere lit without one) and its `light_grid` slot (every light without one).
    pub fn new(ctx: &CreateContext<'_>, pass: &PlannedPass) -> ShadingInputs {
        let device = &ctx.gpu.device;
        let queue = &ctx.gpu.queue;
        let ao = match slot(ctx, pass, "ao") {
            Some(Bound::Texture { view, .. }) => view.clone(),
            _ => textures::solid(device, queue, "no ao", wgpu::TextureFormat::R8Unorm, &[255]),
        };
        // Sun shadows: the map bound to the `shadows` slot, whose cascades its writer
        // publishes each frame.
        let shadow_input = pass
            .slots
            .iter()
            .find(|(s, _)| s == "shadows")
            .and_then(|(_, r)| {
                let Bound::Texture { texture, .. } = ctx.resource(r)? else {
                    return None;
                };
                let view = texture.create_view(&wgpu::TextureViewDescriptor {
                    dimension: Some(wgpu::TextureViewDimension::D2Array),
                    ..Default::default()
                });
                Some((view, r.clone(), texture.depth_or_array_layers()))
            });
        let shadow_view = match &shadow_input {
            Some((view, _, _)) => view.clone(),
            None => {
                textures::blank_depth(device, "no shadows", wgpu::TextureViewDimension::D2Array)
            }
        };
        let compare_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow compare"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let shadows = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("shadows"),
            size: SHADOW_UNIFORM_BYTES,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let grid = match slot(ctx, pass, "light_grid") {
            Some(Bound::Buffer {
                buffer,
                offset,
                size,
            }) => Some((buffer.clone(), offset, size)),
            _ => None,
        };
        let has_light_grid = grid.is_some();
        let light_grid = grid.unwrap_or_else(|| {
            let stand_in = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("no light grid"),
                size: 16,
                usage: wgpu::BufferUsages::STORAGE,
                mapped_at_creation: false,
            });
            (stand_in, 0, 16)
        });
        let depth_array = wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Depth,
            view_dimension: wgpu::TextureViewDimension::D2Array,
            multisampled: false,
        };
        let comparison = wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison);
        let layout = layout_for(
            device,
            "shading inputs",
            wgpu::ShaderStages::FRAGMENT,
            [
                FLOAT_TEXTURE_2D,
                depth_array,
                comparison,
                UNIFORM_BUFFER,
                FLOAT_TEXTURE_2D,
                FILTERING_SAMPLER,
                UNIFORM_BUFFER,
                FLOAT_TEXTURE_2D,
                READ_ONLY_STORAGE_BUFFER,
            ],
        );
        ShadingInputs {
            layout,
            group: None,
            ao,
            shadow_map: shadow_input.map(|(_, r, layers)| (r, layers)),
            shadow_view,
            compare_sampler,
            shadows,
            light_grid,
            has_light_grid,
        }
    }

    /// Follow one frame: the group for the scene's environment, and the shadow uniform
    /// for this frame's cascades and the pass's parameters.
    pub fn update(&mut self, pass: &PlannedPass, frame: &FrameContext<'_>, scene: &GpuScene) {
        if self.group.as_ref().map(|(id, _)| *id) != Some(scene.environment_id) {
            let group = self.group_for(&frame.gpu.device, scene);
            self.group = Some((scene.environment_id, group));
        }
        let cascades = self
            .shadow_map
            .as_ref()
            .and_then(|(map, layers)| Some((frame.derived.cascades(map)?, *layers)));
        frame.gpu.queue.write_buffer(
            &self.shadows,
            0,
            &shadow_uniform(pass, frame.view, cascades, self.has_light_grid),
        );
    }

    /// The group for this frame, once `update` made it.
    pub fn group(&self) -> Option<&wgpu::BindGroup> {
        self.group.as_ref().map(|(_, g)| g)
    }

    fn group_for(&self, device: &wgpu::Device, scene: &GpuScene) -> wgpu::BindGroup {
        let (environment, irradiance) = match &scene.environment {
            Some(e) => (&e.view, &e.irradiance),
            None => (&scene.black, &scene.black),
        };
        use wgpu::BindingResource::{Buffer, Sampler, TextureView};
        let (grid, offset, size) = &self.light_grid;
        group_for(
            device,
            "shading inputs",
            &self.layout,
            [
                TextureView(&self.ao),
                TextureView(&self.shadow_view),
                Sampler(&self.compare_sampler),
                self.shadows.as_entire_binding(),
                TextureView(environment),
                Sampler(&scene.environment_sampler),
                scene.ibl.as_entire_binding(),
                TextureView(irradiance),
                Buffer(wgpu::BufferBinding {
                    buffer: grid,
                    offset: *offset,
                    size: std::num::NonZeroU64::new(*size),
                }),
            ],
        )
    }
}
