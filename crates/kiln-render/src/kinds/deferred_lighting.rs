//! `deferred_lighting`: one fullscreen pass that lights the G-buffer (`scene/gbuffer.wgsl`)
//! with the scene's sun, shadows, local lights and environment, by the lighting code
//! forward shading uses (`scene/lighting.wgsl`). It reads the G-buffer and the depth from
//! the `albedo`, `normal`, `material` and `depth` slots, and the optional `ao` and `shadows`
//! slots as forward shading does. Its light is added onto its one color attachment, the HDR
//! target that already holds the G-buffer's emission; pixels no surface covered (depth at
//! the far plane) are left for the sky pass.

use super::scene_common::{check_depth_direction, reversed_z, scene_and_view};
use super::shading_inputs::{ShadingInputs, slot};
use super::triangle::{Stage, blended_triangle_pipeline};
use crate::attachments::RenderTarget;
use crate::bind_groups::{FLOAT_TEXTURE_2D, UNIFORM_BUFFER, layout_and_group};
use crate::commands::{Command, Commands};
use crate::pass::{CreateContext, FrameContext, PassImpl, RecordContext};
use crate::resources::Bound;
use crate::scene_gpu::bytes::Bytes;
use kiln_graph::plan::PlannedPass;
use wgpu::util::DeviceExt;

struct DeferredLighting {
    pipeline: wgpu::RenderPipeline,
    reversed_z: bool,
    /// Group 1: the G-buffer, the depth and where the far plane lies.
    gbuffer: wgpu::BindGroup,
    /// Group 2: the AO, the sun's shadows and the scene's environment.
    inputs: ShadingInputs,
    target: RenderTarget,
}

/// Light adds onto the emission already in the target; its alpha is kept.
const ADD_LIGHT: wgpu::BlendState = wgpu::BlendState {
    color: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
    alpha: wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::Zero,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    },
};

fn texture_slot(
    ctx: &CreateContext<'_>,
    pass: &PlannedPass,
    name: &str,
) -> Result<wgpu::TextureView, String> {
    match slot(ctx, pass, name) {
        Some(Bound::Texture { view, .. }) => Ok(view.clone()),
        _ => Err(format!(
            "deferred lighting reads the G-buffer's `{name}` from a texture bound to that slot"
        )),
    }
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("deferred lighting needs a scene")?;
    let device = &ctx.gpu.device;
    let module = ctx
        .gpu
        .modules
        .scene(device, "scene/deferred_lighting.wgsl")?;
    let targets = ctx.render_target(pass);
    if targets.color_formats.len() != 1 {
        return Err("deferred lighting writes exactly one color attachment".into());
    }
    let albedo = texture_slot(ctx, pass, "albedo")?;
    let normal = texture_slot(ctx, pass, "normal")?;
    let material = texture_slot(ctx, pass, "material")?;
    let depth = texture_slot(ctx, pass, "depth")?;
    let reversed = reversed_z(scene);
    let mut far = Bytes::default();
    far.f32s(&[if reversed { 0.0 } else { 1.0 }, 0.0, 0.0, 0.0]);
    let far = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("deferred far plane"),
        contents: &far.0,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    let depth_texture = wgpu::BindingType::Texture {
        sample_type: wgpu::TextureSampleType::Depth,
        view_dimension: wgpu::TextureViewDimension::D2,
        multisampled: false,
    };
    use wgpu::BindingResource::TextureView;
    let (gbuffer_layout, gbuffer) = layout_and_group(
        device,
        "g-buffer",
        wgpu::ShaderStages::FRAGMENT,
        [
            (FLOAT_TEXTURE_2D, TextureView(&albedo)),
            (FLOAT_TEXTURE_2D, TextureView(&normal)),
            (FLOAT_TEXTURE_2D, TextureView(&material)),
            (depth_texture, TextureView(&depth)),
            (UNIFORM_BUFFER, far.as_entire_binding()),
        ],
    );
    let inputs = ShadingInputs::new(ctx, pass);
    let pipeline = blended_triangle_pipeline(
        device,
        &pass.name,
        &[
            Some(&scene.frame_layout),
            Some(&gbuffer_layout),
            Some(&inputs.layout),
        ],
        Stage {
            module: &module,
            entry: "vs_main",
        },
        Stage {
            module: &module,
            entry: "fs_main",
        },
        &targets.color_formats,
        None,
        Some(ADD_LIGHT),
    );
    Ok(Box::new(DeferredLighting {
        pipeline,
        reversed_z: reversed,
        gbuffer,
        inputs,
        target: targets,
    }))
}

impl PassImpl for DeferredLighting {
    fn update(&mut self, pass: &PlannedPass, frame: &mut FrameContext<'_>) -> Result<(), String> {
        let scene = frame.scene()?;
        check_depth_direction(self.reversed_z, frame.view)?;
        self.inputs.update(pass, frame, scene);
        Ok(())
    }

    /// `pcf_radius`, `min_roughness` and `exposure_ev` are written each frame.
    fn params_changed(&mut self, _: &CreateContext<'_>, _: &PlannedPass) -> bool {
        true
    }

    fn record<'a>(
        &'a self,
        pass: &'a PlannedPass,
        frame: &RecordContext<'a>,
        out: &mut Commands<'a>,
    ) {
        let (Some((_, view_group)), Some(inputs)) = (scene_and_view(frame), self.inputs.group())
        else {
            return;
        };
        out.begin_render(&pass.name, &self.target);
        out.push(Command::RenderPipeline(&self.pipeline));
        out.push(Command::BindGroup(0, view_group));
        out.push(Command::BindGroup(1, &self.gbuffer));
        out.push(Command::BindGroup(2, inputs));
        out.push(Command::Draw {
            vertices: 0..3,
            instances: 0..1,
        });
    }
}
