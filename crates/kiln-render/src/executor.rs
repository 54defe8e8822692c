//! The executor: a plan's realized resources, one implementation per pass, and the frame
//! loop that follows a view and records the passes in schedule order with per-pass GPU
//! timing.

use crate::Gpu;
use crate::capture::Captures;
use crate::commands::{Commands, encode};
use crate::error::RenderError;
use crate::pass::{CreateContext, Derived, FrameContext, PassImpl, RecordContext};
use crate::pass_key::PassKey;
use crate::realize::{Realization, realize};
use crate::registry::Registry;
use crate::resources::ResourceTable;
use crate::scene_gpu::GpuScene;
use crate::timing::PassTimer;
use crate::view::{FrameView, ViewState};
use crate::view_slot::ViewSlot;
use kiln_graph::plan::{Name, Plan};

pub struct Executor {
    pub plan: Plan,
    pub realization: Realization,
    resources: ResourceTable,
    passes: Vec<Box<dyn PassImpl>>,
    /// What each pass was made from, so the next re-plan can keep it.
    keys: Vec<PassKey>,
    /// How the last `new` came by its passes.
    pub reuse: PassReuse,
    timer: Option<PassTimer>,
    /// The camera's uniform and frame bind group: this executor's own, so another view of
    /// the same scene does not overwrite it.
    view_slot: ViewSlot,
    /// The view group of generic passes, when one of them reads it.
    generic_view: Option<crate::generic_view::GenericView>,
    /// The view of the frame last updated, and what its passes derived.
    state: Option<ViewState>,
    derived: Derived,
    /// Textures copied each frame right after their last writer (`capture`).
    captures: Captures,
    /// Captures of the previous executor that the last `new` could not keep, with why.
    pub dropped_captures: Vec<(String, String)>,
    /// The pose generation this executor poses itself before its first pass this frame:
    /// the scene's pose is stale and no pass of the plan poses it (`posing_fallback`).
    fallback_pose: Option<u64>,
    /// Frames recorded with that fallback.
    pub fallback_poses: u64,
}

/// The label of the posing the executor records for a plan without a `skinning` pass.
const FALLBACK_POSING: &str = "skinning (executor, no graph pass)";

/// What passes are created against besides the plan: the scene (its layouts), and the
/// generic passes' shaders.
#[derive(Default)]
pub struct ExecutorInputs<'s> {
    pub scene: Option<&'s GpuScene>,
    pub shaders: crate::generic::GenericShaders,
}

/// How a re-plan came by each pass implementation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PassReuse {
    /// Kept as they were.
    pub kept: usize,
    /// Kept, with new parameter values written in place.
    pub params_in_place: usize,
    /// Made anew: new passes, and passes whose inputs changed.
    pub created: usize,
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

    /// Each pass's median over `frames`, in the first frame's order: on a shared machine a
    /// single frame's times are noisy. Passes missing from some frames take the median of
    /// the frames that have them.
    pub fn median(frames: &[FrameTimes]) -> FrameTimes {
        let Some(first) = frames.first() else {
            return FrameTimes { passes: Vec::new() };
        };
        let passes = first
            .passes
            .iter()
            .map(|(name, _)| {
                let mut times: Vec<f64> = frames
                    .iter()
                    .filter_map(|f| f.passes.iter().find(|(n, _)| n == name).map(|(_, ms)| *ms))
                    .collect();
                times.sort_by(f64::total_cmp);
                let mid = times.len() / 2;
                let median = if times.len() % 2 == 1 {
                    times[mid]
                } else {
                    (times[mid - 1] + times[mid]) / 2.0
                };
                (name.clone(), median)
            })
            .collect();
        FrameTimes { passes }
    }
}

/// Close an error scope; what it caught becomes an error about `during`.
fn refused(scope: wgpu::ErrorScopeGuard, during: &str) -> Result<(), RenderError> {
    match pollster::block_on(scope.pop()) {
        None => Ok(()),
        Some(e) => Err(RenderError::Wgpu {
            during: during.to_string(),
            message: error_text(&e),
        }),
    }
}

