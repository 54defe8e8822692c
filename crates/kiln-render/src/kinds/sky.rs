//! `sky`: the analytic sky lit by the scene's sun, or the scene's HDR environment, drawn
//! behind everything already in the color target.

use super::param;
use super::scene_common::{check_depth_direction, reversed_z, scene_and_view};
use super::triangle::{Stage, triangle_pipeline};
use crate::attachments::RenderTarget;
use crate::bind_groups::{
    FILTERING_SAMPLER, FLOAT_TEXTURE_2D, UNIFORM_BUFFER, group_for, layout_for,
};
use crate::commands::{Command, Commands};
use crate::pass::{CreateContext, FrameContext, PassImpl, RecordContext};
use crate::scene_gpu::GpuScene;
use crate::scene_gpu::bytes::Bytes;
use kiln_graph::plan::PlannedPass;

/// `SkyParams` in sky.wgsl: three vec4s.
const SKY_UNIFORM_BYTES: u64 = 3 * 16;

struct Sky {
    pipeline: wgpu::RenderPipeline,
    reversed_z: bool,
    uniform: wgpu::Buffer,
    layout: wgpu::BindGroupLayout,
    /// Group 1, for the scene environment it was made from (`GpuScene::environment_id`).
    group: Option<(u64, wgpu::BindGroup)>,
    target: RenderTarget,
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("the sky needs a scene")?;
    let device = &ctx.gpu.device;
    let module = ctx.gpu.modules.scene(device, "scene/sky.wgsl")?;
    let targets = ctx.render_target(pass);
    let layout = layout_for(
        device,
        "sky",
        wgpu::ShaderStages::VERTEX_FRAGMENT,
        [UNIFORM_BUFFER, FLOAT_TEXTURE_2D, FILTERING_SAMPLER],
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
    Ok(Box::new(Sky {
        pipeline,
        reversed_z: reversed_z(scene),
        uniform: device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("sky"),
            size: SKY_UNIFORM_BYTES,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        }),
        layout,
        group: None,
        target: targets,
    }))
}

impl Sky {
    fn uniform_bytes(&self, pass: &PlannedPass, scene: &GpuScene) -> Bytes {
        let (intensity, rotation, use_map) = match &scene.environment {
            Some(e) => (e.intensity, e.rotation, 1.0),
            None => (0.0, 0.0, 0.0),
        };
        let mut b = Bytes::default();
        // The atmosphere is the scene's: its turbidity and intensity come from `Sky(..)`
        // in the scene file. The graph chooses only how the sun's disk is drawn.
        b.f32s(&[
            scene.sky.turbidity,
            param::number(pass, "sun_disk_scale"),
            use_map,
            intensity,
        ]);
        let g = scene.sky.ground_albedo;
        b.f32s(&[g.x, g.y, g.z, rotation]);
        b.f32s(&[
            if self.reversed_z { 0.0 } else { 1.0 },
            scene.sky.intensity,
            0.0,
            0.0,
        ]);
        debug_assert_eq!(b.0.len() as u64, SKY_UNIFORM_BYTES);
        b
    }
}

impl PassImpl for Sky {
    /// Follow the scene's environment: the uniform and the group change only when it does.
    fn update(&mut self, pass: &PlannedPass, frame: &mut FrameContext<'_>) -> Result<(), String> {
        let scene = frame.scene()?;
        check_depth_direction(self.reversed_z, frame.view)?;
        if self.group.as_ref().map(|(id, _)| *id) == Some(scene.environment_id) {
            return Ok(());
        }
        frame
            .gpu
            .queue
            .write_buffer(&self.uniform, 0, &self.uniform_bytes(pass, scene).0);
        let env_view = match &scene.environment {
            Some(e) => &e.view,
            None => &scene.black,
        };
        let group = group_for(
            &frame.gpu.device,
            "sky",
            &self.layout,
            [
                self.uniform.as_entire_binding(),
                wgpu::BindingResource::TextureView(env_view),
                wgpu::BindingResource::Sampler(&scene.environment_sampler),
            ],
        );
        self.group = Some((scene.environment_id, group));
        Ok(())
    }

    /// `sun_disk_scale` is in the uniform: write it again next frame.
    fn params_changed(&mut self, _: &CreateContext<'_>, _: &PlannedPass) -> bool {
        self.group = None;
        true
    }

    fn record<'a>(
        &'a self,
        pass: &'a PlannedPass,
        frame: &RecordContext<'a>,
        out: &mut Commands<'a>,
    ) {
        let (Some((_, view_group)), Some((_, group))) = (scene_and_view(frame), &self.group) else {
            return;
        };
        out.begin_render(&pass.name, &self.target);
        out.push(Command::RenderPipeline(&self.pipeline));
        out.push(Command::BindGroup(0, view_group));
        out.push(Command::BindGroup(1, group));
        out.push(Command::Draw {
            vertices: 0..3,
            instances: 0..1,
        });
    }
}
