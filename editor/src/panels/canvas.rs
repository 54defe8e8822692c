//! The graph canvas: passes as nodes with typed pins, wires coloured by access, culled
//! passes greyed with their reason on hover, diagnostics on their nodes. Pan and zoom come
//! from `egui::Scene`; dragging a node moves it, dragging from an output pin to a node
//! connects, dragging a wire's end off an input pin disconnects it (or moves it to the
//! pass it is dropped on), shift-drag on the background selects a box, Delete removes the
//! selection.

use crate::graph_edit::{self, Direction, NewPass};
use crate::graph_view::{
    GraphView, HEADER_HEIGHT, NODE_WIDTH, PIN_SPACING, access_rgb, node_height,
};
use crate::session::{Selection, Session};
use egui::{Color32, Pos2, Rect, Sense, Stroke, StrokeKind, Vec2, pos2, vec2};
use std::collections::BTreeSet;

#[derive(Default)]
pub struct CanvasState {
    /// `None` until the first frame fits the graph in view.
    pub scene_rect: Option<Rect>,
    /// From the canvas's coordinates to the window's, as the last frame drew it (what a
    /// test needs to point at a pin, whose accessible rect is in canvas coordinates).
    pub to_window: Option<egui::emath::TSTransform>,
    pub selected: BTreeSet<String>,
    /// An output pin being dragged to a reader: (node, pin).
    wire_from: Option<(usize, usize)>,
    /// A wire's end picked up from an input pin: (node, pin).
    wire_end: Option<(usize, usize)>,
    box_from: Option<Pos2>,
    pub palette_query: String,
}

fn pin_pos(origin: [f32; 2], index: usize, output: bool) -> Pos2 {
    let x = if output {
        origin[0] + NODE_WIDTH
    } else {
        origin[0]
    };
    pos2(
        x,
        origin[1] + HEADER_HEIGHT + PIN_SPACING * (index as f32 + 0.5),
    )
}

/// The pointer in the canvas's coordinates (the scene layer is transformed).
fn canvas_pointer(ui: &egui::Ui) -> Option<Pos2> {
    let pointer = ui.ctx().pointer_latest_pos()?;
    Some(
        ui.ctx()
            .layer_transform_from_global(ui.layer_id())
            .map_or(pointer, |t| t * pointer),
    )
}

/// The node whose box holds `at`, if any.
fn node_under(view: &GraphView, positions: &[[f32; 2]], at: Pos2) -> Option<usize> {
    view.nodes.iter().enumerate().position(|(i, n)| {
        Rect::from_min_size(
            pos2(positions[i][0], positions[i][1]),
            vec2(NODE_WIDTH, node_height(n)),
        )
        .contains(at)
    })
}

/// A pin's response, named for accessibility ("tonemap reads hdr"): how a screen reader,
/// and a test, finds it.
fn pin_widget(
    ui: &egui::Ui,
    at: Pos2,
    id: egui::Id,
    sense: Sense,
    label: String,
) -> egui::Response {
    let response = ui.interact(Rect::from_center_size(at, Vec2::splat(12.0)), id, sense);
    response.widget_info(|| egui::WidgetInfo::labeled(egui::Role::Button, true, &label));
    response
}

fn color(rgb: [u8; 3]) -> Color32 {
    Color32::from_rgb(rgb[0], rgb[1], rgb[2])
}

