//! The material extensions on the GPU, forward (minimal) and deferred: a plane seen from
//! above under the sun, its HDR target read back.
//!
//! - Unlit: the plane's HDR value is its base color, whatever the light (emission and
//!   unlit color are display-referred: exposure does not scale them).
//! - Emissive strength: raising the strength from 1 to 4 adds three times the emissive
//!   color to the lit frame and changes nothing else.
//! - Transmission (KHR_materials_transmission, KHR_materials_volume): a glass plane over a
//!   lit one. Through fully transmissive glass the frame is the glass's own specular
//!   reflection plus the plane behind, times the mean of what the glass keeps of it (its
//!   base color and its volume's Beer-Lambert attenuation through its thickness); half
//!   transmissive glass adds half its diffuse light and half the plane behind. The glass's
//!   reflection and diffuse light come from frames with the glass made opaque. In the
//!   deferred graph the glass is drawn by the same transparent pass over the lit G-buffer.
//! - Deferred shading keeps the index of refraction and the specular strength within the
//!   G-buffer's rounding of the forward frame, and differs from the plain dielectric.
//!
//! The lit plane fails the unlit check, a frame at strength 2 fails the strength check, and
//! the attenuated glass fails against the attenuation of another distance: the checks can
//! fail.

mod support;

use glam::Vec3;
use kiln_render::readback::{f16_to_f32, read_texture};
use kiln_render::scene_gpu::GpuScene;
use kiln_render::{FrameView, Gpu};
use kiln_scene::{Scene, Transmission};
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

