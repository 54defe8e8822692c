//! `sky`: the analytic sky lit by the scene's sun, or the scene's HDR environment, drawn
//! behind everything already in the color target.

use super::scene_common::reversed_z;
use super::triangle::{Stage, triangle_pipeline};
use crate::attachments::RenderTarget;
use crate::binding_types::{FILTERING_SAMPLER, FLOAT_TEXTURE_2D, UNIFORM_BUFFER};
use crate::commands::{Command, Commands};
use crate::pass::{CreateContext, PassImpl};
use crate::scene_gpu::bytes::Bytes;
use crate::scene_gpu::{GpuScene, textures};
use kiln_graph::compile::validate::ParamValue;
use kiln_graph::plan::PlannedPass;
use std::sync::Arc;
use wgpu::util::DeviceExt;

struct Sky {
    scene: Arc<GpuScene>,
    pipeline: wgpu::RenderPipeline,
    group: wgpu::BindGroup,
    target: RenderTarget,
}

fn f32_param(pass: &PlannedPass, name: &str, default: f32) -> f32 {
    match pass.params.iter().find(|(n, _)| n == name) {
        Some((_, ParamValue::F32(x))) => *x,
        _ => default,
    }
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("the sky needs a scene")?.clone();
    let device = &ctx.gpu.device;
    let queue = &ctx.gpu.queue;
    let module = crate::scene_shaders::scene_module(device, "scene/sky.wgsl")?;
    let targets = ctx.render_target(pass);
    let reversed = reversed_z(&scene);
    let black = textures::solid(
        device,
        queue,
        "no environment",
        wgpu::TextureFormat::Rgba8Unorm,
        &[0, 0, 0, 255],
    );
    let (env_view, intensity, rotation, use_map) = match &scene.environment {
        Some(e) => (e.view.clone(), e.intensity, e.rotation, 1.0),
        None => (black, 0.0, 0.0, 0.0),
    };
    let mut b = Bytes::default();
    let turbidity = f32_param(pass, "turbidity", scene.sky.turbidity);
    b.f32s(&[
        turbidity,
        f32_param(pass, "sun_disk_scale", 1.0),
        use_map,
        intensity,
    ]);
    let g = scene.sky.ground_albedo;
    b.f32s(&[g.x, g.y, g.z, rotation]);
    b.f32s(&[if reversed { 0.0 } else { 1.0 }, 0.0, 0.0, 0.0]);
    let uniform = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("sky"),
        contents: &b.0,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
        label: Some("environment"),
        address_mode_u: wgpu::AddressMode::Repeat,
        mag_filter: wgpu::FilterMode::Linear,
        min_filter: wgpu::FilterMode::Linear,
        ..Default::default()
    });
    let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
        ty,
        count: None,
    };
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("sky"),
        entries: &[
            entry(0, UNIFORM_BUFFER),
            entry(1, FLOAT_TEXTURE_2D),
            entry(2, FILTERING_SAMPLER),
        ],
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("sky"),
        layout: &layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: uniform.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: wgpu::BindingResource::TextureView(&env_view),
            },
            wgpu::BindGroupEntry {
                binding: 2,
                resource: wgpu::BindingResource::Sampler(&sampler),
            },
        ],
    });
    // Only where nothing was drawn: the depth buffer still holds the far plane.
    let depth = targets.depth_format.map(|format| wgpu::DepthStencilState {
        format,
        depth_write_enabled: Some(false),
        depth_compare: Some(wgpu::CompareFunction::Equal),
        stencil: Default::default(),
        bias: Default::default(),
    });
    let pipeline = triangle_pipeline(
        device,
        &pass.name,
        &[Some(&scene.frame_layout), Some(&layout)],
        Stage {
            module: &module,
            entry: "vs_main",
        },
        Stage {
            module: &module,
            entry: "fs_main",
        },
        &targets.color_formats,
        depth,
    );
    Ok(Box::new(Sky {
        scene,
        pipeline,
        group,
        target: targets,
    }))
}

impl PassImpl for Sky {
    fn record<'a>(&'a self, pass: &'a PlannedPass, out: &mut Commands<'a>) {
        out.push(Command::BeginRender {
            label: &pass.name,
            target: &self.target,
            stamps: Default::default(),
        });
        out.push(Command::RenderPipeline(&self.pipeline));
        out.push(Command::BindGroup(0, &self.scene.frame));
        out.push(Command::BindGroup(1, &self.group));
        out.push(Command::Draw {
            vertices: 0..3,
            instances: 0..1,
        });
    }
}
