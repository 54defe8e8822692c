//! The outliner: the scene's entity tree. Select, rename, add (a primitive, a light, a glTF
//! file) and delete; edits go to the scene text.

use crate::scene_text_edit;
use crate::session::{Selection, Session};

#[derive(Default)]
pub struct OutlinerState {
    pub renaming: Option<(usize, String)>,
    pub model_path: String,
}

pub fn show(ui: &mut egui::Ui, session: &mut Session, state: &mut OutlinerState) {
    let Some(scene) = &session.live.scene else {
        ui.label(
            session
                .scene_error
                .clone()
                .unwrap_or_else(|| "no scene".into()),
        );
        return;
    };
    if let Some(e) = &session.scene_error {
        ui.colored_label(egui::Color32::LIGHT_RED, e);
    }
    let paths = session.entity_paths.clone();
    let mut actions = TreeActions::default();
    let roots: Vec<usize> = (0..scene.entities.len())
        .filter(|&i| scene.entities[i].parent.is_none())
        .collect();
    egui::ScrollArea::vertical()
        .auto_shrink([false, true])
        .max_height(ui.available_height() - 60.0)
        .show(ui, |ui| {
            for root in roots {
                tree(ui, session, state, scene, &paths, root, &mut actions);
            }
        });
    ui.separator();
    ui.horizontal(|ui| {
        if ui.button("+ Cube").clicked() {
            add(session, "Entity(\n    name: \"cube\",\n    translation: (0.0, 0.5, 0.0),\n    mesh: Cube(size: (1.0, 1.0, 1.0)),\n)");
        }
        if ui.button("+ Sphere").clicked() {
            add(session, "Entity(\n    name: \"sphere\",\n    translation: (0.0, 1.0, 0.0),\n    mesh: Sphere(radius: 0.5),\n)");
        }
        if ui.button("+ Point light").clicked() {
            add(session, "Entity(\n    name: \"light\",\n    translation: (0.0, 2.0, 0.0),\n    light: Point(color: (1.0, 1.0, 1.0), intensity: 100.0, range: 10.0),\n)");
        }
    });
    ui.horizontal(|ui| {
        ui.add(egui::TextEdit::singleline(&mut state.model_path).hint_text("path/to/model.gltf"));
        if ui.button("+ glTF").clicked() && !state.model_path.is_empty() {
            let model = kiln_graph::syntax::literal::string_literal(&state.model_path);
            add(
                session,
                &format!("Entity(\n    name: \"model\",\n    model: {model},\n)"),
            );
        }
    });
    let TreeActions {
        select,
        delete,
        rename,
        reparent,
    } = actions;
    if let Some((entity, parent)) = reparent {
        session
            .edit_scene_text(|t| scene_text_edit::reparent_entity(t, &entity, parent.as_deref()));
    }
    if let Some(i) = select {
        session.selection = Selection::Entity(i);
    }
    if let Some(path) = delete {
        session.edit_scene_text(|t| scene_text_edit::delete_entity(t, &path));
        session.selection = Selection::Nothing;
    }
    if let Some((path, name)) = rename {
        session.edit_scene_text(|t| scene_text_edit::rename_entity(t, &path, &name));
    }
}

fn add(session: &mut Session, entity: &str) {
    session.edit_scene_text(|t| scene_text_edit::add_entity(t, entity));
}

type Path = Vec<kiln_graph::syntax::Step>;

/// What a click in the tree asked for.
#[derive(Default)]
struct TreeActions {
    select: Option<usize>,
    delete: Option<Path>,
    rename: Option<(Path, String)>,
    /// An entity to move, and the entity to move it under (`None`: the top level).
    reparent: Option<(Path, Option<Path>)>,
}

fn row(
    ui: &mut egui::Ui,
    selected: bool,
    state: &mut OutlinerState,
    scene: &kiln_scene::Scene,
    paths: &[Option<Path>],
    i: usize,
    out: &mut TreeActions,
) {
    let path = paths.get(i).and_then(|p| p.as_ref());
    let e = &scene.entities[i];
    if let Some((at, name)) = &mut state.renaming
        && *at == i
    {
        let r = ui.text_edit_singleline(name);
        if r.lost_focus() {
            if let Some(p) = path {
                out.rename = Some((p.clone(), name.clone()));
            }
            state.renaming = None;
        }
        return;
    }
    let mut label = e.name.clone();
    if e.light.is_some() {
        label.push_str("  (light)");
    }
    if e.camera.is_some() {
        label.push_str("  (camera)");
    }
    let r = ui.selectable_label(selected, &label);
    if r.clicked() {
        out.select = Some(i);
    }
    if let Some(path) = path {
        r.context_menu(|ui| {
            if ui.button("Rename").clicked() {
                state.renaming = Some((i, e.name.clone()));
                ui.close();
            }
            if ui.button("Delete").clicked() {
                out.delete = Some(path.clone());
                ui.close();
            }
            ui.menu_button("Move under", |ui| {
                if ui.button("(top level)").clicked() {
                    out.reparent = Some((path.clone(), None));
                    ui.close();
                }
                for (j, other) in paths.iter().enumerate() {
                    let Some(other) = other else { continue };
                    if j != i
                        && !other.starts_with(path)
                        && ui.button(&scene.entities[j].name).clicked()
                    {
                        out.reparent = Some((path.clone(), Some(other.clone())));
                        ui.close();
                    }
                }
            });
        });
    }
}

fn tree(
    ui: &mut egui::Ui,
    session: &Session,
    state: &mut OutlinerState,
    scene: &kiln_scene::Scene,
    paths: &[Option<Path>],
    i: usize,
    out: &mut TreeActions,
) {
    let e = &scene.entities[i];
    let selected = session.selection == Selection::Entity(i);
    row(ui, selected, state, scene, paths, i, out);
    if !e.children.is_empty() {
        ui.indent(("children", i), |ui| {
            for &c in &e.children {
                tree(ui, session, state, scene, paths, c, out);
            }
        });
    }
}
