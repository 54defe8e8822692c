//! What the sky's lookup tables cost when they are made again (`cargo bench -p kiln-render
//! --bench sky_tables`): frames of the sky alone at 64x36, waited for, with the sun still
//! (no table is made), with the sun's elevation changed before each frame (the sky-view
//! table is made again) and with the turbidity changed before each frame (all three). The
//! differences from the first are the tables' cost; 64x36 keeps the pixels' share small.

use criterion::{Criterion, criterion_group, criterion_main};
use kiln_graph::{CompileOptions, Diagnostics, Sources, compile, parse_graph_text};
use kiln_render::generic::GenericShaders;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::scene_gpu::edit::SceneEdit;
use kiln_render::{Executor, ExecutorInputs, FrameView, Gpu, kinds};
use kiln_scene::environment::Environment;
use kiln_scene::scene::Scene;
use std::hint::black_box;

const SIZE: (u32, u32) = (64, 36);

const GRAPH: &str = r#"Graph(name: "sky", output: "hdr", resources: {
    "hdr": Texture(format: Rgba16Float, size: Output),
}, passes: [
    Pass(name: "sky", kind: "sky", writes: {"hdr": Color(Clear((0.0, 0.0, 0.0, 1.0)))}),
])"#;

const SCENE: &str = r#"Scene(
    entities: [
        Entity(name: "sun", rotation: Euler(pitch: -30.0), light: Directional(illuminance: 100000.0)),
        Entity(name: "camera", translation: (0.0, 2.0, 0.0), rotation: Euler(pitch: 10.0),
               camera: Perspective(fov_y_degrees: 60.0, near: 0.1)),
    ],
    environment: Sky(turbidity: 2.5, ground_albedo: (0.3, 0.3, 0.3), intensity: 1.0),
)"#;

fn scene() -> Scene {
    let path =
        std::env::temp_dir().join(format!("kiln-bench-sky-{}.scene.ron", std::process::id()));
    std::fs::write(&path, SCENE).unwrap();
    kiln_scene::load(&path).unwrap()
}

fn executor(gpu: &Gpu, scene: &Scene, gpu_scene: &GpuScene) -> Executor {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = parse_graph_text("sky.graph.ron", GRAPH, &mut sources, &mut diags).unwrap();
    let options = CompileOptions {
        width: SIZE.0,
        height: SIZE.1,
        features: scene.features(),
        ..CompileOptions::default()
    };
    let plan = compile(&desc, &options, &mut diags).unwrap();
    let inputs = ExecutorInputs {
        scene: Some(gpu_scene),
        shaders: GenericShaders::default(),
    };
    Executor::new(gpu, plan, &kinds::builtin(), &inputs, None).unwrap()
}

fn benches(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("a GPU adapter");
    let mut scene = scene();
    let mut gpu_scene = GpuScene::new(&gpu, &scene);
    let mut exec = executor(&gpu, &scene, &gpu_scene);
    let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
    exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
    let mut group = c.benchmark_group(format!("sky tables on {}", gpu.info.name));
    group.sample_size(10);
    group.bench_function("frame, sun still", |b| {
        b.iter(|| black_box(exec.render(&gpu, Some(&gpu_scene), &view).unwrap()))
    });
    let sun = 0;
    let directions = [
        scene.lights[sun].direction,
        (scene.lights[sun].direction * glam::Vec3::new(1.0, 0.5, 1.0)).normalize(),
    ];
    let mut k = 0;
    group.bench_function("frame, sun's elevation changed (sky view)", |b| {
        b.iter(|| {
            k += 1;
            scene.lights[sun].direction = directions[k % 2];
            gpu_scene
                .apply(&gpu, &scene, &SceneEdit::Light(sun))
                .unwrap();
            black_box(exec.render(&gpu, Some(&gpu_scene), &view).unwrap())
        })
    });
    group.bench_function("frame, turbidity changed (all three tables)", |b| {
        b.iter(|| {
            k += 1;
            if let Some(Environment::Sky(sky)) = &mut scene.environment {
                sky.turbidity = if k % 2 == 0 { 2.5 } else { 3.0 };
            }
            gpu_scene
                .apply(&gpu, &scene, &SceneEdit::Environment)
                .unwrap();
            black_box(exec.render(&gpu, Some(&gpu_scene), &view).unwrap())
        })
    });
    group.finish();
}

criterion_group!(sky, benches);
criterion_main!(sky);
