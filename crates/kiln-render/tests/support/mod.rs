//! What the frame tests share: the adapter, the shipped files, an executor for a graph's
//! text on a scene, and its output read back.

// Each test file uses some of these.
#![allow(dead_code)]

use kiln_graph::{CompileOptions, Diagnostics, Sources, compile, parse_graph_text};
use kiln_render::generic::GenericShaders;
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, Gpu, kinds};
use kiln_scene::scene::Scene;
use std::path::{Path, PathBuf};

pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

pub fn gpu() -> Gpu {
    Gpu::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"))
}

pub fn shipped_graph(name: &str) -> String {
    std::fs::read_to_string(root().join("graphs").join(name)).unwrap()
}

pub fn shipped_scene(name: &str) -> Scene {
    kiln_scene::load(&root().join("assets/scenes").join(name)).unwrap_or_else(|e| panic!("{e}"))
}

/// The courtyard's text, with its texture path made absolute so a copy loads anywhere.
pub fn courtyard_text() -> String {
    let dir = root().join("assets/scenes");
    std::fs::read_to_string(dir.join("courtyard.scene.ron"))
        .unwrap()
        .replace(
            "\"textures/checker.png\"",
            &format!(
                "{:?}",
                dir.join("textures/checker.png").display().to_string()
            ),
        )
}

