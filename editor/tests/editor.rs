//! The real editor driven through egui_kittest on lavapipe: opening, parameter and entity
//! edits reaching the next frame, the palette, deleting with undo, hot reload of a broken
//! file, saving, and recovery.

mod support;

use egui_kittest::kittest::Queryable;
use kiln_editor::dock::Panel;
use kiln_editor::entity_edit::EntityEdit;
use kiln_editor::graph_edit::{self, Direction};
use kiln_editor::graph_view::GraphView;
use kiln_editor::session::Selection;
use kiln_graph::desc::ParamLiteral;
use support::*;

#[test]
fn opens_a_graph_and_draws_every_panel_with_a_frame() {
    let dir = scratch("open");
    let mut h = editor(&dir.join("graphs/forward_plus.graph.ron"), &courtyard());
    steps(&mut h, 2);
    let app = h.state();
    assert!(
        app.session.frames >= 3,
        "frames rendered: {}",
        app.session.frames
    );
    assert!(
        app.session
            .compiled
            .as_ref()
            .is_some_and(|c| c.plan.is_some()),
        "forward_plus compiles"
    );
    for panel in Panel::ALL {
        assert!(
            app.panels.drawn.iter().any(|(p, _)| *p == panel),
            "{} did not draw",
            panel.title()
        );
    }
    let frame = frame_bytes(app);
    let m = mean(&frame);
    assert!(m > 20.0 && m < 235.0, "the frame is blank (mean {m})");
    // The panels whose contents change run to run (GPU times, the log's clock) are masked.
    let masked: Vec<egui::Rect> = app
        .panels
        .drawn
        .iter()
        .filter(|(p, _)| matches!(p, Panel::Profiler | Panel::Log))
        .map(|(_, r)| *r)
        .collect();
    for r in masked {
        h.mask(r);
    }
    h.snapshot("open_forward_plus_courtyard");
}

#[test]
fn a_parameter_edit_is_in_the_next_frame_and_equals_a_fresh_open() {
    let dir = scratch("param");
    let graph = dir.join("graphs/forward_plus.graph.ron");
    let mut h = editor(&graph, &courtyard());
    h.state_mut().session.selection = Selection::Pass("tonemap".into());
    steps(&mut h, 1);
    let before = frame_bytes(h.state());
    let edited = h.state_mut().session.edit_graph(|t| {
        graph_edit::set_param(t, "tonemap", "exposure_ev", &ParamLiteral::Float(1.5))
    });
    assert!(edited);
    // One frame: the edit is in it.
    steps(&mut h, 1);
    let after = frame_bytes(h.state());
    assert!(
        mean(&after) > mean(&before) + 5.0,
        "exposure +1.5 EV brightens: {} -> {}",
        mean(&before),
        mean(&after)
    );
    let reuse = h.state().session.live.reuse;
    assert_eq!(
        reuse.created, 0,
        "a parameter edit makes no pass anew: {reuse:?}"
    );
    assert!(reuse.params_in_place >= 1, "{reuse:?}");
    // The same text opened afresh renders the same frame.
    let text = h.state().session.doc.graph.clone();
    let fresh_graph = dir.join("graphs/fresh.graph.ron");
    std::fs::write(&fresh_graph, &text).unwrap();
    let mut fresh = editor(&fresh_graph, &courtyard());
    steps(&mut fresh, 1);
    // Both viewports have the same size, so the plans match.
    assert_eq!(
        frame_bytes(fresh.state()),
        after,
        "a live edit renders what a fresh open renders"
    );
}

#[test]
fn a_pass_added_from_the_palette_and_connected_reaches_the_plan() {
    let dir = scratch("palette");
    let graph = dir.join("graphs/minimal.graph.ron");
    let mut h = editor(&graph, &courtyard());
    h.get_by_label("Add pass").click();
    steps(&mut h, 2);
    h.get_by_label("kind: copy").click();
    steps(&mut h, 2);
    let app = h.state();
    let desc = app
        .session
        .compiled
        .as_ref()
        .and_then(|c| c.desc.as_ref())
        .expect("parses");
    assert!(
        desc.passes
            .iter()
            .any(|p| &*p.name.value == "copy" && p.kind.value == "copy"),
        "the palette added a copy pass"
    );
    assert_eq!(app.session.selection, Selection::Pass("copy".into()));
    // Connect it: it reads the HDR target, as a drag from `hdr`'s output pin does.
    h.state_mut()
        .session
        .edit_graph(|t| graph_edit::connect(t, "copy", Direction::Reads, "hdr", "CopySrc"));
    steps(&mut h, 1);
    let app = h.state();
    let desc = app
        .session
        .compiled
        .as_ref()
        .and_then(|c| c.desc.as_ref())
        .unwrap();
    let copy = desc
        .passes
        .iter()
        .find(|p| &*p.name.value == "copy")
        .unwrap();
    assert_eq!(copy.reads.len(), 1);
    assert_eq!(copy.reads[0].resource.value, "hdr");
    let view = GraphView::of(desc, app.session.compiled.as_ref().unwrap());
    assert!(
        view.wires
            .iter()
            .any(|w| view.nodes[w.to.0].pass == "copy" && w.resource == "hdr"),
        "the canvas draws the new wire"
    );
}

