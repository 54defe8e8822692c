//! `forward_pbr`: shades the scene's opaque and masked meshes (or, with `transparent`, its
//! blended ones, back to front) with the lights, the optional AO input, the sun shadows and
//! the environment map's image-based lighting.
//! After a depth prepass it tests depth for equality, so each pixel is shaded once.

use super::scene_common::{DrawSet, PipelineSpec, SetPipelines, draw_set, pipeline, reversed_z};
use crate::attachments::RenderTarget;
use crate::bind_groups::{FILTERING_SAMPLER, FLOAT_TEXTURE_2D, UNIFORM_BUFFER, layout_and_group};
use crate::commands::{Command, Commands};
use crate::frustum::Frustum;
use crate::pass::{CreateContext, PassImpl};
use crate::resources::Bound;
use crate::scene_gpu::bytes::Bytes;
use crate::scene_gpu::{GpuScene, textures};
use kiln_graph::plan::PlannedPass;
use std::sync::Arc;
use wgpu::util::DeviceExt;

struct ForwardPbr {
    scene: Arc<GpuScene>,
    sets: Vec<SetPipelines>,
    inputs: wgpu::BindGroup,
    frustum: Frustum,
    /// Draw order, fixed for the plan's view: back to front for blended meshes.
    order: Vec<usize>,
    target: RenderTarget,
}

fn slot<'a>(ctx: &CreateContext<'a>, pass: &PlannedPass, name: &str) -> Option<Bound<'a>> {
    let (_, resource) = pass.slots.iter().find(|(s, _)| s == name)?;
    ctx.resource(resource)
}

/// The shadow uniform (`Shadows` in forward.wgsl) for fitted cascades, or with no cascades,
/// which the shader then treats as everywhere lit.
fn shadow_uniform(
    pass: &PlannedPass,
    scene: &GpuScene,
    cascades: Option<(&crate::cascades::Cascades, u32)>,
) -> Vec<u8> {
    let (matrices, splits, texel): (&[glam::Mat4], &[f32], f32) = match cascades {
        Some((c, layers)) => {
            let count = c.light_from_world.len().min(layers as usize).min(8);
            (
                &c.light_from_world[..count],
                &c.splits[..count],
                c.texel_size[0],
            )
        }
        None => (&[], &[], 0.0),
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
        pass.number("pcf_radius").unwrap_or(1.5),
        1.5,
    ]);
    b.f32s(&[
        scene.camera_forward.x,
        scene.camera_forward.y,
        scene.camera_forward.z,
        0.0,
    ]);
    b.f32s(&[
        pass.number("min_roughness").unwrap_or(0.045),
        pass.number("exposure_ev").unwrap_or(0.0).exp2(),
        0.0,
        0.0,
    ]);
    b.0
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("forward shading needs a scene")?.clone();
    let device = &ctx.gpu.device;
    let queue = &ctx.gpu.queue;
    let module = crate::scene_shaders::scene_module(device, "scene/forward.wgsl")?;
    let targets = ctx.render_target(pass);
    if targets.color_formats.len() != 1 {
        return Err("forward shading writes exactly one color attachment here".into());
    }
    let transparent = pass.flag("transparent").unwrap_or(false);
    let reversed = reversed_z(&scene);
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
    // Sun shadows: the cascades of the shadow pass that wrote the bound map, fitted the same
    // way that pass fitted them.
    let shadow_input = pass
        .slots
        .iter()
        .find(|(s, _)| s == "shadows")
        .and_then(|(_, r)| {
            let Bound::Texture { texture, .. } = ctx.resource(r)? else {
                return None;
            };
            let writer = super::shadow_cascades::writer(ctx.plan, r)?;
            let settings = super::shadow_cascades::settings(writer, texture.width());
            let cascades = crate::cascades::fit(
                &scene,
                &settings,
                ctx.plan.width as f32 / ctx.plan.height.max(1) as f32,
            )?;
            let view = texture.create_view(&wgpu::TextureViewDescriptor {
                dimension: Some(wgpu::TextureViewDimension::D2Array),
                ..Default::default()
            });
            Some((view, cascades, texture.depth_or_array_layers()))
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
    let contents = shadow_uniform(
        pass,
        &scene,
        shadow_input.as_ref().map(|(_, c, layers)| (c, *layers)),
    );
    let shadows = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("shadows"),
        contents: &contents,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let (environment, irradiance) = match &scene.environment {
        Some(e) => (&e.view, &e.irradiance),
        None => (&scene.black, &scene.black),
    };
    let depth_array = wgpu::BindingType::Texture {
        sample_type: wgpu::TextureSampleType::Depth,
        view_dimension: wgpu::TextureViewDimension::D2Array,
        multisampled: false,
    };
    let comparison = wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison);
    use wgpu::BindingResource::{Sampler, TextureView};
    let (layout, inputs) = layout_and_group(
        device,
        "forward inputs",
        wgpu::ShaderStages::FRAGMENT,
        [
            (FLOAT_TEXTURE_2D, TextureView(&ao)),
            (depth_array, TextureView(&shadow_view)),
            (comparison, Sampler(&compare_sampler)),
            (UNIFORM_BUFFER, shadows.as_entire_binding()),
            (FLOAT_TEXTURE_2D, TextureView(environment)),
            (FILTERING_SAMPLER, Sampler(&scene.environment_sampler)),
            (UNIFORM_BUFFER, scene.ibl.as_entire_binding()),
            (FLOAT_TEXTURE_2D, TextureView(irradiance)),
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
    let frustum = Frustum::from_clip(
        scene.clip_from_world(ctx.plan.width, ctx.plan.height),
        reversed,
    );
    let order = draw_order(&scene, transparent);
    Ok(Box::new(ForwardPbr {
        scene,
        sets,
        inputs,
        frustum,
        order,
        target: targets,
    }))
}

/// The order to draw in: as stored, or back to front by each box's center for blended
/// meshes. The view is fixed for a plan, so this is computed once.
fn draw_order(scene: &GpuScene, back_to_front: bool) -> Vec<usize> {
    let mut order: Vec<usize> = (0..scene.draws.len()).collect();
    if back_to_front {
        let eye = scene.camera_position;
        let dist = |i: usize| {
            ((scene.draws[i].bounds_min + scene.draws[i].bounds_max) * 0.5 - eye).length_squared()
        };
        order.sort_by(|a, b| dist(*b).total_cmp(&dist(*a)));
    }
    order
}

impl PassImpl for ForwardPbr {
    fn record<'a>(&'a self, pass: &'a PlannedPass, out: &mut Commands<'a>) {
        out.begin_render(&pass.name, &self.target);
        out.push(Command::BindGroup(0, &self.scene.frame));
        out.push(Command::BindGroup(2, &self.inputs));
        for set in &self.sets {
            draw_set(
                out,
                &self.scene,
                set,
                &self.frustum,
                self.order.iter().copied(),
            );
        }
    }
}
