//! `shadow_cascades`: the sun's depth from each cascade's view into one layer of a depth
//! array, with slope-scaled bias (clamped) from the rasterizer and unclipped depth where the
//! adapter allows, so casters in front of a cascade's near plane still cast.

use super::param;
use super::scene_common::{DepthOnly, SetPipelines, depth_only_sets, draw_set};
use crate::attachments::RenderTarget;
use crate::cascades::{CascadeSettings, fit};
use crate::commands::{Command, Commands};
use crate::frustum::Frustum;
use crate::pass::{CreateContext, FrameContext, PassImpl, RecordContext};
use crate::resources::Bound;
use crate::scene_gpu::transform_uniform;
use crate::view_slot::ViewSlot;
use kiln_graph::desc::{Access, LoadOp};
use kiln_graph::plan::{Name, PlannedPass};

struct ShadowCascades {
    sets: Vec<SetPipelines>,
    settings: CascadeSettings,
    /// The map this pass writes: the fitted cascades are published under its name.
    map: Name,
    /// Per layer of the map: its view (one per cascade) and its layer as a target.
    layers: Vec<(ViewSlot, RenderTarget)>,
    /// This frame's frustum per cascade; fewer than `layers` when the scene has no sun.
    frustums: Vec<Frustum>,
}

/// The cascade settings of a shadow pass.
pub fn settings(pass: &PlannedPass, resolution: u32) -> CascadeSettings {
    CascadeSettings {
        count: param::number(pass, "cascades") as u32,
        split_lambda: param::number(pass, "split_lambda"),
        max_distance: param::number(pass, "max_distance"),
        resolution,
        stabilize: param::flag(pass, "stabilize"),
        normal_bias: param::number(pass, "normal_bias"),
    }
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    let scene = ctx.scene.ok_or("shadows need a scene")?;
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
    let settings = settings(pass, texture.width());
    let module = ctx.gpu.modules.scene(device, "scene/prepass.wgsl")?;
    let bias = wgpu::DepthBiasState {
        constant: param::number(pass, "depth_bias").round() as i32,
        slope_scale: param::number(pass, "slope_bias"),
        clamp: param::number(pass, "bias_clamp"),
    };
    let sets = depth_only_sets(
        device,
        scene,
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
            normals: None,
        },
    );
    // One view per layer; a frame draws as many as its cascades, which the scene may
    // lower.
    let count = texture.depth_or_array_layers().min(8);
    let layers = (0..count)
        .map(|i| {
            let view = texture.create_view(&wgpu::TextureViewDescriptor {
                label: Some("cascade layer"),
                dimension: Some(wgpu::TextureViewDimension::D2),
                base_array_layer: i,
                array_layer_count: Some(1),
                ..Default::default()
            });
            (
                ViewSlot::new(device, "cascade view"),
                RenderTarget::depth_only(view, texture.format(), clear),
            )
        })
        .collect();
    Ok(Box::new(ShadowCascades {
        sets,
        settings,
        map: target.resource.clone(),
        layers,
        frustums: Vec::new(),
    }))
}

impl PassImpl for ShadowCascades {
    /// Fit the cascades around this frame's view, write their views, and publish them
    /// for the passes that sample the map.
    fn update(&mut self, _: &PlannedPass, frame: &mut FrameContext<'_>) -> Result<(), String> {
        let scene = frame.scene()?;
        self.frustums.clear();
        let settings = self.settings.with_scene(scene.sun.and_then(|s| s.shadows));
        let Some(mut cascades) = fit(scene, &settings, frame.view) else {
            return Ok(());
        };
        let drawn = cascades.light_from_world.len().min(self.layers.len());
        cascades.light_from_world.truncate(drawn);
        cascades.splits.truncate(drawn);
        cascades.texel_size.truncate(drawn);
        for (m, (slot, _)) in cascades.light_from_world.iter().zip(&mut self.layers) {
            slot.write(frame.gpu, scene, &transform_uniform(*m).0);
            self.frustums.push(Frustum::from_clip(*m, false));
        }
        frame.derived.publish_cascades(&self.map, cascades);
        Ok(())
    }

    fn record<'a>(
        &'a self,
        pass: &'a PlannedPass,
        frame: &RecordContext<'a>,
        out: &mut Commands<'a>,
    ) {
        let Some(scene) = frame.scene else { return };
        for ((slot, target), frustum) in self.layers.iter().zip(&self.frustums) {
            let Some(group) = slot.group() else { continue };
            out.begin_render(&pass.name, target);
            out.push(Command::BindGroup(0, group));
            for set in &self.sets {
                draw_set(out, scene, set, frustum, 0..scene.draws.len());
            }
        }
    }
}
