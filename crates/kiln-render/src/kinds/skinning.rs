//! `skinning`: poses the scene's skinned and morphed meshes (`scene_gpu::skinning`) at its
//! place in the frame, when the pose changed since the last frame recorded against the
//! scene; otherwise it records nothing and costs nothing. It writes the scene's own posed
//! vertex buffers, not graph resources, so graphs declare it `side_effect: true` with
//! `when: Has(Skinning)` and order every pass that draws meshes `after` it.

use crate::commands::Commands;
use crate::pass::{CreateContext, FrameContext, PassImpl, RecordContext};
use kiln_graph::plan::PlannedPass;

/// The kinds that draw the scene's meshes, and so must run after the posing.
pub const MESH_DRAWING_KINDS: [&str; 4] =
    ["depth_prepass", "shadow_cascades", "forward_pbr", "gbuffer"];

struct Skinning {
    /// The generation this frame poses, decided in `update`.
    posing: Option<u64>,
}

pub fn create(ctx: &CreateContext<'_>, pass: &PlannedPass) -> Result<Box<dyn PassImpl>, String> {
    // A drawing pass scheduled first would draw last frame's pose, or none.
    let earlier = ctx
        .plan
        .passes
        .iter()
        .take_while(|p| p.name != pass.name)
        .find(|p| MESH_DRAWING_KINDS.contains(&p.kind));
    if let Some(p) = earlier {
        return Err(format!(
            "`{}` draws the scene's meshes and runs before the posing; give it `after: [\"{}\"]`",
            p.name, pass.name
        ));
    }
    Ok(Box::new(Skinning { posing: None }))
}

impl PassImpl for Skinning {
    fn update(&mut self, _: &PlannedPass, frame: &mut FrameContext<'_>) -> Result<(), String> {
        self.posing = frame.scene()?.stale_pose();
        if let Some(generation) = self.posing {
            frame.derived.publish_pose(generation);
        }
        Ok(())
    }

    fn record<'a>(
        &'a self,
        pass: &'a PlannedPass,
        frame: &RecordContext<'a>,
        out: &mut Commands<'a>,
    ) {
        if let (Some(_), Some(scene)) = (self.posing, frame.scene) {
            scene.record_pose(&pass.name, out);
        }
    }
}
