//! The GPU side of the editor: the scene on the device, the executor of the last graph that
//! compiled, and the frame copied where egui can show it. A graph or scene that fails
//! keeps the last good one running, so the viewport never goes blank on a typo.

use kiln_graph::Plan;
use kiln_render::generic::GenericShaders;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::scene_gpu::edit::SceneEdit;
use kiln_render::{Executor, ExecutorInputs, FrameTimes, FrameView, Gpu, PassReuse, Registry};
use kiln_scene::Scene;
use std::sync::Arc;

/// What the running executor was made from, to make it again after a failed re-plan.
struct Running {
    plan: Plan,
    shaders: GenericShaders,
}

pub struct Live {
    /// Shared with the scene loader's thread, which uploads a new scene beside the UI.
    pub gpu: Arc<Gpu>,
    registry: Registry,
    /// The last scene that loaded, as the document describes it.
    pub scene: Option<Scene>,
    pub gpu_scene: Option<GpuScene>,
    executor: Option<Executor>,
    running: Option<Running>,
    /// How the last re-plan came by its passes.
    pub reuse: PassReuse,
    /// Scenes uploaded whole, and executors made, so far: an in-place edit makes neither.
    pub scenes_uploaded: u64,
    pub executors_made: u64,
}

impl Live {
    pub fn new(gpu: Gpu) -> Live {
        Live {
            gpu: Arc::new(gpu),
            registry: kiln_render::kinds::builtin(),
            scene: None,
            gpu_scene: None,
            executor: None,
            running: None,
            reuse: PassReuse::default(),
            scenes_uploaded: 0,
            executors_made: 0,
        }
    }

    /// Upload a scene in place of the current one. The executor's passes were made against
    /// the old scene's layouts, so they are made again.
    pub fn set_scene(&mut self, scene: Scene) -> Result<(), String> {
        let uploaded = GpuScene::new(&self.gpu, &scene);
        self.set_uploaded_scene(scene, uploaded)
    }

    /// Take a scene uploaded already (on the loader's thread) in place of the current one.
    pub fn set_uploaded_scene(&mut self, scene: Scene, uploaded: GpuScene) -> Result<(), String> {
        self.gpu_scene = Some(uploaded);
        self.scenes_uploaded += 1;
        self.scene = Some(scene);
        self.remake()
    }

    /// Follow an edit of the loaded scene in place: only the GPU data it touches is
    /// written. Returns whether the scene's features changed (the graph must be compiled
    /// again).
    pub fn edit_scene(
        &mut self,
        edit: impl FnOnce(&mut Scene) -> Option<SceneEdit>,
    ) -> Result<bool, String> {
        let (Some(scene), Some(gpu_scene)) = (&mut self.scene, &mut self.gpu_scene) else {
            return Err("no scene is loaded".into());
        };
        let Some(what) = edit(scene) else {
            return Ok(false);
        };
        scene.update_world_transforms().map_err(|e| e.to_string())?;
        let outcome = gpu_scene
            .apply(&self.gpu, scene, &what)
            .map_err(|e| e.to_string())?;
        Ok(outcome.replan)
    }

    /// Pose the loaded scene at `time` seconds of its animations, in place on the GPU.
    pub fn pose(&mut self, time: f32) -> Result<(), String> {
        let (Some(scene), Some(gpu_scene)) = (&mut self.scene, &mut self.gpu_scene) else {
            return Ok(());
        };
        kiln_render::scene_gpu::pose::pose(&self.gpu, scene, gpu_scene, time)
    }

    /// The length of the loaded scene's animations; 0 with none.
    pub fn animation_duration(&self) -> f32 {
        self.scene
            .as_ref()
            .map_or(0.0, kiln_render::scene_gpu::pose::duration)
    }

    pub fn plan(&self) -> Option<&Plan> {
        self.executor.as_ref().map(|e| &e.plan)
    }

    pub fn executor(&self) -> Option<&Executor> {
        self.executor.as_ref()
    }

