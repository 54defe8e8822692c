//! The executor's CPU cost: recording one frame (every pass's commands, without waiting for
//! the GPU), and realizing a plan. Runs on whatever adapter wgpu finds (lavapipe here).
//! `cargo bench -p kiln-render --bench executor`.

use criterion::{Criterion, criterion_group, criterion_main};
use kiln_graph::{CompileOptions, Diagnostics, FsLoader, Sources, compile, load_graph};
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

fn executor(gpu: &Gpu, graph: &str, scene: &str) -> Executor {
    let scene = kiln_scene::load(&root().join(scene)).expect("scene");
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = load_graph(
        &root().join("graphs").join(graph),
        &mut FsLoader,
        &mut sources,
        &mut diags,
    )
    .expect("graph");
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

fn benches(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a GPU adapter");
    let exec = executor(
        &gpu,
        "minimal.graph.ron",
        "assets/scenes/courtyard.scene.ron",
    );
    c.bench_function("record frame: minimal on courtyard", |b| {
        b.iter(|| black_box(exec.record(&gpu)))
    });
    // Let the recorded buffers go without running them.
    let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
    let plan = exec.plan.clone();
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