#[test]
fn deleting_a_pass_marks_its_dangling_consumer_and_undo_restores_it() {
    let dir = scratch("delete");
    let graph = dir.join("graphs/minimal.graph.ron");
    let mut h = editor(&graph, &courtyard());
    let original = h.state().session.doc.graph.clone();
    h.state_mut()
        .panels
        .canvas
        .selected
        .insert("forward".into());
    h.key_press(egui::Key::Delete);
    steps(&mut h, 2);
    let app = h.state();
    let compiled = app.session.compiled.as_ref().unwrap();
    let desc = compiled.desc.as_ref().unwrap();
    assert!(
        !desc.passes.iter().any(|p| &*p.name.value == "forward"),
        "the pass is gone"
    );
    let view = GraphView::of(desc, compiled);
    let marked: Vec<&str> = view
        .dangling
        .iter()
        .map(|(n, _)| view.nodes[*n].pass.as_str())
        .chain(
            view.nodes
                .iter()
                .filter(|n| n.diagnostics.iter().any(|(e, _)| *e))
                .map(|n| n.pass.as_str()),
        )
        .collect();
    assert!(
        !marked.is_empty(),
        "a consumer of what `forward` wrote is marked on the canvas"
    );
    // The frame goes on with the last good plan.
    assert!(
        app.session
            .live
            .plan()
            .is_some_and(|p| p.passes.iter().any(|pp| &*pp.name == "forward"))
    );
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::Z);
    steps(&mut h, 2);
    assert_eq!(
        h.state().session.doc.graph,
        original,
        "undo restores the pass, byte for byte"
    );
    h.key_press_modifiers(
        egui::Modifiers::COMMAND | egui::Modifiers::SHIFT,
        egui::Key::Z,
    );
    steps(&mut h, 1);
    assert!(
        !h.state().session.doc.graph.contains("name: \"forward\""),
        "redo deletes it again"
    );
}

#[test]
fn entity_transform_and_light_edits_are_in_the_next_frame_in_place() {
    let dir = scratch("entity");
    let scene = dir.join("small.scene.ron");
    std::fs::write(&scene, SMALL_SCENE).unwrap();
    let mut h = editor(&dir.join("graphs/minimal.graph.ron"), &scene);
    let before = frame_bytes(h.state());
    let made = (
        h.state().session.live.scenes_uploaded,
        h.state().session.live.executors_made,
    );
    let cube = h
        .state()
        .session
        .live
        .scene
        .as_ref()
        .unwrap()
        .entities
        .iter()
        .position(|e| e.name == "cube")
        .unwrap();
    h.state_mut().session.selection = Selection::Entity(cube);
    h.state_mut().session.edit_entity(
        cube,
        EntityEdit::Translation(glam::Vec3::new(1.0, 0.5, 0.0)),
    );
    steps(&mut h, 1);
    let moved = frame_bytes(h.state());
    assert_ne!(moved, before, "the moved cube is in the next frame");
    let text = h.state().session.doc.scene.clone().unwrap();
    let changed: Vec<(&str, &str)> = SMALL_SCENE
        .lines()
        .zip(text.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(
        changed,
        vec![(
            "            translation: (0.0, 0.5, 0.0),",
            "            translation: (1.0, 0.5, 0.0),"
        )]
    );
    let lamp = h
        .state()
        .session
        .live
        .scene
        .as_ref()
        .unwrap()
        .entities
        .iter()
        .position(|e| e.name == "lamp")
        .unwrap();
    // Exposure is metered from the brightest light, so a brighter lamp alone leaves the
    // frame as it was; a bluer one shows.
    h.state_mut()
        .session
        .edit_entity(lamp, EntityEdit::LightColor(glam::Vec3::new(0.2, 0.3, 1.0)));
    steps(&mut h, 1);
    let bluer = frame_bytes(h.state());
    let blue_minus_red = |f: &[u8]| {
        f.chunks(4).map(|p| p[2] as f64 - p[0] as f64).sum::<f64>() / (f.len() / 4) as f64
    };
    assert!(
        blue_minus_red(&bluer) > blue_minus_red(&moved) + 5.0,
        "a bluer lamp: blue - red {} -> {}",
        blue_minus_red(&moved),
        blue_minus_red(&bluer)
    );
    assert!(
        h.state()
            .session
            .doc
            .scene
            .as_ref()
            .unwrap()
            .contains("color: (0.2, 0.3, 1.0)")
    );
    // The edits reached the GPU in place: no scene upload, no new executor.
    assert_eq!(
        (
            h.state().session.live.scenes_uploaded,
            h.state().session.live.executors_made
        ),
        made
    );
}

#[test]
fn a_broken_graph_file_keeps_the_last_frame_and_fixing_it_recovers() {
    let dir = scratch("reload");
    let graph = dir.join("graphs/minimal.graph.ron");
    let good = std::fs::read_to_string(&graph).unwrap();
    let mut h = editor(&graph, &courtyard());
    let frames = h.state().session.frames;
    std::fs::write(
        &graph,
        good.replace("kind: \"depth_prepass\"", "kind: \"depth_prepass\",,"),
    )
    .unwrap();
    assert!(
        until(&mut h, |a| a
            .session
            .compiled
            .as_ref()
            .is_some_and(|c| c.errors().next().is_some())),
        "the broken file is reloaded and its error reported"
    );
    let app = h.state();
    let compiled = app.session.compiled.as_ref().unwrap();
    let error = compiled.describe(compiled.errors().next().unwrap());
    let line = 1 + good[..good.find("kind: \"depth_prepass\"").unwrap()]
        .matches('\n')
        .count();
    assert!(
        error.contains(&format!("minimal.graph.ron:{line}:")),
        "the error is spanned at file:line:col (line {line}): {error}"
    );
    assert!(app.session.frames > frames, "frames go on");
    assert!(
        app.session.live.plan().is_some(),
        "the last good graph keeps running"
    );
    std::fs::write(&graph, &good).unwrap();
    assert!(
        until(&mut h, |a| a.session.compiled.as_ref().is_some_and(|c| c
            .errors()
            .next()
            .is_none()
            && c.plan.is_some())),
        "fixing the file recovers"
    );
    assert_eq!(h.state().session.doc.graph, good);
    // Each reload is an undo step: undo goes back to the broken text, then to the good.
    h.state_mut().session.undo();
    assert!(
        h.state()
            .session
            .doc
            .graph
            .contains("kind: \"depth_prepass\",,"),
        "undo across the reload"
    );
    h.state_mut().session.redo();
    assert_eq!(h.state().session.doc.graph, good);
}

#[test]
fn saving_with_no_edit_leaves_the_file_and_one_edit_is_a_one_line_diff() {
    let dir = scratch("save");
    let graph = dir.join("graphs/forward_plus.graph.ron");
    let original = std::fs::read_to_string(&graph).unwrap();
    let mut h = editor(&graph, &courtyard());
    h.get_by_label("Save").click();
    steps(&mut h, 1);
    assert_eq!(std::fs::read_to_string(&graph).unwrap(), original);
    // An edit made and taken back by hand is no edit: the same bytes.
    let s = &mut h.state_mut().session;
    s.edit_graph(|t| {
        graph_edit::set_param(t, "shadows", "split_lambda", &ParamLiteral::Float(0.5))
    });
    s.edit_graph(|t| {
        graph_edit::set_param(t, "shadows", "split_lambda", &ParamLiteral::Float(0.75))
    });
    assert_eq!(s.doc.graph, original);
    s.edit_graph(|t| {
        graph_edit::set_param(t, "shadows", "split_lambda", &ParamLiteral::Float(0.5))
    });
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::S);
    steps(&mut h, 2);
    let saved = std::fs::read_to_string(&graph).unwrap();
    let diff: Vec<(&str, &str)> = original
        .lines()
        .zip(saved.lines())
        .filter(|(a, b)| a != b)
        .collect();
    assert_eq!(original.lines().count(), saved.lines().count());
    assert_eq!(diff.len(), 1, "one line changed: {diff:?}");
    assert!(diff[0].1.contains("\"split_lambda\": 0.5"), "{diff:?}");
    assert!(!h.state().session.is_dirty());
    // The editor's own save is no reload: no new undo step, no log of a reload.
    steps(&mut h, 5);
    assert!(
        !h.state()
            .session
            .log
            .entries
            .iter()
            .any(|e| e.text.starts_with("reloaded"))
    );
}

