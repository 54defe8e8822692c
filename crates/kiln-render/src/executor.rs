//! The executor: a plan's realized resources, one implementation per pass, and the frame
//! loop that records them in schedule order with per-pass GPU timing.

use crate::Gpu;
use crate::commands::{Commands, encode};
use crate::error::RenderError;
use crate::pass::{CreateContext, PassImpl};
use crate::realize::{Realization, realize};
use crate::registry::Registry;
use crate::resources::ResourceTable;
use crate::timing::PassTimer;
use kiln_graph::plan::{Name, Plan};

pub struct Executor {
    pub plan: Plan,
    pub realization: Realization,
    resources: ResourceTable,
    passes: Vec<Box<dyn PassImpl>>,
    timer: Option<PassTimer>,
}

/// What passes draw from besides the plan: the scene, and the generic passes' shaders.
#[derive(Default)]
pub struct ExecutorInputs {
    pub scene: Option<std::sync::Arc<crate::scene_gpu::GpuScene>>,
    pub shaders: crate::generic::GenericShaders,
}

/// One frame's GPU time per pass, in schedule order.
#[derive(Clone, Debug, Default)]
pub struct FrameTimes {
    pub passes: Vec<(Name, f64)>,
}

impl FrameTimes {
    pub fn total_ms(&self) -> f64 {
        self.passes.iter().map(|(_, ms)| ms).sum()
    }
}

impl Executor {
    /// Realize the plan and create every pass's pipelines. `previous` lends its objects to
    /// the new realization, so a resize or graph edit re-creates only what changed.
    pub fn new(
        gpu: &Gpu,
        plan: Plan,
        registry: &Registry,
        inputs: &ExecutorInputs,
        previous: Option<Executor>,
    ) -> Result<Executor, RenderError> {
        registry.check(&plan, &inputs.shaders)?;
        if let Some(scene) = &inputs.scene {
            scene.set_view(&gpu.queue, plan.width, plan.height);
        }
        let realization = realize(&gpu.device, &plan, previous.map(|p| p.realization));
        let resources = ResourceTable::new(&plan, &realization);
        let ctx = CreateContext {
            gpu,
            plan: &plan,
            realization: &realization,
            resources: &resources,
            scene: inputs.scene.as_ref(),
            shaders: &inputs.shaders,
        };
        let mut passes = Vec::with_capacity(plan.passes.len());
        for p in &plan.passes {
            let factory = registry.get(p.kind).expect("checked above");
            passes.push(factory(&ctx, p).map_err(|message| RenderError::Pass {
                pass: p.name.to_string(),
                message,
            })?);
        }
        let timer = PassTimer::new(gpu, plan.passes.len() as u32);
        Ok(Executor {
            plan,
            realization,
            resources,
            passes,
            timer,
        })
    }

    /// The executor's CPU work for one frame: every pass's commands, in schedule order,
    /// into `out` (cleared first, its memory kept). No wgpu call is made here.
    pub fn prepare<'a>(&'a self, out: &mut Commands<'a>) {
        out.clear();
        for (i, (pass, implementation)) in self.plan.passes.iter().zip(&self.passes).enumerate() {
            let from = out.len();
            implementation.record(pass, out);
            if self.timer.is_some() {
                out.stamp(from, i as u32);
            }
        }
    }

    /// Turn prepared commands into a command buffer: the wgpu side of recording a frame.
    pub fn encode(&self, gpu: &Gpu, commands: &Commands<'_>) -> wgpu::CommandBuffer {
        let mut encoder = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("kiln frame"),
            });
        encode(
            &mut encoder,
            commands.as_slice(),
            self.timer.as_ref().map(|t| t.query_set()),
        );
        if let Some(t) = &self.timer {
            t.resolve(&mut encoder, self.plan.passes.len() as u32);
        }
        encoder.finish()
    }

    /// Record one frame's commands without submitting them.
    pub fn record(&self, gpu: &Gpu) -> wgpu::CommandBuffer {
        let mut commands = Commands::default();
        self.prepare(&mut commands);
        self.encode(gpu, &commands)
    }

    /// Record and submit one frame; wait for it and return the pass times (empty when the
    /// adapter has no timestamp queries).
    pub fn render(&mut self, gpu: &Gpu) -> FrameTimes {
        let commands = self.record(gpu);
        let n = self.plan.passes.len() as u32;
        gpu.queue.submit([commands]);
        let ms = match &self.timer {
            Some(t) => t.read_ms(gpu, n),
            None => {
                let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
                Vec::new()
            }
        };
        FrameTimes {
            passes: self
                .plan
                .passes
                .iter()
                .map(|p| p.name.clone())
                .zip(ms)
                .collect(),
        }
    }

    /// The texture a resource lives in (for readback, `--dump`, or uploading imports).
    pub fn texture(&self, name: &str) -> Option<&wgpu::Texture> {
        match self.resources.get(&self.plan, &self.realization, name)? {
            crate::resources::Bound::Texture { texture, .. } => Some(texture),
            crate::resources::Bound::Buffer { .. } => None,
        }
    }
}
