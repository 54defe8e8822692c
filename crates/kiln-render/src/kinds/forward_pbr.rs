//! `forward_pbr`: shades the scene's opaque and masked meshes (or, with `transparent`, its
//! blended ones, back to front) with the lights, the optional AO input, the sun shadows and
//! the environment map's image-based lighting.
//! After a depth prepass it tests depth for equality, so each pixel is shaded once.

use super::param;
use super::scene_common::{
    DrawSet, PipelineSpec, SetPipelines, check_depth_direction, draw_set, pipeline, reversed_z,
    scene_and_view,
};
use crate::attachments::RenderTarget;
use crate::bind_groups::{
    FILTERING_SAMPLER, FLOAT_TEXTURE_2D, UNIFORM_BUFFER, group_for, layout_for,
};
use crate::cascades::Cascades;
use crate::commands::{Command, Commands};
use crate::pass::{CreateContext, FrameContext, PassImpl, RecordContext};
use crate::resources::Bound;
use crate::scene_gpu::bytes::Bytes;
use crate::scene_gpu::{GpuScene, textures};
use crate::view::ViewState;
use kiln_graph::plan::{Name, PlannedPass};

struct ForwardPbr {
    sets: Vec<SetPipelines>,
    transparent: bool,
    reversed_z: bool,
    /// Group 2: the pass's own inputs and the scene's environment. Rebuilt when the
    /// scene's environment changes (`GpuScene::environment_id`).
    inputs_layout: wgpu::BindGroupLayout,
    inputs: Option<(u64, wgpu::BindGroup)>,
    ao: wgpu::TextureView,
    /// The shadow map this pass samples, as a layer array, and its layer count.
    shadow_map: Option<(Name, u32)>,
    shadow_view: wgpu::TextureView,
    compare_sampler: wgpu::Sampler,
    /// The `Shadows` uniform, written each frame from the cascades the shadow pass
    /// published for the map.
    shadows: wgpu::Buffer,
    /// This frame's back-to-front draw order, for a pass of blended meshes; opaque and
    /// masked meshes draw as stored, the depth test ordering them.
    order: Vec<usize>,
    target: RenderTarget,
}

/// `Shadows` in forward.wgsl: eight matrices, eight split distances, three vec4s.
const SHADOW_UNIFORM_BYTES: u64 = 8 * 64 + 8 * 4 + 3 * 16;

fn slot<'a>(ctx: &CreateContext<'a>, pass: &PlannedPass, name: &str) -> Option<Bound<'a>> {
    let (_, resource) = pass.slots.iter().find(|(s, _)| s == name)?;
    ctx.resource(resource)
}

/// The shadow uniform (`Shadows` in forward.wgsl) for fitted cascades, or with no cascades,
/// which the shader then treats as everywhere lit.
fn shadow_uniform(
    pass: &PlannedPass,
    view: &ViewState,
    cascades: Option<(&Cascades, u32)>,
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
    for i in 0..8 {
        b.mat4(matrices.get(i).copied().unwrap_or(glam::Mat4::IDENTITY));
    }
    let mut padded = [0.0f32; 8];
    padded[..splits.len()].copy_from_slice(splits);
    b.f32s(&padded);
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
        0.0,
        0.0,
    ]);
    debug_assert_eq!(b.0.len() as u64, SHADOW_UNIFORM_BYTES);
    b.0
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("forward shading needs a scene")?;
    let device = &ctx.gpu.device;
    let queue = &ctx.gpu.queue;
    let module = ctx.gpu.modules.scene(device, "scene/forward.wgsl")?;
    let targets = ctx.render_target(pass);
    if targets.color_formats.len() != 1 {
        return Err("forward shading writes exactly one color attachment here".into());
    }
    let transparent = param::flag(pass, "transparent");
    let reversed = reversed_z(scene);
    let (nearer, nearer_or_equal) = if reversed {
        (
            wgpu::CompareFunction::Greater,
            wgpu::CompareFunction::GreaterEqual,
        )
    } else {
        (
            wgpu::CompareFunction::Less,
            wgpu::CompareFunction::LessEqual,
        )
    };
    let (depth_write, depth_compare) = match (targets.depth_read_only, transparent) {
        (_, true) => (false, nearer_or_equal),
        // The prepass laid down exactly these depths: shade only the visible surface.
        (true, false) => (false, wgpu::CompareFunction::Equal),
        (false, false) => (true, nearer),
    };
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
        None => device
            .create_texture(&wgpu::TextureDescriptor {
                label: Some("no shadows"),
                size: wgpu::Extent3d {
                    width: 1,
                    height: 1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Depth32Float,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            })
            .create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                ..Default::default()
            }),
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
    let depth_array = wgpu::BindingType::Texture {
        sample_type: wgpu::TextureSampleType::Depth,
        view_dimension: wgpu::TextureViewDimension::D2Array,
        multisampled: false,
    };
    let comparison = wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison);
    let layout = layout_for(
        device,
        "forward inputs",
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
        ],
    );
    let layouts = [
        Some(&scene.frame_layout),
        Some(&scene.material_layout),
        Some(&layout),
    ];
    let blend = transparent.then_some(wgpu::BlendState::ALPHA_BLENDING);
    let make = |cull: Option<wgpu::Face>| {
        pipeline(
            device,
            &PipelineSpec {
                label: &pass.name,
                module: &module,
                fragment_entry: Some("fs_main"),
                layouts: &layouts,
                color_formats: &targets.color_formats,
                blend,
                depth_format: targets.depth_format,
                depth_write,
                depth_compare,
                cull,
                depth_bias: Default::default(),
                unclipped_depth: false,
            },
        )
    };
    let sets_to_draw: &[DrawSet] = if transparent {
        &[DrawSet::Blended]
    } else {
        &[DrawSet::Opaque, DrawSet::Masked]
    };
    let sets = sets_to_draw
        .iter()
        .map(|&set| SetPipelines {
            set,
            culled: make(Some(wgpu::Face::Back)),
            double_sided: make(None),
        })
        .collect();
    Ok(Box::new(ForwardPbr {
        sets,
        transparent,
        reversed_z: reversed,
        inputs_layout: layout,
        inputs: None,
        ao,
        shadow_map: shadow_input
            .as_ref()
            .map(|(_, r, layers)| (r.clone(), *layers)),
        shadow_view,
        compare_sampler,
        shadows,
        order: Vec::new(),
        target: targets,
    }))
}

