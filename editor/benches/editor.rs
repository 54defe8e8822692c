//! The editor's speed (criterion, on whatever adapter there is; lavapipe here):
//! - `edit_to_submit`: a parameter or transform edit to the submission of the frame that
//!   shows it, against a frame with no edit (the baseline, in the same run);
//! - `reload`: an edited `forward_plus` file on disk to its new frame;
//! - `ui_frame`: one editor frame with every panel open at a 640x360 viewport, on the
//!   shipped graphs, and on a 200-pass synthetic graph for the canvas.

use criterion::{Criterion, criterion_group, criterion_main};
use egui_kittest::Harness;
use kiln_editor::document::DocumentFiles;
use kiln_editor::entity_edit::EntityEdit;
use kiln_editor::graph_edit;
use kiln_editor::{EditorApp, Session};
use kiln_graph::desc::ParamLiteral;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn scratch_graph(name: &str, text: &str) -> PathBuf {
    let dir = workspace().join("target/editor-bench");
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

fn session(graph: &Path, scene: &Path) -> Session {
    let gpu = kiln_render::Gpu::headless().expect("a GPU adapter (lavapipe will do)");
    let files = DocumentFiles {
        graph: graph.to_path_buf(),
        scene: scene.to_path_buf(),
    };
    let mut s = Session::open(gpu, files, &workspace().join("shaders")).unwrap();
    s.size = (640, 360);
    // The scene loads on a thread of its own.
    while s.frames == 0 {
        s.step(0.0, 0.0);
        std::thread::sleep(Duration::from_millis(20));
    }
    s
}

fn edit_to_submit(c: &mut Criterion) {
    let text = std::fs::read_to_string(workspace().join("graphs/forward_plus.graph.ron")).unwrap();
    let graph = scratch_graph("edit.graph.ron", &text);
    let mut s = session(
        &graph,
        &workspace().join("assets/scenes/courtyard.scene.ron"),
    );
    let mut group = c.benchmark_group("edit_to_submit");
    group
        .sample_size(20)
        .measurement_time(Duration::from_secs(20));
    let frame = |s: &mut Session, edit: &mut dyn FnMut(&mut Session)| {
        let start = Instant::now();
        edit(s);
        s.follow(0.0);
        let view = s.frame_view().expect("a plan runs");
        s.live.submit(&view).expect("the frame records");
        let took = start.elapsed();
        s.live.wait();
        took
    };
    group.bench_function("no_edit", |b| {
        b.iter_custom(|n| (0..n).map(|_| frame(&mut s, &mut |_| {})).sum())
    });
    let mut flip = false;
    group.bench_function("parameter", |b| {
        b.iter_custom(|n| {
            (0..n)
                .map(|_| {
                    flip = !flip;
                    let ev = if flip { 0.5 } else { 0.0 };
                    frame(&mut s, &mut |s| {
                        s.edit_graph(|t| {
                            graph_edit::set_param(
                                t,
                                "tonemap",
                                "exposure_ev",
                                &ParamLiteral::Float(ev),
                            )
                        });
                    })
                })
                .sum()
        })
    });
    let ball = s
        .live
        .scene
        .as_ref()
        .unwrap()
        .entities
        .iter()
        .position(|e| e.name == "ball_red")
        .unwrap();
    group.bench_function("transform", |b| {
        b.iter_custom(|n| {
            (0..n)
                .map(|i| {
                    let x = (i % 7) as f32 * 0.1;
                    frame(&mut s, &mut |s| {
                        s.edit_entity(ball, EntityEdit::Translation(glam::Vec3::new(x, 0.5, 1.0)))
                    })
                })
                .sum()
        })
    });
    group.finish();
}

fn reload(c: &mut Criterion) {
    let text = std::fs::read_to_string(workspace().join("graphs/forward_plus.graph.ron")).unwrap();
    let graph = scratch_graph("reload.graph.ron", &text);
    let mut s = session(
        &graph,
        &workspace().join("assets/scenes/courtyard.scene.ron"),
    );
    let mut group = c.benchmark_group("reload");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(20));
    let mut flip = false;
    group.bench_function("forward_plus_edited_on_disk_to_frame", |b| {
        b.iter_custom(|n| {
            (0..n)
                .map(|_| {
                    flip = !flip;
                    let edited = text.replace(
                        "\"split_lambda\": 0.75",
                        if flip {
                            "\"split_lambda\": 0.5"
                        } else {
                            "\"split_lambda\": 0.75"
                        },
                    );
                    std::fs::write(&graph, &edited).unwrap();
                    // From the change's notice on: the debouncer's 150 ms wait is not counted.
                    let start = Instant::now();
                    s.files_changed(std::slice::from_ref(&graph));
                    s.step(0.0, 0.0);
                    start.elapsed()
                })
                .sum()
        })
    });
    group.finish();
}

