//! Scene fields the graph could also decide: each one changes the frame, and where the
//! scene and the graph both set it, the scene's value wins (`docs/scene-format.md`,
//! "Shadows"). Frames are compared bit for bit on lavapipe.

mod support;

use kiln_render::scene_gpu::GpuScene;
use kiln_render::{FrameView, Gpu};
use support::{
    courtyard_text as courtyard, differing, gpu, ldr, root, scene_from_text, shipped_graph,
};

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

/// Renders a scene text and gives its frame with the features it planned for.
fn frame_and_features(gpu: &Gpu, graph: &str, scene: &str) -> (Vec<u8>, kiln_graph::SceneFeatures) {
    let loaded = scene_from_text("scene-fields-each", "s.scene.ron", scene);
    let features = loaded.features();
    (frame(gpu, graph, scene), features)
}

/// Every field of `docs/scene-format.md` that the courtyard can show, changed one at a time:
/// each changes the frame, or the scene's features and so the plan.
#[test]
fn each_scene_field_changes_the_frame_or_the_plan() {
    let gpu = gpu();
    let graph = minimal();
    let base = courtyard();
    let (before, features) = frame_and_features(&gpu, &graph, &base);
    let cases: &[(&str, &str, &str)] = &[
        (
            "translation",
            "translation: (3.0, 0.4, 1.8)",
            "translation: (2.0, 0.4, 3.0)",
        ),
        (
            "rotation",
            "rotation: Euler(yaw: 20.0),",
            "rotation: Euler(yaw: 60.0, pitch: 20.0),",
        ),
        (
            "look_at",
            "look_at: (0.0, 1.0, -2.0)",
            "look_at: (2.0, 0.0, -2.0)",
        ),
        (
            "scale",
            "name: \"bench\",\n            translation: (3.5, 0.25, -4.0),",
            "name: \"bench\",\n            translation: (3.5, 0.25, -4.0),\n            scale: (1.0, 3.0, 1.0),",
        ),
        (
            "children",
            "                    material: \"gold\",\n                ),\n            ],",
            "                    material: \"gold\",\n                ),\n                Entity(name: \"second_orb\", translation: (0.0, 2.6, 0.0), mesh: Sphere(radius: 0.3), material: \"chrome\"),\n            ],",
        ),
        (
            "Cube size",
            "mesh: Cube(size: (3.0, 0.5, 0.8)),",
            "mesh: Cube(size: (3.0, 1.5, 0.8)),",
        ),
        (
            "Sphere radius",
            "mesh: Sphere(radius: 0.6, segments: 48, rings: 24),",
            "mesh: Sphere(radius: 0.9, segments: 48, rings: 24),",
        ),
        (
            "Sphere segments",
            "mesh: Sphere(radius: 0.6, segments: 48, rings: 24),",
            "mesh: Sphere(radius: 0.6, segments: 5, rings: 3),",
        ),
        (
            "Plane size",
            "mesh: Plane(size: (30.0, 30.0), subdivisions: 30),",
            "mesh: Plane(size: (12.0, 12.0), subdivisions: 30),",
        ),
        (
            "base_color",
            "\"brick\": Material(base_color: (0.56, 0.22, 0.14, 1.0)",
            "\"brick\": Material(base_color: (0.16, 0.52, 0.14, 1.0)",
        ),
        (
            "metallic",
            "\"concrete\": Material(base_color: (0.55, 0.55, 0.52, 1.0), roughness: 0.7)",
            "\"concrete\": Material(base_color: (0.55, 0.55, 0.52, 1.0), roughness: 0.7, metallic: 1.0)",
        ),
        (
            "roughness",
            "\"red_plastic\": Material(base_color: (0.8, 0.05, 0.04, 1.0), roughness: 0.35)",
            "\"red_plastic\": Material(base_color: (0.8, 0.05, 0.04, 1.0), roughness: 0.05)",
        ),
        (
            "emissive",
            "emissive: (4.0, 3.2, 2.0),",
            "emissive: (40.0, 3.2, 2.0),",
        ),
        (
            "base_color_texture sampler",
            "mag_filter: Nearest",
            "mag_filter: Linear",
        ),
        (
            "normal_texture",
            "            roughness: 0.85,\n        ),",
            "            roughness: 0.85,\n            normal_texture: Texture(path: CHECKER),\n            normal_scale: 1.0,\n        ),",
        ),
        (
            "occlusion_texture",
            "            roughness: 0.85,\n        ),",
            "            roughness: 0.85,\n            occlusion_texture: Texture(path: CHECKER),\n            occlusion_strength: 1.0,\n        ),",
        ),
        (
            "metallic_roughness_texture",
            "            roughness: 0.85,\n        ),",
            "            roughness: 0.85,\n            metallic: 1.0,\n            metallic_roughness_texture: Texture(path: CHECKER),\n        ),",
        ),
        (
            "Directional color",
            "color: (1.0, 0.96, 0.9),",
            "color: (1.0, 0.5, 0.3),",
        ),
        (
            "illuminance",
            "illuminance: 100000.0,",
            "illuminance: 30000.0,",
        ),
        (
            "Point intensity",
            "intensity: 250.0, range: 10.0",
            "intensity: 2500.0, range: 10.0",
        ),
        (
            "Point range",
            "intensity: 400.0, range: 12.0",
            "intensity: 400.0, range: 2.0",
        ),
        (
            "Spot outer cone",
            "outer_cone_degrees: 20.0",
            "outer_cone_degrees: 45.0",
        ),
        (
            "fov_y_degrees",
            "fov_y_degrees: 50.0",
            "fov_y_degrees: 30.0",
        ),
        (
            "far",
            "fov_y_degrees: 50.0, near: 0.1)",
            "fov_y_degrees: 50.0, near: 0.1, far: 14.0)",
        ),
        (
            "aspect_ratio",
            "fov_y_degrees: 50.0, near: 0.1)",
            "fov_y_degrees: 50.0, near: 0.1, aspect_ratio: 1.0)",
        ),
        (
            "Orthographic",
            "camera: Perspective(fov_y_degrees: 50.0, near: 0.1),",
            "camera: Orthographic(xmag: 12.0, ymag: 7.0, near: 0.1, far: 100.0),",
        ),
        ("turbidity", "Sky(turbidity: 2.5,", "Sky(turbidity: 9.0,"),
        (
            "ground_albedo",
            "ground_albedo: (0.3, 0.3, 0.3)",
            "ground_albedo: (0.9, 0.1, 0.1)",
        ),
        (
            "Sky intensity",
            "ground_albedo: (0.3, 0.3, 0.3), intensity: 1.0)",
            "ground_albedo: (0.3, 0.3, 0.3), intensity: 0.3)",
        ),
        (
            "Hdr",
            "environment: Sky(turbidity: 2.5, ground_albedo: (0.3, 0.3, 0.3), intensity: 1.0)",
            "environment: Hdr(path: HDR, intensity: 20000.0)",
        ),
        (
            "clouds",
            "    environment:",
            "    clouds: Clouds(),\n    environment:",
        ),
        (
            "fog",
            "    environment:",
            "    fog: Fog(),\n    environment:",
        ),
    ];
    let checker = format!(
        "{:?}",
        root()
            .join("assets/scenes/textures/checker.png")
            .display()
            .to_string()
    );
    let hdr = format!(
        "{:?}",
        root()
            .join("../shared/assets/hdr/spiaggia_di_mondello_1k.hdr")
            .display()
            .to_string()
    );
    let mut unchanged = Vec::new();
    for (field, from, to) in cases {
        let to = to.replace("CHECKER", &checker).replace("HDR", &hdr);
        let edited = replace(&base, from, &to);
        let (after, after_features) = frame_and_features(&gpu, &graph, &edited);
        let n = differing(&before, &after);
        println!("{field}: {n} pixels changed, features {after_features}");
        if n == 0 && after_features == features {
            unchanged.push(*field);
        }
    }
    assert!(
        unchanged.is_empty(),
        "fields that changed nothing: {unchanged:?}"
    );
}