/// wgpu's error with its chain of sources, which hold the label and the rule broken.
fn error_text(e: &wgpu::Error) -> String {
    let mut text = e.to_string();
    let mut source = std::error::Error::source(e);
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

impl Executor {
    /// Realize the plan and create every pass's pipelines. `previous` lends its objects to
    /// the new executor, so a resize or graph edit re-creates only what changed: textures
    /// whose descriptors are unchanged, and pass implementations made from the same kind,
    /// accesses, shader source and bound objects. A pass whose parameters alone changed
    /// takes them in place where its kind allows.
    pub fn new(
        gpu: &Gpu,
        plan: Plan,
        registry: &Registry,
        inputs: &ExecutorInputs<'_>,
        previous: Option<Executor>,
    ) -> Result<Executor, RenderError> {
        registry.check(&plan, &inputs.shaders)?;
        if let Some(why) = gpu.health.lost() {
            return Err(RenderError::DeviceLost(why));
        }
        let too_large = crate::limits_check::exceeding(&plan, &gpu.device.limits());
        if !too_large.is_empty() {
            return Err(RenderError::Limits(too_large));
        }
        let (old_realization, mut old_passes, view_slot, old_captures) = match previous {
            Some(p) => {
                let old: Vec<_> = p
                    .plan
                    .passes
                    .into_iter()
                    .zip(p.keys)
                    .zip(p.passes)
                    .map(|((pass, key), implementation)| Some((pass.name, key, implementation)))
                    .collect();
                (Some(p.realization), old, Some(p.view_slot), p.captures)
            }
            None => (None, Vec::new(), None, Captures::default()),
        };
        let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let realization = realize(&gpu.device, &plan, old_realization);
        let resources = ResourceTable::new(&plan, &realization);
        refused(scope, "realization of the plan")?;
        let ctx = CreateContext {
            gpu,
            plan: &plan,
            realization: &realization,
            resources: &resources,
            scene: inputs.scene,
            shaders: &inputs.shaders,
        };
        let mut passes = Vec::with_capacity(plan.passes.len());
        let mut keys = Vec::with_capacity(plan.passes.len());
        let mut reuse = PassReuse::default();
        for p in &plan.passes {
            let key = PassKey::of(&ctx, p, &inputs.shaders);
            let old = old_passes
                .iter()
                .position(|o| o.as_ref().is_some_and(|(name, _, _)| *name == p.name))
                .and_then(|i| old_passes[i].take());
            let kept = match old {
                Some((_, old_key, implementation)) if old_key.same_shape(&key) => {
                    if old_key.same_params(&key) {
                        reuse.kept += 1;
                        Some(implementation)
                    } else {
                        let mut implementation = implementation;
                        if implementation.params_changed(&ctx, p) {
                            reuse.params_in_place += 1;
                            Some(implementation)
                        } else {
                            None
                        }
                    }
                }
                _ => None,
            };
            let implementation = match kept {
                Some(i) => i,
                None => {
                    reuse.created += 1;
                    let factory = registry.get(p.kind).expect("checked above");
                    let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
                    let made = factory(&ctx, p);
                    refused(scope, &format!("creation of pass `{}`", p.name))?;
                    made.map_err(|message| RenderError::Pass {
                        pass: p.name.to_string(),
                        message,
                    })?
                }
            };
            passes.push(implementation);
            keys.push(key);
        }
        let timer = PassTimer::new(gpu, plan.passes.len() as u32);
        let uses_view = plan
            .passes
            .iter()
            .any(|p| inputs.shaders.of(p).is_some_and(|(i, _)| i.uses_view));
        let mut executor = Executor {
            plan,
            realization,
            resources,
            passes,
            keys,
            reuse,
            timer,
            view_slot: view_slot.unwrap_or_else(|| ViewSlot::new(&gpu.device, "view")),
            generic_view: uses_view.then(|| crate::generic_view::GenericView::new(&gpu.device)),
            state: None,
            derived: Derived::default(),
            captures: Captures::default(),
            dropped_captures: Vec::new(),
            fallback_pose: None,
            fallback_poses: 0,
        };
        let (captures, dropped) =
            old_captures.carry_over(gpu, &executor.plan, |name| executor.texture(name));
        executor.captures = captures;
        executor.dropped_captures = dropped;
        Ok(executor)
    }

    /// Copy mip 0, layer 0 of `resource` every frame, right after the last pass that
    /// writes it, into a texture of its own (`captured_texture`): what it held in the frame
    /// even where its memory is shared later. The plan must have been compiled with the
    /// resource in `CompileOptions::capture`; the error says why a texture cannot be
    /// captured. Captures carry over to the executor made from this one.
    pub fn capture(&mut self, gpu: &Gpu, resource: &str) -> Result<(), String> {
        self.capture_layer(gpu, resource, 0)
    }

    /// `capture` of one array layer, or one depth slice of a 3D texture.
    pub fn capture_layer(&mut self, gpu: &Gpu, resource: &str, layer: u32) -> Result<(), String> {
        let source = self.texture(resource).cloned();
        self.captures
            .add(gpu, &self.plan, source.as_ref(), resource, layer)
    }

    /// Stop capturing `resource`; whether it was captured.
    pub fn release_capture(&mut self, resource: &str) -> bool {
        self.captures.remove(resource)
    }

    /// The copy of `resource` the last frame made (zeros before the first frame).
    pub fn captured_texture(&self, resource: &str) -> Option<&wgpu::Texture> {
        self.captures.texture(resource)
    }

    /// The captured resources, with the layer each copies.
    pub fn captures(&self) -> impl Iterator<Item = (&str, u32)> {
        self.captures.names()
    }

    /// Follow a view for the next frame: derive the view state, write the camera's
    /// uniform, and let every pass derive what depends on the view and the scene, in
    /// schedule order.
    pub fn update(
        &mut self,
        gpu: &Gpu,
        scene: Option<&GpuScene>,
        view: &FrameView,
    ) -> Result<(), RenderError> {
        let size = (view.viewport.x, view.viewport.y);
        if size != (self.plan.width, self.plan.height) {
            return Err(RenderError::Viewport {
                plan: (self.plan.width, self.plan.height),
                view: size,
            });
        }
        let state = ViewState::new(view);
        if let Some(scene) = scene {
            self.view_slot
                .write(gpu, scene, &scene.view_uniform(&state).0);
        }
        if let Some(g) = &mut self.generic_view {
            g.write(gpu, &state, scene)
                .map_err(|message| RenderError::Pass {
                    pass: "the view group's cloud noise".to_string(),
                    message,
                })?;
        }
        self.derived.clear();
        let mut frame = FrameContext {
            gpu,
            scene,
            view: &state,
            derived: &mut self.derived,
        };
        for (pass, implementation) in self.plan.passes.iter().zip(&mut self.passes) {
            implementation
                .update(pass, &mut frame)
                .map_err(|message| RenderError::Pass {
                    pass: pass.name.to_string(),
                    message,
                })?;
        }
        if let Some(g) = &self.generic_view {
            g.write_cascades(gpu, &state, self.derived.first_cascades());
        }
        // A stale pose no pass claimed: the plan has no `skinning` pass (or culled it for
        // features the scene no longer matches), so the executor poses before any pass draws.
        self.fallback_pose = match (scene, self.derived.pose()) {
            (Some(scene), None) => scene.stale_pose(),
            _ => None,
        };
        if let Some(generation) = self.fallback_pose {
            self.derived.publish_pose(generation);
        }
        self.state = Some(state);
        Ok(())
    }

    /// Why frames of this plan pose `scene`'s skinned and morphed meshes outside the graph,
    /// if they do: the scene has some, and the plan has no `skinning` pass to pose them at
    /// its place in the frame. The executor then poses them before its first pass (the
    /// meshes are still drawn posed), and that work is in no pass's timings.
    pub fn posing_fallback(&self, scene: Option<&GpuScene>) -> Option<String> {
        scene.filter(|s| s.poses_meshes())?;
        (!self.plan.passes.iter().any(|p| p.kind == "skinning")).then(|| {
            format!(
                "graph `{}` has no kept `skinning` pass for this skinned or morphed scene: the executor poses its meshes before the first pass, outside the per-pass timings",
                self.plan.graph
            )
        })
    }

    /// The executor's CPU work for recording the frame last updated: every pass's commands,
    /// in schedule order, into `out` (cleared first, its memory kept). No wgpu call is made
    /// here. `scene` must be the one given to `update`.
    pub fn prepare<'a>(&'a self, scene: Option<&'a GpuScene>, out: &mut Commands<'a>) {
        out.clear();
        let Some(view) = &self.state else { return };
        let frame = RecordContext {
            scene,
            view_group: scene.and(self.view_slot.group()),
            generic_view: self.generic_view.as_ref().and_then(|g| g.group()),
            view,
        };
        if let (Some(scene), Some(_)) = (scene, self.fallback_pose) {
            scene.record_pose(FALLBACK_POSING, out);
        }
        for (i, (pass, implementation)) in self.plan.passes.iter().zip(&self.passes).enumerate() {
            let from = out.len();
            implementation.record(pass, &frame, out);
            if self.timer.is_some() {
                out.stamp(from, i as u32);
            }
            self.captures.record_after(i, out);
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
            self.timer.as_ref().map(|t| t.query_sets()),
        );
        if let Some(t) = &self.timer {
            t.resolve(&mut encoder, self.plan.passes.len() as u32);
        }
        encoder.finish()
    }

    /// Follow the view and record one frame's commands without submitting them. A frame
    /// that poses the scene marks its pose current here, so the views recorded after it do
    /// not pose again: submit frames in the order they were recorded. (A frame only
    /// `prepare`d and `encode`d marks nothing; the next one poses again.)
    pub fn record(
        &mut self,
        gpu: &Gpu,
        scene: Option<&GpuScene>,
        view: &FrameView,
    ) -> Result<wgpu::CommandBuffer, RenderError> {
        self.update(gpu, scene, view)?;
        let mut commands = Commands::default();
        self.prepare(scene, &mut commands);
        let buffer = self.encode(gpu, &commands);
        if let (Some(scene), Some(generation)) = (scene, self.derived.pose()) {
            scene.mark_posed(generation);
            if self.fallback_pose.is_some() {
                self.fallback_poses += 1;
            }
        }
        Ok(buffer)
    }

    /// Record and submit one frame of `scene` seen from `view`; wait for it and return the
    /// pass times (empty when the adapter has no timestamp queries).
    pub fn render(
        &mut self,
        gpu: &Gpu,
        scene: Option<&GpuScene>,
        view: &FrameView,
    ) -> Result<FrameTimes, RenderError> {
        let scope = gpu.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let commands = self.record(gpu, scene, view);
        let commands = match commands {
            Ok(c) => c,
            Err(e) => {
                drop(scope);
                return Err(e);
            }
        };
        let n = self.plan.passes.len() as u32;
        gpu.queue.submit([commands]);
        refused(scope, "frame")?;
        if let Some(why) = gpu.health.lost() {
            return Err(RenderError::DeviceLost(why));
        }
        if let Some(message) = gpu.health.take_uncaptured().into_iter().next() {
            return Err(RenderError::Wgpu {
                during: "frame".into(),
                message,
            });
        }
        let ms = match &self.timer {
            Some(t) => t.read_ms(gpu, n),
            None => {
                let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
                Vec::new()
            }
        };
        Ok(FrameTimes {
            passes: self
                .plan
                .passes
                .iter()
                .map(|p| p.name.clone())
                .zip(ms)
                .collect(),
        })
    }

    /// Render one frame of a plan that draws no scene (post effects, generic passes) at
    /// the plan's size.
    pub fn render_without_scene(&mut self, gpu: &Gpu) -> Result<FrameTimes, RenderError> {
        let view = FrameView::without_scene(self.plan.width, self.plan.height);
        self.render(gpu, None, &view)
    }

    /// The buffer a resource lives in, with its offset and size there (for uploading an
    /// imported buffer, or reading one back).
    pub fn buffer(&self, name: &str) -> Option<(&wgpu::Buffer, u64, u64)> {
        match self.resources.get(&self.plan, &self.realization, name)? {
            crate::resources::Bound::Buffer {
                buffer,
                offset,
                size,
            } => Some((buffer, offset, size)),
            crate::resources::Bound::Texture { .. } => None,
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

#[cfg(test)]
mod frame_time_tests {
    use super::FrameTimes;

    fn frame(times: &[(&str, f64)]) -> FrameTimes {
        FrameTimes {
            passes: times.iter().map(|(n, ms)| ((*n).into(), *ms)).collect(),
        }
    }

    #[test]
    fn the_median_is_taken_per_pass() {
        let m = FrameTimes::median(&[
            frame(&[("a", 1.0), ("b", 10.0)]),
            frame(&[("a", 3.0), ("b", 30.0)]),
            frame(&[("a", 2.0), ("b", 90.0)]),
        ]);
        assert_eq!(m.passes, frame(&[("a", 2.0), ("b", 30.0)]).passes);
        let even = FrameTimes::median(&[frame(&[("a", 1.0)]), frame(&[("a", 4.0)])]);
        assert_eq!(even.passes[0].1, 2.5);
    }
}