/// A lit plane (the base color of the other tests) and, 1 m above it, filling the view, a
/// white glass plane, as rough as the lit one, made transmissive by the caller; without
/// `glass`, the lit plane alone.
fn glass_scene(glass: bool, glass_base: f32) -> Scene {
    let glass = if glass {
        r#"Entity(name: "glass", mesh: Plane(size: (4.0, 4.0)), material: "glass",
            translation: (0.0, 1.0, 0.0)),"#
            .to_string()
    } else {
        String::new()
    };
    let text = format!(
        r#"Scene(
    materials: {{
        "plane": Material(base_color: ({}, {}, {}, 1.0), roughness: 0.7),
        "glass": Material(base_color: ({glass_base}, {glass_base}, {glass_base}, 1.0), roughness: 0.4),
    }},
    entities: [
        Entity(name: "plane", mesh: Plane(size: (4.0, 4.0)), material: "plane"),
        {glass}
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
    scene_from_text("material-extensions", "glass.scene.ron", &text)
}

/// The glass scene with the glass's transmission set.
fn with_glass(glass_base: f32, transmission: Transmission) -> Scene {
    let mut scene = glass_scene(true, glass_base);
    let glass = scene
        .materials
        .iter_mut()
        .find(|m| m.name == "glass")
        .unwrap();
    glass.transmission = transmission;
    scene
}

/// Pixels farther from `want` than the half-float rounding of the values summed, `scale`.
fn off_by_more_than_rounding(
    pixels: &[Vec3],
    want: impl Fn(usize) -> Vec3,
    scale: impl Fn(usize) -> Vec3,
) -> usize {
    pixels
        .iter()
        .enumerate()
        .filter(|(i, p)| {
            let slack = scale(*i).abs() * (4.0 / 2048.0) + Vec3::splat(1e-5);
            ((**p - want(*i)).abs() - slack).max_element() > 0.0
        })
        .count()
}

#[test]
fn transmission_shows_the_background_through_the_glass() {
    let gpu = gpu();
    // Deferred too: the glass goes through the transparent pass after deferred lighting.
    for (name, graph) in graphs() {
        transmission_in(&gpu, name, &graph);
    }
}

fn transmission_in(gpu: &Gpu, name: &str, graph: &str) {
    // What is behind: the lit plane alone. The glass's own reflection: the glass opaque and
    // black (a dielectric's specular light does not depend on its base color). Its diffuse
    // and specular light: the glass opaque and white.
    let behind = hdr(gpu, graph, &glass_scene(false, 1.0));
    let reflection = hdr(gpu, graph, &glass_scene(true, 0.0));
    let white = hdr(gpu, graph, &glass_scene(true, 1.0));
    let full = Transmission {
        factor: 1.0,
        ..Transmission::default()
    };
    let clear = hdr(gpu, graph, &with_glass(1.0, full));
    let scale = |i: usize| reflection[i] + behind[i];
    assert_eq!(
        off_by_more_than_rounding(&clear, |i| reflection[i] + behind[i], scale),
        0,
        "{name}: clear glass: its reflection plus everything behind"
    );
    // Half transmissive: half the diffuse light, half what is behind.
    let half = hdr(
        gpu,
        graph,
        &with_glass(
            1.0,
            Transmission {
                factor: 0.5,
                ..Transmission::default()
            },
        ),
    );
    let half_want = |i: usize| reflection[i] + (white[i] - reflection[i]) * 0.5 + behind[i] * 0.5;
    assert_eq!(
        off_by_more_than_rounding(&half, half_want, |i| white[i] + behind[i]),
        0,
        "{name}: half transmissive glass"
    );
    // A volume: 1 m thick, keeping (0.25, 0.5, 1) of the light over 2 m. Beer-Lambert:
    // exp(-sigma x) with sigma = -ln(color) / distance.
    let volume = |distance: f32| Transmission {
        thickness_factor: 1.0,
        attenuation_distance: distance,
        attenuation_color: Vec3::new(0.25, 0.5, 1.0),
        ..full
    };
    let kept = |t: &Transmission| {
        let sigma = -t.attenuation_color.map(f32::ln) / t.attenuation_distance;
        (-sigma * t.thickness_factor).exp().element_sum() / 3.0
    };
    let tinted = hdr(gpu, graph, &with_glass(1.0, volume(2.0)));
    let through = kept(&volume(2.0));
    assert!((through - (0.5 + 0.5f32.sqrt() + 1.0) / 3.0).abs() < 1e-6);
    assert_eq!(
        off_by_more_than_rounding(&tinted, |i| reflection[i] + behind[i] * through, scale),
        0,
        "{name}: glass with a volume keeps {through} of what is behind"
    );
    // Known bad: the attenuation over 1 m instead of 2.
    let wrong = kept(&volume(1.0));
    assert_eq!(
        off_by_more_than_rounding(&tinted, |i| reflection[i] + behind[i] * wrong, scale),
        tinted.len(),
        "{name}: the attenuation of another distance fails everywhere"
    );
}

/// The lit plane made black (all its light specular) with the given index of refraction
/// and specular strength.
fn black_dielectric(ior: f32, specular: f32) -> Scene {
    let mut scene = plane_scene(false);
    let m = &mut scene.materials[0];
    m.base_color_factor = glam::Vec4::new(0.0, 0.0, 0.0, 1.0);
    m.specular.ior = ior;
    m.specular.factor = specular;
    scene
}

/// Pixels whose value differs from `want`'s by more than `relative` of it.
fn relatively_off(pixels: &[Vec3], want: &[Vec3], relative: f32) -> usize {
    pixels
        .iter()
        .zip(want)
        .filter(|(p, w)| {
            ((**p - **w).abs() - w.abs() * relative - Vec3::splat(1e-6)).max_element() > 0.0
        })
        .count()
}

#[test]
fn deferred_keeps_the_index_of_refraction_and_the_specular_strength() {
    // The G-buffer stores the square root of F0 and the strength in 8 bits each, and the
    // roughness too: 0.7 is rounded by up to 1/510, which moves this lobe by under 1%, and
    // these F0 by under 0.7% (a rounding of 1/510 moves F0 by 2 / (510 sqrt(F0)) of itself
    // at most: 2% at F0 = 0.04, which 51/255 stores exactly).
    const ROUNDING: f32 = 0.03;
    let gpu = gpu();
    let [(_, forward), (_, deferred)] = graphs();
    let forward_plain = hdr(&gpu, &forward, &black_dielectric(1.5, 1.0));
    for (ior, specular) in [(1.5, 1.0), (2.0, 0.5), (1.33, 1.0), (0.0, 0.3)] {
        let scene = black_dielectric(ior, specular);
        let want = hdr(&gpu, &forward, &scene);
        let got = hdr(&gpu, &deferred, &scene);
        assert_eq!(
            relatively_off(&got, &want, ROUNDING),
            0,
            "ior {ior}, specular {specular}: deferred as forward"
        );
        if (ior, specular) != (1.5, 1.0) {
            assert_eq!(
                relatively_off(&got, &forward_plain, ROUNDING),
                got.len(),
                "ior {ior}, specular {specular}: not the plain dielectric anywhere"
            );
        }
    }
}
