//! The executor end to end on a real adapter, with the built-in kinds.

use kiln_graph::{CompileOptions, compile_text};
use kiln_render::readback::read_texture;
use kiln_render::{Executor, Gpu, RenderError, kinds};

fn gpu() -> Gpu {
    Gpu::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"))
}

fn plan(text: &str) -> kiln_graph::Plan {
    let (plan, diags, _) = compile_text(
        "t.graph.ron",
        text,
        &CompileOptions {
            width: 64,
            height: 32,
            ..CompileOptions::default()
        },
    );
    plan.unwrap_or_else(|| panic!("{:#?}", diags.items))
}

const BLIT_COPY: &str = r#"Graph(name: "b", output: "ldr", resources: {
    "src": Texture(format: Rgba8Unorm, size: Fixed(16, 8), origin: Imported),
    "mid": Texture(format: Rgba8Unorm, size: Output),
    "ldr": Texture(format: Rgba8Unorm, size: Output),
}, passes: [
    Pass(name: "scale", kind: "blit", reads: {"src": Sampled}, writes: {"mid": Color(DontCare)}, params: {"linear": false}),
    Pass(name: "present", kind: "copy", reads: {"mid": CopySrc}, writes: {"ldr": CopyDst}),
])"#;

#[test]
fn blit_and_copy_produce_the_expected_pixels() {
    let gpu = gpu();
    let mut exec = Executor::new(
        &gpu,
        plan(BLIT_COPY),
        &kinds::builtin(),
        &Default::default(),
        None,
    )
    .unwrap();
    // A 16x8 source: left half red, right half blue.
    let mut pixels = Vec::new();
    for _y in 0..8 {
        for x in 0..16 {
            pixels.extend_from_slice(if x < 8 {
                &[255, 0, 0, 255]
            } else {
                &[0, 0, 255, 255]
            });
        }
    }
    let src = exec.texture("src").unwrap();
    gpu.queue.write_texture(
        src.as_image_copy(),
        &pixels,
        wgpu::TexelCopyBufferLayout {
            offset: 0,
            bytes_per_row: Some(16 * 4),
            rows_per_image: Some(8),
        },
        src.size(),
    );
    let times = exec.render_without_scene(&gpu).unwrap();
    let out = read_texture(&gpu, exec.texture("ldr").unwrap()).unwrap();
    assert_eq!((out.width, out.height), (64, 32));
    let at = |x: usize, y: usize| &out.bytes[(y * 64 + x) * 4..(y * 64 + x) * 4 + 4];
    assert_eq!(at(0, 0), [255, 0, 0, 255]);
    assert_eq!(at(31, 20), [255, 0, 0, 255]);
    assert_eq!(at(32, 20), [0, 0, 255, 255]);
    assert_eq!(at(63, 31), [0, 0, 255, 255]);
    if gpu.timestamps {
        let names: Vec<&str> = times.passes.iter().map(|(n, _)| &**n).collect();
        assert_eq!(names, ["scale", "present"]);
        assert!(
            times
                .passes
                .iter()
                .all(|(_, ms)| ms.is_finite() && *ms >= 0.0)
        );
    }
    // A second frame reuses everything.
    exec.render_without_scene(&gpu).unwrap();
}

#[test]
fn unimplemented_kinds_are_refused_with_the_full_list() {
    let gpu = gpu();
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../graphs/forward_plus.graph.ron"
    ))
    .unwrap();
    let err = Executor::new(
        &gpu,
        plan(&text),
        &kinds::builtin(),
        &Default::default(),
        None,
    )
    .err()
    .expect("refused");
    let RenderError::Unimplemented(missing) = &err else {
        panic!("{err}")
    };
    let passes: Vec<&str> = missing.iter().map(|(p, _)| p.as_str()).collect();
    // The scene kinds run, the forward passes with their light grid among them; every
    // generic pass is listed, since no shader was loaded here.
    for implemented in ["prepass", "shadows", "forward", "sky", "transparent"] {
        assert!(
            !passes.contains(&implemented),
            "{implemented} is implemented: {passes:?}"
        );
    }
    assert_eq!(missing.len(), 19, "{passes:?}");
    let text = err.to_string();
    // No shaders were loaded here, so every generic pass is listed with its shader.
    assert!(text.contains("gtao_upsample: shader `bilateral_upsample.wgsl` is missing or does not check against the graph"), "{text}");
    assert!(
        text.contains("gtao: shader `gtao.wgsl` is missing or does not check against the graph"),
        "{text}"
    );
}

