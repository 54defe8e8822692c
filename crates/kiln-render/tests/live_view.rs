//! The executor follows a view given to each frame: two views of one uploaded scene keep
//! their own cameras, and a moved camera renders what a fresh executor renders from there,
//! so nothing of the first view (culling, cascade fits, draw order) stays frozen.

mod support;

use glam::{Mat4, Vec3};
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{Executor, FrameView, Gpu};
use support::{gpu, ldr, shipped_graph, shipped_scene as load_scene};

/// An executor for `minimal` at a size, for the scene's features.
fn executor(
    gpu: &Gpu,
    scene: &kiln_scene::scene::Scene,
    gpu_scene: &GpuScene,
    size: (u32, u32),
) -> Executor {
    support::executor(
        gpu,
        &shipped_graph("minimal.graph.ron"),
        Some((scene, gpu_scene)),
        size,
    )
}

/// The scene's camera swung about the vertical axis through the origin.
fn swung(view: &FrameView, degrees: f32) -> FrameView {
    let mut v = view.clone();
    v.world_from_view = Mat4::from_rotation_y(degrees.to_radians()) * view.world_from_view;
    v
}

#[test]
fn two_views_of_one_scene_keep_their_own_cameras() {
    let gpu = gpu();
    let scene = load_scene("courtyard.scene.ron");
    let gpu_scene = GpuScene::new(&gpu, &scene);
    let mut wide = executor(&gpu, &scene, &gpu_scene, (320, 180));
    let mut small = executor(&gpu, &scene, &gpu_scene, (160, 120));
    let wide_view = FrameView::of_scene(&gpu_scene, 320, 180);
    let small_view = swung(&FrameView::of_scene(&gpu_scene, 160, 120), 40.0);

    // Each alone.
    wide.render(&gpu, Some(&gpu_scene), &wide_view).unwrap();
    let wide_alone = ldr(&gpu, &wide);
    small.render(&gpu, Some(&gpu_scene), &small_view).unwrap();
    let small_alone = ldr(&gpu, &small);
    assert_ne!(
        wide_alone.len(),
        small_alone.len(),
        "the two views differ in size"
    );

    // Both recorded before either is submitted: the second view's uniform writes land
    // before the first view's frame runs, so shared view buffers would show here.
    let a = wide.record(&gpu, Some(&gpu_scene), &wide_view).unwrap();
    let b = small.record(&gpu, Some(&gpu_scene), &small_view).unwrap();
    gpu.queue.submit([a, b]);
    assert!(ldr(&gpu, &wide) == wide_alone, "the wide view changed");
    assert!(ldr(&gpu, &small) == small_alone, "the small view changed");
}

#[test]
fn a_moved_camera_renders_what_a_fresh_executor_renders_from_there() {
    let gpu = gpu();
    for name in ["courtyard.scene.ron", "helmets.scene.ron"] {
        let scene = load_scene(name);
        let gpu_scene = GpuScene::new(&gpu, &scene);
        let start = FrameView::of_scene(&gpu_scene, 240, 160);
        let mut moved = swung(&start, 150.0);
        moved.world_from_view =
            Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)) * moved.world_from_view;

        let mut live = executor(&gpu, &scene, &gpu_scene, (240, 160));
        live.render(&gpu, Some(&gpu_scene), &start).unwrap();
        let first = ldr(&gpu, &live);
        let mut next = start.clone();
        next.advance(1.0 / 60.0);
        next.world_from_view = moved.world_from_view;
        live.render(&gpu, Some(&gpu_scene), &next).unwrap();
        let after_move = ldr(&gpu, &live);

        let mut fresh = executor(&gpu, &scene, &gpu_scene, (240, 160));
        fresh.render(&gpu, Some(&gpu_scene), &moved).unwrap();
        let fresh_frame = ldr(&gpu, &fresh);

        let differing = first
            .chunks_exact(4)
            .zip(after_move.chunks_exact(4))
            .filter(|(a, b)| a != b)
            .count();
        assert!(
            differing > 240 * 160 / 4,
            "{name}: the camera moved but only {differing} pixels changed"
        );
        assert!(
            after_move == fresh_frame,
            "{name}: the live executor and a fresh one disagree after the move"
        );
    }
}

#[test]
fn a_view_at_another_size_than_the_plan_is_refused() {
    let gpu = gpu();
    let scene = load_scene("courtyard.scene.ron");
    let gpu_scene = GpuScene::new(&gpu, &scene);
    let mut exec = executor(&gpu, &scene, &gpu_scene, (64, 32));
    let view = FrameView::of_scene(&gpu_scene, 65, 32);
    let err = exec.render(&gpu, Some(&gpu_scene), &view).unwrap_err();
    assert!(err.to_string().contains("65x32"), "{err}");
    // Without a scene, a plan of scene passes is refused by name, not drawn empty.
    let err = exec
        .render(&gpu, None, &FrameView::of_scene(&gpu_scene, 64, 32))
        .unwrap_err();
    assert!(err.to_string().contains("prepass"), "{err}");
}

#[test]
fn a_second_scene_with_the_same_map_reuses_its_image_based_lighting() {
    let gpu = gpu();
    let scene = load_scene("helmets.scene.ron");
    let first = GpuScene::new(&gpu, &scene);
    let before = gpu.environments.preparations();
    let second = GpuScene::new(&gpu, &scene);
    assert_eq!(
        gpu.environments.preparations(),
        before,
        "the map was prepared again"
    );
    assert_eq!(first.environment.is_some(), second.environment.is_some());
    // A map with other texels is prepared anew.
    let mut other = scene;
    if let Some(kiln_scene::environment::Environment::Map(m)) = &mut other.environment {
        m.rgb[0][0] += 1.0;
    }
    let _third = GpuScene::new(&gpu, &other);
    assert_eq!(gpu.environments.preparations(), before + 1);
    // The same texels with other prefilter sample counts are prepared anew too, and the
    // prefilter's GPU time is measured (lavapipe has timestamps).
    if let Some(kiln_scene::environment::Environment::Map(m)) = &mut other.environment {
        m.prefilter_samples = [4; 5];
    }
    let fourth = GpuScene::new(&gpu, &other);
    assert_eq!(gpu.environments.preparations(), before + 2);
    let ms = fourth
        .environment
        .as_ref()
        .and_then(|e| e.prefilter_gpu_ms(&gpu));
    assert!(ms.is_some_and(|ms| ms > 0.0), "{ms:?}");
}
