//! Loading a scene beside the UI. On a thread of its own the files are read and decoded,
//! the image-based lighting is prepared and everything is uploaded to the shared device;
//! the work is counted in a `LoadProgress` that the viewport draws as a bar, and the
//! window keeps responding, with the last good scene rendering meanwhile.

use kiln_render::Gpu;
use kiln_render::scene_gpu::GpuScene;
use kiln_scene::{Environment, LoadProgress, Scene};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::mpsc::{Receiver, TryRecvError, channel};

/// A scene read and uploaded.
pub struct LoadedScene {
    pub scene: Scene,
    pub uploaded: GpuScene,
}

pub struct SceneLoad {
    /// The scene text it was started for (`None`: a glTF file, read from disk).
    pub text: Option<String>,
    /// When it started, in the session's seconds.
    pub started: f64,
    pub progress: LoadProgress,
    result: Receiver<Result<LoadedScene, String>>,
}

impl SceneLoad {
    pub fn start(gpu: Arc<Gpu>, text: Option<String>, path: PathBuf, now: f64) -> SceneLoad {
        let progress = LoadProgress::default();
        let (send, result) = channel();
        let job = (text.clone(), progress.clone());
        std::thread::spawn(move || {
            let (text, progress) = job;
            let _ = send.send(load_and_upload(&gpu, text.as_deref(), &path, &progress));
        });
        SceneLoad {
            text,
            started: now,
            progress,
            result,
        }
    }

    /// The outcome, once the thread has one.
    pub fn poll(&self) -> Option<Result<LoadedScene, String>> {
        match self.result.try_recv() {
            Ok(r) => Some(r),
            Err(TryRecvError::Empty) => None,
            Err(TryRecvError::Disconnected) => {
                Some(Err("the scene loader stopped (it panicked)".to_string()))
            }
        }
    }
}

fn load_and_upload(
    gpu: &Gpu,
    text: Option<&str>,
    path: &std::path::Path,
    progress: &LoadProgress,
) -> Result<LoadedScene, String> {
    // The device's two steps are known from the start, so the bar never reads full while
    // they are still to come.
    progress.expect(2);
    let scene = match text {
        Some(text) => kiln_scene::parse_scene_text_with_progress(text, path, progress),
        None => kiln_scene::load_with_progress(path, progress),
    }
    .map_err(|e| e.to_string())?;
    progress.begin("preparing image-based lighting");
    if let Some(Environment::Map(map)) = &scene.environment {
        // Prepared into the device's cache, where the upload below finds it.
        kiln_render::scene_gpu::ibl_cache::prepare(gpu, map)?;
    }
    progress.finish_one();
    progress.begin("uploading to the GPU");
    let uploaded = GpuScene::new(gpu, &scene);
    progress.finish_one();
    Ok(LoadedScene { scene, uploaded })
}
