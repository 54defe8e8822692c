//! `forward_pbr`: shades the scene's opaque and masked meshes (or, with `transparent`, its
//! blended ones, back to front) with the lights, the optional AO input, the sun shadows and
//! the environment map's image-based lighting.
//! After a depth prepass it tests depth for equality, so each pixel is shaded once.

use super::scene_common::{DrawSet, PipelineSpec, SetPipelines, draw_set, pipeline, reversed_z};
use crate::attachments::RenderTarget;
use crate::binding_types::{FILTERING_SAMPLER, FLOAT_TEXTURE_2D, UNIFORM_BUFFER};
use crate::commands::{Command, Commands};
use crate::frustum::Frustum;
use crate::pass::{CreateContext, PassImpl};
use crate::resources::Bound;
use crate::scene_gpu::bytes::Bytes;
use crate::scene_gpu::{GpuScene, textures};
use kiln_graph::compile::validate::ParamValue;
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

fn param(pass: &PlannedPass, name: &str) -> Option<ParamValue> {
    pass.params
        .iter()
        .find(|(n, _)| n == name)
        .map(|(_, v)| v.clone())
}

fn f32_param(pass: &PlannedPass, name: &str, default: f32) -> f32 {
    match param(pass, name) {
        Some(ParamValue::F32(x)) => x,
        _ => default,
    }
}

fn slot<'a>(ctx: &CreateContext<'a>, pass: &PlannedPass, name: &str) -> Option<Bound<'a>> {
    let (_, resource) = pass.slots.iter().find(|(s, _)| s == name)?;
    ctx.resource(resource)
}

fn inputs_layout(device: &wgpu::Device) -> wgpu::BindGroupLayout {
    let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty,
        count: None,
    };
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("forward inputs"),
        entries: &[
            entry(0, FLOAT_TEXTURE_2D),
            entry(
                1,
                wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Depth,
                    view_dimension: wgpu::TextureViewDimension::D2Array,
                    multisampled: false,
                },
            ),
            entry(
                2,
                wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
            ),
            entry(3, UNIFORM_BUFFER),
            entry(4, FLOAT_TEXTURE_2D),
            entry(5, FILTERING_SAMPLER),
            entry(6, UNIFORM_BUFFER),
            entry(7, FLOAT_TEXTURE_2D),
        ],
    })
}

/// The image-based-lighting uniform (`Ibl` in forward.wgsl); all zero without a map.
fn ibl_uniform(scene: &GpuScene) -> Vec<u8> {
    let mut b = Bytes::default();
    match &scene.environment {
        Some(e) => b.f32s(&[
            1.0,
            e.intensity,
            e.rotation,
            e.mip_levels.saturating_sub(1) as f32,
        ]),
        None => b.f32s(&[0.0; 4]),
    };
    b.0
}

/// The shadow uniform with no cascades: the shader then treats every point as lit.
fn no_shadows(pass: &PlannedPass, scene: &GpuScene) -> Vec<u8> {
    let mut b = Bytes::default();
    for _ in 0..8 {
        b.mat4(glam::Mat4::IDENTITY);
    }
    b.f32s(&[0.0; 8]);
    b.f32s(&[0.0, 0.0, f32_param(pass, "pcf_radius", 1.5), 1.0]);
    b.f32s(&[
        scene.camera_forward.x,
        scene.camera_forward.y,
        scene.camera_forward.z,
        0.0,
    ]);
    b.f32s(&[f32_param(pass, "min_roughness", 0.045), 0.0, 0.0, 0.0]);
    b.0
}

/// The shadow uniform for fitted cascades.
fn shadow_uniform(
    pass: &PlannedPass,
    scene: &GpuScene,
    c: &crate::cascades::Cascades,
    layers: u32,
) -> Vec<u8> {
    let count = c.light_from_world.len().min(layers as usize).min(8);
    let mut b = Bytes::default();
    for i in 0..8 {
        b.mat4(
            c.light_from_world
                .get(i)
                .copied()
                .unwrap_or(glam::Mat4::IDENTITY),
        );
    }
    let mut splits = [0.0f32; 8];
    splits[..count].copy_from_slice(&c.splits[..count]);
    b.f32s(&splits);
    // The normal offset is measured in the first cascade's texels; the shader scales it.
    b.f32s(&[
        count as f32,
        c.texel_size[0],
        f32_param(pass, "pcf_radius", 1.5),
        1.5,
    ]);
    b.f32s(&[
        scene.camera_forward.x,
        scene.camera_forward.y,
        scene.camera_forward.z,
        0.0,
    ]);
    b.f32s(&[f32_param(pass, "min_roughness", 0.045), 0.0, 0.0, 0.0]);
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
    let transparent = param(pass, "transparent") == Some(ParamValue::Bool(true));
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
    let contents = match &shadow_input {
        Some((_, cascades, layers)) => shadow_uniform(pass, &scene, cascades, *layers),
        None => no_shadows(pass, &scene),
    };
    let shadows = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("shadows"),
        contents: &contents,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let (environment, irradiance) = match &scene.environment {
        Some(e) => (e.view.clone(), e.irradiance.clone()),
        None => {
            let black = textures::solid(
                device,
                queue,
                "no environment",
                wgpu::TextureFormat::Rgba8Unorm,
                &[0, 0, 0, 255],
            );
            (black.clone(), black)
        }
    };
    let environment_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("environment"),
        address_mode_u: wgpu::AddressMode::Repeat,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        mipmap_filter: wgpu::MipmapFilterMode::Linear,
        ..Default::default()
    });
    let ibl = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("ibl"),
        contents: &ibl_uniform(&scene),
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let layout = inputs_layout(device);
    let inputs = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("forward inputs"),
        layout: &layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: wgpu::BindingResource::TextureView(&ao),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&shadow_view),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(&compare_sampler),
            },
            wgpu::BindGroupEntry {
                binding: 3,
                resource: shadows.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 4,
                resource: wgpu::BindingResource::TextureView(&environment),
            },
            wgpu::BindGroupEntry {
                binding: 5,
                resource: wgpu::BindingResource::Sampler(&environment_sampler),
            },
            wgpu::BindGroupEntry {
                binding: 6,
                resource: ibl.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 7,
                resource: wgpu::BindingResource::TextureView(&irradiance),
            },
        ],
    });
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
        out.push(Command::BeginRender {
            label: &pass.name,
            target: &self.target,
            stamps: Default::default(),
        });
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
