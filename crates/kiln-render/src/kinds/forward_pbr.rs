//! `forward_pbr`: shades the scene's opaque and masked meshes (or, with `transparent`, its
//! blended ones, back to front) with the lights, the optional AO input, the sun shadows and
//! the environment map's image-based lighting.
//! After a depth prepass it tests depth for equality, so each pixel is shaded once.

use super::param;
use super::scene_common::{
    DrawSet, PipelineSpec, SetPipelines, check_depth_direction, draw_set, pipeline, reversed_z,
    scene_and_view,
};
use super::shading_inputs::ShadingInputs;
use crate::attachments::RenderTarget;
use crate::commands::{Command, Commands};
use crate::pass::{CreateContext, FrameContext, PassImpl, RecordContext};
use crate::scene_gpu::GpuScene;
use kiln_graph::plan::PlannedPass;

struct ForwardPbr {
    sets: Vec<SetPipelines>,
    transparent: bool,
    reversed_z: bool,
    /// Group 2: the AO, the sun's shadows and the scene's environment.
    inputs: ShadingInputs,
    /// This frame's back-to-front draw order, for a pass of blended meshes; opaque and
    /// masked meshes draw as stored, the depth test ordering them.
    order: Vec<usize>,
    target: RenderTarget,
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("forward shading needs a scene")?;
    let device = &ctx.gpu.device;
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
    let inputs = ShadingInputs::new(ctx, pass);
    let layouts = [
        Some(&scene.frame_layout),
        Some(&scene.material_layout),
        Some(&inputs.layout),
    ];
    // scene/forward.wgsl premultiplies blended materials' color by their coverage, and
    // their alpha is what they hide of the background (less than the coverage where light
    // is transmitted).
    let blend = transparent.then_some(wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING);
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
        inputs,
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

impl PassImpl for ForwardPbr {
    fn update(&mut self, pass: &PlannedPass, frame: &mut FrameContext<'_>) -> Result<(), String> {
        let scene = frame.scene()?;
        check_depth_direction(self.reversed_z, frame.view)?;
        self.inputs.update(pass, frame, scene);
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
        let (Some((scene, view_group)), Some(inputs)) =
            (scene_and_view(frame), self.inputs.group())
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
