//! `shadow_cascades`: the sun's depth from each cascade's view into one layer of a depth
//! array, with slope-scaled bias (clamped) from the rasterizer and unclipped depth where the
//! adapter allows, so casters in front of a cascade's near plane still cast.

use super::scene_common::{DepthOnly, SetPipelines, depth_only_sets, draw_set};
use crate::attachments::RenderTarget;
use crate::cascades::{CascadeSettings, fit};
use crate::commands::{Command, Commands};
use crate::frustum::Frustum;
use crate::pass::{CreateContext, PassImpl};
use crate::resources::Bound;
use crate::scene_gpu::GpuScene;
use kiln_graph::desc::{Access, LoadOp};
use kiln_graph::plan::{Plan, PlannedPass};
use std::sync::Arc;

struct ShadowCascades {
    scene: Arc<GpuScene>,
    sets: Vec<SetPipelines>,
    /// Per cascade: its frame bind group, its layer as a target and its frustum.
    cascades: Vec<(wgpu::BindGroup, RenderTarget, Frustum)>,
}

/// The cascade settings of a shadow pass, as both it and the passes sampling its output use.
pub fn settings(pass: &PlannedPass, resolution: u32) -> CascadeSettings {
    CascadeSettings {
        count: pass.number("cascades").unwrap_or(4.0) as u32,
        split_lambda: pass.number("split_lambda").unwrap_or(0.75),
        max_distance: pass.number("max_distance").unwrap_or(150.0),
        resolution,
        stabilize: pass.flag("stabilize").unwrap_or(true),
    }
}

/// The shadow pass that writes `resource`.
pub fn writer<'p>(plan: &'p Plan, resource: &str) -> Option<&'p PlannedPass> {
    plan.passes.iter().find(|p| {
        p.kind == "shadow_cascades"
            && p.accesses
                .iter()
                .any(|a| &*a.resource == resource && a.access.writes())
    })
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("shadows need a scene")?.clone();
    let device = &ctx.gpu.device;
    let target = pass
        .accesses
        .iter()
        .find(|a| matches!(a.access, Access::Depth(_)))
        .ok_or("shadow cascades write a depth array")?;
    let clear = match target.access {
        Access::Depth(LoadOp::Clear(c)) => c[0] as f32,
        _ => 1.0,
    };
    let Some(Bound::Texture { texture, .. }) = ctx.resource(&target.resource) else {
        return Err("the shadow target is not a texture".into());
    };
    let s = settings(pass, texture.width());
    let aspect = ctx.plan.width as f32 / ctx.plan.height.max(1) as f32;
    let fitted = fit(&scene, &s, aspect);
    let module = crate::scene_shaders::scene_module(device, "scene/prepass.wgsl")?;
    let bias = wgpu::DepthBiasState {
        constant: pass.number("depth_bias").unwrap_or(1.0).round() as i32,
        slope_scale: pass.number("slope_bias").unwrap_or(2.0),
        clamp: pass.number("bias_clamp").unwrap_or(0.01),
    };
    let sets = depth_only_sets(
        device,
        &scene,
        &module,
        &DepthOnly {
            label: &pass.name,
            depth_format: texture.format(),
            compare: wgpu::CompareFunction::Less,
            // Both faces cast: closed meshes and open ones alike.
            cull_back: false,
            bias,
            unclipped: device
                .features()
                .contains(wgpu::Features::DEPTH_CLIP_CONTROL),
        },
    );
    let layers = texture.depth_or_array_layers();
    let cascades = match fitted {
        Some(c) => c
            .light_from_world
            .iter()
            .take(layers as usize)
            .enumerate()
            .map(|(i, m)| {
                let view = texture.create_view(&wgpu::TextureViewDescriptor {
                    label: Some("cascade layer"),
                    dimension: Some(wgpu::TextureViewDimension::D2),
                    base_array_layer: i as u32,
                    array_layer_count: Some(1),
                    ..Default::default()
                });
                (
                    scene.frame_for(device, *m),
                    RenderTarget::depth_only(view, texture.format(), clear),
                    Frustum::from_clip(*m, false),
                )
            })
            .collect(),
        None => Vec::new(),
    };
    Ok(Box::new(ShadowCascades {
        scene,
        sets,
        cascades,
    }))
}

impl PassImpl for ShadowCascades {
    fn record<'a>(&'a self, pass: &'a PlannedPass, out: &mut Commands<'a>) {
        for (frame, target, frustum) in &self.cascades {
            out.begin_render(&pass.name, target);
            out.push(Command::BindGroup(0, frame));
            for set in &self.sets {
                draw_set(out, &self.scene, set, frustum, 0..self.scene.draws.len());
            }
        }
    }
}
