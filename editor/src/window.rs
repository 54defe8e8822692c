//! Opening the editor in a window: one wgpu device, made by kiln-render and lent to eframe,
//! so the executor's textures are the ones egui draws.

use crate::app::{EditorApp, ScreenshotRequest};
use crate::args::EditorArgs;
use crate::document::DocumentFiles;
use crate::session::Session;
use kiln_render::Gpu;

/// egui-wgpu's setup for an existing device: the executor's.
pub fn wgpu_setup(gpu: &Gpu) -> egui_wgpu::WgpuSetup {
    egui_wgpu::WgpuSetup::Existing(egui_wgpu::WgpuSetupExisting {
        instance: gpu.instance.clone(),
        adapter: gpu.adapter.clone(),
        device: gpu.device.clone(),
        queue: gpu.queue.clone(),
    })
}

/// Whether there is a display to open a window on.
pub fn has_display() -> bool {
    std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty())
        || std::env::var_os("WAYLAND_DISPLAY").is_some_and(|d| !d.is_empty())
}

pub fn run(args: EditorArgs) -> Result<(), String> {
    let gpu = Gpu::headless().map_err(|e| e.to_string())?;
    let setup = wgpu_setup(&gpu);
    let files = DocumentFiles {
        graph: args.graph.clone(),
        scene: args.scene.clone(),
    };
    let mut session = Session::open(gpu, files, &args.shaders)?;
    for also in &args.also {
        session.open_also(also)?;
    }
    let screenshot = args.screenshot.clone().map(|path| ScreenshotRequest {
        path,
        after_frames: args.exit_after_frames.unwrap_or(3),
    });
    let dock_file = if screenshot.is_some() {
        None
    } else {
        crate::dock::layout_file()
    };
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_title("Kiln")
            .with_inner_size([args.size.0 as f32, args.size.1 as f32]),
        wgpu_options: egui_wgpu::WgpuConfiguration {
            wgpu_setup: setup,
            ..Default::default()
        },
        ..Default::default()
    };
    eframe::run_native(
        "Kiln",
        options,
        Box::new(move |_cc| Ok(Box::new(EditorApp::new(session, screenshot, dock_file)))),
    )
    .map_err(|e| format!("the window failed: {e}"))
}
