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
    pub message: Option<String>,
    /// The split view's other graph, when one is chosen.
    pub comparison: Option<crate::compare::Comparison>,
    pub difference: Option<MeasuredDifference>,
    pub other_frame: Option<egui::TextureHandle>,
    pub heatmap: Option<egui::TextureHandle>,
}

/// The split view's difference, with the two frames it was measured on.
pub struct MeasuredDifference {
    pub difference: crate::compare::Difference,
    /// The shown frame's and the other graph's RGBA8 bytes.
    pub of_frames: (Vec<u8>, Vec<u8>),
}

pub fn show(ui: &mut egui::Ui, session: &mut Session, state: &mut ViewportState) {
    ui.horizontal_wrapped(|ui| {
        ui.selectable_value(&mut session.camera.mode, CameraMode::Orbit, "Orbit");
        ui.selectable_value(&mut session.camera.mode, CameraMode::Fly, "Fly");
        if ui.button("Scene camera").clicked() {
            session.reset_camera();
        }
        ui.checkbox(&mut session.paused, "Pause")
            .on_hover_text("Stop rendering frames; edits still compile and apply");
        let duration = session.live.animation_duration();
        if duration > 0.0 {
            let clock = &mut session.animation;
            let label = if clock.playing {
                "Pause animation"
            } else {
                "Play animation"
            };
            if ui.button(label).clicked() {
                clock.playing = !clock.playing;
            }
            let mut time = clock.time;
            let scrub = ui.add(
                egui::Slider::new(&mut time, 0.0..=duration)
                    .suffix(" s")
                    .text("animation time"),
            );
            if scrub.changed() {
                clock.seek(time, duration);
            }
        }
        if let Some(plan) = session.live.plan() {
            ui.label(format!("{} at {}x{}", plan.graph, plan.width, plan.height));
        }
        if let Some(e) = session.plan_error.as_ref().or(session.scene_error.as_ref()) {
            ui.colored_label(egui::Color32::LIGHT_RED, "error")
                .on_hover_text(e);
        }
    });
    if let Some((progress, seconds)) = session.scene_loading() {
        let (done, expected) = progress.counts();
        let bar = egui::ProgressBar::new(progress.fraction().unwrap_or(0.0))
            .text(format!(
                "loading {}: {} ({done} of {expected}, {seconds:.1} s)",
                session.files.scene.display(),
                progress.current()
            ))
            .animate(true);
        ui.add(bar);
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
    let mut shown = Vec2::new(size.0 as f32 / ppp, size.1 as f32 / ppp);
    if state.comparison.is_some() {
        // Side by side, each as wide as half the panel, the heatmap and figures below.
        let half_width = ((ui.available_width() - 12.0) * 0.5).max(16.0);
        shown = Vec2::new(half_width, half_width * shown.y / shown.x.max(1.0));
        split_view(ui, session, state, id, shown);
        return;
    }
    let response = ui.add(egui::Image::new((id, shown)).sense(egui::Sense::click_and_drag()));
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
    ui.horizontal_wrapped(|ui| {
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
        let others: Vec<std::path::PathBuf> =
            session.others.iter().map(|o| o.path.clone()).collect();
        if !others.is_empty() {
            let current = state.comparison.as_ref().map(|c| c.graph.clone());
            let mut chosen = current.clone();
            let name = |p: &std::path::Path| {
                p.file_name()
                    .map(|n| n.to_string_lossy().into_owned())
                    .unwrap_or_default()
            };
            egui::ComboBox::from_label("split with")
                .selected_text(chosen.as_deref().map(name).unwrap_or_else(|| "none".into()))
                .show_ui(ui, |ui| {
                    ui.selectable_value(&mut chosen, None, "none");
                    for o in &others {
                        ui.selectable_value(&mut chosen, Some(o.clone()), name(o));
                    }
                });
            if chosen != current {
                state.comparison = chosen.and_then(|p| match crate::compare::Comparison::new(p) {
                    Ok(c) => Some(c),
                    Err(e) => {
                        session.log(crate::log::Level::Error, e);
                        None
                    }
                });
                state.difference = None;
            }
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

/// The shown graph and the other one side by side, with where and how much they differ,
/// and what each costs.
fn split_view(
    ui: &mut egui::Ui,
    session: &Session,
    state: &ViewportState,
    shown_id: egui::TextureId,
    half: Vec2,
) {
    let Some(comparison) = &state.comparison else {
        return;
    };
    let name = |p: &std::path::Path| {
        p.file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default()
    };
    ui.horizontal_wrapped(|ui| {
        ui.vertical(|ui| {
            ui.label(name(&session.files.graph));
            ui.image((shown_id, half));
        });
        ui.vertical(|ui| {
            ui.label(name(&comparison.graph));
            match &state.other_frame {
                Some(t) => {
                    ui.image((t.id(), half));
                }
                None => {
                    ui.label(
                        comparison
                            .error
                            .clone()
                            .unwrap_or_else(|| "no frame yet".into()),
                    );
                }
            }
        });
    });
    ui.horizontal_wrapped(|ui| {
        if let Some(h) = &state.heatmap {
            ui.image((h.id(), half * 0.5));
        }
        ui.vertical(|ui| {
            if let Some(d) = state.difference.as_ref().map(|m| &m.difference) {
                ui.label(format!(
                    "FLIP mean {:.4}, PSNR {}; mean {:.3} steps, max {}, {} pixels over 3 steps (heatmap full scale: {} steps)",
                    d.flip_mean,
                    d.psnr_db.map_or("infinite (equal frames)".to_string(), |p| format!("{p:.2} dB")),
                    d.mean_steps,
                    d.max_steps,
                    d.pixels_over_3_steps,
                    kiln_compare::images::HEATMAP_FULL_SCALE_STEPS
                ));
            }
            let mib = |p: Option<&kiln_graph::Plan>| p.map_or(0.0, |p| p.memory.heap_bytes as f64 / (1024.0 * 1024.0));
            let ms = session.profile.frames.back().map_or(0.0, |f| f.passes.iter().map(|(_, ms)| ms).sum::<f64>());
            ui.label(format!("{}: {ms:.2} ms GPU, {:.2} MiB transient", name(&session.files.graph), mib(session.live.plan())));
            ui.label(format!(
                "{}: {:.2} ms GPU, {:.2} MiB transient",
                name(&comparison.graph),
                comparison.times.total_ms(),
                mib(comparison.executor.as_ref().map(|e| &e.plan))
            ));
        });
    });
}
