//! The inspector: typed widgets for the selected pass's parameters (from its kind's schema,
//! or its shader's params struct), the selected resource's format and size, and the
//! selected entity's transform and light. Every edit goes into the document, so it reaches
//! the next frame and the undo history.

use crate::entity_edit::EntityEdit;
use crate::graph_edit;
use crate::session::{Selection, Session};
use kiln_graph::desc::ParamLiteral;
use kiln_graph::plan::outcome::ParamValue;

pub fn show(ui: &mut egui::Ui, session: &mut Session) {
    match session.selection.clone() {
        Selection::Nothing => {
            ui.label("Select a pass on the canvas, a resource in the timeline, or an entity in the outliner.");
        }
        Selection::Pass(pass) => pass_inspector(ui, session, &pass),
        Selection::Resource(name) => resource_inspector(ui, session, &name),
        Selection::Entity(entity) => entity_inspector(ui, session, entity),
    }
}

fn literal_of(value: &ParamValue) -> ParamLiteral {
    match value {
        ParamValue::Bool(b) => ParamLiteral::Bool(*b),
        ParamValue::U32(v) => ParamLiteral::Int(*v as i64),
        ParamValue::I32(v) => ParamLiteral::Int(*v as i64),
        ParamValue::F32(v) => ParamLiteral::Float(*v as f64),
        ParamValue::Vec(v) => ParamLiteral::Vector(v.iter().map(|&x| x as f64).collect()),
        ParamValue::Enum(n) => ParamLiteral::Name(n.clone()),
    }
}