#[test]
fn a_graph_that_does_not_parse_is_never_written() {
    let dir = scratch("unparsable");
    let graph = dir.join("graphs/minimal.graph.ron");
    let original = std::fs::read_to_string(&graph).unwrap();
    let mut h = editor(&graph, &courtyard());
    let s = &mut h.state_mut().session;
    let mut doc = s.doc.clone();
    doc.graph.push_str(")))");
    s.commit(doc);
    assert!(s.save(true).is_err());
    assert_eq!(std::fs::read_to_string(&graph).unwrap(), original);
    // A graph that parses but does not compile asks first.
    let s = &mut h.state_mut().session;
    s.undo();
    s.edit_graph(|t| graph_edit::delete_pass(t, "prepass"));
    steps(&mut h, 1);
    assert!(h.state_mut().session.save(false).is_err());
    assert!(
        h.state().session.confirm_invalid_save,
        "the save asks first"
    );
    steps(&mut h, 3);
    h.get_by_label("Save anyway").click();
    steps(&mut h, 1);
    assert!(
        !std::fs::read_to_string(&graph)
            .unwrap()
            .contains("name: \"prepass\"")
    );
}

#[test]
fn unsaved_edits_are_recovered_after_the_editor_dies() {
    let dir = scratch("recover");
    let graph = dir.join("graphs/minimal.graph.ron");
    let edited = {
        let mut h = editor(&graph, &courtyard());
        let s = &mut h.state_mut().session;
        s.edit_graph(|t| {
            graph_edit::set_param(t, "shadows", "split_lambda", &ParamLiteral::Float(0.25))
        });
        s.autosave_now();
        let doc = s.doc.clone();
        // Killed: nothing saved, the harness dropped without closing.
        std::mem::forget(h);
        doc
    };
    // A kill in the middle of the next autosave leaves a half-written temporary file; the
    // recovery file itself is whole.
    let recovery = kiln_editor::recovery::recovery_path(&graph);
    std::fs::write(
        kiln_editor::save::temporary_path(&recovery),
        b"(graph_path: \"trunc",
    )
    .unwrap();
    let mut h = editor(&graph, &courtyard());
    assert_eq!(
        h.state().session.recovery_offer.as_ref(),
        Some(&edited),
        "the editor offers the unsaved edits"
    );
    h.get_by_label("Recover").click();
    steps(&mut h, 2);
    assert_eq!(h.state().session.doc, edited);
    assert!(
        h.state().session.is_dirty(),
        "recovered edits are unsaved until saved"
    );
}

#[test]
fn a_broken_shader_keeps_the_last_frame_and_fixing_it_recovers() {
    let dir = scratch("shader");
    let shaders = dir.join("shaders");
    copy_tree(&workspace().join("shaders"), &shaders);
    let (session, setup) = open_session_with_shaders(
        &dir.join("graphs/minimal.graph.ron"),
        &courtyard(),
        &shaders,
    );
    let mut h = harness(session, setup);
    let tonemap = shaders.join("tonemap.wgsl");
    let good = std::fs::read_to_string(&tonemap).unwrap();
    std::fs::write(&tonemap, good.replacen("fn ", "fn fn ", 1)).unwrap();
    assert!(
        until(&mut h, |a| a.session.compiled.as_ref().is_some_and(|c| c
            .errors()
            .any(|d| c.describe(d).contains("tonemap.wgsl")))),
        "the shader's error is reported, spanned in the shader"
    );
    let frames = h.state().session.frames;
    steps(&mut h, 2);
    assert!(
        h.state().session.frames > frames,
        "the last good graph keeps rendering"
    );
    std::fs::write(&tonemap, &good).unwrap();
    assert!(
        until(&mut h, |a| a
            .session
            .compiled
            .as_ref()
            .is_some_and(|c| c.errors().next().is_none())),
        "fixing the shader recovers"
    );
}

