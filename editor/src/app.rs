//! The editor window: the session stepped once per UI frame, the docked panels, the
//! shortcuts (Ctrl+Z, Ctrl+Shift+Z, Ctrl+S), the recovery offer, and the screenshot mode of
//! the smoke test.

use crate::dock::{self, Panel};
use crate::panels::{canvas, inspector, log_panel, outliner, profiler, timeline, viewport};
use crate::session::Session;
use egui_dock::{DockArea, DockState, TabViewer};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

/// Take a screenshot of the window after this many rendered frames, write it, and close.
#[derive(Clone, Debug)]
pub struct ScreenshotRequest {
    pub path: PathBuf,
    pub after_frames: u64,
}

pub struct EditorApp {
    pub session: Session,
    pub dock: DockState<Panel>,
    dock_file: Option<PathBuf>,
    pub panels: PanelStates,
    screenshot: Option<ScreenshotRequest>,
    screenshot_taken: Arc<AtomicBool>,
    screenshot_asked: bool,
    started: Instant,
    last_frame_ms: f64,
    /// Destroy the device after this many frames (the window test of recovery).
    pub lose_device_after_frames: Option<u64>,
    /// Set when the device was lost: the window closes, and the editor opens it again on a
    /// new device with this app (`window::run`).
    pub device_lost: Option<String>,
}

#[derive(Default)]
pub struct PanelStates {
    pub canvas: canvas::CanvasState,
    pub viewport: viewport::ViewportState,
    pub outliner: outliner::OutlinerState,
    /// A panel made to panic when drawn: the way tests reach the panic path.
    pub fail_panel: Option<Panel>,
    /// Panels that drew this frame and where, for the smoke test.
    pub drawn: Vec<(Panel, egui::Rect)>,
}

impl EditorApp {
    pub fn new(
        session: Session,
        screenshot: Option<ScreenshotRequest>,
        dock_file: Option<PathBuf>,
    ) -> EditorApp {
        EditorApp {
            session,
            dock: dock::load(dock_file.as_deref()),
            dock_file,
            panels: PanelStates::default(),
            screenshot,
            screenshot_taken: Arc::new(AtomicBool::new(false)),
            screenshot_asked: false,
            started: Instant::now(),
            last_frame_ms: 0.0,
            lose_device_after_frames: None,
            device_lost: None,
        }
    }

    /// Go on on a new device: the session moves there, and what the panels made on the old
    /// device or in the old window's egui context is dropped, to be made again.
    pub fn move_to_device(&mut self, gpu: kiln_render::Gpu) {
        let why = self.device_lost.take().unwrap_or_default();
        self.session.move_to_device(gpu, &why);
        let viewport = &mut self.panels.viewport;
        viewport.display = None;
        viewport.preview = None;
        viewport.readout = None;
        viewport.other_frame = None;
        viewport.heatmap = None;
        if let Some(c) = &mut viewport.comparison {
            c.forget_device();
        }
        // Asked of the old window, which closed before it could be served.
        self.screenshot_asked = false;
    }

    /// Whether the device is lost (or was just destroyed on request): the edits are
    /// autosaved at once, and the window closes so that it can open again on a new device
    /// (egui-wgpu cannot move a window's renderer to another device).
    fn follow_device(&mut self, ctx: &egui::Context) -> bool {
        if self
            .lose_device_after_frames
            .is_some_and(|n| self.session.frames >= n)
        {
            self.lose_device_after_frames = None;
            self.session.live.gpu.device.destroy();
            // The loss is reported when the device is next polled.
            let _ = self
                .session
                .live
                .gpu
                .device
                .poll(wgpu::PollType::wait_indefinitely());
        }
        let Some(why) = self.session.device_lost() else {
            return false;
        };
        if self.device_lost.is_none() {
            self.session.autosave_now();
            self.session.log(
                crate::log::Level::Error,
                format!("the GPU device was lost: {why} (edits autosaved)"),
            );
            self.device_lost = Some(why);
        }
        ctx.send_viewport_cmd(egui::ViewportCommand::Close);
        true
    }

