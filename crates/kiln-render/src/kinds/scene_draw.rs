//! A pass that draws the scene's opaque and masked meshes into its targets with pipelines
//! made once, and has no parameters: what `depth_prepass` and `gbuffer` do each frame, once
//! their pipelines are made.

use super::scene_common::{SetPipelines, check_depth_direction, draw_set, scene_and_view};
use crate::attachments::RenderTarget;
use crate::commands::{Command, Commands};
use crate::pass::{CreateContext, FrameContext, PassImpl, RecordContext};
use kiln_graph::plan::PlannedPass;

pub struct SceneDraw {
    pub sets: Vec<SetPipelines>,
    /// The depth direction the pipelines compare in, checked against each frame's view.
    pub reversed_z: bool,
    pub target: RenderTarget,
}

impl PassImpl for SceneDraw {
    fn update(&mut self, _: &PlannedPass, frame: &mut FrameContext<'_>) -> Result<(), String> {
        frame.scene()?;
        check_depth_direction(self.reversed_z, frame.view)
    }

    fn params_changed(&mut self, _: &CreateContext<'_>, _: &PlannedPass) -> bool {
        // No parameters: nothing changes in place.
        true
    }

    fn record<'a>(
        &'a self,
        pass: &'a PlannedPass,
        frame: &RecordContext<'a>,
        out: &mut Commands<'a>,
    ) {
        let Some((scene, view_group)) = scene_and_view(frame) else {
            return;
        };
        out.begin_render(&pass.name, &self.target);
        out.push(Command::BindGroup(0, view_group));
        for set in &self.sets {
            draw_set(out, scene, set, &frame.view.frustum, 0..scene.draws.len());
        }
    }
}
