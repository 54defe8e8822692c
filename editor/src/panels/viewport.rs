//! The viewport: the current graph's frame on the current scene, from the editor's own
//! camera (drag to orbit or look, scroll to zoom, WASD/QE to fly), with the pixel under the
//! cursor read out.

use crate::camera::CameraMode;
use crate::display::Display;
use crate::session::Session;
use egui::Vec2;

#[derive(Default)]
pub struct ViewportState {
    pub display: Option<Display>,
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
        if let Some(plan) = session.live.plan() {
            ui.label(format!("{} at {}x{}", plan.graph, plan.width, plan.height));
        }
        if let Some(e) = session.plan_error.as_ref().or(session.scene_error.as_ref()) {
            ui.colored_label(egui::Color32::LIGHT_RED, "⚠")
                .on_hover_text(e);
        }
    });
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
            let px = ((p.x - response.rect.min.x) * ppp) as u32;
            let py = ((p.y - response.rect.min.y) * ppp) as u32;
            response.on_hover_text(format!("pixel ({px}, {py})"));
        }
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
