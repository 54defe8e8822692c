//! Opening the real editor in a test: a copy of the shipped graphs in a folder of the
//! test's own (saves and broken files must not touch the repository), the scene where it
//! is or written beside them, lavapipe's device shared with egui_kittest's renderer.

#![allow(dead_code)]

use egui_kittest::Harness;
use kiln_editor::document::DocumentFiles;
use kiln_editor::{EditorApp, Session};
use kiln_render::Gpu;
use std::path::{Path, PathBuf};

pub fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

/// A fresh folder under the target directory, with a copy of `graphs/`.
pub fn scratch(test: &str) -> PathBuf {
    // One folder per test name: the path shows in the window, and snapshots compare it.
    let dir = workspace().join("target/editor-tests").join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("graphs")).unwrap();
    for entry in std::fs::read_dir(workspace().join("graphs")).unwrap() {
        let entry = entry.unwrap();
        std::fs::copy(entry.path(), dir.join("graphs").join(entry.file_name())).unwrap();
    }
    dir
}

/// A GPU adapter, or a loud failure: these tests never pass by skipping.
pub fn gpu() -> Gpu {
    Gpu::headless()
        .unwrap_or_else(|e| panic!("the editor tests need a GPU adapter (lavapipe will do): {e}"))
}

pub fn open_session(graph: &Path, scene: &Path) -> (Session, egui_wgpu::WgpuSetup) {
    open_session_with_shaders(graph, scene, &workspace().join("shaders"))
}

pub fn open_session_with_shaders(
    graph: &Path,
    scene: &Path,
    shaders: &Path,
) -> (Session, egui_wgpu::WgpuSetup) {
    let gpu = gpu();
    let setup = kiln_editor::window::wgpu_setup(&gpu);
    let files = DocumentFiles {
        graph: graph.to_path_buf(),
        scene: scene.to_path_buf(),
    };
    let session = Session::open(gpu, files, shaders).expect("the files open");
    (session, setup)
}

pub fn copy_tree(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_tree(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// The editor on `graph` and `scene`, in a 1400x800 window, after its first frames.
pub fn editor(graph: &Path, scene: &Path) -> Harness<'static, EditorApp> {
    let (session, setup) = open_session(graph, scene);
    harness(session, setup)
}

pub fn harness(session: Session, setup: egui_wgpu::WgpuSetup) -> Harness<'static, EditorApp> {
    let mut harness = harness_before_first_frame(session, setup);
    // The scene loads on a thread of its own; the first frame follows it.
    assert!(
        until(&mut harness, |a| a.session.frames > 0),
        "the editor renders a first frame"
    );
    steps(&mut harness, 2);
    harness
}

/// The editor in a 1400x800 window, with no UI frame run yet.
pub fn harness_before_first_frame(
    session: Session,
    setup: egui_wgpu::WgpuSetup,
) -> Harness<'static, EditorApp> {
    Harness::builder()
        .with_size(egui::vec2(1400.0, 800.0))
        // egui_dock's splitters carry no accessible name; the editor's own widgets do.
        .with_accessibility_check(false)
        .wgpu_setup(setup)
        .build_eframe(|_cc| EditorApp::new(session, None, None))
}

/// Run UI frames. The editor always asks for the next frame (its viewport is live), so
/// `Harness::run` would never settle; step a fixed count instead.
pub fn steps(harness: &mut Harness<'static, EditorApp>, n: usize) {
    for _ in 0..n {
        harness.step();
    }
}

pub fn courtyard() -> PathBuf {
    workspace().join("assets/scenes/courtyard.scene.ron")
}

/// The running graph's output as it is after the last frame: RGBA8 bytes.
pub fn frame_bytes(app: &EditorApp) -> Vec<u8> {
    let session = &app.session;
    let executor = session.live.executor().expect("a graph runs");
    let output = session.output_name().expect("the graph parses").to_string();
    let texture = executor.texture(&output).expect("the output exists");
    kiln_render::readback::read_texture(&session.live.gpu, texture)
        .expect("readback")
        .bytes
}

pub fn mean(bytes: &[u8]) -> f64 {
    bytes.iter().map(|&b| b as f64).sum::<f64>() / bytes.len().max(1) as f64
}

/// Run frames until `done` holds (file events arrive on another thread), at most ~10 s.
pub fn until(
    harness: &mut Harness<'static, EditorApp>,
    mut done: impl FnMut(&EditorApp) -> bool,
) -> bool {
    for _ in 0..200 {
        harness.step();
        if done(harness.state()) {
            return true;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    false
}

/// A small scene of our own: a floor, a cube and a point light, with no files it refers to.
pub const SMALL_SCENE: &str = r#"// A test scene.
Scene(
    entities: [
        Entity(name: "floor", mesh: Plane(size: (10.0, 10.0))),
        Entity(
            name: "cube",
            translation: (0.0, 0.5, 0.0),
            mesh: Cube(size: (1.0, 1.0, 1.0)),
        ),
        Entity(
            name: "lamp",
            translation: (1.5, 2.0, 1.5),
            light: Point(color: (1.0, 0.9, 0.8), intensity: 60.0, range: 10.0),
        ),
        Entity(name: "camera", translation: (0.0, 2.0, 6.0), look_at: (0.0, 0.5, 0.0), camera: Perspective(fov_y_degrees: 50.0)),
    ],
)
"#;
