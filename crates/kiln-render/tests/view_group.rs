//! A generic pass reads the view group (`common/view.wgsl`): the values it sees are the
//! frame's view and the scene's sun and lights, frame after frame.

use glam::{Mat4, Vec3, Vec4};
use kiln_graph::{CompileOptions, Diagnostics, Sources, compile, parse_graph_text};
use kiln_render::generic::GenericShaders;
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, FrameView, Gpu, kinds};
use kiln_shader::{FsShaderFiles, MemoryShaderFiles, ShaderLibrary};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

const PROBE: &str = r#"
#import common::view::{view, lights}

@group(0) @binding(0) var out: texture_storage_2d<rgba32float, write>;

@compute @workgroup_size(1)
fn main() {
    textureStore(out, vec2<u32>(0u, 0u), vec4<f32>(view.viewport.xy, view.time, f32(view.frame_index)));
    textureStore(out, vec2<u32>(1u, 0u), vec4<f32>(view.sun_direction.xyz, view.exposure * 1e6));
    textureStore(out, vec2<u32>(2u, 0u), vec4<f32>(f32(view.light_count), lights[0].position_range.xyz));
    textureStore(out, vec2<u32>(3u, 0u), view.clip_from_world * vec4<f32>(1.0, 2.0, 3.0, 1.0));
    textureStore(out, vec2<u32>(4u, 0u), view.previous_clip_from_world * vec4<f32>(1.0, 2.0, 3.0, 1.0));
    textureStore(out, vec2<u32>(5u, 0u), view.world_from_view * vec4<f32>(0.0, 0.0, 0.0, 1.0));
}
"#;

const GRAPH: &str = r#"Graph(name: "probe", output: "ldr", resources: {
    "probe": Texture(format: Rgba32Float, size: Fixed(6, 1)),
    "ldr": Texture(format: Rgba8Unorm, size: Output),
}, passes: [
    Pass(name: "probe", kind: "compute", shader: "probe.wgsl", entry: "main", writes: {"probe": StorageWrite}, side_effect: true),
    Pass(name: "clear", kind: "fullscreen", shader: "clear.wgsl", entry: "fs_main", writes: {"ldr": Color(DontCare)}),
])"#;

const CLEAR: &str = r#"
#import common::fullscreen::FullscreenOutput
@fragment
fn fs_main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> { return vec4<f32>(uv, 0.0, 1.0); }
"#;

fn close(a: Vec4, b: Vec4) -> bool {
    (a - b).abs().max_element() <= 1e-4 * b.abs().max_element().max(1.0)
}

#[test]
fn a_generic_pass_sees_the_frames_view_and_the_scenes_lights() {
    let gpu = Gpu::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"));
    let scene = kiln_scene::load(&root().join("assets/scenes/courtyard.scene.ron")).unwrap();
    let gpu_scene = GpuScene::new(&gpu, &scene);

    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = parse_graph_text("probe.graph.ron", GRAPH, &mut sources, &mut diags)
        .unwrap_or_else(|| panic!("{diags:#?}"));
    let plan = compile(
        &desc,
        &CompileOptions {
            width: 64,
            height: 32,
            features: scene.features(),
            read_back: vec!["probe".into()],
            ..CompileOptions::default()
        },
        &mut diags,
    )
    .unwrap_or_else(|| panic!("{diags:#?}"));
    // The shipped shaders for the imports, with the probe in memory beside them.
    let mut files = MemoryShaderFiles::new()
        .with("probe.wgsl", PROBE)
        .with("clear.wgsl", CLEAR);
    let shipped = FsShaderFiles::new(root().join("shaders"));
    for path in ["common/view.wgsl", "common/fullscreen.wgsl"] {
        let text = std::fs::read_to_string(shipped.root().join(path)).unwrap();
        files.insert(path, &text);
    }
    let mut library = ShaderLibrary::with_files(files);
    let shaders = GenericShaders::load(&desc, &mut library, &mut sources, &mut diags);
    assert!(!diags.has_errors(), "{diags:#?}");
    assert!(shaders.interface("probe").unwrap().0.uses_view);
    let inputs = ExecutorInputs {
        scene: Some(&gpu_scene),
        shaders,
    };
    let mut exec = Executor::new(&gpu, plan, &kinds::builtin(), &inputs, None)
        .unwrap_or_else(|e| panic!("{e}"));

    let mut view = FrameView::of_scene(&gpu_scene, 64, 32);
    let first = view.matrices().clip_from_world;
    view.advance(0.25);
    view.advance(0.25);
    view.world_from_view = Mat4::from_translation(Vec3::new(1.0, 0.0, 0.0)) * view.world_from_view;
    exec.render(&gpu, Some(&gpu_scene), &view)
        .unwrap_or_else(|e| panic!("{e}"));
    let texels = read_texture(&gpu, exec.texture("probe").unwrap())
        .unwrap()
        .to_rgba_f32()
        .unwrap();
    let texel = |i: usize| Vec4::from_slice(&texels[i * 4..i * 4 + 4]);

    assert_eq!(
        texel(0),
        Vec4::new(64.0, 32.0, 0.5, 2.0),
        "viewport, time, frame"
    );
    let sun = gpu_scene.sun.unwrap();
    assert!(
        close(texel(1), sun.to_sun.extend(view.exposure * 1e6)),
        "{}",
        texel(1)
    );
    let lamp = scene
        .lights
        .iter()
        .find(|l| !matches!(l.kind, kiln_scene::light::LightKind::Directional { .. }))
        .unwrap();
    assert_eq!(gpu_scene.light_count, 4);
    assert!(
        close(
            texel(2),
            Vec4::new(4.0, lamp.position.x, lamp.position.y, lamp.position.z)
        ),
        "{}",
        texel(2)
    );
    let p = Vec4::new(1.0, 2.0, 3.0, 1.0);
    assert!(
        close(texel(3), view.matrices().clip_from_world * p),
        "{}",
        texel(3)
    );
    // The previous frame's matrices are the frame before the move.
    assert!(close(texel(4), first * p), "{}", texel(4));
    // The bound tells the two apart: the current matrices are not the previous ones.
    assert!(!close(texel(3), first * p), "the move did not show");
    assert!(close(texel(5), view.position().extend(1.0)), "{}", texel(5));
}
