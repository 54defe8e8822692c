//! GTAO on lavapipe, on scenes whose answer is known without a reference: a flat plane seen
//! at grazing angles must be unoccluded, near and 1 km away, and a corner must darken.

mod support;

use kiln_reference::ao::AoSettings;
use kiln_reference::ao::metrics::{AoError, ao_error};
use kiln_render::FrameView;
use kiln_render::readback::read_texture;
use kiln_render::scene_gpu::GpuScene;
use support::{executor_reading, gpu, scene_from_text};

const SIZE: (u32, u32) = (320, 180);

/// The GTAO passes of `forward_plus`, on their own, with the given parameters of `gtao` and
/// XeGTAO's radius multiplier.
fn gtao_graph(slices: u32, steps: u32, radius_m: f32) -> String {
    gtao_graph_with_multiplier(slices, steps, radius_m, 1.457)
}

fn gtao_graph_with_multiplier(slices: u32, steps: u32, radius_m: f32, multiplier: f32) -> String {
    format!(
        r#"Graph(name: "gtao", output: "ao", resources: {{
        "depth": Texture(format: Depth32Float, size: Output),
        "normals": Texture(format: Rg16Float, size: Output),
        "depth_half": Texture(format: R32Float, size: Scaled(0.5)),
        "depth_half_1": Texture(format: R32Float, size: SameAs("depth_half", 0.5)),
        "depth_half_2": Texture(format: R32Float, size: SameAs("depth_half", 0.25)),
        "depth_half_3": Texture(format: R32Float, size: SameAs("depth_half", 0.125)),
        "ao_half": Texture(format: R32Float, size: Scaled(0.5)),
        "ao_denoised": Texture(format: R32Float, size: Scaled(0.5)),
        "ao": Texture(format: R8Unorm, size: Output),
    }}, passes: [
        Pass(name: "prepass", kind: "depth_prepass",
             writes: {{"depth": Depth(Clear(0.0)), "normals": Color(Clear((0.0, 0.0, 0.0, 0.0)))}}),
        Pass(name: "gtao_depth", kind: "compute", shader: "gtao.wgsl", entry: "prefilter_depth",
             reads: {{"depth": Sampled(Depth)}},
             writes: {{"depth_half": StorageWrite, "depth_half_1": StorageWrite,
                      "depth_half_2": StorageWrite, "depth_half_3": StorageWrite}}),
        Pass(name: "gtao", kind: "compute", shader: "gtao.wgsl", entry: "main",
             reads: {{"depth_half": Sampled(UnfilterableFloat), "depth_half_1": Sampled(UnfilterableFloat),
                     "depth_half_2": Sampled(UnfilterableFloat), "depth_half_3": Sampled(UnfilterableFloat),
                     "normals": Sampled}},
             writes: {{"ao_half": StorageWrite}},
             params: {{"slices": {slices}, "steps": {steps}, "radius_m": {radius_m:?}, "radius_multiplier": {multiplier:?}, "falloff": 0.6, "thickness": 0.0}}),
        Pass(name: "gtao_denoise", kind: "compute", shader: "gtao_denoise.wgsl", entry: "main",
             reads: {{"ao_half": Sampled(UnfilterableFloat), "depth_half": Sampled(UnfilterableFloat)}},
             writes: {{"ao_denoised": StorageWrite}}, params: {{"depth_sigma": 0.05}}),
        Pass(name: "gtao_upsample", kind: "fullscreen", shader: "bilateral_upsample.wgsl", entry: "fs_main",
             reads: {{"ao_denoised": Sampled(UnfilterableFloat), "depth": Sampled(Depth), "normals": Sampled}},
             writes: {{"ao": Color(DontCare)}}, params: {{"depth_sigma": 0.05}}),
    ])"#
    )
}

/// A scene of `entities` (RON) lit by nothing, seen from `eye` towards `target`.
fn scene_text(entities: &str, eye: [f32; 3], target: [f32; 3]) -> String {
    scene_text_with_fov(entities, eye, target, 60.0)
}

fn scene_text_with_fov(entities: &str, eye: [f32; 3], target: [f32; 3], fov_y: f32) -> String {
    format!(
        r#"Scene(
    materials: {{
        "grey": Material(base_color: (0.5, 0.5, 0.5, 1.0), roughness: 0.8),
        "two_sided": Material(base_color: (0.5, 0.5, 0.5, 1.0), roughness: 0.8, double_sided: true),
    }},
    entities: [
        {entities}
        Entity(name: "camera", translation: ({:?}, {:?}, {:?}), look_at: ({:?}, {:?}, {:?}),
               camera: Perspective(fov_y_degrees: {fov_y:?}, near: 0.05)),
    ],
)"#,
        eye[0], eye[1], eye[2], target[0], target[1], target[2]
    )
}

