//! Scene fields the graph could also decide: each one changes the frame, and where the
//! scene and the graph both set it, the scene's value wins (`docs/scene-format.md`,
//! "Shadows"). Frames are compared bit for bit on lavapipe.

mod support;

use kiln_render::scene_gpu::GpuScene;
use kiln_render::{FrameView, Gpu};
use support::{courtyard_text as courtyard, differing, gpu, ldr, scene_from_text, shipped_graph};

fn minimal() -> String {
    shipped_graph("minimal.graph.ron")
}

fn replace(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "`{from}` is not there");
    text.replacen(from, to, 1)
}

/// The frame of `graph` on `scene` at 160x96.
fn frame(gpu: &Gpu, graph: &str, scene: &str) -> Vec<u8> {
    let scene = scene_from_text("scene-fields", "s.scene.ron", scene);
    let gpu_scene = GpuScene::new(gpu, &scene);
    let mut exec = support::executor(gpu, graph, Some((&scene, &gpu_scene)), (160, 96));
    let view = FrameView::of_scene(&gpu_scene, 160, 96);
    exec.render(gpu, Some(&gpu_scene), &view)
        .unwrap_or_else(|e| panic!("{e}"));
    ldr(gpu, &exec)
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
