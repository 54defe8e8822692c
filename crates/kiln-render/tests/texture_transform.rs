//! KHR_texture_transform on the GPU: Khronos' TextureTransformTest rendered head-on with an
//! orthographic camera, forward (minimal) and deferred, and judged by the model's own
//! reference. The top row must show the quadrant of the UV texture its offset selects
//! (green "U", blue "V", cyan "UV"; yellow means the offset was not applied). On the arrow
//! quads, the arrow must point at the green "Correct" marker, its tip just short of it, and
//! stay away from the yellow "Not Supported" one (where it points untransformed). The
//! markers are hidden for the render, and their places taken from the scene.
//!
//! Frames with the transforms removed, and with the rotations reversed, must fail the same
//! judgement: that is what shows the checks can fail. With `KILN_SAVE_FRAMES` set to a
//! folder, the forward and deferred frames are written there as PNGs for review.

mod support;

use glam::{Vec2, Vec3};
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{FrameView, Gpu};
use kiln_scene::{Scene, UvTransform};
use support::{gpu, ldr, minimal_deferred, scene_from_text, shipped_graph};

const SIZE: u32 = 256;
/// The orthographic camera's half extent, in metres: the model spans x in [-1.65, 1.65].
const HALF: f32 = 1.7;

fn model_scene() -> Scene {
    let model = support::root()
        .join("../shared/assets/gltf/TextureTransformTest/glTF/TextureTransformTest.gltf");
    let text = format!(
        r#"Scene(
    entities: [
        Entity(name: "model", model: {:?}),
        Entity(
            name: "sun",
            translation: (0.0, 0.0, 10.0),
            look_at: (0.0, 0.0, 0.0),
            light: Directional(illuminance: 100000.0),
        ),
        Entity(
            name: "camera",
            translation: (0.0, 0.0, 5.0),
            camera: Orthographic(xmag: {HALF}, ymag: {HALF}, near: 0.1, far: 20.0),
        ),
    ],
)"#,
        model.display().to_string()
    );
    let mut scene = scene_from_text("texture-transform", "t.scene.ron", &text);
    // The markers (children named "... - Correct" and so on) would hide what they mark.
    for e in &mut scene.entities {
        if e.name.contains(" - ") {
            e.mesh = None;
        }
    }
    scene
}

fn frame(gpu: &Gpu, graph: &str, scene: &Scene) -> Vec<u8> {
    let gpu_scene = GpuScene::new(gpu, scene);
    let mut exec = support::executor_in_graphs(
        gpu,
        graph,
        Some((scene, &gpu_scene)),
        (SIZE, SIZE),
        &["ldr"],
    );
    let view = FrameView::of_scene(&gpu_scene, SIZE, SIZE);
    exec.render(gpu, Some(&gpu_scene), &view)
        .unwrap_or_else(|e| panic!("{e}"));
    ldr(gpu, &exec)
}

fn pixel_of(world: Vec3) -> (i32, i32) {
    let x = (world.x / HALF + 1.0) * 0.5 * SIZE as f32;
    let y = (1.0 - world.y / HALF) * 0.5 * SIZE as f32;
    (x as i32, y as i32)
}

/// The pixels within `radius` metres of `world`.
fn around(pixels: &[u8], world: Vec3, radius: f32) -> Vec<[f32; 3]> {
    let (cx, cy) = pixel_of(world);
    let r = (radius / HALF * 0.5 * SIZE as f32) as i32;
    let mut out = Vec::new();
    for y in cy - r..=cy + r {
        for x in cx - r..=cx + r {
            if (x - cx).pow(2) + (y - cy).pow(2) > r * r {
                continue;
            }
            let i = (y as usize * SIZE as usize + x as usize) * 4;
            out.push([0, 1, 2].map(|c| pixels[i + c] as f32));
        }
    }
    out
}

fn mean(pixels: &[[f32; 3]]) -> [f32; 3] {
    let n = pixels.len() as f32;
    [0, 1, 2].map(|c| pixels.iter().map(|p| p[c]).sum::<f32>() / n)
}

/// Where `world` lies from the arrow drawn on the unit quad centred on `quad`, in metres:
/// how far the nearest of its black pixels is, and how far `world` is off the arrow's axis
/// (the principal axis of its black pixels). The white ground and the grey border are well
/// above the threshold in every channel; the dark ground around the quads is left out.
fn from_the_arrow(pixels: &[u8], quad: Vec3, world: Vec3) -> (f32, f32) {
    let metres_per_pixel = 2.0 * HALF / SIZE as f32;
    let (lo, hi) = (
        pixel_of(quad + Vec3::new(-0.47, 0.47, 0.0)),
        pixel_of(quad + Vec3::new(0.47, -0.47, 0.0)),
    );
    let (px, py) = pixel_of(world);
    let point = Vec2::new(px as f32, py as f32);
    let mut black = Vec::new();
    for y in lo.1..=hi.1 {
        for x in lo.0..=hi.0 {
            let i = (y as usize * SIZE as usize + x as usize) * 4;
            if pixels[i..i + 3].iter().all(|&c| c < 40) {
                black.push(Vec2::new(x as f32, y as f32));
            }
        }
    }
    assert!(black.len() > 20, "the arrow on {quad} is drawn");
    let nearest = black
        .iter()
        .map(|b| b.distance(point))
        .fold(f32::INFINITY, f32::min);
    let centroid = black.iter().copied().sum::<Vec2>() / black.len() as f32;
    let (mut xx, mut xy, mut yy) = (0.0, 0.0, 0.0);
    for b in &black {
        let d = *b - centroid;
        (xx, xy, yy) = (xx + d.x * d.x, xy + d.x * d.y, yy + d.y * d.y);
    }
    let angle = 0.5 * f32::atan2(2.0 * xy, xx - yy);
    let axis = Vec2::from_angle(angle);
    let off_axis = axis.perp_dot(point - centroid).abs();
    (nearest * metres_per_pixel, off_axis * metres_per_pixel)
}