pub fn show(ui: &mut egui::Ui, session: &mut Session, state: &mut CanvasState) {
    let (Some(compiled), true) = (&session.compiled, true) else {
        ui.label("no graph");
        return;
    };
    let Some(desc) = &compiled.desc else {
        ui.colored_label(Color32::LIGHT_RED, "The graph does not parse:");
        for d in compiled.errors() {
            ui.label(compiled.describe(d));
        }
        return;
    };
    let view = GraphView::of(desc, compiled);
    ui.horizontal(|ui| {
        palette(ui, session, state, &view);
        if ui.button("Fit").clicked() {
            state.scene_rect = None;
        }
        if ui.button("Auto layout").clicked() {
            let mut doc = session.doc.clone();
            doc.layout = view.auto_layout();
            session.commit(doc);
        }
        ui.label(format!(
            "{} passes, {} culled",
            view.nodes.len(),
            view.nodes.iter().filter(|n| n.culled.is_some()).count()
        ));
    });
    let positions = view.positions(&session.doc.layout);
    if state.scene_rect.is_none() {
        state.scene_rect = Some(bounds(&view, &positions));
    }
    let mut actions: Vec<Action> = Vec::new();
    let scene = egui::Scene::new().zoom_range(0.1..=4.0);
    let mut scene_rect = state.scene_rect.unwrap_or(Rect::ZERO);
    scene.show(ui, &mut scene_rect, |ui| {
        state.to_window = ui.ctx().layer_transform_to_global(ui.layer_id());
        // The background is made first so that the nodes and pins made after it are on
        // top of it: egui gives a press to the topmost widget under the pointer.
        let background = ui.interact(
            ui.clip_rect(),
            ui.scope_id().with("canvas-background"),
            Sense::click_and_drag(),
        );
        let painter = ui.painter().clone();
        for w in &view.wires {
            let from = pin_pos(positions[w.from.0], w.from.1, true);
            let to = pin_pos(positions[w.to.0], w.to.1, false);
            let access = view.nodes[w.to.0].inputs[w.to.1].access;
            let culled =
                view.nodes[w.from.0].culled.is_some() || view.nodes[w.to.0].culled.is_some();
            let mut c = color(access_rgb(access));
            if culled {
                c = c.gamma_multiply(0.3);
            }
            // A wire a diagnostic is about is drawn red and thick.
            let (c, width) = if w.error {
                (Color32::from_rgb(255, 70, 70), 3.5)
            } else {
                (c, 2.0)
            };
            let bend = ((to.x - from.x).abs() * 0.5).max(30.0);
            let curve = egui::epaint::CubicBezierShape::from_points_stroke(
                [from, from + vec2(bend, 0.0), to - vec2(bend, 0.0), to],
                false,
                Color32::TRANSPARENT,
                Stroke::new(width, c),
            );
            painter.add(curve);
        }
        for (i, node) in view.nodes.iter().enumerate() {
            let origin = positions[i];
            let rect = Rect::from_min_size(
                pos2(origin[0], origin[1]),
                vec2(NODE_WIDTH, node_height(node)),
            );
            let id = ui.scope_id().with(("node", &node.pass));
            let response = ui.interact(rect, id, Sense::click_and_drag());
            let selected = state.selected.contains(&node.pass);
            let has_error = node.diagnostics.iter().any(|(e, _)| *e);
            let fill = if node.culled.is_some() {
                Color32::from_gray(45)
            } else {
                Color32::from_gray(70)
            };
            let outline = if has_error {
                Stroke::new(2.5, Color32::from_rgb(255, 80, 80))
            } else if selected {
                Stroke::new(2.0, Color32::from_rgb(255, 210, 90))
            } else {
                Stroke::new(1.0, Color32::from_gray(120))
            };
            painter.rect(rect, 4.0, fill, outline, StrokeKind::Inside);
            let text_color = if node.culled.is_some() {
                Color32::from_gray(130)
            } else {
                Color32::WHITE
            };
            painter.text(
                rect.min + vec2(6.0, 4.0),
                egui::Align2::LEFT_TOP,
                &node.pass,
                egui::FontId::proportional(13.0),
                text_color,
            );
            let subtitle = node.shader.clone().unwrap_or_else(|| node.kind.clone());
            painter.text(
                pos2(rect.max.x - 6.0, rect.min.y + 6.0),
                egui::Align2::RIGHT_TOP,
                subtitle,
                egui::FontId::proportional(9.0),
                Color32::from_gray(170),
            );
            for (p, pin) in node.inputs.iter().enumerate() {
                let at = pin_pos(origin, p, false);
                let dangling = view.dangling.contains(&(i, p));
                painter.circle_filled(at, 4.5, color(access_rgb(pin.access)));
                if dangling {
                    painter.circle_stroke(
                        at,
                        7.0,
                        Stroke::new(2.0, Color32::from_rgb(255, 80, 80)),
                    );
                }
                painter.text(
                    at + vec2(8.0, 0.0),
                    egui::Align2::LEFT_CENTER,
                    &pin.resource,
                    egui::FontId::proportional(10.0),
                    text_color,
                );
                let pin_response = pin_widget(
                    ui,
                    at,
                    id.with(("in", p)),
                    Sense::click_and_drag(),
                    format!("{} reads {}", node.pass, pin.resource),
                );
                if pin_response.drag_started() {
                    state.wire_end = Some((i, p));
                }
                if pin_response.secondary_clicked() {
                    actions.push(Action::Disconnect(
                        node.pass.clone(),
                        Direction::Reads,
                        pin.resource.clone(),
                    ));
                }
                pin_response.on_hover_text(format!(
                    "{} reads `{}` ({}); drag the wire off to disconnect it or onto another pass to move it, or right-click to disconnect",
                    node.pass,
                    pin.resource,
                    pin.access.name()
                ));
            }
            for (p, pin) in node.outputs.iter().enumerate() {
                let at = pin_pos(origin, p, true);
                painter.circle_filled(at, 4.5, color(access_rgb(pin.access)));
                painter.text(
                    at - vec2(8.0, 0.0),
                    egui::Align2::RIGHT_CENTER,
                    &pin.resource,
                    egui::FontId::proportional(10.0),
                    text_color,
                );
                let pin_response = pin_widget(
                    ui,
                    at,
                    id.with(("out", p)),
                    Sense::drag(),
                    format!("{} writes {}", node.pass, pin.resource),
                );
                if pin_response.drag_started() {
                    state.wire_from = Some((i, p));
                }
                pin_response.on_hover_text(format!(
                    "{} writes `{}` ({}); drag to a pass to connect",
                    node.pass,
                    pin.resource,
                    pin.access.name()
                ));
            }
            let mut hover = String::new();
            if let Some(why) = &node.culled {
                hover.push_str(&format!("culled: {why}\n"));
            }
            for (_, d) in &node.diagnostics {
                hover.push_str(d);
                hover.push('\n');
            }
            let response = if hover.is_empty() {
                response
            } else {
                response.on_hover_text(hover.trim_end())
            };
            if response.drag_started() {
                session.undo.add_undo(&session.doc);
            }
            if response.dragged() {
                let d = response.drag_delta();
                session.set_node_position(&node.pass, [origin[0] + d.x, origin[1] + d.y], false);
            }
            if response.drag_stopped() {
                session.undo.add_undo(&session.doc);
            }
            if response.clicked() {
                if !ui.input(|i| i.modifiers.shift) {
                    state.selected.clear();
                }
                state.selected.insert(node.pass.clone());
                session.selection = Selection::Pass(node.pass.clone());
            }
        }
        // A wire being dragged from an output pin.
        if let Some((from, pin)) = state.wire_from {
            let start = pin_pos(positions[from], pin, true);
            if let Some(pointer) = canvas_pointer(ui) {
                painter.line_segment([start, pointer], Stroke::new(2.0, Color32::WHITE));
                if ui.input(|i| i.pointer.any_released()) {
                    if let Some(t) = node_under(&view, &positions, pointer)
                        && t != from
                    {
                        let resource = view.nodes[from].outputs[pin].resource.clone();
                        actions.push(Action::Connect(view.nodes[t].pass.clone(), resource));
                    }
                    state.wire_from = None;
                }
            }
        }
        // A wire's end being dragged off an input pin.
        if let Some((node, pin)) = state.wire_end {
            let start = pin_pos(positions[node], pin, false);
            if let Some(pointer) = canvas_pointer(ui) {
                let input = &view.nodes[node].inputs[pin];
                painter.line_segment(
                    [start, pointer],
                    Stroke::new(2.0, color(access_rgb(input.access))),
                );
                if ui.input(|i| i.pointer.any_released()) {
                    let pass = view.nodes[node].pass.clone();
                    let resource = input.resource.clone();
                    match node_under(&view, &positions, pointer) {
                        // Dropped back on its own pass: nothing changes.
                        Some(t) if t == node => {}
                        Some(t) => actions.push(Action::MoveRead(
                            pass,
                            view.nodes[t].pass.clone(),
                            resource,
                        )),
                        None => actions.push(Action::Disconnect(pass, Direction::Reads, resource)),
                    }
                    state.wire_end = None;
                }
            }
        }
        // Box selection with shift-drag on the background.
        if background.drag_started() && ui.input(|i| i.modifiers.shift) {
            state.box_from = background.interact_pointer_pos();
        }
        if let (Some(from), Some(now)) = (state.box_from, background.interact_pointer_pos()) {
            let rect = Rect::from_two_pos(from, now);
            painter.rect_stroke(
                rect,
                0.0,
                Stroke::new(1.0, Color32::from_rgb(255, 210, 90)),
                StrokeKind::Inside,
            );
            if background.drag_stopped() {
                state.selected = view
                    .nodes
                    .iter()
                    .enumerate()
                    .filter(|(i, _)| rect.contains(pos2(positions[*i][0], positions[*i][1])))
                    .map(|(_, n)| n.pass.clone())
                    .collect();
                state.box_from = None;
            }
        }
        if background.clicked() {
            state.selected.clear();
        }
    });
    state.scene_rect = Some(scene_rect);
    if ui.input(|i| i.key_pressed(egui::Key::Delete))
        && !state.selected.is_empty()
        && !ui.ctx().egui_wants_keyboard_input()
    {
        for pass in std::mem::take(&mut state.selected) {
            actions.push(Action::Delete(pass));
        }
    }
    for action in actions {
        match action {
            Action::Connect(pass, resource) => {
                session.edit_graph(|t| {
                    graph_edit::connect(t, &pass, Direction::Reads, &resource, "Sampled")
                });
            }
            Action::Disconnect(pass, direction, resource) => {
                session.edit_graph(|t| graph_edit::disconnect(t, &pass, direction, &resource));
            }
            Action::MoveRead(from, to, resource) => {
                session.edit_graph(|t| graph_edit::move_read(t, &from, &to, &resource));
            }
            Action::Delete(pass) => {
                if session.edit_graph(|t| graph_edit::delete_pass(t, &pass)) {
                    session.log(crate::log::Level::Info, format!("deleted pass `{pass}`"));
                }
            }
        }
    }
}