#[test]
fn node_positions_are_saved_beside_the_graph_and_restored_on_open() {
    let dir = scratch("layout");
    let graph = dir.join("graphs/minimal.graph.ron");
    let original = std::fs::read_to_string(&graph).unwrap();
    {
        let mut h = editor(&graph, &courtyard());
        h.state_mut()
            .session
            .set_node_position("tonemap", [123.0, -45.5], true);
        h.get_by_label("Save").click();
        steps(&mut h, 1);
    }
    assert_eq!(
        std::fs::read_to_string(&graph).unwrap(),
        original,
        "the graph file stays clean"
    );
    let layout = dir.join("graphs/minimal.layout.ron");
    assert!(
        std::fs::read_to_string(&layout)
            .unwrap()
            .contains("tonemap")
    );
    let h = editor(&graph, &courtyard());
    assert_eq!(
        h.state().session.doc.layout.nodes.get("tonemap"),
        Some(&[123.0, -45.5])
    );
    // A hostile layout file is refused with its position, and the graph still opens.
    std::fs::write(&layout, "(nodes: {\"tonemap\": (1.0, 2.0, 3.0)}").unwrap();
    let h = editor(&graph, &courtyard());
    assert!(h.state().session.doc.layout.nodes.is_empty());
    assert!(
        h.state()
            .session
            .log
            .entries
            .iter()
            .any(|e| e.text.contains("minimal.layout.ron:1:")),
        "the error has file:line:col"
    );
}

#[test]
fn any_intermediate_can_be_shown_and_its_texels_read() {
    let dir = scratch("intermediate");
    let mut h = editor(&dir.join("graphs/forward_plus.graph.ron"), &courtyard());
    let output = frame_bytes(h.state());
    h.state_mut().panels.viewport.shown = Some("normals".into());
    h.state_mut().session.captures = vec!["normals".into()];
    steps(&mut h, 3);
    let app = h.state();
    let executor = app.session.live.executor().unwrap();
    assert!(
        executor.captured_texture("normals").is_some(),
        "the shown resource is captured"
    );
    let shown = kiln_render::readback::read_texture(
        &app.session.live.gpu,
        app.panels.viewport.display.as_ref().unwrap().target(),
    )
    .unwrap();
    assert_ne!(
        shown.bytes, output,
        "the viewport shows the normals, not the output"
    );
    // The readout under the cursor is the captured texel's value.
    h.state_mut().panels.viewport.hovered_texel = Some((200, 150));
    steps(&mut h, 1);
    let app = h.state();
    let captured = app
        .session
        .live
        .executor()
        .unwrap()
        .captured_texture("normals")
        .unwrap();
    let expected =
        kiln_render::readback::pixel_value(&app.session.live.gpu, captured, 200, 150).unwrap();
    let (at, value) = app.panels.viewport.readout.expect("a readout");
    assert_eq!(at, (200, 150));
    assert_eq!(value, expected);
    assert!(
        value[0] != 0.0 || value[1] != 0.0,
        "the normals texel is not empty: {value:?}"
    );
    // Shown back to the output, nothing is captured any more.
    h.state_mut().panels.viewport.shown = None;
    h.state_mut().session.captures.clear();
    steps(&mut h, 2);
    assert!(
        h.state()
            .session
            .live
            .executor()
            .unwrap()
            .captured_texture("normals")
            .is_none()
    );
    let display = h.state().panels.viewport.display.as_ref().unwrap().target();
    let shown = kiln_render::readback::read_texture(&h.state().session.live.gpu, display).unwrap();
    // The output is Rgba8UnormSrgb; the display shows its stored bytes.
    assert_eq!(
        shown.bytes,
        frame_bytes(h.state()),
        "the output is shown as stored"
    );
}

#[test]
fn one_key_switches_the_viewport_between_open_graphs_and_keeps_their_edits() {
    let dir = scratch("switch");
    let mut h = editor(&dir.join("graphs/minimal.graph.ron"), &courtyard());
    h.state_mut()
        .session
        .open_also(&dir.join("graphs/forward_plus.graph.ron"))
        .unwrap();
    h.state_mut().session.edit_graph(|t| {
        graph_edit::set_param(t, "shadows", "split_lambda", &ParamLiteral::Float(0.25))
    });
    let minimal_edited = h.state().session.doc.graph.clone();
    let minimal_frame = frame_bytes(h.state());
    h.key_press(egui::Key::F2);
    steps(&mut h, 2);
    assert_eq!(h.state().session.live.plan().unwrap().graph, "forward_plus");
    assert_ne!(frame_bytes(h.state()), minimal_frame);
    h.key_press(egui::Key::F2);
    steps(&mut h, 2);
    assert_eq!(h.state().session.live.plan().unwrap().graph, "minimal");
    assert_eq!(
        h.state().session.doc.graph,
        minimal_edited,
        "the unsaved edit waited"
    );
}

#[test]
fn a_panel_that_panics_is_reported_and_the_edits_are_autosaved_first() {
    let dir = scratch("panic");
    let graph = dir.join("graphs/minimal.graph.ron");
    let mut h = editor(&graph, &courtyard());
    h.state_mut().session.edit_graph(|t| {
        graph_edit::set_param(t, "shadows", "split_lambda", &ParamLiteral::Float(0.3))
    });
    let edited = h.state().session.doc.clone();
    h.state_mut().panels.fail_panel = Some(Panel::Inspector);
    steps(&mut h, 2);
    let app = h.state();
    assert!(
        app.session
            .log
            .entries
            .iter()
            .any(|e| e.text.contains("the Inspector panel failed"))
    );
    assert!(
        app.panels.drawn.iter().any(|(p, _)| *p == Panel::Viewport),
        "the other panels go on"
    );
    let files = app.session.files.clone();
    let recovered = kiln_editor::recovery::read(&files)
        .expect("a recovery file")
        .expect("it reads");
    assert_eq!(
        recovered, edited,
        "the document was autosaved before the panic unwound"
    );
}