/// Write `text` as `name` in a folder of its own, and load it. Each call has its own folder
/// because tests run in parallel threads of one process: two tests writing the same name in
/// one folder would read each other's half-written files.
pub fn scene_from_text(folder: &str, name: &str, text: &str) -> Scene {
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let call = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = std::env::temp_dir().join(format!("kiln-{folder}-{}-{call}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    kiln_scene::load(&path).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// Compile the graph `text` with `options` and check its generic passes' shaders in
/// `library`; panics on any error.
pub fn plan_and_shaders(
    text: &str,
    options: &CompileOptions,
    library: &mut kiln_shader::ShaderLibrary,
) -> (kiln_graph::Plan, GenericShaders) {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = parse_graph_text("test.graph.ron", text, &mut sources, &mut diags)
        .unwrap_or_else(|| panic!("{diags:#?}"));
    let plan = compile(&desc, options, &mut diags).unwrap_or_else(|| panic!("{diags:#?}"));
    let shaders = GenericShaders::load(&desc, library, &mut sources, &mut diags);
    assert!(!diags.has_errors(), "{diags:#?}");
    (plan, shaders)
}

/// Compile options at `size` for the scene's features (every feature without a scene),
/// keeping `read_back` for reading.
pub fn options(size: (u32, u32), scene: Option<&Scene>, read_back: &[&str]) -> CompileOptions {
    CompileOptions {
        width: size.0,
        height: size.1,
        features: scene.map_or(kiln_graph::SceneFeatures::all(), |s| s.features()),
        read_back: read_back.iter().map(|s| s.to_string()).collect(),
        ..CompileOptions::default()
    }
}

/// An executor for the graph `text` at `size` with the shipped shaders, keeping
/// `read_back` for reading.
pub fn executor_reading(
    gpu: &Gpu,
    text: &str,
    scene: Option<(&Scene, &GpuScene)>,
    size: (u32, u32),
    read_back: &[&str],
) -> Executor {
    let mut library = kiln_shader::ShaderLibrary::new(root().join("shaders"));
    let options = options(size, scene.map(|(s, _)| s), read_back);
    let (plan, shaders) = plan_and_shaders(text, &options, &mut library);
    let inputs = ExecutorInputs {
        scene: scene.map(|(_, g)| g),
        shaders,
    };
    Executor::new(gpu, plan, &kinds::builtin(), &inputs, None).unwrap_or_else(|e| panic!("{e}"))
}

/// `executor_reading` for graph `text` read as a file of `graphs/`, so its `extends` finds
/// the shipped graphs.
pub fn executor_in_graphs(
    gpu: &Gpu,
    text: &str,
    scene: Option<(&Scene, &GpuScene)>,
    size: (u32, u32),
    read_back: &[&str],
) -> Executor {
    try_executor_in_graphs(gpu, text, scene, size, read_back).unwrap_or_else(|e| panic!("{e}"))
}

/// `executor_in_graphs`, or why the executor refuses the plan; panics if the graph does
/// not compile.
pub fn try_executor_in_graphs(
    gpu: &Gpu,
    text: &str,
    scene: Option<(&Scene, &GpuScene)>,
    size: (u32, u32),
    read_back: &[&str],
) -> Result<Executor, kiln_render::RenderError> {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let name = root().join("graphs/under_test.graph.ron");
    let desc = parse_graph_text(&name.display().to_string(), text, &mut sources, &mut diags)
        .unwrap_or_else(|| panic!("{diags:#?}"));
    let options = options(size, scene.map(|(s, _)| s), read_back);
    let plan = compile(&desc, &options, &mut diags).unwrap_or_else(|| panic!("{diags:#?}"));
    let mut library = kiln_shader::ShaderLibrary::new(root().join("shaders"));
    let shaders = GenericShaders::load(&desc, &mut library, &mut sources, &mut diags);
    assert!(!diags.has_errors(), "{diags:#?}");
    let inputs = ExecutorInputs {
        scene: scene.map(|(_, g)| g),
        shaders,
    };
    Executor::new(gpu, plan, &kinds::builtin(), &inputs, None)
}

/// minimal's prepass and forward pass replaced by a G-buffer and deferred lighting, as
/// graphs/deferred.graph.ron does to forward_plus.
const MINIMAL_DEFERRED: &str = r#"Graph(
    extends: "minimal.graph.ron",
    name: "minimal_deferred",
    remove_passes: ["prepass", "forward"],
    resources: {
        "gbuffer_albedo": Texture(format: Rgba8UnormSrgb, size: Output),
        "normals": Texture(format: Rg16Float, size: Output),
        "gbuffer_material": Texture(format: Rgba8Unorm, size: Output),
    },
    overrides: {
        "sky": Patch(after: ["lighting"]),
    },
    passes: [
        Pass(
            name: "gbuffer",
            kind: "gbuffer",
            writes: {
                "depth": Depth(Clear(0.0)),
                "gbuffer_albedo": Color(DontCare),
                "normals": Color(Clear((0.0, 0.0, 0.0, 0.0))),
                "gbuffer_material": Color(DontCare),
                "hdr": Color(Clear((0.0, 0.0, 0.0, 1.0))),
            },
        ),
        Pass(
            name: "lighting",
            kind: "deferred_lighting",
            reads: {
                "gbuffer_albedo": Sampled,
                "normals": Sampled,
                "gbuffer_material": Sampled,
                "depth": Sampled(Depth),
                "shadow_map": Optional(Sampled(Depth)),
            },
            writes: {"hdr": Color(Load)},
            slots: {
                "albedo": "gbuffer_albedo",
                "normal": "normals",
                "material": "gbuffer_material",
                "depth": "depth",
                "shadows": "shadow_map",
            },
            params: {LIGHTING_PARAMS},
        ),
    ],
)"#;

/// `MINIMAL_DEFERRED` with `lighting_params` (`"name": value` pairs) for its lighting pass.
pub fn minimal_deferred(lighting_params: &str) -> String {
    MINIMAL_DEFERRED.replace("LIGHTING_PARAMS", lighting_params)
}

/// `executor_reading` that keeps `ldr`.
pub fn executor(
    gpu: &Gpu,
    text: &str,
    scene: Option<(&Scene, &GpuScene)>,
    size: (u32, u32),
) -> Executor {
    executor_reading(gpu, text, scene, size, &["ldr"])
}

/// The `ldr` output's bytes.
pub fn ldr(gpu: &Gpu, exec: &Executor) -> Vec<u8> {
    read_texture(gpu, exec.texture("ldr").unwrap())
        .unwrap()
        .bytes
}

/// Pixels of two RGBA8 images that differ in any channel.
pub fn differing(a: &[u8], b: &[u8]) -> usize {
    a.chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(x, y)| x != y)
        .count()
}
