//! `sky`: the analytic sky lit by the scene's sun, or the scene's HDR environment, drawn
//! behind everything already in the color target.

use super::scene_common::reversed_z;
use super::triangle::{ScreenTriangle, Stage, triangle_pipeline};
use crate::bind_groups::{FILTERING_SAMPLER, FLOAT_TEXTURE_2D, UNIFORM_BUFFER, layout_and_group};
use crate::pass::{CreateContext, PassImpl};
use crate::scene_gpu::bytes::Bytes;
use kiln_graph::plan::PlannedPass;
use wgpu::util::DeviceExt;

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("the sky needs a scene")?.clone();
    let device = &ctx.gpu.device;
    let module = crate::scene_shaders::scene_module(device, "scene/sky.wgsl")?;
    let targets = ctx.render_target(pass);
    let reversed = reversed_z(&scene);
    let (env_view, intensity, rotation, use_map) = match &scene.environment {
        Some(e) => (&e.view, e.intensity, e.rotation, 1.0),
        None => (&scene.black, 0.0, 0.0, 0.0),
    };
    let mut b = Bytes::default();
    let turbidity = pass.number("turbidity").unwrap_or(scene.sky.turbidity);
    b.f32s(&[
        turbidity,
        pass.number("sun_disk_scale").unwrap_or(1.0),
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
    let (layout, group) = layout_and_group(
        device,
        "sky",
        wgpu::ShaderStages::VERTEX_FRAGMENT,
        [
            (UNIFORM_BUFFER, uniform.as_entire_binding()),
            (
                FLOAT_TEXTURE_2D,
                wgpu::BindingResource::TextureView(env_view),
            ),
            (
                FILTERING_SAMPLER,
                wgpu::BindingResource::Sampler(&scene.environment_sampler),
            ),
        ],
    );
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
    Ok(Box::new(ScreenTriangle {
        pipeline,
        groups: vec![(0, scene.frame.clone()), (1, group)],
        target: targets,
    }))
}