/// The AO of every pixel (None for the sky), full and half resolution, and the sky mask.
struct AoFrame {
    full: Vec<f32>,
    half: Vec<f32>,
    half_depth: Vec<f32>,
}

fn render_ao(name: &str, scene: &str, graph: &str) -> AoFrame {
    let gpu = gpu();
    let scene = scene_from_text("gtao", name, scene);
    let gpu_scene = GpuScene::new(&gpu, &scene);
    let mut exec = executor_reading(
        &gpu,
        graph,
        Some((&scene, &gpu_scene)),
        SIZE,
        &["ao", "ao_denoised", "depth_half"],
    );
    let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
    exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
    let floats = |name: &str| -> Vec<f32> {
        read_texture(&gpu, exec.texture(name).unwrap())
            .unwrap()
            .bytes
            .chunks_exact(4)
            .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
            .collect()
    };
    let full = read_texture(&gpu, exec.texture("ao").unwrap())
        .unwrap()
        .bytes
        .iter()
        .map(|&b| f32::from(b) / 255.0)
        .collect();
    AoFrame {
        full,
        half: floats("ao_denoised"),
        half_depth: floats("depth_half"),
    }
}

/// The smallest AO over the surface texels at half resolution, and how many there are.
fn least_surface_ao(frame: &AoFrame) -> (f32, usize) {
    let surface: Vec<f32> = frame
        .half
        .iter()
        .zip(&frame.half_depth)
        .filter(|(_, z)| **z < 1.0e29)
        .map(|(a, _)| *a)
        .collect();
    (surface.iter().copied().fold(1.0, f32::min), surface.len())
}

const GROUND: &str = r#"Entity(name: "ground", mesh: Plane(size: (4000.0, 4000.0), subdivisions: 4), material: "grey"),"#;

#[test]
fn a_flat_plane_at_grazing_angles_is_unoccluded() {
    // Eye 1 m above the ground, looking 3 degrees down: the plane runs from under the
    // camera to a horizon at grazing angles of a fraction of a degree.
    for (name, eye, target) in [
        ("grazing", [0.0, 1.0, 0.0], [0.0, 0.476, -10.0]),
        ("steep", [0.0, 3.0, 0.0], [0.0, 0.0, -3.0]),
    ] {
        let frame = render_ao(
            &format!("{name}.scene.ron"),
            &scene_text(GROUND, eye, target),
            &gtao_graph(3, 6, 0.5),
        );
        let (least, count) = least_surface_ao(&frame);
        let least_full = frame.full.iter().copied().fold(1.0, f32::min);
        println!("{name}: least AO {least} over {count} half-res texels, {least_full} at full res");
        assert!(count > 1000, "{name}: the plane covers only {count} texels");
        assert!(
            least >= 0.99,
            "{name}: a flat plane occludes itself: AO {least}"
        );
        assert!(
            least_full >= 0.99,
            "{name}: full resolution AO {least_full}"
        );
    }
}

#[test]
fn a_plane_1_km_away_is_unoccluded() {
    // Reversed-Z keeps precision far away; the plane is seen from 1 km at 20 degrees.
    let frame = render_ao(
        "far.scene.ron",
        &scene_text(GROUND, [0.0, 342.0, 940.0], [0.0, 0.0, 0.0]),
        &gtao_graph(3, 6, 5.0),
    );
    let (least, count) = least_surface_ao(&frame);
    println!("1 km: least AO {least} over {count} texels");
    assert!(count > 1000);
    assert!(least >= 0.99, "the far plane occludes itself: AO {least}");
}

#[test]
fn the_flat_plane_check_fails_where_a_wall_meets_the_ground() {
    // The known-bad input of the 1% criterion: a wall on the same plane darkens the floor
    // along its foot, well past 1%.
    let wall = format!(
        "{GROUND}\n        Entity(name: \"wall\", translation: (0.0, 1.0, -4.0), mesh: Cube(size: (8.0, 2.0, 0.2)), material: \"grey\"),"
    );
    let frame = render_ao(
        "wall.scene.ron",
        &scene_text(&wall, [0.0, 1.5, 0.0], [0.0, 0.5, -4.0]),
        &gtao_graph(3, 6, 0.5),
    );
    let (least, _) = least_surface_ao(&frame);
    println!("corner: least AO {least}");
    assert!(least < 0.8, "the corner should be occluded: AO {least}");
    assert!(frame.full.iter().all(|a| (0.0..=1.0).contains(a)));
}

/// The pixels the reference traces: every fourth in each direction.
fn sampled_pixels() -> Vec<(u32, u32)> {
    (0..SIZE.1)
        .step_by(4)
        .flat_map(|y| (0..SIZE.0).step_by(4).map(move |x| (x, y)))
        .collect()
}

struct Case {
    name: &'static str,
    scene: String,
    radius_m: f32,
}

