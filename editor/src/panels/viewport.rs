//! The viewport: the current graph's frame on the current scene, from the editor's own
//! camera (drag to orbit or look, scroll to zoom, WASD/QE to fly), with the pixel under the
//! cursor read out.

use crate::camera::CameraMode;
use crate::display::Display;
use crate::session::Session;
use egui::Vec2;
use kiln_render::preview::{Channel, Preview, PreviewSettings};

#[derive(Default)]
pub struct ViewportState {
    pub display: Option<Display>,
    pub preview: Option<Preview>,
    /// The resource shown: `None` for the graph's output.
    pub shown: Option<String>,
    /// How the shown texture is mapped to the screen; reset when another is chosen.
    pub settings: Option<PreviewSettings>,
    /// The value of the texel under the cursor, read back after the frame.
    pub readout: Option<((u32, u32), [f64; 4])>,
    pub hovered_texel: Option<(u32, u32)>,
    /// The rectangle the frame was drawn in last, in points.
    pub rect: Option<egui::Rect>,
    pub message: Option<String>,
}

pub fn show(ui: &mut egui::Ui, session: &mut Session, state: &mut ViewportState) {
    ui.horizontal(|ui| {
        ui.selectable_value(&mut session.camera.mode, CameraMode::Orbit, "Orbit");
        ui.selectable_value(&mut session.camera.mode, CameraMode::Fly, "Fly");
        if ui.button("Scene camera").clicked() {
            session.reset_camera();
        }
        ui.checkbox(&mut session.paused, "Pause")
            .on_hover_text("Stop rendering frames; edits still compile and apply");
        if let Some(plan) = session.live.plan() {
            ui.label(format!("{} at {}x{}", plan.graph, plan.width, plan.height));
        }
        if let Some(e) = session.plan_error.as_ref().or(session.scene_error.as_ref()) {
            ui.colored_label(egui::Color32::LIGHT_RED, "error")
                .on_hover_text(e);
        }
    });
    if let Some(seconds) = session.scene_loading_for() {
        ui.horizontal(|ui| {
            // The loaders report no fraction done, so this shows that work goes on and for
            // how long, not how much is left.
            ui.add(egui::Spinner::new());
            ui.label(format!(
                "loading {} ({seconds:.1} s)",
                session.files.scene.display()
            ));
        });
    }
    show_controls(ui, session, state);
    let available = ui.available_size();
    let ppp = ui.ctx().pixels_per_point();
    let want = (
        ((available.x * ppp) as u32).clamp(16, 4096),
        ((available.y * ppp) as u32).clamp(16, 4096),
    );
    session.size = want;
    let Some(id) = state.display.as_ref().map(|d| d.id) else {
        ui.label(
            state
                .message
                .clone()
                .unwrap_or_else(|| "no frame yet".into()),
        );
        return;
    };
    let size = state.display.as_ref().map_or((1, 1), |d| d.size);
    let shown = Vec2::new(size.0 as f32 / ppp, size.1 as f32 / ppp);
    let response = ui.add(egui::Image::new((id, shown)).sense(egui::Sense::click_and_drag()));
    state.rect = Some(response.rect);
    if response.dragged() {
        let d = response.drag_delta();
        session.camera.turn(d.x * 0.01, d.y * 0.01);
    }
    if response.hovered() {
        let scroll = ui.input(|i| i.smooth_scroll_delta.y);
        if scroll != 0.0 {
            session.camera.zoom(scroll / 50.0);
        }
        if let Some(p) = response.hover_pos() {
            let px = (((p.x - response.rect.min.x) * ppp) as u32).min(size.0.saturating_sub(1));
            let py = (((p.y - response.rect.min.y) * ppp) as u32).min(size.1.saturating_sub(1));
            state.hovered_texel = Some((px, py));
            let value = match state.readout {
                Some((at, v)) if at == (px, py) => {
                    format!("{:.5}, {:.5}, {:.5}, {:.5}", v[0], v[1], v[2], v[3])
                }
                _ => "…".into(),
            };
            response.on_hover_text(format!("texel ({px}, {py}): {value}"));
        }
    } else {
        state.hovered_texel = None;
    }
    if session.camera.mode == CameraMode::Fly && !ui.ctx().egui_wants_keyboard_input() {
        let dt = ui.input(|i| i.stable_dt).min(0.1);
        let key = |k: egui::Key| ui.input(|i| i.key_down(k)) as i32 as f32;
        use egui::Key::{A, D, E, Q, S, W};
        let local = glam::Vec3::new(key(D) - key(A), key(E) - key(Q), key(S) - key(W));
        if local != glam::Vec3::ZERO {
            session.camera.fly(local, dt);
        }
    }
    if let Some(m) = &state.message {
        ui.colored_label(egui::Color32::LIGHT_RED, m);
    }
}

/// Which resource is shown, and how: exposure, channel and range.
fn show_controls(ui: &mut egui::Ui, session: &mut Session, state: &mut ViewportState) {
    let textures: Vec<String> = session
        .live
        .plan()
        .map(|p| {
            p.resources
                .iter()
                .filter(|r| matches!(r.desc, kiln_graph::plan::ResourceShape::Texture { .. }))
                .map(|r| r.name.to_string())
                .collect()
        })
        .unwrap_or_default();
    ui.horizontal(|ui| {
        let before = state.shown.clone();
        egui::ComboBox::from_label("shown")
            .selected_text(state.shown.clone().unwrap_or_else(|| "output".into()))
            .show_ui(ui, |ui| {
                ui.selectable_value(&mut state.shown, None, "output");
                for t in &textures {
                    ui.selectable_value(&mut state.shown, Some(t.clone()), t);
                }
            });
        if state.shown != before {
            // Only the shown intermediate is copied, and only while it is shown.
            session.captures = state.shown.iter().cloned().collect();
            state.settings = None;
        }
        if let Some(settings) = &mut state.settings {
            ui.add(
                egui::DragValue::new(&mut settings.exposure_ev)
                    .speed(0.05)
                    .prefix("EV "),
            );
            egui::ComboBox::from_id_salt("channel")
                .selected_text(format!("{:?}", settings.channel))
                .show_ui(ui, |ui| {
                    for c in [Channel::Rgb, Channel::R, Channel::G, Channel::B, Channel::A] {
                        ui.selectable_value(&mut settings.channel, c, format!("{c:?}"));
                    }
                });
            ui.add(
                egui::DragValue::new(&mut settings.range.0)
                    .speed(0.01)
                    .prefix("from "),
            );
            ui.add(
                egui::DragValue::new(&mut settings.range.1)
                    .speed(0.01)
                    .prefix("to "),
            );
            ui.checkbox(&mut settings.srgb_encode, "sRGB");
        }
    });
}