#[test]
fn the_split_view_shows_two_graphs_and_where_they_differ() {
    let dir = scratch("split");
    let mut h = editor(&dir.join("graphs/forward_plus.graph.ron"), &courtyard());
    std::fs::copy(
        dir.join("graphs/forward_plus.graph.ron"),
        dir.join("graphs/same.graph.ron"),
    )
    .unwrap();
    h.state_mut()
        .session
        .open_also(&dir.join("graphs/forward_plus_no_ao.graph.ron"))
        .unwrap();
    h.state_mut()
        .session
        .open_also(&dir.join("graphs/same.graph.ron"))
        .unwrap();
    // The same graph on the same scene and camera: no difference at all.
    h.state_mut().panels.viewport.comparison =
        Some(kiln_editor::compare::Comparison::new(dir.join("graphs/same.graph.ron")).unwrap());
    steps(&mut h, 3);
    let d = h
        .state()
        .panels
        .viewport
        .difference
        .as_ref()
        .map(|m| m.difference.clone())
        .expect("a difference is measured");
    assert_eq!(
        (d.max_steps, d.pixels_over_3_steps, d.flip_mean),
        (0, 0, 0.0),
        "a graph against itself"
    );
    // Without AO, the contact shadows go: the heatmap finds them.
    h.state_mut().panels.viewport.comparison = Some(
        kiln_editor::compare::Comparison::new(dir.join("graphs/forward_plus_no_ao.graph.ron"))
            .unwrap(),
    );
    steps(&mut h, 3);
    let app = h.state();
    let d = app
        .panels
        .viewport
        .difference
        .as_ref()
        .map(|m| m.difference.clone())
        .expect("a difference is measured");
    assert!(
        d.max_steps > 3 && d.pixels_over_3_steps > 100 && d.flip_mean > 0.0,
        "AO's difference is seen: {} max, {} pixels",
        d.max_steps,
        d.pixels_over_3_steps
    );
    let c = app.panels.viewport.comparison.as_ref().unwrap();
    assert!(
        c.times.passes.len() < app.session.live.plan().unwrap().passes.len(),
        "each graph's own times"
    );
    assert!(app.panels.viewport.heatmap.is_some() && app.panels.viewport.other_frame.is_some());
}

#[test]
fn the_inspector_takes_a_written_parameter_out_of_the_file() {
    let dir = scratch("reset");
    let mut h = editor(&dir.join("graphs/minimal.graph.ron"), &courtyard());
    h.state_mut().session.selection = Selection::Pass("shadows".into());
    steps(&mut h, 2);
    // cascades, split_lambda and max_distance are written: each has its button.
    let buttons = h.get_all_by_label("default").count();
    assert_eq!(buttons, 3);
    h.get_all_by_label("default").next().unwrap().click();
    steps(&mut h, 2);
    let text = &h.state().session.doc.graph;
    assert!(
        text.contains("params: {\"split_lambda\": 0.75, \"max_distance\": 60.0}"),
        "{text}"
    );
}

#[test]
fn a_drag_of_an_entity_is_one_undo_step() {
    let dir = scratch("drag");
    let scene = dir.join("small.scene.ron");
    std::fs::write(&scene, SMALL_SCENE).unwrap();
    let mut h = editor(&dir.join("graphs/minimal.graph.ron"), &scene);
    let cube = h
        .state()
        .session
        .live
        .scene
        .as_ref()
        .unwrap()
        .entities
        .iter()
        .position(|e| e.name == "cube")
        .unwrap();
    let s = &mut h.state_mut().session;
    s.edit_entity(
        cube,
        EntityEdit::Translation(glam::Vec3::new(0.1, 0.5, 0.0)),
    );
    s.edit_entity_continuing(
        cube,
        EntityEdit::Translation(glam::Vec3::new(0.2, 0.5, 0.0)),
    );
    s.edit_entity_continuing(
        cube,
        EntityEdit::Translation(glam::Vec3::new(0.3, 0.5, 0.0)),
    );
    assert!(
        s.doc
            .scene
            .as_ref()
            .unwrap()
            .contains("translation: (0.3, 0.5, 0.0)")
    );
    s.undo();
    assert_eq!(
        s.doc.scene.as_deref(),
        Some(SMALL_SCENE),
        "one undo takes the whole drag back"
    );
}

#[test]
fn a_diagnostic_about_an_access_marks_its_wire() {
    let dir = scratch("wire");
    let mut h = editor(&dir.join("graphs/minimal.graph.ron"), &courtyard());
    let s = &mut h.state_mut().session;
    let mut doc = s.doc.clone();
    assert!(doc.graph.contains("reads: {\"hdr\": Sampled}"));
    doc.graph = doc.graph.replace(
        "reads: {\"hdr\": Sampled}",
        "reads: {\"hdr\": Sampled(Uint)}",
    );
    s.commit(doc);
    steps(&mut h, 1);
    let app = h.state();
    let compiled = app.session.compiled.as_ref().unwrap();
    assert!(
        compiled.errors().next().is_some(),
        "a float texture read as Uint is an error"
    );
    let view = GraphView::of(compiled.desc.as_ref().unwrap(), compiled);
    let marked: Vec<&str> = view
        .wires
        .iter()
        .filter(|w| w.error)
        .map(|w| w.resource.as_str())
        .collect();
    assert_eq!(marked, vec!["hdr"], "only the wire the error is about");
}