fn hard_cases() -> Vec<Case> {
    let wall = format!(
        "{GROUND}\n        Entity(name: \"wall\", translation: (0.0, 1.0, -4.0), mesh: Cube(size: (8.0, 2.0, 0.2)), material: \"grey\"),"
    );
    let pillar = format!(
        "{GROUND}\n        Entity(name: \"far_wall\", translation: (0.0, 2.0, -6.0), mesh: Cube(size: (12.0, 4.0, 0.2)), material: \"grey\"),\n        Entity(name: \"pillar\", translation: (0.0, 1.5, -3.0), mesh: Cube(size: (0.12, 3.0, 0.12)), material: \"grey\"),"
    );
    let far_corner = format!(
        "{GROUND}\n        Entity(name: \"wall\", translation: (0.0, 20.0, 0.0), mesh: Cube(size: (200.0, 40.0, 4.0)), material: \"grey\"),"
    );
    let room = r#"Entity(name: "room", translation: (0.0, 1.5, 0.0), mesh: Cube(size: (4.0, 3.0, 4.0)), material: "two_sided"),
        Entity(name: "block", translation: (0.5, 0.4, -1.2), mesh: Cube(size: (0.8, 0.8, 0.8)), material: "grey"),"#;
    vec![
        Case {
            name: "corner",
            scene: scene_text(&wall, [0.0, 1.5, 0.0], [0.0, 0.5, -4.0]),
            radius_m: 0.5,
        },
        Case {
            name: "thin pillar before a far wall",
            scene: scene_text(&pillar, [0.3, 1.5, 1.0], [0.0, 1.2, -6.0]),
            radius_m: 0.5,
        },
        Case {
            name: "corner 1 km away",
            // 1 km from the corner, with a narrow lens so that the corner fills the frame.
            scene: scene_text_with_fov(&far_corner, [300.0, 200.0, 900.0], [0.0, 10.0, 0.0], 4.0),
            radius_m: 20.0,
        },
        Case {
            name: "camera inside a room",
            scene: scene_text(room, [-1.2, 1.2, 1.5], [0.5, 0.4, -1.2]),
            radius_m: 0.5,
        },
    ]
}

/// GTAO with `multiplier` on `case` against the ray-traced AO at the case's radius and
/// GTAO's falloff, on every fourth pixel.
fn compare_with_reference(case: &Case, multiplier: f32) -> AoError {
    let frame = render_ao(
        &format!("{}.scene.ron", case.name.replace(' ', "_")),
        &case.scene,
        &gtao_graph_with_multiplier(3, 6, case.radius_m, multiplier),
    );
    let scene = scene_from_text(
        "gtao",
        &format!("{}.scene.ron", case.name.replace(' ', "_")),
        &case.scene,
    );
    let pixels = sampled_pixels();
    let settings = AoSettings {
        radius: f64::from(case.radius_m),
        falloff_range: 0.6,
        rays: 512,
    };
    let reference = kiln_reference::ao::traced(&scene, SIZE.0, SIZE.1, &pixels, &settings);
    let estimate: Vec<Option<f64>> = pixels
        .iter()
        .zip(&reference)
        .map(|(&(x, y), r)| r.map(|_| f64::from(frame.full[(y * SIZE.0 + x) as usize])))
        .collect();
    ao_error(&estimate, &reference)
}

/// Bounds on (MSE, mean absolute error) against the reference for each hard case: half as
/// much again as measured on lavapipe at forward_plus's settings (3 slices, 6 steps,
/// XeGTAO's multiplier), where the frame is deterministic.
const BOUNDS: &[(&str, f64, f64)] = &[
    ("corner", 0.0007, 0.009),
    ("thin pillar before a far wall", 0.001, 0.009),
    ("corner 1 km away", 0.0024, 0.025),
    ("camera inside a room", 0.005, 0.03),
];

#[test]
fn gtao_against_ray_traced_ao_on_the_hard_cases() {
    for case in hard_cases() {
        let e = compare_with_reference(&case, 1.457);
        println!(
            "{}: MSE {:.5}, mean |error| {:.4}, p95 {:.4} over {} pixels",
            case.name, e.mse, e.mean_abs, e.p95_abs, e.pixels
        );
        let &(_, mse, mean) = BOUNDS.iter().find(|b| b.0 == case.name).unwrap();
        assert!(e.mse <= mse && e.mean_abs <= mean, "{}: {e:?}", case.name);
        // The known-bad input: a search of half the radius it should have fails each bound.
        let bad = compare_with_reference(&case, 1.457 * 0.5);
        println!(
            "{}: at half the radius, MSE {:.5}, mean {:.4}",
            case.name, bad.mse, bad.mean_abs
        );
        assert!(
            bad.mse > mse,
            "{}: the bound misses a halved radius: {bad:?}",
            case.name
        );
    }
}
