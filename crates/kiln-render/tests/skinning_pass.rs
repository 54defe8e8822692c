//! The `skinning` pass: culled on scenes without skinned or morphed meshes and kept before
//! every pass that draws meshes on scenes with them (through the plan of each shipped
//! graph); it dispatches only when the pose changed, once for every view sharing the
//! uploaded scene; and a graph without it still draws the posed meshes, posed by the
//! executor with a warning.

mod support;

use kiln_graph::CompileOptions;
use kiln_render::commands::{Command, Commands};
use kiln_render::kinds::skinning::MESH_DRAWING_KINDS;
use kiln_render::scene_gpu::{GpuScene, pose};
use kiln_render::view::FrameView;
use kiln_render::{Executor, Gpu};
use kiln_scene::Scene;
use support::{executor, gpu, ldr, root, shipped_graph};

const SIZE: (u32, u32) = (320, 180);

/// SimpleSkin on a floor under a shadowed sun, so the prepass, the shadow cascades and the
/// forward pass all draw it.
fn skin_on_floor() -> Scene {
    let model = root().join("../shared/assets/gltf/SimpleSkin/glTF/SimpleSkin.gltf");
    let text = format!(
        r#"Scene(
    materials: {{ "floor": Material(base_color: (0.6, 0.6, 0.6, 1.0), roughness: 0.8) }},
    entities: [
        Entity(name: "floor", mesh: Plane(size: (12.0, 12.0)), material: "floor"),
        Entity(name: "model", model: {:?}),
        Entity(
            name: "sun",
            translation: (3.0, 6.0, 4.0),
            look_at: (0.0, 0.0, 0.0),
            light: Directional(illuminance: 100000.0, shadows: Shadows(cascades: 2, max_distance: 20.0)),
        ),
        Entity(name: "camera", translation: (0.5, 1.4, 4.5), look_at: (0.0, 1.0, 0.0), camera: Perspective(fov_y_degrees: 45.0, near: 0.1)),
    ],
)"#,
        model.display().to_string()
    );
    support::scene_from_text("skinning-pass", "skin.scene.ron", &text)
}

/// The shipped graph `name`'s plan for `scene`.
fn plan(name: &str, scene: &Scene) -> kiln_graph::Plan {
    let mut sources = kiln_graph::Sources::new();
    let mut diags = kiln_graph::Diagnostics::default();
    let desc = kiln_graph::load_graph(
        &root().join("graphs").join(name),
        &mut kiln_graph::FsLoader,
        &mut sources,
        &mut diags,
    )
    .unwrap_or_else(|| panic!("{name}: {diags:#?}"));
    let options = CompileOptions {
        width: SIZE.0,
        height: SIZE.1,
        features: scene.features(),
        ..CompileOptions::default()
    };
    kiln_graph::compile(&desc, &options, &mut diags).unwrap_or_else(|| panic!("{diags:#?}"))
}

const SHIPPED: [&str; 5] = [
    "minimal.graph.ron",
    "forward_plus.graph.ron",
    "forward_plus_no_ao.graph.ron",
    "forward_plus_cheap_clouds.graph.ron",
    "deferred.graph.ron",
];

#[test]
fn the_pass_is_culled_without_skins_and_runs_before_every_mesh_drawing_pass_with_them() {
    let courtyard = support::shipped_scene("courtyard.scene.ron");
    let helmets = support::shipped_scene("helmets.scene.ron");
    let skinned = skin_on_floor();
    for graph in SHIPPED {
        for (name, scene) in [("courtyard", &courtyard), ("helmets", &helmets)] {
            let p = plan(graph, scene);
            assert!(!p.passes.iter().any(|p| p.kind == "skinning"), "{graph}");
            let culled = p.culled.iter().find(|c| &*c.pass == "skinning");
            let culled = culled.unwrap_or_else(|| panic!("{graph} on {name}: not culled"));
            assert_eq!(
                (culled.code, &*culled.reason),
                ("condition", "scene has no skinned or morphed meshes"),
                "{graph} on {name}"
            );
        }
        let p = plan(graph, &skinned);
        let at = |kind: &str| p.passes.iter().position(|p| p.kind == kind);
        let skinning = at("skinning").unwrap_or_else(|| panic!("{graph}: culled on SimpleSkin"));
        let drawing: Vec<(usize, &str)> = p
            .passes
            .iter()
            .enumerate()
            .filter(|(_, p)| MESH_DRAWING_KINDS.contains(&p.kind))
            .map(|(i, p)| (i, &*p.name))
            .collect();
        // Each graph draws the skin's shadow, and its depth and shading (one G-buffer pass
        // in deferred, a prepass and a forward pass in the others).
        assert!(
            drawing.iter().any(|(_, n)| *n == "shadows"),
            "{graph}: {drawing:?}"
        );
        assert!(drawing.len() >= 2, "{graph}: {drawing:?}");
        for (i, name) in drawing {
            assert!(skinning < i, "{graph}: `{name}` runs before the posing");
        }
    }
}