#[test]
fn an_entity_moves_under_another_with_its_text() {
    let dir = scratch("reparent");
    let scene = dir.join("small.scene.ron");
    std::fs::write(&scene, SMALL_SCENE).unwrap();
    let mut h = editor(&dir.join("graphs/minimal.graph.ron"), &scene);
    let paths = {
        let s = &h.state().session;
        kiln_editor::scene_text_edit::entity_paths(
            s.doc.scene.as_ref().unwrap(),
            s.live.scene.as_ref().unwrap(),
        )
    };
    let names: Vec<String> = h
        .state()
        .session
        .live
        .scene
        .as_ref()
        .unwrap()
        .entities
        .iter()
        .map(|e| e.name.clone())
        .collect();
    let at = |n: &str| {
        paths[names.iter().position(|e| e == n).unwrap()]
            .clone()
            .unwrap()
    };
    // The lamp (after the cube in the list) moves under the cube.
    let (lamp, cube) = (at("lamp"), at("cube"));
    h.state_mut()
        .session
        .edit_scene_text(|t| kiln_editor::scene_text_edit::reparent_entity(t, &lamp, Some(&cube)));
    assert!(
        until(&mut h, |a| a.session.live.scene.as_ref().is_some_and(|s| {
            let lamp = s.entities.iter().find(|e| e.name == "lamp").unwrap();
            lamp.parent.is_some_and(|p| s.entities[p].name == "cube")
        })),
        "the scene loads with the lamp under the cube"
    );
    let text = h.state().session.doc.scene.clone().unwrap();
    assert!(
        text.contains("            children: [\n                Entity(\n                    name: \"lamp\",\n"),
        "indented as a child of the cube: {text}"
    );
    assert!(
        text.contains("intensity: 60.0, range: 10.0)"),
        "the lamp's text moved as written"
    );
    // Moving an entity under itself is refused; back to the top level works.
    let s = &h.state().session;
    let paths = kiln_editor::scene_text_edit::entity_paths(&text, s.live.scene.as_ref().unwrap());
    let names: Vec<String> = s
        .live
        .scene
        .as_ref()
        .unwrap()
        .entities
        .iter()
        .map(|e| e.name.clone())
        .collect();
    let at = |n: &str| {
        paths[names.iter().position(|e| e == n).unwrap()]
            .clone()
            .unwrap()
    };
    assert!(
        kiln_editor::scene_text_edit::reparent_entity(&text, &at("cube"), Some(&at("lamp")))
            .is_err()
    );
    let back = kiln_editor::scene_text_edit::reparent_entity(&text, &at("lamp"), None).unwrap();
    assert!(kiln_scene::parse_scene_text(&back, &scene).is_ok());
}

#[test]
fn a_scene_loads_beside_the_ui_with_a_bar_that_fills() {
    let (session, setup) =
        open_session(&workspace().join("graphs/minimal.graph.ron"), &courtyard());
    // Building the harness runs the first UI frame: it starts the load and draws the bar,
    // and it returned while the load was still in flight.
    let mut h = harness_before_first_frame(session, setup);
    assert!(h.state().session.live.scene.is_none());
    h.get_by_label_contains("loading");
    let progress = h.state().session.scene_loading().unwrap().0.clone();
    let mut seen = Vec::new();
    assert!(
        until(&mut h, |a| {
            if let Some((p, _)) = a.session.scene_loading() {
                seen.push(p.counts());
            }
            a.session.frames > 0
        }),
        "the scene loads and a frame renders"
    );
    assert!(
        seen.windows(2).all(|w| w[0].0 <= w[1].0),
        "the count only goes up: {seen:?}"
    );
    // The courtyard's one texture file, then the image-based lighting and the upload.
    assert_eq!(progress.counts(), (3, 3));
    assert!(
        h.query_by_label_contains("loading").is_none(),
        "the bar goes when the scene is in"
    );
}

#[test]
fn a_model_the_scene_reads_changing_on_disk_loads_the_scene_again() {
    let dir = scratch("model_reload");
    let model = dir.join("box.gltf");
    let red = std::fs::read_to_string(
        workspace().join("../shared/assets/gltf/Box/glTF-Embedded/Box.gltf"),
    )
    .unwrap();
    std::fs::write(&model, &red).unwrap();
    let scene = dir.join("boxed.scene.ron");
    std::fs::write(
        &scene,
        SMALL_SCENE.replace("mesh: Cube(size: (1.0, 1.0, 1.0)),", "model: \"box.gltf\","),
    )
    .unwrap();
    let mut h = editor(&dir.join("graphs/minimal.graph.ron"), &scene);
    let base_red = |a: &kiln_editor::EditorApp| {
        a.session.live.scene.as_ref().map(|s| {
            s.materials
                .iter()
                .find(|m| m.name == "Red")
                .expect("the model's material")
                .base_color_factor
        })
    };
    assert_eq!(base_red(h.state()).unwrap().y, 0.0);
    let uploads = h.state().session.live.scenes_uploaded;
    let doc = h.state().session.doc.clone();
    std::fs::write(
        &model,
        red.replacen(
            "0.800000011920929,\n                    0.0,",
            "0.0,\n                    0.8,",
            1,
        ),
    )
    .unwrap();
    assert!(
        until(&mut h, |a| base_red(a).is_some_and(|c| c.y == 0.8)),
        "the changed model is loaded again"
    );
    let app = h.state();
    assert_eq!(app.session.live.scenes_uploaded, uploads + 1);
    assert_eq!(app.session.doc, doc, "the document did not change");
    assert!(
        !app.session.undo.has_undo(&app.session.doc),
        "and took no undo step"
    );
}