    fn shortcuts(&mut self, ctx: &egui::Context) {
        use egui::{Key, KeyboardShortcut, Modifiers};
        let redo = KeyboardShortcut::new(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
        let undo = KeyboardShortcut::new(Modifiers::COMMAND, Key::Z);
        let save = KeyboardShortcut::new(Modifiers::COMMAND, Key::S);
        if ctx.input_mut(|i| i.consume_shortcut(&redo)) {
            self.session.redo();
        } else if ctx.input_mut(|i| i.consume_shortcut(&undo)) {
            self.session.undo();
        }
        if ctx.input_mut(|i| i.consume_shortcut(&save)) {
            let _ = self.session.save(false);
        }
        // One key swaps the viewport to the next open graph, to compare techniques.
        if ctx.input_mut(|i| i.consume_key(Modifiers::NONE, Key::F2)) {
            self.session.switch_to_next_graph();
            self.panels.canvas.scene_rect = None;
        }
    }

    /// Draw the shown texture where the viewport shows it, and read the texel under the
    /// cursor.
    fn show_frame(&mut self, frame: &eframe::Frame) {
        let Some(render_state) = frame.wgpu_render_state() else {
            self.panels.viewport.message = Some("this window has no wgpu renderer".into());
            return;
        };
        let Some(executor) = self.session.live.executor() else {
            return;
        };
        let gpu = &self.session.live.gpu;
        let state = &mut self.panels.viewport;
        let output = self.session.output_name().map(str::to_string);
        let source = match &state.shown {
            Some(name) => executor.captured_texture(name),
            None => output.as_deref().and_then(|n| executor.texture(n)),
        };
        let Some(source) = source else {
            state.message = state
                .shown
                .as_ref()
                .map(|n| format!("`{n}` is not captured in this plan (culled, or a buffer)"));
            return;
        };
        let preview = state
            .preview
            .get_or_insert_with(|| kiln_render::preview::Preview::new(&gpu.device));
        let settings = *state.settings.get_or_insert_with(|| {
            kiln_render::preview::PreviewSettings::default_for(source.format())
        });
        let mut renderer = render_state.renderer.write();
        match crate::display::Display::show(
            &mut state.display,
            &mut renderer,
            gpu,
            preview,
            source,
            &settings,
        ) {
            Ok(_) => state.message = None,
            Err(e) => state.message = Some(e),
        }
        if let (Some((x, y)), Some(display)) = (state.hovered_texel, &state.display) {
            let read = display.source(source);
            state.readout = kiln_render::readback::pixel_value(gpu, read, x, y)
                .ok()
                .map(|v| ((x, y), v));
        }
    }

    /// Render the split view's other graph from the same view, and how it differs.
    fn follow_comparison(&mut self, ctx: &egui::Context) {
        let state = &mut self.panels.viewport;
        let Some(comparison) = &mut state.comparison else {
            state.other_frame = None;
            state.heatmap = None;
            return;
        };
        comparison.follow(&mut self.session);
        let Some(view) = self.session.frame_view() else {
            return;
        };
        let Some(other) = comparison.render(&mut self.session, &view) else {
            return;
        };
        let (w, h) = (view.viewport.x, view.viewport.y);
        let image = egui::ColorImage::from_rgba_unmultiplied([w as usize, h as usize], &other);
        match &mut state.other_frame {
            Some(t) => t.set(image, egui::TextureOptions::NEAREST),
            None => {
                state.other_frame =
                    Some(ctx.load_texture("split view", image, egui::TextureOptions::NEAREST))
            }
        }
        let shown = self.session.live.executor().and_then(|e| {
            let texture = e.texture(self.session.output_name()?)?;
            kiln_render::readback::read_texture(&self.session.live.gpu, texture).ok()
        });
        // Measured again only when a frame changed: FLIP takes tens of ms.
        let Some(shown) = shown else {
            state.difference = None;
            return;
        };
        if state
            .difference
            .as_ref()
            .is_some_and(|d| d.of_frames.0 == shown.bytes && d.of_frames.1 == other)
        {
            return;
        }
        state.difference = crate::compare::Difference::of(w, h, &shown.bytes, &other).map(|d| {
            crate::panels::viewport::MeasuredDifference {
                difference: d,
                of_frames: (shown.bytes, other),
            }
        });
        if let Some(d) = state.difference.as_ref().map(|m| &m.difference) {
            let heat = d.heatmap();
            match &mut state.heatmap {
                Some(t) => t.set(heat, egui::TextureOptions::NEAREST),
                None => {
                    state.heatmap =
                        Some(ctx.load_texture("difference", heat, egui::TextureOptions::NEAREST))
                }
            }
        }
    }

    fn dialogs(&mut self, ctx: &egui::Context) {
        if self.session.recovery_offer.is_some() {
            egui::Window::new("Recover unsaved edits?")
                .collapsible(false)
                .show(ctx, |ui| {
                    ui.label(format!(
                        "{} has unsaved edits from a session that did not close.",
                        self.session.files.graph.display()
                    ));
                    ui.horizontal(|ui| {
                        if ui.button("Recover").clicked() {
                            self.session.recover();
                        }
                        if ui.button("Discard").clicked() {
                            self.session.discard_recovery();
                        }
                    });
                });
        }
        if self.session.confirm_invalid_save {
            egui::Window::new("Save a graph with errors?")
                .collapsible(false)
                .show(ctx, |ui| {
                    ui.label("The graph parses but does not compile. Save it anyway?");
                    ui.horizontal(|ui| {
                        if ui.button("Save anyway").clicked() {
                            let _ = self.session.save(true);
                        }
                        if ui.button("Cancel").clicked() {
                            self.session.confirm_invalid_save = false;
                        }
                    });
                });
        }
    }

    fn screenshot(&mut self, ctx: &egui::Context) {
        let Some(request) = &self.screenshot else {
            return;
        };
        if self.screenshot_taken.load(Ordering::SeqCst) {
            ctx.send_viewport_cmd(egui::ViewportCommand::Close);
            return;
        }
        if self.session.frames >= request.after_frames && !self.screenshot_asked {
            self.screenshot_asked = true;
            let path = request.path.clone();
            let ppp = ctx.pixels_per_point();
            let drawn: String = self
                .panels
                .drawn
                .iter()
                .map(|(p, r)| {
                    let r = *r * ppp;
                    format!(
                        "{} {} {} {} {}\n",
                        p.title(),
                        r.min.x as i32,
                        r.min.y as i32,
                        r.max.x as i32,
                        r.max.y as i32
                    )
                })
                .collect();
            let panels_file = panels_path(&path);
            if let Err(e) = std::fs::write(&panels_file, drawn) {
                eprintln!("error: {}: {e}", panels_file.display());
            }
            let taken = self.screenshot_taken.clone();
            let ctx2 = ctx.clone();
            ctx.request_screenshot(move |image| {
                let [w, h] = image.size;
                let bytes: Vec<u8> = image.pixels.iter().flat_map(|c| c.to_array()).collect();
                match image::save_buffer(&path, &bytes, w as u32, h as u32, image::ColorType::Rgba8)
                {
                    Ok(()) => eprintln!("screenshot written to {}", path.display()),
                    Err(e) => eprintln!("error: screenshot not written to {}: {e}", path.display()),
                }
                taken.store(true, Ordering::SeqCst);
                ctx2.request_repaint();
            });
        }
        ctx.request_repaint();
    }
}

/// Beside a screenshot, the panels that drew in that frame, a line each:
/// `TITLE MIN_X MIN_Y MAX_X MAX_Y` in pixels.
pub fn panels_path(screenshot: &std::path::Path) -> PathBuf {
    let mut name = screenshot.as_os_str().to_owned();
    name.push(".panels");
    PathBuf::from(name)
}

struct Viewer<'a> {
    session: &'a mut Session,
    panels: &'a mut PanelStates,
}