fn pass_inspector(ui: &mut egui::Ui, session: &mut Session, pass: &str) {
    let Some(compiled) = &session.compiled else {
        return;
    };
    let Some(desc) = compiled
        .desc
        .as_ref()
        .and_then(|d| d.passes.iter().find(|p| &*p.name.value == pass))
        .cloned()
    else {
        ui.label(format!("`{pass}` is not in the graph any more"));
        return;
    };
    ui.heading(pass);
    ui.label(format!("kind: {}", desc.kind.value));
    if let Some(s) = &desc.shader {
        ui.label(format!("shader: {}", s.value));
    }
    let planned = session
        .live
        .plan()
        .and_then(|p| p.passes.iter().find(|pp| &*pp.name == pass))
        .map(|p| p.params.clone());
    let culled = compiled
        .plan
        .as_ref()
        .and_then(|p| p.culled.iter().find(|c| &*c.pass == pass))
        .map(|c| c.reason.clone());
    if let Some(why) = culled {
        ui.colored_label(egui::Color32::GRAY, format!("culled: {why}"));
    }
    let schema = kiln_graph::kinds::kind(&desc.kind.value).and_then(|k| k.params);
    let written: Vec<(String, ParamLiteral)> = desc
        .params
        .iter()
        .map(|p| (p.name.value.clone(), p.value.value.clone()))
        .collect();
    let mut names: Vec<String> = match schema {
        Some(s) => s.iter().map(|p| p.name.to_string()).collect(),
        None => planned.iter().flatten().map(|(n, _)| n.clone()).collect(),
    };
    for (n, _) in &written {
        if !names.contains(n) {
            names.push(n.clone());
        }
    }
    ui.separator();
    let mut edit: Option<(String, ParamLiteral, bool)> = None;
    let mut reset: Option<String> = None;
    egui::Grid::new("params").num_columns(3).show(ui, |ui| {
        for name in &names {
            let current = written
                .iter()
                .find(|(n, _)| n == name)
                .map(|(_, v)| v.clone())
                .or_else(|| {
                    planned
                        .iter()
                        .flatten()
                        .find(|(n, _)| n == name)
                        .map(|(_, v)| literal_of(v))
                })
                .or_else(|| {
                    schema?
                        .iter()
                        .find(|p| p.name == name)
                        .map(|p| match p.default {
                            kiln_graph::kinds::ParamDefault::Bool(b) => ParamLiteral::Bool(b),
                            kiln_graph::kinds::ParamDefault::Number(x) => ParamLiteral::Float(x),
                            kiln_graph::kinds::ParamDefault::Name(n) => {
                                ParamLiteral::Name(n.to_string())
                            }
                        })
                });
            let Some(current) = current else { continue };
            let info = schema.and_then(|s| s.iter().find(|p| p.name == name));
            let label = ui.label(name);
            if let Some(info) = info {
                label.on_hover_text(info.doc);
            }
            let ty = info.map(|i| i.ty);
            let integer = matches!(
                ty,
                Some(kiln_graph::desc::ParamType::U32 | kiln_graph::desc::ParamType::I32)
            );
            let changed = match current.clone() {
                ParamLiteral::Bool(mut b) => ui
                    .checkbox(&mut b, "")
                    .changed()
                    .then_some((ParamLiteral::Bool(b), true)),
                ParamLiteral::Int(_) | ParamLiteral::Typed(_, _)
                    if integer || matches!(current, ParamLiteral::Int(_)) =>
                {
                    let mut v = match current {
                        ParamLiteral::Int(i) => i,
                        ParamLiteral::Typed(_, x) => x as i64,
                        _ => 0,
                    };
                    let mut drag = egui::DragValue::new(&mut v);
                    if let Some((lo, hi)) = info.and_then(|i| i.range) {
                        drag = drag.range(lo as i64..=hi as i64);
                    }
                    let r = ui.add(drag);
                    r.changed()
                        .then(|| (ParamLiteral::Int(v), r.drag_started() || !r.dragged()))
                }
                ParamLiteral::Float(x) | ParamLiteral::Typed(_, x) => {
                    let mut v = x;
                    let mut drag = egui::DragValue::new(&mut v).speed((x.abs() * 0.01).max(0.001));
                    if let Some((lo, hi)) = info.and_then(|i| i.range) {
                        drag = drag.range(lo..=hi);
                    }
                    let r = ui.add(drag);
                    r.changed()
                        .then(|| (ParamLiteral::Float(v), r.drag_started() || !r.dragged()))
                }
                ParamLiteral::Name(n) => {
                    let mut chosen = n.clone();
                    let choices = info.map(|i| i.choices).unwrap_or(&[]);
                    egui::ComboBox::from_id_salt(("enum", name))
                        .selected_text(&chosen)
                        .show_ui(ui, |ui| {
                            for c in choices {
                                ui.selectable_value(&mut chosen, c.to_string(), *c);
                            }
                        });
                    (chosen != n).then_some((ParamLiteral::Name(chosen), true))
                }
                ParamLiteral::Vector(items) => {
                    let mut items = items.clone();
                    let mut changed = false;
                    ui.horizontal(|ui| {
                        for x in &mut items {
                            changed |= ui.add(egui::DragValue::new(x).speed(0.01)).changed();
                        }
                    });
                    changed.then_some((ParamLiteral::Vector(items), true))
                }
                ParamLiteral::Int(_) | ParamLiteral::Text(_) => {
                    ui.label(format!("{current:?}"));
                    None
                }
            };
            if let Some((value, discrete)) = changed {
                edit = Some((name.clone(), value, discrete));
            }
            // A value the file writes can be taken out, so the pass takes its default.
            if written.iter().any(|(n, _)| n == name)
                && ui
                    .small_button("default")
                    .on_hover_text("remove it from the file")
                    .clicked()
            {
                reset = Some(name.clone());
            }
            ui.end_row();
        }
    });
    ui.separator();
    for (title, accesses) in [("reads:", &desc.reads), ("writes:", &desc.writes)] {
        ui.label(title);
        for a in accesses {
            ui.label(format!(
                "  {} ({})",
                a.resource.value,
                a.access.value.name()
            ));
        }
    }
    if let Some(name) = reset {
        let pass = pass.to_string();
        session.edit_graph(|t| graph_edit::reset_param(t, &pass, &name));
    }
    if let Some((name, value, discrete)) = edit {
        let pass = pass.to_string();
        let edit = |t: &str| graph_edit::set_param(t, &pass, &name, &value);
        // A drag is one undo step: the first change of it records one, the rest follow it.
        if discrete {
            session.edit_graph(edit);
        } else {
            session.edit_graph_continuing(edit);
        }
    }
}

