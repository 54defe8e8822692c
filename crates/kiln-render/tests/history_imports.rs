//! History and imported resources are created and bindable: a history texture keeps its
//! contents across frames, its readers see the previous frame's write, and an imported
//! buffer holds what the caller uploaded.

use kiln_graph::{CompileOptions, Diagnostics, Sources, compile, parse_graph_text};
use kiln_render::generic::GenericShaders;
use kiln_render::readback::read_texture;
use kiln_render::{Executor, ExecutorInputs, Gpu, kinds};
use kiln_shader::{MemoryShaderFiles, ShaderLibrary};

const ACCUMULATE: &str = r#"
@group(0) @binding(0) var acc: texture_storage_2d<r32float, read_write>;
@compute @workgroup_size(1)
fn main() {
    let v = textureLoad(acc, vec2<u32>(0u, 0u));
    textureStore(acc, vec2<u32>(0u, 0u), v + vec4<f32>(1.0));
}
"#;

const SHOW: &str = r#"
struct Offset { value: f32, pad0: f32, pad1: f32, pad2: f32 }
@group(0) @binding(0) var acc: texture_storage_2d<r32float, read>;
@group(0) @binding(1) var<uniform> offset: Offset;
@group(0) @binding(2) var out: texture_storage_2d<rgba8unorm, write>;
@compute @workgroup_size(1)
fn main() {
    let v = textureLoad(acc, vec2<u32>(0u, 0u)).r;
    textureStore(out, vec2<u32>(0u, 0u), vec4<f32>(v, v + offset.value, 0.0, 255.0) / 255.0);
}
"#;

// Declared in the order they would run without the history rule: the reader is declared
// last, yet runs first and sees what the previous frame accumulated.
const GRAPH: &str = r#"Graph(name: "history", output: "ldr", resources: {
    "acc": Texture(format: R32Float, size: Fixed(1, 1), origin: History),
    "offset": Buffer(size: Bytes(16), origin: Imported),
    "ldr": Texture(format: Rgba8Unorm, size: Output),
}, passes: [
    Pass(name: "accumulate", kind: "compute", shader: "accumulate.wgsl", entry: "main", writes: {"acc": StorageReadWrite}),
    Pass(name: "show", kind: "compute", shader: "show.wgsl", entry: "main", reads: {"acc": StorageRead, "offset": Uniform}, writes: {"ldr": StorageWrite}),
])"#;

#[test]
fn a_history_texture_accumulates_and_its_reader_sees_the_previous_frame() {
    let gpu = Gpu::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"));
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = parse_graph_text("history.graph.ron", GRAPH, &mut sources, &mut diags)
        .unwrap_or_else(|| panic!("{diags:#?}"));
    let plan = compile(
        &desc,
        &CompileOptions {
            width: 1,
            height: 1,
            read_back: vec!["ldr".into()],
            ..CompileOptions::default()
        },
        &mut diags,
    )
    .unwrap_or_else(|| panic!("{diags:#?}"));
    let order: Vec<&str> = plan.passes.iter().map(|p| &*p.name).collect();
    assert_eq!(order, ["show", "accumulate"]);
    let mut library = ShaderLibrary::with_files(
        MemoryShaderFiles::new()
            .with("accumulate.wgsl", ACCUMULATE)
            .with("show.wgsl", SHOW),
    );
    let shaders = GenericShaders::load(&desc, &mut library, &mut sources, &mut diags);
    assert!(!diags.has_errors(), "{diags:#?}");
    let inputs = ExecutorInputs {
        scene: None,
        shaders,
    };
    let mut exec = Executor::new(&gpu, plan, &kinds::builtin(), &inputs, None)
        .unwrap_or_else(|e| panic!("{e}"));
    let (buffer, offset, size) = exec.buffer("offset").expect("the imported buffer exists");
    assert_eq!(size, 16);
    gpu.queue.write_buffer(
        buffer,
        offset,
        &[40f32.to_le_bytes(), [0; 4], [0; 4], [0; 4]].concat(),
    );
    for frame in 0..4u8 {
        exec.render_without_scene(&gpu)
            .unwrap_or_else(|e| panic!("{e}"));
        let out = read_texture(&gpu, exec.texture("ldr").unwrap()).unwrap();
        // Frame n shows the n additions of the frames before it, and the uploaded 40.
        assert_eq!(&out.bytes[..2], [frame, frame + 40], "frame {frame}");
    }
}