/// The rectangle that holds every node, with a margin: the view a graph opens in.
fn bounds(view: &GraphView, positions: &[[f32; 2]]) -> Rect {
    let mut rect = Rect::NOTHING;
    for (n, p) in view.nodes.iter().zip(positions) {
        rect = rect.union(Rect::from_min_size(
            pos2(p[0], p[1]),
            vec2(NODE_WIDTH, node_height(n)),
        ));
    }
    if rect.is_positive() {
        rect.expand(40.0)
    } else {
        Rect::from_min_size(Pos2::ZERO, vec2(800.0, 600.0))
    }
}

enum Action {
    Connect(String, String),
    Disconnect(String, Direction, String),
    /// A read moved from one pass to another: (from, to, resource).
    MoveRead(String, String, String),
    Delete(String),
}

/// The searchable palette of kinds and shaders; choosing one appends a pass.
fn palette(ui: &mut egui::Ui, session: &mut Session, state: &mut CanvasState, view: &GraphView) {
    ui.menu_button("Add pass", |ui| {
        ui.add(
            egui::TextEdit::singleline(&mut state.palette_query)
                .hint_text("search kinds and shaders"),
        );
        let query = state.palette_query.to_lowercase();
        let taken: Vec<String> = view.nodes.iter().map(|n| n.pass.clone()).collect();
        let mut choice = None;
        egui::ScrollArea::vertical()
            .max_height(300.0)
            .show(ui, |ui| {
                for kind in kiln_graph::kinds::kind_names() {
                    let schema = kiln_graph::kinds::kind(kind);
                    if schema.is_some_and(|s| s.needs_shader) || !kind.contains(&query) {
                        continue;
                    }
                    if ui.button(format!("kind: {kind}")).clicked() {
                        choice = Some(NewPass {
                            name: graph_edit::unused_name(&taken, kind),
                            kind: kind.to_string(),
                            shader: None,
                        });
                    }
                }
                let shaders = session.library.shader_paths().unwrap_or_default();
                for shader in shaders
                    .iter()
                    .filter(|s| !s.starts_with("common/") && !s.starts_with("scene/"))
                {
                    if !shader.to_lowercase().contains(&query) {
                        continue;
                    }
                    for kind in ["fullscreen", "compute"] {
                        if ui.button(format!("{kind}: {shader}")).clicked() {
                            let stem = shader.trim_end_matches(".wgsl").replace('/', "_");
                            choice = Some(NewPass {
                                name: graph_edit::unused_name(&taken, &stem),
                                kind: kind.to_string(),
                                shader: Some(shader.clone()),
                            });
                        }
                    }
                }
            });
        if let Some(new) = choice {
            if session.edit_graph(|t| graph_edit::add_pass(t, &new)) {
                session.selection = Selection::Pass(new.name.clone());
                session.log(
                    crate::log::Level::Info,
                    format!("added pass `{}`", new.name),
                );
            }
            ui.close();
        }
    });
}