impl TabViewer for Viewer<'_> {
    type Tab = Panel;

    fn id(&mut self, tab: &mut Panel) -> egui::Id {
        egui::Id::unique(("kiln panel", tab.title()))
    }

    fn title(&mut self, tab: &mut Panel) -> egui::WidgetText {
        tab.title().into()
    }

    fn is_closeable(&self, _tab: &Panel) -> bool {
        false
    }

    fn ui(&mut self, ui: &mut egui::Ui, tab: &mut Panel) {
        let session = &mut *self.session;
        let panels = &mut *self.panels;
        // A panel that panics is reported and skipped; the document is autosaved first.
        let fail = panels.fail_panel == Some(*tab);
        let drawn = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| match tab {
            _ if fail => panic!("{} was made to fail", tab.title()),
            Panel::Viewport => viewport::show(ui, session, &mut panels.viewport),
            Panel::Canvas => canvas::show(ui, session, &mut panels.canvas),
            Panel::Inspector => inspector::show(ui, session),
            Panel::Outliner => outliner::show(ui, session, &mut panels.outliner),
            Panel::Timeline => timeline::show(ui, session),
            Panel::Profiler => profiler::show(ui, session),
            Panel::Log => log_panel::show(ui, session),
        }));
        match drawn {
            Ok(()) => panels.drawn.push((*tab, ui.clip_rect())),
            Err(panic) => {
                session.autosave_now();
                let why = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                    .unwrap_or_default();
                session.log(
                    crate::log::Level::Error,
                    format!("the {} panel failed: {why} (edits autosaved)", tab.title()),
                );
            }
        }
    }
}

