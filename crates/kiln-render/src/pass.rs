//! The pass-implementation trait: what each pass kind provides to the executor.

use crate::Gpu;
use crate::attachments::{RenderTarget, render_target};
use crate::cascades::Cascades;
use crate::commands::Commands;
use crate::realize::Realization;
use crate::resources::{Bound, ResourceTable};
use crate::scene_gpu::GpuScene;
use crate::view::ViewState;
use kiln_graph::plan::{Name, Plan, PlannedPass};

/// What a pass may use while it is created for a plan.
pub struct CreateContext<'a> {
    pub gpu: &'a Gpu,
    pub plan: &'a Plan,
    pub realization: &'a Realization,
    pub resources: &'a ResourceTable,
    /// The scene the plan is created for, for scene pass kinds: its bind group layouts.
    /// What a pass draws comes from the scene given to each frame.
    pub scene: Option<&'a GpuScene>,
    /// Interfaces of generic passes, from checking their shaders against the graph.
    pub shaders: &'a crate::generic::GenericShaders,
}

impl<'a> CreateContext<'a> {
    pub fn resource(&self, name: &str) -> Option<Bound<'a>> {
        self.resources.get(self.plan, self.realization, name)
    }

    /// The pass's planned attachments, for a raster pass to keep.
    pub fn render_target(&self, pass: &PlannedPass) -> RenderTarget {
        render_target(pass, |n| self.resource(n))
    }
}

/// Data a pass derives each frame for the passes after it, attached to the resource it
/// describes: a shadow pass publishes the cascades it rendered into its map, and a pass
/// that samples that map reads them here. Passes never look into each other.
#[derive(Default)]
pub struct Derived {
    cascades: Vec<(Name, Cascades)>,
    /// The pose generation this frame's `skinning` pass records, which the scene takes as
    /// posed once the frame is recorded for submission.
    pose: Option<u64>,
}

impl Derived {
    pub fn clear(&mut self) {
        self.cascades.clear();
        self.pose = None;
    }

    /// This frame poses the scene's meshes up to `generation`.
    pub fn publish_pose(&mut self, generation: u64) {
        self.pose = Some(generation);
    }

    pub fn pose(&self) -> Option<u64> {
        self.pose
    }

    pub fn publish_cascades(&mut self, resource: &Name, cascades: Cascades) {
        self.cascades.retain(|(r, _)| r != resource);
        self.cascades.push((resource.clone(), cascades));
    }

    pub fn cascades(&self, resource: &str) -> Option<&Cascades> {
        self.cascades
            .iter()
            .find(|(r, _)| &**r == resource)
            .map(|(_, c)| c)
    }

    /// The cascades published first this frame: the sun's, for the view group of generic
    /// passes (a frame draws one sun shadow map).
    pub fn first_cascades(&self) -> Option<&Cascades> {
        self.cascades.first().map(|(_, c)| c)
    }
}

/// What a pass sees while it follows one frame: the view, the scene, and the data derived
/// by the passes before it in schedule order.
pub struct FrameContext<'f> {
    pub gpu: &'f Gpu,
    pub scene: Option<&'f GpuScene>,
    pub view: &'f ViewState,
    pub derived: &'f mut Derived,
}

impl<'f> FrameContext<'f> {
    /// The scene, for a pass that draws it.
    pub fn scene(&self) -> Result<&'f GpuScene, String> {
        self.scene
            .ok_or_else(|| "this pass draws the scene, and the frame has none".to_string())
    }
}

/// What a pass records against: the frame's scene, the camera's frame bind group and the
/// view it was made from.
pub struct RecordContext<'a> {
    pub scene: Option<&'a GpuScene>,
    /// Group 0 of the scene passes for the camera; `None` without a scene.
    pub view_group: Option<&'a wgpu::BindGroup>,
    /// Group 3 of generic passes that read the view (`generic_view`).
    pub generic_view: Option<&'a wgpu::BindGroup>,
    pub view: &'a ViewState,
}

pub trait PassImpl {
    /// Follow one frame before it is recorded: derive what depends on the view or the
    /// scene (cascade fits, draw order) and write this pass's uniforms. Passes whose work
    /// does not change from frame to frame keep the default.
    fn update(&mut self, _pass: &PlannedPass, _frame: &mut FrameContext<'_>) -> Result<(), String> {
        Ok(())
    }

    /// Take new parameters in place after a re-plan that changed nothing else about the
    /// pass. Returns false when a parameter shapes what was created (a pipeline state, a
    /// sampler, a layer count): the pass is then made anew.
    fn params_changed(&mut self, _ctx: &CreateContext<'_>, _pass: &PlannedPass) -> bool {
        false
    }

    /// Append the pass's commands for one frame. Everything it points at was created with
    /// the pass or in `update`, so this only chooses what to draw.
    fn record<'a>(
        &'a self,
        pass: &'a PlannedPass,
        frame: &RecordContext<'a>,
        out: &mut Commands<'a>,
    );
}
