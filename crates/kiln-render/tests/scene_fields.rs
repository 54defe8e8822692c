//! Scene fields the graph could also decide: each one changes the frame, and where the
//! scene and the graph both set it, the scene's value wins (`docs/scene-format.md`,
//! "Shadows"). Frames are compared bit for bit on lavapipe.

use kiln_graph::{CompileOptions, Diagnostics, Sources, compile, parse_graph_text};
use kiln_render::generic::GenericShaders;
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, ExecutorInputs, FrameView, Gpu, kinds};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn gpu() -> Gpu {
    Gpu::headless().unwrap_or_else(|e| panic!("this test needs a GPU adapter: {e}"))
}

fn courtyard() -> String {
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

fn minimal() -> String {
    std::fs::read_to_string(root().join("graphs/minimal.graph.ron")).unwrap()
}

fn replace(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "`{from}` is not there");
    text.replacen(from, to, 1)
}

/// The frame of `graph` on `scene` at 160x96.
fn frame(gpu: &Gpu, graph: &str, scene: &str) -> Vec<u8> {
    let dir = std::env::temp_dir().join(format!("kiln-scene-fields-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("s.scene.ron");
    std::fs::write(&path, scene).unwrap();
    let scene = kiln_scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let gpu_scene = GpuScene::new(gpu, &scene);
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = parse_graph_text("g.graph.ron", graph, &mut sources, &mut diags)
        .unwrap_or_else(|| panic!("{diags:#?}"));
    let options = CompileOptions {
        width: 160,
        height: 96,
        features: scene.features(),
        read_back: vec!["ldr".into()],
        ..CompileOptions::default()
    };
    let plan = compile(&desc, &options, &mut diags).unwrap_or_else(|| panic!("{diags:#?}"));
    let mut library = kiln_shader::ShaderLibrary::new(root().join("shaders"));
    let shaders = GenericShaders::load(&desc, &mut library, &mut sources, &mut diags);
    let inputs = ExecutorInputs {
        scene: Some(&gpu_scene),
        shaders,
    };
    let mut exec = Executor::new(gpu, plan, &kinds::builtin(), &inputs, None)
        .unwrap_or_else(|e| panic!("{e}"));
    let view = FrameView::of_scene(&gpu_scene, 160, 96);
    exec.render(gpu, Some(&gpu_scene), &view)
        .unwrap_or_else(|e| panic!("{e}"));
    read_texture(gpu, exec.texture("ldr").unwrap())
        .unwrap()
        .bytes
}

fn differing(a: &[u8], b: &[u8]) -> usize {
    a.chunks_exact(4)
        .zip(b.chunks_exact(4))
        .filter(|(x, y)| x != y)
        .count()
}

const SHADOWS: &str =
    "shadows: Shadows(cascades: 4, split_lambda: 0.75, normal_bias: 1.0, max_distance: 60.0)";

#[test]
fn every_shadow_field_of_the_scene_changes_the_frame() {
    let gpu = gpu();
    let graph = minimal();
    let base = courtyard();
    let before = frame(&gpu, &graph, &base);
    for (field, with) in [
        (
            "cascades",
            "shadows: Shadows(cascades: 1, split_lambda: 0.75, normal_bias: 1.0, max_distance: 60.0)",
        ),
        (
            "split_lambda",
            "shadows: Shadows(cascades: 4, split_lambda: 0.0, normal_bias: 1.0, max_distance: 60.0)",
        ),
        (
            "normal_bias",
            "shadows: Shadows(cascades: 4, split_lambda: 0.75, normal_bias: 6.0, max_distance: 60.0)",
        ),
        (
            "max_distance",
            "shadows: Shadows(cascades: 4, split_lambda: 0.75, normal_bias: 1.0, max_distance: 12.0)",
        ),
    ] {
        let after = frame(&gpu, &graph, &replace(&base, SHADOWS, with));
        let n = differing(&before, &after);
        println!("{field}: {n} pixels changed");
        assert!(n > 0, "the scene's `{field}` changed nothing");
    }
}

#[test]
fn the_scenes_shadow_settings_win_over_the_graphs() {
    let gpu = gpu();
    let graph = minimal();
    let graph_params = r#"params: {"cascades": 4, "split_lambda": 0.75, "max_distance": 60.0},"#;
    // The scene asks for 2 cascades over 25 m; the graph says 4 over 60 m.
    let scene_says = frame(
        &gpu,
        &graph,
        &replace(
            &courtyard(),
            SHADOWS,
            "shadows: Shadows(cascades: 2, split_lambda: 0.75, normal_bias: 1.0, max_distance: 25.0)",
        ),
    );
    // The same distance from the graph, with a scene that leaves it out. (The graph's
    // `cascades` must equal its map's 4 layers, so the count stays the scene's.)
    let graph_says = frame(
        &gpu,
        &replace(
            &graph,
            graph_params,
            r#"params: {"cascades": 4, "split_lambda": 0.75, "max_distance": 25.0},"#,
        ),
        &replace(
            &courtyard(),
            SHADOWS,
            "shadows: Shadows(cascades: 2, split_lambda: 0.75, normal_bias: 1.0)",
        ),
    );
    assert_eq!(
        differing(&scene_says, &graph_says),
        0,
        "the scene's max_distance did not win, or the graph's was not used when the scene left it out"
    );
    // And a graph value the scene overrides makes no difference.
    let overridden = frame(
        &gpu,
        &replace(
            &graph,
            graph_params,
            r#"params: {"cascades": 4, "split_lambda": 0.1, "max_distance": 90.0},"#,
        ),
        &replace(
            &courtyard(),
            SHADOWS,
            "shadows: Shadows(cascades: 2, split_lambda: 0.75, normal_bias: 1.0, max_distance: 25.0)",
        ),
    );
    assert_eq!(
        differing(&scene_says, &overridden),
        0,
        "the graph's values leaked through"
    );
}
