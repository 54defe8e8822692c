//! The pass-implementation trait: what each pass kind provides to the executor.

use crate::Gpu;
use crate::attachments::{RenderTarget, render_target};
use crate::commands::Commands;
use crate::realize::Realization;
use crate::resources::{Bound, ResourceTable};
use kiln_graph::plan::{Plan, PlannedPass};

/// What a pass may use while it is created for a plan.
pub struct CreateContext<'a> {
    pub gpu: &'a Gpu,
    pub plan: &'a Plan,
    pub realization: &'a Realization,
    pub resources: &'a ResourceTable,
    /// The scene, for scene pass kinds.
    pub scene: Option<&'a std::sync::Arc<crate::scene_gpu::GpuScene>>,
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

pub trait PassImpl {
    /// Append the pass's commands for one frame. Everything it points at was created with
    /// the pass, so this only chooses what to draw.
    fn record<'a>(&'a self, pass: &'a PlannedPass, out: &mut Commands<'a>);
}