#[test]
fn compute_passes_run_from_their_shader_and_params() {
    const SHADER: &str = r#"
@group(0) @binding(0) var grid: texture_storage_2d<rgba8unorm, write>;
struct FillParams { offset: u32 }
@group(1) @binding(0) var<uniform> params: FillParams;

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(grid);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    textureStore(grid, id.xy, vec4<f32>(f32(id.x + params.offset) / 255.0, f32(id.y) / 255.0, 0.5, 1.0));
}
"#;
    let text = r#"Graph(name: "c", output: "ldr", resources: {
        "grid": Texture(format: Rgba8Unorm, size: Output),
        "ldr": Texture(format: Rgba8Unorm, size: Output),
    }, passes: [
        Pass(name: "fill", kind: "compute", shader: "fill.wgsl", entry: "main", writes: {"grid": StorageWrite}, params: {"offset": U32(3)}),
        Pass(name: "present", kind: "copy", reads: {"grid": CopySrc}, writes: {"ldr": CopyDst}),
    ])"#;
    let gpu = gpu();
    let mut sources = kiln_graph::Sources::new();
    let mut diags = kiln_graph::Diagnostics::default();
    let desc = kiln_graph::parse_graph_text("c.graph.ron", text, &mut sources, &mut diags).unwrap();
    let mut library = kiln_shader::ShaderLibrary::with_files(
        kiln_shader::MemoryShaderFiles::new().with("fill.wgsl", SHADER),
    );
    let shaders =
        kiln_render::generic::GenericShaders::load(&desc, &mut library, &mut sources, &mut diags);
    assert!(!diags.has_errors(), "{:#?}", diags.items);
    let inputs = kiln_render::ExecutorInputs {
        scene: None,
        shaders,
    };
    let mut exec = Executor::new(&gpu, plan(text), &kinds::builtin(), &inputs, None)
        .unwrap_or_else(|e| panic!("{e}"));
    exec.render_without_scene(&gpu).unwrap();
    let out = read_texture(&gpu, exec.texture("ldr").unwrap()).unwrap();
    // 64x32 target: 8x4 workgroups of 8x8; every texel written, with the parameter applied.
    for (x, y) in [(0usize, 0usize), (63, 31), (17, 9)] {
        let p = &out.bytes[(y * 64 + x) * 4..(y * 64 + x) * 4 + 4];
        assert_eq!(p, [x as u8 + 3, y as u8, 128, 255], "texel ({x}, {y})");
    }
}

#[test]
fn a_compute_pass_dispatches_what_the_graph_says() {
    // One invocation per workgroup: each writes the texel of its workgroup id, so the
    // texels written show the dispatch (wgpu zeroes the rest before first use).
    const MARK: &str = r#"
@group(0) @binding(0) var grid: texture_storage_2d<rgba8unorm, write>;
@compute @workgroup_size(1, 1, 1)
fn main(@builtin(workgroup_id) id: vec3<u32>) {
    textureStore(grid, id.xy, vec4<f32>(1.0, 1.0, 1.0, 1.0));
}
"#;
    let gpu = gpu();
    for (dispatch, written) in [
        ("Fixed(3, 2)", 6usize),
        (r#"PerTile("grid", 4)"#, 4 * 2),
        (r#"PerTexel("grid")"#, 16 * 8),
    ] {
        let text = format!(
            r#"Graph(name: "c", output: "ldr", resources: {{
                "grid": Texture(format: Rgba8Unorm, size: Output),
                "ldr": Texture(format: Rgba8Unorm, size: Output),
            }}, passes: [
                Pass(name: "mark", kind: "compute", shader: "mark.wgsl", entry: "main", writes: {{"grid": StorageWrite}}, dispatch: {dispatch}),
                Pass(name: "present", kind: "copy", reads: {{"grid": CopySrc}}, writes: {{"ldr": CopyDst}}),
            ])"#
        );
        let mut sources = kiln_graph::Sources::new();
        let mut diags = kiln_graph::Diagnostics::default();
        let desc =
            kiln_graph::parse_graph_text("c.graph.ron", &text, &mut sources, &mut diags).unwrap();
        let mut library = kiln_shader::ShaderLibrary::with_files(
            kiln_shader::MemoryShaderFiles::new().with("mark.wgsl", MARK),
        );
        let shaders = kiln_render::generic::GenericShaders::load(
            &desc,
            &mut library,
            &mut sources,
            &mut diags,
        );
        assert!(!diags.has_errors(), "{:#?}", diags.items);
        let plan = kiln_graph::compile(
            &desc,
            &kiln_graph::CompileOptions {
                width: 16,
                height: 8,
                read_back: vec!["ldr".into()],
                ..Default::default()
            },
            &mut diags,
        )
        .unwrap();
        let inputs = kiln_render::ExecutorInputs {
            scene: None,
            shaders,
        };
        let mut exec = Executor::new(&gpu, plan, &kinds::builtin(), &inputs, None)
            .unwrap_or_else(|e| panic!("{e}"));
        exec.render_without_scene(&gpu).unwrap();
        let out = read_texture(&gpu, exec.texture("ldr").unwrap()).unwrap();
        let marked = out.bytes.chunks_exact(4).filter(|p| p[0] == 255).count();
        assert_eq!(marked, written, "{dispatch}");
    }
}