fn harness(graph: &Path, scene: &Path) -> Harness<'static, EditorApp> {
    let gpu = kiln_render::Gpu::headless().expect("a GPU adapter");
    let setup = kiln_editor::window::wgpu_setup(&gpu);
    let files = DocumentFiles {
        graph: graph.to_path_buf(),
        scene: scene.to_path_buf(),
    };
    let session = Session::open(gpu, files, &workspace().join("shaders")).unwrap();
    // A window whose viewport panel is about 640x360 in the default layout.
    let mut h = Harness::builder()
        .with_size(egui::vec2(1640.0, 1000.0))
        .with_accessibility_check(false)
        .wgpu_setup(setup)
        .build_eframe(|_cc| EditorApp::new(session, None, None));
    while h.state().session.live.scene.is_none() {
        h.step();
        std::thread::sleep(Duration::from_millis(20));
    }
    for _ in 0..3 {
        h.step();
    }
    h
}

fn ui_frame(c: &mut Criterion) {
    let mut group = c.benchmark_group("ui_frame");
    group
        .sample_size(10)
        .measurement_time(Duration::from_secs(15));
    let scene = workspace().join("assets/scenes/courtyard.scene.ron");
    for name in ["minimal", "forward_plus", "deferred"] {
        let mut h = harness(
            &workspace().join(format!("graphs/{name}.graph.ron")),
            &scene,
        );
        // With the viewport's frame (rendered on the adapter, lavapipe here) ...
        group.bench_function(format!("{name}_with_frame"), |b| b.iter(|| h.step()));
        // ... and the UI alone: every panel laid out, the frame paused ...
        h.state_mut().session.paused = true;
        group.bench_function(format!("{name}_ui_only"), |b| b.iter(|| h.step()));
        // ... and also tessellated and drawn by egui-wgpu (kittest reads the image back
        // too, so this is an upper bound of what a window pays).
        h.set_render_every_step(true);
        group.bench_function(format!("{name}_ui_drawn"), |b| b.iter(|| h.step()));
    }
    let synthetic = kiln_graph::synthetic::synth_graph(&kiln_graph::synthetic::SynthOptions {
        passes: 200,
        seed: 7,
        defect: kiln_graph::synthetic::Defect::None,
        conditional_percent: 0,
        mix: Default::default(),
    });
    let graph = scratch_graph("synthetic200.graph.ron", &synthetic.text());
    let mut h = harness(&graph, &scene);
    let passes = h
        .state()
        .session
        .compiled
        .as_ref()
        .and_then(|c| c.desc.as_ref())
        .map_or(0, |d| d.passes.len());
    assert_eq!(passes, 200, "the canvas shows the 200-pass graph");
    h.state_mut().session.paused = true;
    group.bench_function("canvas_200_passes_ui_only", |b| b.iter(|| h.step()));
    h.set_render_every_step(true);
    group.bench_function("canvas_200_passes_ui_drawn", |b| b.iter(|| h.step()));
    group.finish();
}

criterion_group!(benches, edit_to_submit, reload, ui_frame);
criterion_main!(benches);
