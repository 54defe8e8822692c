//! Plans that push the device: thousands of passes (more timestamp queries than one query
//! set holds), a dispatch past the workgroup limit, textures past the device's limits, and
//! a plan wgpu itself refuses. Each renders or gives a typed error; none panics.

mod support;

use kiln_render::generic::GenericShaders;
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, Gpu, RenderError, kinds};
use kiln_shader::{MemoryShaderFiles, ShaderLibrary};
use support::{gpu, root};

/// The chain's graph, compiled at `size` with `files` as the shader folder.
fn plan_and_shaders(
    text: &str,
    size: (u32, u32),
    files: MemoryShaderFiles,
) -> (kiln_graph::Plan, GenericShaders) {
    support::plan_and_shaders(
        text,
        &support::options(size, None, &["ldr"]),
        &mut ShaderLibrary::with_files(files),
    )
}

/// `minimal` at 64x32 for the scene's features, with the shipped shaders.
fn minimal_plan(scene: &kiln_scene::scene::Scene) -> (kiln_graph::Plan, GenericShaders) {
    support::plan_and_shaders(
        &support::shipped_graph("minimal.graph.ron"),
        &support::options((64, 32), Some(scene), &[]),
        &mut ShaderLibrary::new(root().join("shaders")),
    )
}

const SEED: &str = r#"
@group(0) @binding(0) var<storage, read_write> dst: array<u32>;
@compute @workgroup_size(1)
fn main() { dst[0] = 0u; }
"#;

const STEP: &str = r#"
@group(0) @binding(0) var<storage, read> src: array<u32>;
@group(0) @binding(1) var<storage, read_write> dst: array<u32>;
@compute @workgroup_size(1)
fn main() { dst[0] = src[0] + 1u; }
"#;

const SHOW: &str = r#"
@group(0) @binding(0) var<storage, read> src: array<u32>;
@group(0) @binding(1) var out: texture_storage_2d<rgba8unorm, write>;
@compute @workgroup_size(1)
fn main() {
    let v = src[0];
    textureStore(out, vec2<u32>(0u, 0u), vec4<f32>(f32(v % 256u), f32((v / 256u) % 256u), 0.0, 255.0) / 255.0);
}
"#;

/// A seed pass, `steps` passes each adding one to the previous pass's buffer, and a pass
/// that writes the count into the 1x1 output.
fn chain(steps: usize) -> String {
    let mut resources = String::from(r#""ldr": Texture(format: Rgba8Unorm, size: Output),"#);
    let mut passes = String::from(
        r#"Pass(name: "seed", kind: "compute", shader: "seed.wgsl", entry: "main", writes: {"b0": StorageWrite}),"#,
    );
    for i in 0..=steps {
        resources.push_str(&format!(r#""b{i}": Buffer(size: Bytes(4)),"#));
    }
    for i in 1..=steps {
        passes.push_str(&format!(
            r#"Pass(name: "step{i}", kind: "compute", shader: "step.wgsl", entry: "main", reads: {{"b{}": StorageRead}}, writes: {{"b{i}": StorageWrite}}),"#,
            i - 1
        ));
    }
    passes.push_str(&format!(
        r#"Pass(name: "show", kind: "compute", shader: "show.wgsl", entry: "main", reads: {{"b{steps}": StorageRead}}, writes: {{"ldr": StorageWrite}}),"#
    ));
    format!(
        r#"Graph(name: "chain", output: "ldr", resources: {{{resources}}}, passes: [{passes}])"#
    )
}

fn chain_files() -> MemoryShaderFiles {
    MemoryShaderFiles::new()
        .with("seed.wgsl", SEED)
        .with("step.wgsl", STEP)
        .with("show.wgsl", SHOW)
}

#[test]
fn three_thousand_generic_passes_run_and_are_all_timed() {
    chain_runs(3000);
}

#[test]
fn ten_thousand_passes_run_with_their_timestamps_across_query_sets() {
    chain_runs(10_000);
}

fn chain_runs(steps: usize) {
    let gpu = gpu();
    let (plan, shaders) = plan_and_shaders(&chain(steps), (1, 1), chain_files());
    assert_eq!(plan.passes.len(), steps + 2);
    let inputs = ExecutorInputs {
        scene: None,
        shaders,
    };
    let mut exec = Executor::new(&gpu, plan, &kinds::builtin(), &inputs, None)
        .unwrap_or_else(|e| panic!("{e}"));
    let times = exec
        .render_without_scene(&gpu)
        .unwrap_or_else(|e| panic!("{e}"));
    let out = read_texture(&gpu, exec.texture("ldr").unwrap()).unwrap();
    assert_eq!(
        &out.bytes[..2],
        [(steps % 256) as u8, (steps / 256 % 256) as u8],
        "the chain counted wrong"
    );
    if gpu.timestamps {
        // 2 * (steps + 2) queries: more than the 4096 one query set holds.
        assert_eq!(times.passes.len(), steps + 2);
        assert!(
            times
                .passes
                .iter()
                .all(|(_, ms)| ms.is_finite() && *ms >= 0.0)
        );
        assert_eq!(&*times.passes[steps + 1].0, "show");
    }
}

#[test]
fn a_dispatch_past_the_workgroup_limit_is_refused_by_name() {
    let gpu = gpu();
    let limit = gpu.device.limits().max_compute_workgroups_per_dimension;
    // One invocation per 4-byte word at a workgroup size of 1: one more word than the
    // limit allows workgroups.
    let bytes = (u64::from(limit) + 1) * 4;
    let text = format!(
        r#"Graph(name: "wide", output: "ldr", resources: {{
            "ldr": Texture(format: Rgba8Unorm, size: Output),
            "wide": Buffer(size: Bytes({bytes})),
        }}, passes: [
            Pass(name: "fill", kind: "compute", shader: "seed.wgsl", entry: "main", writes: {{"wide": StorageWrite}}),
            Pass(name: "show", kind: "compute", shader: "show.wgsl", entry: "main", reads: {{"wide": StorageRead}}, writes: {{"ldr": StorageWrite}}),
        ])"#
    );
    let (plan, shaders) = plan_and_shaders(&text, (1, 1), chain_files());
    let inputs = ExecutorInputs {
        scene: None,
        shaders,
    };
    let err = Executor::new(&gpu, plan, &kinds::builtin(), &inputs, None)
        .err()
        .expect("refused");
    let RenderError::Pass { pass, message } = &err else {
        panic!("{err}")
    };
    assert_eq!(pass, "fill");
    assert!(message.contains("past this device's limit"), "{message}");
}