#[test]
fn the_environment_maps_intensity_rotation_and_prefilter_samples_change_the_frame() {
    let gpu = gpu();
    let graph = minimal();
    let dir = root().join("assets/scenes");
    let helmets = std::fs::read_to_string(dir.join("helmets.scene.ron"))
        .unwrap()
        .replace(
            "\"../../../shared/",
            &format!("\"{}/", root().join("../shared").display()),
        );
    let before = frame(&gpu, &graph, &helmets);
    for (field, from, to) in [
        ("intensity", "intensity: 20000.0)", "intensity: 5000.0)"),
        (
            "rotation_degrees",
            "intensity: 20000.0)",
            "intensity: 20000.0, rotation_degrees: 90.0)",
        ),
        (
            "prefilter_samples",
            "intensity: 20000.0)",
            "intensity: 20000.0, prefilter_samples: 1)",
        ),
    ] {
        let after = frame(&gpu, &graph, &replace(&helmets, from, to));
        let n = differing(&before, &after);
        println!("Hdr {field}: {n} pixels changed");
        assert!(n > 0, "the map's {field} changed nothing");
    }
}

/// `double_sided` and a mask's `cutoff` show only on surfaces that need them: a plane seen
/// from behind, and a mask over a translucent base colour.
#[test]
fn sidedness_and_the_mask_cutoff_change_the_frame() {
    let gpu = gpu();
    let graph = minimal();
    // A single-sided brick plane facing away from the camera: culled until double-sided.
    let with_sign = replace(
        &courtyard(),
        "    ],\n    environment:",
        "        Entity(name: \"sign\", translation: (2.0, 1.5, 3.0), rotation: Euler(pitch: -90.0), mesh: Plane(size: (3.0, 3.0)), material: \"brick\"),\n    ],\n    environment:",
    );
    let one_sided = frame(&gpu, &graph, &with_sign);
    let two_sided = frame(
        &gpu,
        &graph,
        &replace(
            &with_sign,
            "\"brick\": Material(base_color: (0.56, 0.22, 0.14, 1.0), roughness: 0.9)",
            "\"brick\": Material(base_color: (0.56, 0.22, 0.14, 1.0), roughness: 0.9, double_sided: true)",
        ),
    );
    let n = differing(&one_sided, &two_sided);
    println!("double_sided: {n} pixels changed");
    assert!(n > 0, "double_sided changed nothing");

    // The hedge at alpha 0.5: kept under a cutoff of 0.4, cut under 0.6.
    let translucent = replace(
        &courtyard(),
        "base_color: (0.1, 0.35, 0.08, 1.0),",
        "base_color: (0.1, 0.35, 0.08, 0.5),",
    );
    let kept = frame(&gpu, &graph, &translucent);
    let cut = frame(
        &gpu,
        &graph,
        &replace(
            &translucent,
            "alpha_mode: Mask(cutoff: 0.4),",
            "alpha_mode: Mask(cutoff: 0.6),",
        ),
    );
    let n = differing(&kept, &cut);
    println!("Mask cutoff: {n} pixels changed");
    assert!(n > 0, "the mask's cutoff changed nothing");
}