#[test]
fn a_lost_device_is_replaced_and_the_edits_and_their_undo_go_on() {
    let dir = scratch("device_loss");
    let graph = dir.join("graphs/forward_plus.graph.ron");
    let mut h = editor(&graph, &courtyard());
    let edited = h.state_mut().session.edit_graph(|t| {
        graph_edit::set_param(t, "tonemap", "exposure_ev", &ParamLiteral::Float(1.5))
    });
    assert!(edited);
    steps(&mut h, 1);
    let before = frame_bytes(h.state());
    let doc = h.state().session.doc.clone();
    // The loss, as a driver reset reports it.
    let device = h.state().session.live.gpu.device.clone();
    device.destroy();
    let _ = device.poll(wgpu::PollType::wait_indefinitely());
    steps(&mut h, 1);
    let app = h.state();
    assert!(app.device_lost.is_some(), "the loss was seen");
    assert_eq!(
        kiln_editor::recovery::read(&app.session.files),
        Some(Ok(doc.clone())),
        "the edits were autosaved the moment the device was lost"
    );
    // The window would close and open again on a new device (`window::run`; the window
    // test covers that part). This harness's renderer stays on the old device, so the
    // session is stepped directly from here on.
    let app = h.state_mut();
    app.move_to_device(gpu());
    let session = &mut app.session;
    for i in 0..400 {
        session.step(10.0 + i as f64 * 0.05, 0.0);
        if session.live.executor().is_some() && session.scene_loading().is_none() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
    session.step(31.0, 0.0);
    assert!(session.device_lost().is_none(), "the new device is whole");
    assert_eq!(session.doc, doc, "the document is kept");
    let after = frame_bytes(app);
    assert_eq!(
        after.len(),
        before.len(),
        "the new device renders the same view"
    );
    assert_eq!(after, before, "and the same frame");
    app.session.undo();
    assert!(
        !app.session.doc.graph.contains("exposure_ev: 1.5"),
        "the undo history is kept"
    );
}

/// Press at `from`, move in steps to `to` and release there, a frame per step.
fn drag(
    h: &mut egui_kittest::Harness<'static, kiln_editor::EditorApp>,
    from: egui::Pos2,
    to: egui::Pos2,
) {
    let button = |pos, pressed| egui::Event::PointerButton {
        pos,
        button: egui::PointerButton::Primary,
        pressed,
        modifiers: egui::Modifiers::NONE,
    };
    h.event(egui::Event::PointerMoved(from));
    h.step();
    h.event(button(from, true));
    h.step();
    for i in 1..=6 {
        h.event(egui::Event::PointerMoved(
            from + (to - from) * (i as f32 / 6.0),
        ));
        h.step();
    }
    h.event(button(to, false));
    steps(h, 2);
}

#[test]
fn pointer_drags_on_the_canvas_disconnect_move_and_connect_wires_and_move_nodes() {
    let dir = scratch("wire_drag");
    let graph = dir.join("graphs/minimal.graph.ron");
    let mut h = editor(&graph, &courtyard());
    let reads = |h: &egui_kittest::Harness<'static, kiln_editor::EditorApp>, pass: &str| {
        let desc = h
            .state()
            .session
            .compiled
            .as_ref()
            .unwrap()
            .desc
            .clone()
            .unwrap();
        let p = desc
            .passes
            .iter()
            .find(|p| &*p.name.value == pass)
            .unwrap()
            .clone();
        p.reads
            .iter()
            .map(|r| r.resource.value.to_string())
            .collect::<Vec<_>>()
    };
    assert!(reads(&h, "forward").contains(&"shadow_map".to_string()));
    // Pins' accessible rects are in canvas coordinates; the pointer is in the window's.
    let at = |h: &egui_kittest::Harness<'static, kiln_editor::EditorApp>, label: &str, dx: f32| {
        let canvas = h.get_by_label(label).rect().center() + egui::vec2(dx, 0.0);
        h.state().panels.canvas.to_window.expect("the canvas drew") * canvas
    };
    // Off the pin into the gap between the layers: the read is gone, as one undo step.
    let (from, to) = (
        at(&h, "forward reads shadow_map", 0.0),
        at(&h, "forward reads shadow_map", -35.0),
    );
    drag(&mut h, from, to);
    assert!(
        !reads(&h, "forward").contains(&"shadow_map".to_string()),
        "{:?}",
        reads(&h, "forward")
    );
    h.state_mut().session.undo();
    steps(&mut h, 2);
    assert!(reads(&h, "forward").contains(&"shadow_map".to_string()));
    // Onto another pass: it reads the resource now, with the access as it was written.
    let (from, to) = (
        at(&h, "forward reads shadow_map", 0.0),
        at(&h, "tonemap reads hdr", 40.0),
    );
    drag(&mut h, from, to);
    assert!(!reads(&h, "forward").contains(&"shadow_map".to_string()));
    assert!(reads(&h, "tonemap").contains(&"shadow_map".to_string()));
    assert!(
        h.state()
            .session
            .doc
            .graph
            .contains("\"shadow_map\": Optional(Sampled(Depth))}"),
        "{}",
        h.state().session.doc.graph
    );
    // A drag from an output pin onto a pass connects it.
    let (from, to) = (
        at(&h, "shadows writes shadow_map", 0.0),
        at(&h, "sky reads depth", 40.0),
    );
    drag(&mut h, from, to);
    assert!(reads(&h, "sky").contains(&"shadow_map".to_string()));
    // A drag of a node's header moves it, and the layout keeps where it went.
    let header = at(&h, "sky reads depth", 60.0) - egui::vec2(0.0, 20.0);
    drag(&mut h, header, header + egui::vec2(30.0, 50.0));
    assert!(
        h.state().session.doc.layout.nodes.contains_key("sky"),
        "{:?}",
        h.state().session.doc.layout
    );
}

/// The child of the kill tests: autosaves ever newer documents, as the editor does, until
/// it is killed. With `KILN_AUTOSAVE_PLAIN` it overwrites the recovery file in place
/// instead, the known-bad way. Run only by those tests, as a process of its own.
#[test]
#[ignore = "the child process of the kill tests"]
fn autosave_until_killed() {
    let dir = std::path::PathBuf::from(
        std::env::var_os("KILN_AUTOSAVE_DIR").expect("run by the kill test"),
    );
    let files = kill_test_files(&dir);
    let graph = std::fs::read_to_string(&files.graph).unwrap();
    let scene = std::fs::read_to_string(&files.scene).unwrap();
    // A megabyte, so that a write takes long enough for kills to land inside one.
    let padding = "// an unsaved comment\n".repeat(50_000);
    let plain = std::env::var_os("KILN_AUTOSAVE_PLAIN").is_some();
    let mut first = None;
    for k in 0u64.. {
        let doc = kiln_editor::document::Document {
            graph: format!("{graph}{padding}// autosave {k}\n"),
            scene: Some(scene.clone()),
            layout: Default::default(),
        };
        match &first {
            Some(bytes) if plain => std::fs::write(files.recovery(), bytes).unwrap(),
            _ => kiln_editor::recovery::write(&files, &doc).unwrap(),
        }
        if k == 0 {
            first = Some(std::fs::read(files.recovery()).unwrap());
            use std::io::Write;
            println!("ready");
            std::io::stdout().flush().unwrap();
        }
    }
}

fn kill_test_files(dir: &std::path::Path) -> kiln_editor::document::DocumentFiles {
    kiln_editor::document::DocumentFiles {
        graph: dir.join("graphs/minimal.graph.ron"),
        scene: courtyard(),
    }
}