impl eframe::App for EditorApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        let frame_start = Instant::now();
        let ctx = ui.ctx().clone();
        if self.follow_device(&ctx) {
            // Nothing is drawn with a lost device.
            return;
        }
        self.shortcuts(&ctx);
        let now = self.started.elapsed().as_secs_f64();
        self.session.step(now, self.last_frame_ms);
        self.show_frame(frame);
        self.follow_comparison(&ctx);
        self.panels.drawn.clear();
        egui::Panel::top("menu").show(ui, |ui| {
            ui.horizontal(|ui| {
                let dirty = if self.session.is_dirty() { " •" } else { "" };
                // The file's name; its folder on hover (it differs machine to machine).
                let graph = &self.session.files.graph;
                let name = graph
                    .file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default();
                ui.label(format!("{name}{dirty}"))
                    .on_hover_text(graph.display().to_string());
                if ui.button("Save").clicked() {
                    let _ = self.session.save(false);
                }
                if ui
                    .add_enabled(
                        self.session.undo.has_undo(&self.session.doc),
                        egui::Button::new("Undo"),
                    )
                    .clicked()
                {
                    self.session.undo();
                }
                if ui
                    .add_enabled(
                        self.session.undo.has_redo(&self.session.doc),
                        egui::Button::new("Redo"),
                    )
                    .clicked()
                {
                    self.session.redo();
                }
                if !self.session.others.is_empty() {
                    let names: Vec<String> = self
                        .session
                        .open_graphs()
                        .iter()
                        .map(|p| {
                            p.file_name()
                                .map(|n| n.to_string_lossy().into_owned())
                                .unwrap_or_default()
                        })
                        .collect();
                    if ui
                        .button(format!("Next graph (F2): {}", names[1]))
                        .on_hover_text(names.join(", "))
                        .clicked()
                    {
                        self.session.switch_to_next_graph();
                        self.panels.canvas.scene_rect = None;
                    }
                }
                if let Some(e) = self.session.log.last_error() {
                    ui.colored_label(egui::Color32::LIGHT_RED, &e.text);
                }
            });
        });
        let mut viewer = Viewer {
            session: &mut self.session,
            panels: &mut self.panels,
        };
        DockArea::new(&mut self.dock)
            .show_close_buttons(false)
            .show_leaf_close_all_buttons(false)
            .show_inside(ui, &mut viewer);
        self.dialogs(&ctx);
        self.screenshot(&ctx);
        // The viewport is live: the next frame follows edits and the camera.
        ctx.request_repaint();
        self.last_frame_ms = frame_start.elapsed().as_secs_f64() * 1e3;
    }

    fn on_exit(&mut self) {
        self.session.autosave_now();
        if let Some(path) = &self.dock_file
            && let Err(e) = dock::save(path, &self.dock)
        {
            eprintln!(
                "warning: the panel layout was not saved to {}: {e}",
                path.display()
            );
        }
    }
}