    /// Run `plan` from the next frame on. The previous executor lends its objects, so a
    /// parameter edit is written in place. When the new plan fails (a shader that does not
    /// compile, a GPU validation error), the last good plan is made again and keeps
    /// running, and the error is returned.
    pub fn set_plan(&mut self, plan: Plan, shaders: GenericShaders) -> Result<PassReuse, String> {
        let inputs = ExecutorInputs {
            scene: self.gpu_scene.as_ref(),
            shaders,
        };
        let previous = self.executor.take();
        self.executors_made += 1;
        match Executor::new(&self.gpu, plan.clone(), &self.registry, &inputs, previous) {
            Ok(e) => {
                self.reuse = e.reuse;
                self.executor = Some(e);
                self.running = Some(Running {
                    plan,
                    shaders: inputs.shaders,
                });
                Ok(self.reuse)
            }
            Err(e) => {
                let _ = self.remake();
                Err(e.to_string())
            }
        }
    }

    /// Make the running executor again from what it was made from.
    fn remake(&mut self) -> Result<(), String> {
        let Some(running) = &self.running else {
            return Ok(());
        };
        let inputs = ExecutorInputs {
            scene: self.gpu_scene.as_ref(),
            shaders: running.shaders.clone(),
        };
        let made = Executor::new(
            &self.gpu,
            running.plan.clone(),
            &self.registry,
            &inputs,
            None,
        );
        match made {
            Ok(e) => {
                self.executor = Some(e);
                Ok(())
            }
            Err(e) => {
                self.executor = None;
                Err(e.to_string())
            }
        }
    }

    /// Render one frame from `view`, which must be at the plan's size.
    pub fn render(&mut self, view: &FrameView) -> Result<FrameTimes, String> {
        let Some(executor) = &mut self.executor else {
            return Err("no graph is running".into());
        };
        executor
            .render(&self.gpu, self.gpu_scene.as_ref(), view)
            .map_err(|e| e.to_string())
    }

    /// An executor of another plan on this scene and device (the split view's).
    pub fn make_executor(
        &self,
        plan: Plan,
        shaders: GenericShaders,
        previous: Option<Executor>,
    ) -> Result<Executor, String> {
        let inputs = ExecutorInputs {
            scene: self.gpu_scene.as_ref(),
            shaders,
        };
        Executor::new(&self.gpu, plan, &self.registry, &inputs, previous).map_err(|e| e.to_string())
    }

    /// Render a frame of another executor on this scene.
    pub fn render_with(
        &self,
        executor: &mut Executor,
        view: &FrameView,
    ) -> Result<FrameTimes, String> {
        executor
            .render(&self.gpu, self.gpu_scene.as_ref(), view)
            .map_err(|e| e.to_string())
    }

    /// Copy `resource` right after the pass that writes it, every frame, so the viewport
    /// can show it whatever shares its memory later in the frame. The plan must have been
    /// compiled with it in `CompileOptions::capture`.
    pub fn capture(&mut self, resource: &str) -> Result<(), String> {
        match &mut self.executor {
            Some(e) => e.capture(&self.gpu, resource),
            None => Err("no graph is running".into()),
        }
    }

    /// Record one frame from `view` and submit it without waiting for it: what an edit
    /// must reach before its frame is on its way.
    pub fn submit(&mut self, view: &FrameView) -> Result<(), String> {
        let Some(executor) = &mut self.executor else {
            return Err("no graph is running".into());
        };
        let commands = executor
            .record(&self.gpu, self.gpu_scene.as_ref(), view)
            .map_err(|e| e.to_string())?;
        self.gpu.queue.submit([commands]);
        Ok(())
    }

    /// Wait until the device has finished what was submitted.
    pub fn wait(&self) {
        let _ = self.gpu.device.poll(wgpu::PollType::wait_indefinitely());
    }

    /// The scene's view at the plan's size, for the first frame.
    pub fn scene_view(&self, width: u32, height: u32) -> FrameView {
        match &self.gpu_scene {
            Some(s) => FrameView::of_scene(s, width, height),
            None => FrameView::without_scene(width, height),
        }
    }
}