/// The compute passes labelled `label` in a prepared frame, with their dispatches each.
fn dispatches(commands: &Commands<'_>, label: &str) -> Vec<usize> {
    let mut out = Vec::new();
    let mut inside = false;
    for c in commands.as_slice() {
        match c {
            Command::BeginCompute { label: l, .. } | Command::BeginRender { label: l, .. } => {
                inside = *l == label;
                if inside {
                    out.push(0);
                }
            }
            Command::Dispatch(_) if inside => *out.last_mut().unwrap() += 1,
            _ => {}
        }
    }
    out
}

/// Follow `view` and prepare a frame, without recording it for submission.
fn prepared<'a>(
    gpu: &Gpu,
    exec: &'a mut Executor,
    scene: &'a GpuScene,
    view: &FrameView,
) -> Commands<'a> {
    exec.update(gpu, Some(scene), view).unwrap();
    let mut commands = Commands::default();
    exec.prepare(Some(scene), &mut commands);
    commands
}

#[test]
fn an_unchanged_pose_is_not_dispatched_again() {
    let gpu = gpu();
    let mut scene = skin_on_floor();
    let mut gpu_scene = GpuScene::new(&gpu, &scene);
    let graph = shipped_graph("minimal.graph.ron");
    let mut exec = executor(&gpu, &graph, Some((&scene, &gpu_scene)), SIZE);
    let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
    // SimpleSkin has one skinned primitive: one dispatch.
    assert_eq!(
        dispatches(&prepared(&gpu, &mut exec, &gpu_scene, &view), "skinning"),
        [1]
    );
    assert_eq!(
        gpu_scene.pose_generations(),
        (1, 0),
        "only prepared: not posed"
    );

    let times = exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
    assert_eq!(gpu_scene.pose_generations(), (1, 1));
    assert!(
        times.passes.iter().any(|(p, _)| &**p == "skinning"),
        "the posing is timed as a pass: {:?}",
        times.passes
    );
    let first = ldr(&gpu, &exec);
    // The same pose: the pass records nothing, and the frame is the same.
    assert_eq!(
        dispatches(&prepared(&gpu, &mut exec, &gpu_scene, &view), "skinning"),
        Vec::<usize>::new()
    );
    exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
    assert_eq!(gpu_scene.pose_generations(), (1, 1));
    assert!(ldr(&gpu, &exec) == first);

    // A new pose is stale until a frame poses it, once.
    pose::pose(&gpu, &mut scene, &mut gpu_scene, 1.0).unwrap();
    let (wanted, posed) = gpu_scene.pose_generations();
    assert!(wanted > posed, "{wanted} {posed}");
    assert_eq!(
        dispatches(&prepared(&gpu, &mut exec, &gpu_scene, &view), "skinning"),
        [1]
    );
    exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
    assert_eq!(gpu_scene.pose_generations(), (wanted, wanted));
    let posed_frame = ldr(&gpu, &exec);
    assert!(
        support::differing(&first, &posed_frame) > 100,
        "the pose shows"
    );
    assert_eq!(
        dispatches(&prepared(&gpu, &mut exec, &gpu_scene, &view), "skinning"),
        Vec::<usize>::new()
    );
}

#[test]
fn views_sharing_a_scene_pose_it_once() {
    let gpu = gpu();
    let mut scene = skin_on_floor();
    let mut gpu_scene = GpuScene::new(&gpu, &scene);
    let graph = shipped_graph("minimal.graph.ron");
    let mut wide = executor(&gpu, &graph, Some((&scene, &gpu_scene)), SIZE);
    let mut small = executor(&gpu, &graph, Some((&scene, &gpu_scene)), (160, 90));
    let wide_view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
    let small_view = FrameView::of_scene(&gpu_scene, 160, 90);
    pose::pose(&gpu, &mut scene, &mut gpu_scene, 1.0).unwrap();
    wide.render(&gpu, Some(&gpu_scene), &wide_view).unwrap();
    let commands = prepared(&gpu, &mut small, &gpu_scene, &small_view);
    assert_eq!(dispatches(&commands, "skinning"), Vec::<usize>::new());
    drop(commands);
    small.render(&gpu, Some(&gpu_scene), &small_view).unwrap();

    // The small view shows the pose the wide one dispatched: the frame of a fresh upload
    // at that time, which the small view poses itself.
    let fresh = GpuScene::new(&gpu, &scene);
    let mut alone = executor(&gpu, &graph, Some((&scene, &fresh)), (160, 90));
    alone.render(&gpu, Some(&fresh), &small_view).unwrap();
    assert!(ldr(&gpu, &small) == ldr(&gpu, &alone));
}

