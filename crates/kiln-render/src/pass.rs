//! The pass-implementation trait: what each pass kind provides to the executor.

use crate::Gpu;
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
}

/// What a pass records into when a frame runs.
pub struct Recorder<'a> {
    pub encoder: &'a mut wgpu::CommandEncoder,
    pub plan: &'a Plan,
    pub realization: &'a Realization,
    pub resources: &'a ResourceTable,
    /// Timestamp writes for this pass, when timing is on.
    pub render_timestamps: Option<wgpu::RenderPassTimestampWrites<'a>>,
    pub compute_timestamps: Option<wgpu::ComputePassTimestampWrites<'a>>,
}

impl<'a> Recorder<'a> {
    pub fn resource(&self, name: &str) -> Option<Bound<'a>> {
        self.resources.get(self.plan, self.realization, name)
    }

    /// Begin the pass's render pass on its planned attachments, timed when timing is on.
    pub fn begin_raster(&mut self, pass: &PlannedPass) -> wgpu::RenderPass<'_> {
        let targets = crate::attachments::attachments(pass, |n| {
            self.resources.get(self.plan, self.realization, n)
        });
        self.encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some(&pass.name),
            color_attachments: &targets.colors,
            depth_stencil_attachment: targets.depth,
            timestamp_writes: self.render_timestamps.take(),
            occlusion_query_set: None,
            multiview_mask: None,
        })
    }
}

pub trait PassImpl {
    /// Record the pass's commands for one frame.
    fn record(&self, pass: &PlannedPass, rec: &mut Recorder<'_>);
}