/// The draws back to front from the eye by each box's center, into `order` (its memory
/// kept from frame to frame).
fn back_to_front(order: &mut Vec<usize>, scene: &GpuScene, eye: glam::Vec3) {
    order.clear();
    order.extend(0..scene.draws.len());
    let dist = |i: usize| {
        ((scene.draws[i].bounds_min + scene.draws[i].bounds_max) * 0.5 - eye).length_squared()
    };
    order.sort_by(|a, b| dist(*b).total_cmp(&dist(*a)));
}

impl ForwardPbr {
    fn inputs_for(&self, device: &wgpu::Device, scene: &GpuScene) -> wgpu::BindGroup {
        let (environment, irradiance) = match &scene.environment {
            Some(e) => (&e.view, &e.irradiance),
            None => (&scene.black, &scene.black),
        };
        use wgpu::BindingResource::{Sampler, TextureView};
        group_for(
            device,
            "forward inputs",
            &self.inputs_layout,
            [
                TextureView(&self.ao),
                TextureView(&self.shadow_view),
                Sampler(&self.compare_sampler),
                self.shadows.as_entire_binding(),
                TextureView(environment),
                Sampler(&scene.environment_sampler),
                scene.ibl.as_entire_binding(),
                TextureView(irradiance),
            ],
        )
    }
}

impl PassImpl for ForwardPbr {
    fn update(&mut self, pass: &PlannedPass, frame: &mut FrameContext<'_>) -> Result<(), String> {
        let scene = frame.scene()?;
        check_depth_direction(self.reversed_z, frame.view)?;
        if self.inputs.as_ref().map(|(id, _)| *id) != Some(scene.environment_id) {
            let group = self.inputs_for(&frame.gpu.device, scene);
            self.inputs = Some((scene.environment_id, group));
        }
        let cascades = self
            .shadow_map
            .as_ref()
            .and_then(|(map, layers)| Some((frame.derived.cascades(map)?, *layers)));
        frame.gpu.queue.write_buffer(
            &self.shadows,
            0,
            &shadow_uniform(pass, frame.view, cascades),
        );
        if self.transparent {
            back_to_front(&mut self.order, scene, frame.view.position);
        }
        Ok(())
    }

    /// `pcf_radius`, `min_roughness` and `exposure_ev` are written each frame; only
    /// `transparent` chooses the pipelines.
    fn params_changed(&mut self, _: &CreateContext<'_>, pass: &PlannedPass) -> bool {
        param::flag(pass, "transparent") == self.transparent
    }

    fn record<'a>(
        &'a self,
        pass: &'a PlannedPass,
        frame: &RecordContext<'a>,
        out: &mut Commands<'a>,
    ) {
        let (Some((scene, view_group)), Some((_, inputs))) = (scene_and_view(frame), &self.inputs)
        else {
            return;
        };
        out.begin_render(&pass.name, &self.target);
        out.push(Command::BindGroup(0, view_group));
        out.push(Command::BindGroup(2, inputs));
        let frustum = &frame.view.frustum;
        for set in &self.sets {
            if self.transparent {
                draw_set(out, scene, set, frustum, self.order.iter().copied());
            } else {
                draw_set(out, scene, set, frustum, 0..scene.draws.len());
            }
        }
    }
}
