//! The executor's CPU cost per frame, split in two (`cargo bench -p kiln-render --bench
//! executor`), and the time to realize a plan. Runs on whatever adapter wgpu finds.
//!
//! - `prepare`: the executor's own work for a frame whose camera moves: deriving the view,
//!   fitting the shadow cascades, sorting blended draws, writing the view uniforms
//!   (`Executor::update`), then walking the schedule, culling meshes per view, choosing
//!   pipelines and draws and placing timestamps (`Executor::prepare`).
//! - `encode`: the wgpu calls those commands make, one per command, measured in the same
//!   process as the baseline the executor adds to.
//! - `record`: both, as a frame pays them.

use criterion::{Criterion, criterion_group, criterion_main};
use kiln_graph::{CompileOptions, Diagnostics, FsLoader, Sources, compile, load_graph};
use kiln_render::commands::Commands;
use kiln_render::generic::GenericShaders;
use kiln_render::realize::realize;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, FrameView, Gpu, kinds};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A scene on the GPU and an executor for a graph on it.
struct Rig {
    scene: GpuScene,
    exec: Executor,
}

fn rig(gpu: &Gpu, graph: &Path, scene: &str) -> Rig {
    let scene = kiln_scene::load(&root().join(scene)).expect("scene");
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = load_graph(graph, &mut FsLoader, &mut sources, &mut diags).expect("graph");
    let options = CompileOptions {
        width: 320,
        height: 180,
        features: scene.features(),
        ..CompileOptions::default()
    };
    let plan = compile(&desc, &options, &mut diags).expect("plan");
    let mut library = kiln_shader::ShaderLibrary::new(root().join("shaders"));
    let shaders = GenericShaders::load(&desc, &mut library, &mut sources, &mut diags);
    let scene = GpuScene::new(gpu, &scene);
    let inputs = ExecutorInputs {
        scene: Some(&scene),
        shaders,
    };
    let exec = Executor::new(gpu, plan, &kinds::builtin(), &inputs, None).expect("executor");
    Rig { scene, exec }
}

/// The scene's camera turned about the vertical through its target by a small angle each
/// frame, so every frame culls, fits and sorts for a new view.
fn orbit(view: &mut FrameView, start: &FrameView) {
    view.advance(1.0 / 60.0);
    let angle = (view.frame_index % 720) as f32 * 0.5f32.to_radians();
    view.world_from_view = glam::Mat4::from_rotation_y(angle) * start.world_from_view;
}

fn frame(c: &mut Criterion, gpu: &Gpu, label: &str, rig: &mut Rig) {
    let scene = &rig.scene;
    let start = FrameView::of_scene(scene, rig.exec.plan.width, rig.exec.plan.height);
    let mut view = start.clone();
    let mut commands = Commands::default();
    rig.exec.update(gpu, Some(scene), &view).expect("update");
    rig.exec.prepare(Some(scene), &mut commands);
    let per_frame = commands.len();
    println!(
        "{label}: {} passes, {per_frame} commands per frame",
        rig.exec.plan.passes.len(),
    );
    drop(commands);
    c.bench_function(&format!("prepare: {label}"), |b| {
        b.iter_custom(|iters| {
            let mut spent = Duration::ZERO;
            for i in 0..iters {
                orbit(&mut view, &start);
                // The list borrows the executor, which `update` changes: a new one each
                // frame, allocated outside the timed part as a renderer would keep one.
                let mut commands = Commands::with_capacity(per_frame * 2);
                let t = Instant::now();
                rig.exec.update(gpu, Some(scene), &view).expect("update");
                rig.exec.prepare(Some(scene), &mut commands);
                black_box(commands.len());
                spent += t.elapsed();
                // The uniform writes wait in the queue until a submit; flush them now and
                // then, outside the timed part, so they do not pile up.
                if i % 256 == 255 {
                    gpu.queue.submit([]);
                }
            }
            gpu.queue.submit([]);
            spent
        })
    });
    let mut commands = Commands::default();
    rig.exec.prepare(Some(scene), &mut commands);
    c.bench_function(&format!("encode: {label}"), |b| {
        b.iter(|| black_box(rig.exec.encode(gpu, &commands)))
    });
    drop(commands);
    c.bench_function(&format!("record: {label}"), |b| {
        b.iter(|| {
            orbit(&mut view, &start);
            black_box(rig.exec.record(gpu, Some(scene), &view).expect("record"))
        })
    });
    gpu.queue.submit([]);
    // Let the recorded buffers go without running them.
    let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
}

fn benches(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a GPU adapter");
    let minimal = root().join("graphs/minimal.graph.ron");
    let twenty = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/twenty_passes.graph.ron");
    let mut courtyard = rig(&gpu, &minimal, "assets/scenes/courtyard.scene.ron");
    frame(c, &gpu, "minimal on courtyard", &mut courtyard);
    let mut helmets = rig(&gpu, &minimal, "assets/scenes/helmets.scene.ron");
    frame(c, &gpu, "minimal on helmets", &mut helmets);
    let mut twenty = rig(&gpu, &twenty, "assets/scenes/courtyard.scene.ron");
    frame(c, &gpu, "20 passes on courtyard", &mut twenty);

    let plan = courtyard.exec.plan.clone();
    c.bench_function("realize: minimal, new", |b| {
        b.iter(|| black_box(realize(&gpu.device, &plan, None)))
    });
    let mut kept = Some(realize(&gpu.device, &plan, None));
    c.bench_function("realize: minimal, unchanged", |b| {
        b.iter(|| {
            kept = Some(realize(&gpu.device, &plan, kept.take()));
        })
    });
}

criterion_group!(executor_benches, benches);
criterion_main!(executor_benches);
