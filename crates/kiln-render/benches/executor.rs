//! The executor's CPU cost per frame, split in two (`cargo bench -p kiln-render --bench
//! executor`), and the time to realize a plan. Runs on whatever adapter wgpu finds.
//!
//! - `prepare`: the executor's own work, with no wgpu call: walking the schedule, culling
//!   meshes per view, choosing pipelines and draws, placing timestamps.
//! - `encode`: the wgpu calls those commands make, one per command, measured in the same
//!   process as the baseline the executor adds to.
//! - `record`: both, as a frame pays them.

use criterion::{Criterion, criterion_group, criterion_main};
use kiln_graph::{CompileOptions, Diagnostics, FsLoader, Sources, compile, load_graph};
use kiln_render::commands::Commands;
use kiln_render::generic::GenericShaders;
use kiln_render::realize::realize;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, Gpu, kinds};
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn executor(gpu: &Gpu, graph: &Path, scene: &str) -> Executor {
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
    let inputs = ExecutorInputs {
        scene: Some(Arc::new(GpuScene::new(&gpu.device, &gpu.queue, &scene))),
        shaders,
    };
    Executor::new(gpu, plan, &kinds::builtin(), &inputs, None).expect("executor")
}

fn frame(c: &mut Criterion, gpu: &Gpu, label: &str, exec: &Executor) {
    let mut commands = Commands::default();
    exec.prepare(&mut commands);
    println!(
        "{label}: {} passes, {} commands per frame",
        exec.plan.passes.len(),
        commands.len()
    );
    c.bench_function(&format!("prepare: {label}"), |b| {
        b.iter(|| {
            exec.prepare(&mut commands);
            black_box(commands.len())
        })
    });
    exec.prepare(&mut commands);
    c.bench_function(&format!("encode: {label}"), |b| {
        b.iter(|| black_box(exec.encode(gpu, &commands)))
    });
    c.bench_function(&format!("record: {label}"), |b| {
        b.iter(|| black_box(exec.record(gpu)))
    });
    // Let the recorded buffers go without running them.
    let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
}

fn benches(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a GPU adapter");
    let minimal = root().join("graphs/minimal.graph.ron");
    let twenty = Path::new(env!("CARGO_MANIFEST_DIR")).join("benches/twenty_passes.graph.ron");
    let courtyard = executor(&gpu, &minimal, "assets/scenes/courtyard.scene.ron");
    frame(c, &gpu, "minimal on courtyard", &courtyard);
    let helmets = executor(&gpu, &minimal, "assets/scenes/helmets.scene.ron");
    frame(c, &gpu, "minimal on helmets", &helmets);
    let twenty = executor(&gpu, &twenty, "assets/scenes/courtyard.scene.ron");
    frame(c, &gpu, "20 passes on courtyard", &twenty);

    let plan = courtyard.plan.clone();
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
