//! Cascaded shadows on lavapipe against exact ray casts to the sun (kiln-reference): the
//! fraction of pixels called lit where the sun is blocked, or shadowed where it is not,
//! outside the penumbra band where a filtered map blurs the edge. Target: at most 1%.
//!
//! The GPU's call comes from the shipped forward pass itself: each scene is rendered twice
//! with the sky's light turned off (`Sky(intensity: 0.0)`), once with the sun's shadows and
//! once without, so the ratio of the two HDR frames is the shadow term the pass applied.

mod support;

use kiln_reference::shadows::metrics::{Misclassified, misclassified};
use kiln_reference::shadows::{BandSettings, Visibility, sun_visibility};
use kiln_render::FrameView;
use kiln_render::readback::{f16_to_f32, read_texture};
use kiln_render::scene_gpu::GpuScene;
use support::{executor_reading, gpu, scene_from_text, shipped_graph};

const SIZE: (u32, u32) = (320, 180);

/// The PCF filter spreads an edge over a shadow texel or two: 1 to 3 cm in the cascades
/// here, about 0.6 degrees seen from an occluder a few metres away.
const BAND: BandSettings = BandSettings {
    cone_half_angle: 0.01,
    samples: 16,
};

/// Where the sun's share of a pixel is at least half of what it would be unshadowed.
fn lit_mask(text: &str, name: &str) -> Vec<bool> {
    let shadowed = hdr_luminance(&scene_from_text("shadows-reference", name, text));
    let open_text = text.replace("shadows: Shadows(", "no_shadows_for: Shadows(");
    let open = hdr_luminance(&scene_from_text(
        "shadows-reference",
        &format!("open_{name}"),
        &strip_shadows(&open_text),
    ));
    shadowed
        .iter()
        .zip(&open)
        .map(|(s, o)| *o > 0.0 && s / o > 0.5)
        .collect()
}

/// The sun entity's `shadows: Shadows(..)` field removed.
fn strip_shadows(text: &str) -> String {
    let start = text
        .find("no_shadows_for: Shadows(")
        .expect("a shadowed sun");
    let end = start + text[start..].find(')').unwrap() + 1;
    let mut out = text[..start].to_string();
    let rest = text[end..].trim_start_matches(',');
    out.push_str(rest);
    out
}

fn hdr_luminance(scene: &kiln_scene::scene::Scene) -> Vec<f32> {
    let gpu = gpu();
    let gpu_scene = GpuScene::new(&gpu, scene);
    let mut exec = executor_reading(
        &gpu,
        &shipped_graph("minimal.graph.ron"),
        Some((scene, &gpu_scene)),
        SIZE,
        &["hdr"],
    );
    let view = FrameView::of_scene(&gpu_scene, SIZE.0, SIZE.1);
    exec.render(&gpu, Some(&gpu_scene), &view).unwrap();
    read_texture(&gpu, exec.texture("hdr").unwrap())
        .unwrap()
        .bytes
        .chunks_exact(8)
        .map(|t| {
            let c = |i: usize| f16_to_f32(u16::from_le_bytes([t[i], t[i + 1]]));
            0.2126 * c(0) + 0.7152 * c(2) + 0.0722 * c(4)
        })
        .collect()
}

fn all_pixels() -> Vec<(u32, u32)> {
    (0..SIZE.1)
        .flat_map(|y| (0..SIZE.0).map(move |x| (x, y)))
        .collect()
}

struct Measured {
    misclassified: Misclassified,
    shadowed_pixels: usize,
    gpu_shadowed_pixels: usize,
}

fn measure(name: &str, text: &str) -> Measured {
    let lit = lit_mask(text, name);
    let scene = scene_from_text("shadows-reference", name, text);
    let truth = sun_visibility(&scene, SIZE.0, SIZE.1, &all_pixels(), &BAND);
    Measured {
        misclassified: misclassified(&truth, &lit),
        gpu_shadowed_pixels: truth
            .iter()
            .zip(&lit)
            .filter(|(t, l)| t.is_some() && !**l)
            .count(),
        shadowed_pixels: truth
            .iter()
            .filter(|v| **v == Some(Visibility::Shadowed))
            .count(),
    }
}

