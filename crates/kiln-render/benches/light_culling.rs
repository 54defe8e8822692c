//! The forward pass's GPU time against the number of lights, with tiled culling and
//! shading every light (`cargo bench -p kiln-render --bench light_culling`), at 320x180 on
//! a floor of stalls like the many-lights scene. Criterion measures the forward pass's own
//! timestamps (and, for the culled frames, the culling pass's), not the wall clock, so the
//! CPU's share of a frame does not count. Each light count is measured both ways in the same
//! run, so the two medians make a ratio on one machine state.

#[path = "../tests/support/shading_graph.rs"]
mod shading_graph;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use kiln_graph::{CompileOptions, Diagnostics, Sources, compile, parse_graph_text};
use kiln_render::generic::GenericShaders;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, FrameView, Gpu, kinds};
use shading_graph::shading_graph;
use std::path::{Path, PathBuf};
use std::time::Duration;

const SIZE: (u32, u32) = (320, 180);
const COUNTS: [usize; 4] = [16, 64, 256, 1024];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A 40 m floor with a grid of boxes under `count` point lights of 3 m reach, spread evenly.
fn scene(count: usize) -> kiln_scene::scene::Scene {
    let mut text = String::from(
        r#"Scene(materials: {"grey": Material(base_color: (0.5, 0.5, 0.5, 1.0), roughness: 0.6)}, entities: [
        Entity(name: "floor", mesh: Plane(size: (40.0, 40.0)), material: "grey"),"#,
    );
    for i in 0..64 {
        let (x, z) = (-15.75 + 4.5 * (i % 8) as f32, -15.75 + 4.5 * (i / 8) as f32);
        text.push_str(&format!(
            "Entity(name: \"box_{i}\", translation: ({x:?}, 0.5, {z:?}), mesh: Cube(), material: \"grey\"),"
        ));
    }
    let side = (count as f32).sqrt().ceil() as usize;
    for i in 0..count {
        let (x, z) = (
            -19.0 + 38.0 * ((i % side) as f32 + 0.5) / side as f32,
            -19.0 + 38.0 * ((i / side) as f32 + 0.5) / side as f32,
        );
        text.push_str(&format!(
            "Entity(name: \"lamp_{i}\", translation: ({x:?}, 1.5, {z:?}), light: Point(color: (1.0, 0.8, 0.6), intensity: 20.0, range: 3.0)),"
        ));
    }
    text.push_str(
        r#"Entity(name: "camera", translation: (17.0, 9.0, 19.0), look_at: (0.0, 0.5, 0.0), camera: Perspective(fov_y_degrees: 55.0, near: 0.1)),
    ])"#,
    );
    let dir = std::env::temp_dir().join(format!("kiln-light-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("lights_{count}.scene.ron"));
    std::fs::write(&path, text).unwrap();
    kiln_scene::load(&path).expect("scene")
}

fn executor(
    gpu: &Gpu,
    scene: &kiln_scene::scene::Scene,
    gpu_scene: &GpuScene,
    culled: bool,
) -> Executor {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = parse_graph_text(
        "shade.graph.ron",
        &shading_graph(culled),
        &mut sources,
        &mut diags,
    )
    .expect("graph");
    let options = CompileOptions {
        width: SIZE.0,
        height: SIZE.1,
        features: scene.features(),
        ..CompileOptions::default()
    };
    let plan = compile(&desc, &options, &mut diags).expect("plan");
    let mut library = kiln_shader::ShaderLibrary::new(root().join("shaders"));
    let shaders = GenericShaders::load(&desc, &mut library, &mut sources, &mut diags);
    let inputs = ExecutorInputs {
        scene: Some(gpu_scene),
        shaders,
    };
    Executor::new(gpu, plan, &kinds::builtin(), &inputs, None).expect("executor")
}

/// GPU time of the shading a frame pays for its lights: the forward pass, plus the culling
/// pass when there is one.
fn shading_time(
    gpu: &Gpu,
    exec: &mut Executor,
    gpu_scene: &GpuScene,
    view: &FrameView,
) -> Duration {
    let times = exec.render(gpu, Some(gpu_scene), view).expect("frame");
    let ms: f64 = times
        .passes
        .iter()
        .filter(|(name, _)| matches!(&**name, "forward" | "light_cull"))
        .map(|(_, ms)| *ms)
        .sum();
    Duration::from_secs_f64(ms / 1000.0)
}

fn forward_against_lights(c: &mut Criterion) {
    let gpu = Gpu::headless().expect("this benchmark needs a GPU adapter");
    let mut group = c.benchmark_group("forward_gpu_time");
    group.sample_size(10);
    group.measurement_time(Duration::from_secs(5));
    group.warm_up_time(Duration::from_secs(1));
    for count in COUNTS {
        let scene = scene(count);
        let gpu_scene = GpuScene::new(&gpu, &scene);
        let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
        for culled in [false, true] {
            let mut exec = executor(&gpu, &scene, &gpu_scene, culled);
            let name = if culled { "culled" } else { "every_light" };
            group.bench_with_input(BenchmarkId::new(name, count), &count, |b, _| {
                b.iter_custom(|iters| {
                    (0..iters)
                        .map(|_| shading_time(&gpu, &mut exec, &gpu_scene, &view))
                        .sum()
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, forward_against_lights);
criterion_main!(benches);