/// minimal's text without its `skinning` pass, and that pass's lines.
fn minimal_and_its_skinning_pass() -> (String, String) {
    let text = shipped_graph("minimal.graph.ron");
    let start = text
        .find("        Pass(\n            name: \"skinning\"")
        .expect("minimal declares the pass");
    let end = start + text[start..].find("        ),\n").unwrap() + "        ),\n".len();
    let pass = text[start..end].to_string();
    (text.replace(&pass, ""), pass)
}

/// minimal without its `skinning` pass.
fn minimal_without_skinning() -> String {
    minimal_and_its_skinning_pass()
        .0
        .replace("after: [\"skinning\"], ", "")
        .replace("            after: [\"skinning\"],\n", "")
        .replace("after: [\"sky\", \"skinning\"]", "after: [\"sky\"]")
}

#[test]
fn a_graph_without_the_pass_is_posed_by_the_executor_with_a_warning() {
    let gpu = gpu();
    let mut scene = skin_on_floor();
    scene.apply_animation(1.0).unwrap();
    let without = minimal_without_skinning();
    assert!(!without.contains("skinning"), "{without}");

    let with_pass = GpuScene::new(&gpu, &scene);
    let mut exec = executor(
        &gpu,
        &shipped_graph("minimal.graph.ron"),
        Some((&scene, &with_pass)),
        SIZE,
    );
    assert_eq!(exec.posing_fallback(Some(&with_pass)), None);
    let view = FrameView::of_scene(&with_pass, SIZE.0, SIZE.1);
    exec.render(&gpu, Some(&with_pass), &view).unwrap();
    assert_eq!(exec.fallback_poses, 0);
    let expected = ldr(&gpu, &exec);

    let fallback = GpuScene::new(&gpu, &scene);
    let mut bare = executor(&gpu, &without, Some((&scene, &fallback)), SIZE);
    let why = bare.posing_fallback(Some(&fallback)).expect("a warning");
    assert!(why.contains("no kept `skinning` pass"), "{why}");
    // The executor poses before the first pass, outside every pass.
    let commands = prepared(&gpu, &mut bare, &fallback, &view);
    assert_eq!(
        dispatches(&commands, "skinning (executor, no graph pass)"),
        [1]
    );
    assert!(matches!(
        commands.as_slice()[0],
        Command::BeginCompute {
            label: "skinning (executor, no graph pass)",
            ..
        }
    ));
    drop(commands);
    let times = bare.render(&gpu, Some(&fallback), &view).unwrap();
    assert!(!times.passes.iter().any(|(p, _)| p.contains("skinning")));
    assert_eq!(bare.fallback_poses, 1);
    assert!(
        ldr(&gpu, &bare) == expected,
        "the fallback draws the same posed mesh"
    );
    // Once posed, the fallback costs nothing either.
    bare.render(&gpu, Some(&fallback), &view).unwrap();
    assert_eq!(bare.fallback_poses, 1);

    // The comparison can fail: at rest the same graph draws another frame.
    let mut rest = skin_on_floor();
    rest.apply_animation(0.0).unwrap();
    let at_rest = GpuScene::new(&gpu, &rest);
    let mut exec = executor(&gpu, &without, Some((&rest, &at_rest)), SIZE);
    exec.render(&gpu, Some(&at_rest), &view).unwrap();
    assert!(support::differing(&ldr(&gpu, &exec), &expected) > 100);

    // A scene without skins has nothing to warn about.
    let courtyard = support::shipped_scene("courtyard.scene.ron");
    let plain = GpuScene::new(&gpu, &courtyard);
    let exec = executor(&gpu, &without, Some((&courtyard, &plain)), SIZE);
    assert_eq!(exec.posing_fallback(Some(&plain)), None);
}

#[test]
fn a_mesh_drawing_pass_scheduled_before_the_posing_is_refused() {
    let gpu = gpu();
    let scene = skin_on_floor();
    let gpu_scene = GpuScene::new(&gpu, &scene);
    // The prepass no longer waits for the posing, and is declared first.
    let (text, pass) = minimal_and_its_skinning_pass();
    let prepass_line = text
        .lines()
        .find(|l| l.contains("name: \"prepass\""))
        .unwrap()
        .to_string();
    let text = text.replace(
        &format!("{prepass_line}\n"),
        &format!(
            "{}\n{pass}",
            prepass_line.replace("after: [\"skinning\"], ", "")
        ),
    );
    let mut library = kiln_shader::ShaderLibrary::new(root().join("shaders"));
    let options = support::options(SIZE, Some(&scene), &[]);
    let (plan, shaders) = support::plan_and_shaders(&text, &options, &mut library);
    assert_eq!(plan.passes[0].name.as_ref(), "prepass", "{text}");
    let inputs = kiln_render::ExecutorInputs {
        scene: Some(&gpu_scene),
        shaders,
    };
    let err = Executor::new(&gpu, plan, &kiln_render::kinds::builtin(), &inputs, None)
        .err()
        .expect("refused")
        .to_string();
    assert!(
        err.contains("`prepass` draws the scene's meshes and runs before the posing"),
        "{err}"
    );
}