/// A grey ground with `entities` under a shadowed sun shining from `to_sun`, seen from
/// `eye` towards `target`; the sky gives no light.
fn scene_text(entities: &str, to_sun: [f32; 3], eye: [f32; 3], target: [f32; 3]) -> String {
    format!(
        r#"Scene(
    materials: {{"grey": Material(base_color: (0.6, 0.6, 0.6, 1.0), roughness: 0.9)}},
    entities: [
        Entity(name: "ground", mesh: Plane(size: (200.0, 200.0), subdivisions: 8), material: "grey"),
        {entities}
        Entity(name: "sun", translation: ({:?}, {:?}, {:?}), look_at: (0.0, 0.0, 0.0),
               light: Directional(illuminance: 100000.0, shadows: Shadows(cascades: 4, max_distance: 60.0))),
        Entity(name: "camera", translation: ({:?}, {:?}, {:?}), look_at: ({:?}, {:?}, {:?}),
               camera: Perspective(fov_y_degrees: 50.0, near: 0.1)),
    ],
    environment: Sky(intensity: 0.0),
)"#,
        to_sun[0], to_sun[1], to_sun[2], eye[0], eye[1], eye[2], target[0], target[1], target[2]
    )
}

/// The sun `elevation` degrees above the horizon, from the south-east.
fn sun_at(elevation: f32) -> [f32; 3] {
    let e = elevation.to_radians();
    [e.cos() * 0.7, e.sin(), e.cos() * 0.7]
}

const BOX: &str =
    r#"Entity(name: "box", translation: (0.0, 0.5, 0.0), mesh: Cube(), material: "grey"),"#;

fn cases() -> Vec<(&'static str, String)> {
    // A row of pillars down a long street, so their shadows cross every cascade split.
    let pillars: String = (0..10)
        .map(|i| {
            format!(
                "Entity(name: \"pillar_{i}\", translation: ({:?}, 1.5, {:?}), mesh: Cube(size: (1.0, 3.0, 1.0)), material: \"grey\"),\n",
                -1.5,
                -(i as f32) * 6.0
            )
        })
        .collect();
    vec![
        // A bare plane with the sun 4 degrees up: acne would shadow the open plane.
        (
            "acne",
            scene_text("", sun_at(4.0), [0.0, 2.0, 6.0], [0.0, 0.0, -6.0]),
        ),
        // A box on the plane with the sun at 45 degrees, seen close: peter-panning would
        // lift the shadow off the box's foot.
        (
            "contact",
            scene_text(BOX, sun_at(45.0), [-3.0, 2.0, 1.5], [-0.6, 0.1, -0.6]),
        ),
        // The sun 2 degrees above the horizon: shadows 28 times their caster's height.
        (
            "horizon",
            scene_text(BOX, sun_at(2.0), [-1.5, 6.0, -18.5], [-10.0, 0.0, -10.0]),
        ),
        (
            "cascade seams",
            scene_text(&pillars, sun_at(30.0), [6.0, 6.0, 4.0], [-4.0, 0.0, -25.0]),
        ),
    ]
}

#[test]
fn cascaded_shadows_misclassify_at_most_1_percent_outside_the_band() {
    for (name, text) in cases() {
        let m = measure(&format!("{}.scene.ron", name.replace(' ', "_")), &text);
        println!(
            "{name}: {} of {} pixels misclassified ({:.3}%), {} truly shadowed, {} shadowed on the GPU",
            m.misclassified.wrong,
            m.misclassified.compared,
            100.0 * m.misclassified.fraction(),
            m.shadowed_pixels,
            m.gpu_shadowed_pixels
        );
        assert!(m.misclassified.compared > 10_000, "{name}: too few pixels");
        assert!(
            m.misclassified.fraction() <= 0.01,
            "{name}: {:.3}% misclassified",
            100.0 * m.misclassified.fraction()
        );
        if name != "acne" {
            assert!(m.shadowed_pixels > 500, "{name}: no shadow to test");
        }
    }
}

#[test]
fn the_1_percent_bound_catches_a_shadow_map_of_another_sun() {
    // The known-bad input: the frame of a sun 10 degrees higher, judged against the rays
    // of the scene's own sun, must fail the bound.
    let text = scene_text(BOX, sun_at(35.0), [-3.0, 2.0, 1.5], [-0.6, 0.1, -0.6]);
    let wrong_sun = scene_text(BOX, sun_at(45.0), [-3.0, 2.0, 1.5], [-0.6, 0.1, -0.6]);
    let lit = lit_mask(&wrong_sun, "wrong_sun.scene.ron");
    let scene = scene_from_text("shadows-reference", "right_sun.scene.ron", &text);
    let truth = sun_visibility(&scene, SIZE.0, SIZE.1, &all_pixels(), &BAND);
    let m = misclassified(&truth, &lit);
    println!("another sun: {:.3}% misclassified", 100.0 * m.fraction());
    assert!(m.fraction() > 0.01);
}