#[test]
fn textures_past_the_device_limits_are_listed_before_anything_is_made() {
    // A device that allows less than the plan's default profile: 1024 texels a side and
    // two array layers. minimal's shadow map is 2048 x 2048 with 4 layers.
    let gpu = Gpu::headless_with_limits(wgpu::Limits {
        max_texture_dimension_2d: 1024,
        max_texture_array_layers: 2,
        ..wgpu::Limits::default()
    })
    .unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"));
    let scene = kiln_scene::load(&root().join("assets/scenes/courtyard.scene.ron")).unwrap();
    let gpu_scene = GpuScene::new(&gpu, &scene);
    let (plan, shaders) = minimal_plan(&scene);
    let inputs = ExecutorInputs {
        scene: Some(&gpu_scene),
        shaders,
    };
    let err = Executor::new(&gpu, plan, &kinds::builtin(), &inputs, None)
        .err()
        .expect("refused");
    let RenderError::Limits(list) = &err else {
        panic!("{err}")
    };
    let named: Vec<&str> = list.iter().map(|(r, _)| r.as_str()).collect();
    assert_eq!(named, ["shadow_map", "shadow_map"], "{err}");
    let text = err.to_string();
    assert!(
        text.contains("1024") && text.contains("2 array layers"),
        "{text}"
    );
}

#[test]
fn a_plan_wgpu_refuses_is_a_typed_error_not_a_panic() {
    let gpu = gpu();
    let scene = kiln_scene::load(&root().join("assets/scenes/courtyard.scene.ron")).unwrap();
    let gpu_scene = GpuScene::new(&gpu, &scene);
    let (mut plan, shaders) = minimal_plan(&scene);
    // Not one the compiler makes: the depth buffer as a 3D texture, which wgpu does not
    // allow for depth formats.
    let depth = plan
        .physical_textures
        .iter_mut()
        .find(|t| t.resources.iter().any(|r| &**r == "depth"))
        .unwrap();
    depth.dimension = wgpu::TextureDimension::D3;
    depth.depth_or_layers = 4;
    let inputs = ExecutorInputs {
        scene: Some(&gpu_scene),
        shaders,
    };
    let err = Executor::new(&gpu, plan, &kinds::builtin(), &inputs, None)
        .err()
        .expect("refused");
    let RenderError::Wgpu { during, message } = &err else {
        panic!("{err}")
    };
    assert_eq!(during, "realization of the plan");
    assert!(!message.is_empty());
    // The device still works afterwards.
    assert!(gpu.health.lost().is_none());
}

#[test]
fn a_lost_device_is_an_error_not_a_panic() {
    let gpu = gpu();
    let (plan, shaders) = plan_and_shaders(&chain(3), (1, 1), chain_files());
    let inputs = ExecutorInputs {
        scene: None,
        shaders,
    };
    let mut exec = Executor::new(&gpu, plan.clone(), &kinds::builtin(), &inputs, None)
        .unwrap_or_else(|e| panic!("{e}"));
    exec.render_without_scene(&gpu).unwrap();
    gpu.device.destroy();
    let _ = gpu.device.poll(wgpu::PollType::wait_indefinitely());
    let err = exec.render_without_scene(&gpu).expect_err("refused");
    assert!(
        matches!(err, RenderError::DeviceLost(_) | RenderError::Wgpu { .. }),
        "{err}"
    );
    let err = Executor::new(&gpu, plan, &kinds::builtin(), &inputs, None)
        .err()
        .expect("refused");
    assert!(matches!(err, RenderError::DeviceLost(_)), "{err}");
}
