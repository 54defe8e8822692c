//! `depth_prepass`: opaque and masked meshes into depth, front to back order being left to
//! the depth test. Masked materials run a fragment shader that discards below the cutoff.

use super::scene_common::{DepthOnly, SetPipelines, depth_only_sets, draw_set, reversed_z};
use crate::attachments::RenderTarget;
use crate::commands::{Command, Commands};
use crate::frustum::Frustum;
use crate::pass::{CreateContext, PassImpl};
use crate::scene_gpu::GpuScene;
use kiln_graph::plan::PlannedPass;
use std::sync::Arc;

struct DepthPrepass {
    scene: Arc<GpuScene>,
    sets: Vec<SetPipelines>,
    frustum: Frustum,
    target: RenderTarget,
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("a depth prepass needs a scene")?.clone();
    let device = &ctx.gpu.device;
    let module = crate::scene_shaders::scene_module(device, "scene/prepass.wgsl")?;
    let targets = ctx.render_target(pass);
    let depth_format = targets
        .depth_format
        .ok_or("a depth prepass writes a depth attachment")?;
    let reversed = reversed_z(&scene);
    let compare = if reversed {
        wgpu::CompareFunction::Greater
    } else {
        wgpu::CompareFunction::Less
    };
    if !targets.color_formats.is_empty() {
        return Err("this depth prepass writes depth only; drop the color attachment".into());
    }
    let sets = depth_only_sets(
        device,
        &scene,
        &module,
        &DepthOnly {
            label: &pass.name,
            depth_format,
            compare,
            cull_back: true,
            bias: Default::default(),
            unclipped: false,
        },
    );
    let frustum = Frustum::from_clip(
        scene.clip_from_world(ctx.plan.width, ctx.plan.height),
        reversed,
    );
    Ok(Box::new(DepthPrepass {
        scene,
        sets,
        frustum,
        target: targets,
    }))
}

impl PassImpl for DepthPrepass {
    fn record<'a>(&'a self, pass: &'a PlannedPass, out: &mut Commands<'a>) {
        out.begin_render(&pass.name, &self.target);
        out.push(Command::BindGroup(0, &self.scene.frame));
        for set in &self.sets {
            draw_set(
                out,
                &self.scene,
                set,
                &self.frustum,
                0..self.scene.draws.len(),
            );
        }
    }
}
