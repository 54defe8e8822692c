//! KHR_materials_unlit and KHR_materials_emissive_strength on the GPU, forward (minimal)
//! and deferred: a plane seen from above under the sun, its HDR target read back.
//!
//! - Unlit: the plane's HDR value is its base color, whatever the light (emission and
//!   unlit color are display-referred: exposure does not scale them).
//! - Emissive strength: raising the strength from 1 to 4 adds three times the emissive
//!   color to the lit frame and changes nothing else.
//!
//! The lit plane fails the unlit check, and a frame at strength 2 fails the strength check:
//! the checks can fail.

mod support;

use glam::Vec3;
use kiln_render::readback::{f16_to_f32, read_texture};
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{FrameView, Gpu};
use kiln_scene::Scene;
use support::{gpu, minimal_deferred, scene_from_text, shipped_graph};

const SIZE: u32 = 64;
const BASE: [f32; 3] = [0.2, 0.5, 0.8];
const EMISSIVE: [f32; 3] = [0.5, 0.25, 0.125];
/// f16 keeps 11 significant bits: a relative error of 2^-11 per value, with a little room
/// for the sums of two.
const F16_RELATIVE: f32 = 2.0 / 2048.0;

fn plane_scene(emissive: bool) -> Scene {
    let emissive = if emissive {
        format!(
            ", emissive: ({}, {}, {})",
            EMISSIVE[0], EMISSIVE[1], EMISSIVE[2]
        )
    } else {
        String::new()
    };
    let text = format!(
        r#"Scene(
    materials: {{
        "plane": Material(base_color: ({}, {}, {}, 1.0), roughness: 0.7{emissive}),
    }},
    entities: [
        Entity(name: "plane", mesh: Plane(size: (4.0, 4.0)), material: "plane"),
        Entity(
            name: "sun",
            translation: (2.0, 10.0, 3.0),
            look_at: (0.0, 0.0, 0.0),
            light: Directional(illuminance: 100000.0),
        ),
        Entity(
            name: "camera",
            translation: (0.0, 5.0, 0.0),
            rotation: Euler(pitch: -90.0),
            camera: Perspective(fov_y_degrees: 20.0, near: 0.1),
        ),
    ],
)"#,
        BASE[0], BASE[1], BASE[2]
    );
    scene_from_text("material-extensions", "m.scene.ron", &text)
}

/// The HDR target's RGB at every pixel.
fn hdr(gpu: &Gpu, graph: &str, scene: &Scene) -> Vec<Vec3> {
    let gpu_scene = GpuScene::new(gpu, scene);
    let mut exec = support::executor_in_graphs(
        gpu,
        graph,
        Some((scene, &gpu_scene)),
        (SIZE, SIZE),
        &["hdr"],
    );
    let view = FrameView::of_scene(&gpu_scene, SIZE, SIZE);
    exec.render(gpu, Some(&gpu_scene), &view)
        .unwrap_or_else(|e| panic!("{e}"));
    let image = read_texture(gpu, exec.texture("hdr").unwrap()).unwrap();
    image
        .bytes
        .chunks_exact(8)
        .map(|p| {
            let c = |i: usize| f16_to_f32(u16::from_le_bytes([p[2 * i], p[2 * i + 1]]));
            Vec3::new(c(0), c(1), c(2))
        })
        .collect()
}

/// Pixels whose value is not `want` to within f16 precision.
fn off(pixels: &[Vec3], want: impl Fn(usize) -> Vec3) -> usize {
    pixels
        .iter()
        .enumerate()
        .filter(|(i, p)| {
            let w = want(*i);
            ((**p - w).abs() - w.abs() * F16_RELATIVE - Vec3::splat(1e-6)).max_element() > 0.0
        })
        .count()
}

fn graphs() -> [(&'static str, String); 2] {
    [
        ("forward", shipped_graph("minimal.graph.ron")),
        ("deferred", minimal_deferred("")),
    ]
}

#[test]
fn unlit_surfaces_show_their_base_color() {
    let gpu = gpu();
    let mut scene = plane_scene(true);
    assert!(!scene.materials[0].unlit);
    let lit_scene = plane_scene(false);
    scene.materials[0].unlit = true;
    let base = Vec3::from(BASE);
    for (name, graph) in graphs() {
        // The plane fills the frame: 4 m wide at 5 m under a 20 degree field of view.
        let unlit = hdr(&gpu, &graph, &scene);
        assert_eq!(off(&unlit, |_| base), 0, "{name}: unlit is the base color");
        let lit = hdr(&gpu, &graph, &lit_scene);
        assert_eq!(
            off(&lit, |_| base),
            lit.len(),
            "{name}: the lit plane is not its base color anywhere"
        );
    }
}

#[test]
fn emissive_strength_multiplies_the_emission() {
    let gpu = gpu();
    let emission = Vec3::from(EMISSIVE);
    let mut strong = plane_scene(true);
    strong.materials[0].emissive_strength = 4.0;
    let mut weaker = plane_scene(true);
    weaker.materials[0].emissive_strength = 2.0;
    let plain = plane_scene(true);
    assert_eq!(plain.materials[0].emissive_strength, 1.0);
    for (name, graph) in graphs() {
        let one = hdr(&gpu, &graph, &plain);
        let four = hdr(&gpu, &graph, &strong);
        assert_eq!(
            off(&four, |i| one[i] + 3.0 * emission),
            0,
            "{name}: strength 4 adds three times the emission"
        );
        let two = hdr(&gpu, &graph, &weaker);
        assert_eq!(
            off(&two, |i| one[i] + 3.0 * emission),
            two.len(),
            "{name}: strength 2 does not"
        );
    }
}
