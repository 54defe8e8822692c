//! Pictures of the editor for the docs, drawn by egui_kittest's wgpu renderer on the same
//! code the window runs: `cargo run -p kiln-editor --example screenshots -- OUT_DIR`.
//! It writes the editor on forward_plus and the courtyard with a pass selected, an
//! entity selected, an intermediate shown, and the split view against forward_plus_no_ao.

use egui_kittest::Harness;
use kiln_editor::document::DocumentFiles;
use kiln_editor::session::Selection;
use kiln_editor::{EditorApp, Session};
use std::path::PathBuf;

fn steps(h: &mut Harness<'static, EditorApp>, n: usize) {
    for _ in 0..n {
        h.step();
    }
}

fn main() {
    let out = PathBuf::from(
        std::env::args()
            .nth(1)
            .unwrap_or_else(|| "editor-shots".into()),
    );
    std::fs::create_dir_all(&out).unwrap();
    let gpu = kiln_render::Gpu::headless().expect("a GPU adapter");
    let setup = kiln_editor::window::wgpu_setup(&gpu);
    let files = DocumentFiles {
        graph: "graphs/forward_plus.graph.ron".into(),
        scene: "assets/scenes/courtyard.scene.ron".into(),
    };
    let mut session = Session::open(gpu, files, "shaders".as_ref()).unwrap();
    session
        .open_also("graphs/forward_plus_no_ao.graph.ron".as_ref())
        .unwrap();
    let mut h = Harness::builder()
        .with_size(egui::vec2(1600.0, 900.0))
        .with_accessibility_check(false)
        .wgpu_setup(setup)
        .build_eframe(|_cc| EditorApp::new(session, None, None));
    while h.state().session.frames == 0 {
        h.step();
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let shoot = |h: &mut Harness<'static, EditorApp>, name: &str| {
        steps(h, 3);
        let image = h.render().expect("the harness renders");
        let path = out.join(format!("{name}.png"));
        image.save(&path).unwrap();
        println!("{}", path.display());
    };
    h.state_mut().session.selection = Selection::Pass("tonemap".into());
    h.state_mut()
        .panels
        .canvas
        .selected
        .insert("tonemap".into());
    shoot(&mut h, "pass_selected");
    let ball = h
        .state()
        .session
        .live
        .scene
        .as_ref()
        .unwrap()
        .entities
        .iter()
        .position(|e| e.name == "spot_pillar")
        .unwrap();
    h.state_mut().session.selection = Selection::Entity(ball);
    shoot(&mut h, "entity_selected");
    h.state_mut().panels.viewport.shown = Some("ao".into());
    h.state_mut().panels.viewport.settings = None;
    h.state_mut().session.captures = vec!["ao".into()];
    shoot(&mut h, "intermediate_ao");
    h.state_mut().panels.viewport.shown = None;
    h.state_mut().panels.viewport.settings = None;
    h.state_mut().session.captures.clear();
    h.state_mut().panels.viewport.comparison = Some(
        kiln_editor::compare::Comparison::new("graphs/forward_plus_no_ao.graph.ron".into())
            .unwrap(),
    );
    shoot(&mut h, "split_view");
}