/// What is wrong with the frame by the model's reference; empty when it is right.
fn judge(scene: &Scene, pixels: &[u8]) -> Vec<String> {
    let at = |name: &str| scene.entity_named(name).unwrap().world.w_axis.truncate();
    let mut wrong = Vec::new();
    // The top row, away from the check marks and the grey border: the upper left of each
    // quad.
    for (quad, want) in [
        ("Offset U", "green"),
        ("Offset V", "blue"),
        ("Offset UV", "cyan"),
    ] {
        let [r, g, b] = mean(&around(pixels, at(quad) + Vec3::new(-0.3, 0.3, 0.0), 0.08));
        let seen = if g > 2.0 * r && g > 2.0 * b {
            "green"
        } else if b > 2.0 * r && b > 2.0 * g {
            "blue"
        } else if g > 2.0 * r && b > 2.0 * r {
            "cyan"
        } else if r > 2.0 * b && g > 2.0 * b {
            "yellow"
        } else {
            "none of them"
        };
        if seen != want {
            wrong.push(format!("{quad}: {seen} ({r}, {g}, {b}), not {want}"));
        }
    }
    // Each arrow points at its correct marker, whose square begins just past the tip: the
    // marker's centre is on the arrow's axis, within ON_AXIS, and the arrow's black comes
    // within NEAR of it. The not-supported marker is where the untransformed arrow points;
    // the transformed one stays beyond FAR of it or points elsewhere.
    const ON_AXIS: f32 = 0.06;
    const NEAR: f32 = 0.2;
    const FAR: f32 = 0.3;
    for (quad, markers) in [
        ("Rotation", &["Correct", "Not Supported"][..]),
        ("Scale", &["Correct", "Not Supported"][..]),
        ("All", &["Correct"][..]),
    ] {
        for marker in markers {
            let name = format!("{quad} - {marker}");
            let (near, off_axis) = from_the_arrow(pixels, at(quad), at(&name));
            let points_here = off_axis < ON_AXIS && near < NEAR;
            let right = match *marker {
                "Correct" => points_here,
                _ => off_axis > ON_AXIS || near > FAR,
            };
            if !right {
                wrong.push(format!(
                    "{name}: the arrow comes within {near:.3} m, its axis within {off_axis:.3} m"
                ));
            }
        }
    }
    wrong
}

fn with_transforms(scene: &mut Scene, change: impl Fn(UvTransform) -> UvTransform) {
    for m in &mut scene.materials {
        if let Some(slot) = &mut m.base_color_texture {
            slot.transform = change(slot.transform);
        }
    }
}

#[test]
fn texture_transform_test_renders_as_its_reference_says_forward_and_deferred() {
    let gpu = gpu();
    let scene = model_scene();
    let forward = shipped_graph("minimal.graph.ron");
    for (graph, text) in [("forward", &forward), ("deferred", &minimal_deferred(""))] {
        let pixels = frame(&gpu, text, &scene);
        if let Some(dir) = std::env::var_os("KILN_SAVE_FRAMES") {
            let path = std::path::Path::new(&dir).join(format!("texture_transform_{graph}.png"));
            image::save_buffer(&path, &pixels, SIZE, SIZE, image::ExtendedColorType::Rgba8)
                .unwrap();
        }
        let wrong = judge(&scene, &pixels);
        assert!(wrong.is_empty(), "{graph}: {wrong:#?}");
    }

    // Without the transforms: every quad is wrong.
    let mut untransformed = model_scene();
    with_transforms(&mut untransformed, |_| UvTransform::IDENTITY);
    let wrong = judge(&untransformed, &frame(&gpu, &forward, &untransformed));
    for quad in [
        "Offset U",
        "Offset V",
        "Offset UV",
        "Rotation",
        "Scale",
        "All",
    ] {
        assert!(
            wrong.iter().any(|w| w.starts_with(quad)),
            "{quad} must be judged wrong without its transform: {wrong:#?}"
        );
    }
    // The rotation reversed: the arrow points away from the correct marker.
    let mut reversed = model_scene();
    with_transforms(&mut reversed, |t| UvTransform {
        rotation: -t.rotation,
        ..t
    });
    let wrong = judge(&reversed, &frame(&gpu, &forward, &reversed));
    assert!(
        wrong.iter().any(|w| w.starts_with("Rotation - Correct")),
        "{wrong:#?}"
    );
    assert!(
        wrong.iter().all(|w| !w.starts_with("Offset")),
        "offsets do not rotate: {wrong:#?}"
    );
}
