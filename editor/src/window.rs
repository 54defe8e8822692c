//! Opening the editor in a window: one wgpu device, made by kiln-render and lent to eframe,
//! so the executor's textures are the ones egui draws.

use crate::app::{EditorApp, ScreenshotRequest};
use crate::args::EditorArgs;
use crate::document::DocumentFiles;
use crate::session::Session;
use kiln_render::Gpu;
use std::cell::RefCell;
use std::rc::Rc;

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
    let mut app = EditorApp::new(session, screenshot, dock_file);
    app.lose_device_after_frames = args.lose_device_after_frames;
    let app = Rc::new(RefCell::new(app));
    // A window per device: when the device is lost the window closes, a new device is
    // made, and the same app (document, undo, layout, camera) opens a window on it.
    loop {
        let options = eframe::NativeOptions {
            viewport: egui::ViewportBuilder::default()
                .with_title("Kiln")
                .with_inner_size([args.size.0 as f32, args.size.1 as f32]),
            wgpu_options: egui_wgpu::WgpuConfiguration {
                wgpu_setup: wgpu_setup(&app.borrow().session.live.gpu),
                ..Default::default()
            },
            // The event loop returns when the window closes, so it can open another.
            run_and_return: true,
            ..Default::default()
        };
        let shared = SharedApp(app.clone());
        eframe::run_native("Kiln", options, Box::new(move |_cc| Ok(Box::new(shared))))
            .map_err(|e| format!("the window failed: {e}"))?;
        if app.borrow().device_lost.is_none() {
            return Ok(());
        }
        let gpu = Gpu::headless().map_err(|e| format!("no new device after a loss: {e}"))?;
        eprintln!("the GPU device was lost; opening the editor again on a new one");
        app.borrow_mut().move_to_device(gpu);
    }
}

/// The app as eframe holds it, while `run` keeps it for the next window.
struct SharedApp(Rc<RefCell<EditorApp>>);

impl eframe::App for SharedApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.0.borrow_mut().ui(ui, frame);
    }

    fn on_exit(&mut self) {
        self.0.borrow_mut().on_exit();
    }
}