fn resource_inspector(ui: &mut egui::Ui, session: &mut Session, name: &str) {
    ui.heading(name);
    let Some(plan) = session.live.plan() else {
        return;
    };
    let Some(r) = plan.resources.iter().find(|r| &*r.name == name) else {
        ui.label("not in the running plan (unused or culled)");
        return;
    };
    ui.label(format!("origin: {:?}", r.origin));
    ui.label(format!("shape: {:?}", r.desc));
    ui.label(format!("usages: {:?}", r.usages));
    ui.label(format!(
        "lifetime: passes {}..={}",
        r.lifetime.first, r.lifetime.last
    ));
    ui.label(format!("{} bytes ({} in the heap)", r.bytes, r.heap_bytes));
    if let Some(offset) = r.heap_offset {
        ui.label(format!("heap offset: {offset}"));
    }
}

fn entity_inspector(ui: &mut egui::Ui, session: &mut Session, entity: usize) {
    let Some(scene) = &session.live.scene else {
        return;
    };
    let Some(e) = scene.entities.get(entity) else {
        ui.label("no such entity");
        return;
    };
    ui.heading(&e.name);
    let (scale, rotation, translation) = e.local.to_scale_rotation_translation();
    let (yaw, pitch, roll) = rotation.to_euler(glam::EulerRot::YXZ);
    let light = e.light.and_then(|l| scene.lights.get(l)).cloned();
    let editable = session
        .entity_paths
        .get(entity)
        .is_some_and(|p| p.is_some());
    if !editable {
        ui.label("This entity comes from a model (or a glTF scene): it is shown, not edited.");
    }
    let mut t = translation.to_array();
    let mut r = [yaw.to_degrees(), pitch.to_degrees(), roll.to_degrees()];
    let mut s = scale.to_array();
    let mut edit = None;
    ui.add_enabled_ui(editable, |ui| {
        egui::Grid::new("transform").num_columns(2).show(ui, |ui| {
            ui.label("translation");
            if let Some(step) = vector(ui, &mut t, 0.05) {
                edit = Some((EntityEdit::Translation(t.into()), step));
            }
            ui.end_row();
            ui.label("rotation (yaw, pitch, roll °)");
            if let Some(step) = vector(ui, &mut r, 0.5) {
                edit = Some((EntityEdit::Rotation(r), step));
            }
            ui.end_row();
            ui.label("scale");
            if let Some(step) = vector(ui, &mut s, 0.01) {
                edit = Some((EntityEdit::Scale(s.into()), step));
            }
            ui.end_row();
            if let Some(light) = &light {
                ui.label("light colour");
                let mut c = light.color.to_array();
                if ui.color_edit_button_rgb(&mut c).changed() {
                    edit = Some((EntityEdit::LightColor(c.into()), true));
                }
                ui.end_row();
                ui.label(
                    if matches!(light.kind, kiln_scene::LightKind::Directional { .. }) {
                        "illuminance (lux)"
                    } else {
                        "intensity (cd)"
                    },
                );
                let mut v = light.intensity;
                let speed = (v * 0.01).max(0.01);
                let r = ui.add(
                    egui::DragValue::new(&mut v)
                        .speed(speed)
                        .range(0.0..=f32::MAX),
                );
                if r.changed() {
                    edit = Some((
                        EntityEdit::LightIntensity(v),
                        r.drag_started() || !r.dragged(),
                    ));
                }
                ui.end_row();
            }
        });
    });
    if let Some((edit, undo_step)) = edit {
        if undo_step {
            session.edit_entity(entity, edit);
        } else {
            session.edit_entity_continuing(entity, edit);
        }
    }
}

/// Three drag values; when one changed, whether the change starts an undo step (a click
/// or typed value, or the first change of a drag) or continues a drag.
fn vector(ui: &mut egui::Ui, v: &mut [f32; 3], speed: f64) -> Option<bool> {
    let mut changed = None;
    ui.horizontal(|ui| {
        for x in v.iter_mut() {
            let r = ui.add(egui::DragValue::new(x).speed(speed));
            if r.changed() {
                changed = Some(r.drag_started() || !r.dragged());
            }
        }
    });
    changed
}