/// One round: start the child, let it autosave a while, SIGKILL it. Returns whether the
/// kill landed inside a write (the temporary file was left) and what the recovery file
/// reads as.
fn kill_an_autosave(
    dir: &std::path::Path,
    plain: bool,
    round: u64,
) -> (
    bool,
    Option<Result<kiln_editor::document::Document, String>>,
) {
    use std::io::BufRead;
    let files = kill_test_files(dir);
    let _ = std::fs::remove_file(kiln_editor::save::temporary_path(&files.recovery()));
    let mut command = std::process::Command::new(std::env::current_exe().unwrap());
    command
        .args([
            "--exact",
            "autosave_until_killed",
            "--ignored",
            "--nocapture",
        ])
        .env("KILN_AUTOSAVE_DIR", dir)
        .stdout(std::process::Stdio::piped());
    if plain {
        command.env("KILN_AUTOSAVE_PLAIN", "1");
    }
    let mut child = command.spawn().unwrap();
    let mut out = std::io::BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    while !line.contains("ready") {
        line.clear();
        assert!(
            out.read_line(&mut line).unwrap() > 0,
            "the child died first"
        );
    }
    std::thread::sleep(std::time::Duration::from_micros(1000 + 3737 * (round % 17)));
    // SIGKILL: no unwinding, no handler, the write stops where it is.
    child.kill().unwrap();
    child.wait().unwrap();
    let inside = kiln_editor::save::temporary_path(&files.recovery()).exists();
    (inside, kiln_editor::recovery::read(&files))
}

#[test]
fn unsaved_edits_survive_a_kill_in_the_middle_of_an_autosave() {
    let dir = scratch("kill");
    let graph = dir.join("graphs/minimal.graph.ron");
    let on_disk = std::fs::read_to_string(&graph).unwrap();
    let mut inside_a_write = 0;
    let mut last = None;
    // Most of an autosave is spent making its text; rounds go on until kills have landed
    // between the temporary file's creation and its rename three times.
    let mut rounds = 0;
    for round in 0..200u64 {
        if inside_a_write == 3 {
            break;
        }
        rounds += 1;
        let (inside, read) = kill_an_autosave(&dir, false, round);
        inside_a_write += usize::from(inside);
        let doc = read
            .expect("a recovery file is there")
            .expect("and it reads whole");
        let tail = doc
            .graph
            .strip_prefix(&on_disk)
            .expect("it is the edited graph");
        let k: u64 = tail
            .trim_end()
            .rsplit_once("// autosave ")
            .and_then(|(_, k)| k.parse().ok())
            .unwrap_or_else(|| panic!("the last autosave is cut: {:?}", &tail[tail.len() - 40..]));
        assert_eq!(tail.lines().count(), 50_001, "autosave {k} is not whole");
        last = Some(doc);
    }
    assert_eq!(
        inside_a_write, 3,
        "in {rounds} rounds, too few kills landed inside a write to test what this is meant to"
    );
    eprintln!("{rounds} rounds for 3 kills inside a write");
    // The editor opened afterwards offers the last autosave.
    let (session, _) = open_session(&graph, &courtyard());
    assert_eq!(session.recovery_offer, last);
}

#[test]
fn the_kill_test_catches_a_recovery_file_overwritten_in_place() {
    let dir = scratch("kill_plain");
    let cut =
        (0..200u64).find(|&round| !matches!(kill_an_autosave(&dir, true, round).1, Some(Ok(_))));
    assert!(
        cut.is_some(),
        "a kill during an in-place overwrite never left a cut file in 200 rounds"
    );
    eprintln!("cut after {} rounds", cut.unwrap() + 1);
}

#[test]
fn the_animation_plays_and_scrubs_and_the_frame_shows_the_moment() {
    let dir = scratch("animation");
    let model = workspace().join("../shared/assets/gltf/BoxAnimated/glTF-Binary/BoxAnimated.glb");
    let scene = dir.join("animated.scene.ron");
    std::fs::write(
        &scene,
        SMALL_SCENE.replace(
            "mesh: Cube(size: (1.0, 1.0, 1.0)),",
            &format!("model: {:?},", model.to_str().unwrap()),
        ),
    )
    .unwrap();
    let mut h = editor(&dir.join("graphs/minimal.graph.ron"), &scene);
    let start = frame_bytes(h.state());
    // Scrub to 1.5 s: the loaded scene is posed there, as a fresh load posed there is.
    let duration = h.state().session.live.animation_duration();
    assert!(duration > 1.5, "BoxAnimated lasts {duration} s");
    h.state_mut().session.animation.seek(1.5, duration);
    steps(&mut h, 2);
    let mut expected = kiln_scene::load(&scene).unwrap();
    expected.apply_animation(1.5).unwrap();
    let posed = h.state().session.live.scene.as_ref().unwrap();
    for (a, b) in posed.entities.iter().zip(&expected.entities) {
        assert!(
            a.world.abs_diff_eq(b.world, 1e-5),
            "{} is not at its 1.5 s pose",
            a.name
        );
    }
    assert_ne!(frame_bytes(h.state()), start, "the frame shows the moment");
    // Play: the clock moves a frame's 1/60 s with each rendered frame.
    h.state_mut().session.animation.seek(0.0, duration);
    h.get_by_label("Play animation").click();
    steps(&mut h, 1);
    let (t0, f0) = (h.state().session.animation.time, h.state().session.frames);
    steps(&mut h, 30);
    let app = h.state();
    let played = app.session.animation.time - t0;
    let frames = (app.session.frames - f0) as f32;
    assert!(app.session.animation.playing);
    assert!(
        (played - frames / 60.0).abs() < 1e-4,
        "{played} s over {frames} frames"
    );
    h.get_by_label("Pause animation").click();
    steps(&mut h, 1);
    let t = h.state().session.animation.time;
    steps(&mut h, 5);
    assert_eq!(h.state().session.animation.time, t, "paused");
}
