//! Node animation: sampling against hand-computed values (step, linear, cubic spline with
//! the glTF tangent scaling, clamping outside the keyframes, quaternion normalization and
//! the shorter arc), applying a clip to a scene's hierarchy, and the import of BoxAnimated
//! and of bad animation data.

mod support;

use glam::{Mat4, Quat, Vec3, Vec4};
use kiln_scene::animation::{Channel, Clip, Interpolation, Property, Sampler, sample};
use kiln_scene::scene::{Entity, Scene};
use kiln_scene::transform::Transform;
use kiln_scene::{SceneErrorKind, load};
use serde_json::json;
use std::f32::consts::{FRAC_1_SQRT_2, FRAC_PI_2, FRAC_PI_4, FRAC_PI_8};
use support::{scratch, triangle_gltf, write_gltf};

fn x(v: f32) -> Vec4 {
    Vec4::new(v, 0.0, 0.0, 0.0)
}

fn sampler(interpolation: Interpolation, times: &[f32], values: &[Vec4]) -> Sampler {
    Sampler {
        interpolation,
        times: times.to_vec(),
        values: values.to_vec(),
    }
}

fn close(a: f32, b: f32, tolerance: f32) -> bool {
    (a - b).abs() <= tolerance
}

#[test]
fn step_holds_each_keyframe_until_the_next() {
    let s = sampler(
        Interpolation::Step,
        &[0.0, 1.0, 2.0],
        &[x(0.0), x(10.0), x(20.0)],
    );
    for (t, want) in [
        (0.5, 0.0),
        (0.999, 0.0),
        (1.0, 10.0),
        (1.999, 10.0),
        (2.0, 20.0),
    ] {
        assert_eq!(s.sample(t, false).x, want, "t = {t}");
    }
}

#[test]
fn linear_interpolates_and_clamps_outside_the_keyframes() {
    let s = sampler(
        Interpolation::Linear,
        &[1.0, 3.0, 4.0],
        &[x(2.0), x(6.0), x(5.0)],
    );
    for (t, want) in [
        (-5.0, 2.0),
        (0.0, 2.0),
        (1.0, 2.0),
        (1.5, 3.0),
        (2.0, 4.0),
        (3.5, 5.5),
        (4.0, 5.0),
        (100.0, 5.0),
    ] {
        assert!(close(s.sample(t, false).x, want, 1e-6), "t = {t}");
    }
}

/// Keyframes at 1 s and 3 s (delta 2): values 1 and 3, out-tangent 2 at the first, in-tangent
/// -4 at the second. At t = 1.5, s = 0.25: the Hermite weights are 0.84375, 0.140625,
/// 0.15625 and -0.046875, so p = 0.84375 * 1 + 2 * 0.140625 * 2 + 0.15625 * 3
/// + 2 * (-0.046875) * (-4) = 2.25. Without the delta on the tangents it would be 1.78125.
#[test]
fn cubic_spline_scales_tangents_by_the_keyframe_delta() {
    // In-tangent of the first keyframe and out-tangent of the last are never used.
    let values = [x(100.0), x(1.0), x(2.0), x(-4.0), x(3.0), x(-100.0)];
    let s = sampler(Interpolation::CubicSpline, &[1.0, 3.0], &values);
    assert!(
        close(s.sample(1.5, false).x, 2.25, 1e-6),
        "{}",
        s.sample(1.5, false)
    );
    // The ends are the keyframe values, and outside the keyframes the values are held.
    assert_eq!(s.sample(1.0, false).x, 1.0);
    assert_eq!(s.sample(3.0, false).x, 3.0);
    assert_eq!(s.sample(0.0, false).x, 1.0);
    assert_eq!(s.sample(9.0, false).x, 3.0);
    // The slope in value per second leaving the first keyframe is its out-tangent, and
    // arriving at the second, its in-tangent.
    let h = 1e-3;
    let leaving = (s.sample(1.0 + h, false).x - s.sample(1.0, false).x) / h;
    let arriving = (s.sample(3.0, false).x - s.sample(3.0 - h, false).x) / h;
    assert!(close(leaving, 2.0, 1e-2), "{leaving}");
    assert!(close(arriving, -4.0, 1e-2), "{arriving}");
}

/// 45 degrees about z: (0, 0, sin 22.5°, cos 22.5°).
fn z_45() -> Vec4 {
    Vec4::new(0.0, 0.0, FRAC_PI_8.sin(), FRAC_PI_8.cos())
}

#[test]
fn rotations_come_out_normalized() {
    // A keyframe of length 2 is the identity rotation.
    let s = sampler(
        Interpolation::Step,
        &[0.0, 1.0],
        &[Vec4::new(0.0, 0.0, 0.0, 2.0), Vec4::new(0.0, 0.0, 3.0, 0.0)],
    );
    assert_eq!(s.sample(0.5, true), Vec4::W);
    assert_eq!(s.sample(1.5, true), Vec4::Z);
    // Cubic spline between the identity and 90 degrees about z with zero tangents: halfway,
    // the weights are 1/2 and 1/2, so the raw value is (0, 0, 0.35355, 0.85355), of length
    // 0.92388; normalized it is 45 degrees about z.
    let quarter = Vec4::new(0.0, 0.0, FRAC_1_SQRT_2, FRAC_1_SQRT_2);
    let s = sampler(
        Interpolation::CubicSpline,
        &[0.0, 2.0],
        &[
            Vec4::ZERO,
            Vec4::W,
            Vec4::ZERO,
            Vec4::ZERO,
            quarter,
            Vec4::ZERO,
        ],
    );
    let q = s.sample(1.0, true);
    assert!((q - z_45()).length() < 1e-6, "{q}");
    assert!(
        !s.sample(1.0, false).length().eq(&1.0),
        "the raw value is not unit"
    );
}

#[test]
fn linear_rotation_takes_the_shorter_arc() {
    // The second keyframe is 90 degrees about z, written as its negation: the same
    // rotation. The shorter arc turns x by 45 degrees at the midpoint and 22.5 at a
    // quarter; the longer one would turn it by -135 at the midpoint.
    let minus_quarter = Vec4::new(0.0, 0.0, -FRAC_1_SQRT_2, -FRAC_1_SQRT_2);
    let s = sampler(
        Interpolation::Linear,
        &[0.0, 1.0],
        &[Vec4::W, minus_quarter],
    );
    for (t, angle) in [(0.25, FRAC_PI_8), (0.5, FRAC_PI_4), (1.0, FRAC_PI_2)] {
        let q = Quat::from_vec4(s.sample(t, true));
        assert!(close(q.length(), 1.0, 1e-6));
        let turned = q * Vec3::X;
        let want = Vec3::new(angle.cos(), angle.sin(), 0.0);
        assert!(
            (turned - want).length() < 1e-5,
            "t = {t}: {turned}, want {want}"
        );
    }
}

/// A parent and a child one metre above it; the clip moves the parent along x and leaves its
/// scale of 2 alone.
fn two_level_scene() -> Scene {
    let mut scene = Scene::new(std::path::Path::new("test"));
    let rest = Transform {
        scale: Vec3::splat(2.0),
        ..Transform::default()
    };
    let parent = scene.add_entity(Entity::new("parent", rest.matrix()), None);
    scene.add_entity(
        Entity::new("child", Mat4::from_translation(Vec3::Y)),
        Some(parent),
    );
    scene.animations.push(Clip {
        name: "slide".to_string(),
        samplers: vec![sampler(
            Interpolation::Linear,
            &[0.0, 2.0],
            &[Vec4::ZERO, Vec4::new(4.0, 0.0, 0.0, 0.0)],
        )],
        channels: vec![Channel {
            entity: parent,
            property: Property::Translation,
            sampler: 0,
        }],
        rest: vec![(parent, rest)],
    });
    scene.update_world_transforms().unwrap();
    scene
}

#[test]
fn sampling_keeps_the_rest_of_the_transform_and_applying_moves_the_hierarchy() {
    let mut scene = two_level_scene();
    let poses = sample(&scene.animations[0], 1.0);
    assert_eq!(poses.len(), 1);
    assert_eq!(poses[0].0, 0);
    assert_eq!(poses[0].1.translation, Vec3::new(2.0, 0.0, 0.0));
    assert_eq!(poses[0].1.scale, Vec3::splat(2.0), "scale is not animated");
    assert_eq!(scene.animations[0].duration(), 2.0);

    scene.apply_animation(1.0).unwrap();
    let child = scene.entity_named("child").unwrap().world.w_axis.truncate();
    // The parent at x = 2, scaled by 2: the child sits 2 m above it.
    assert_eq!(child, Vec3::new(2.0, 2.0, 0.0));
    scene.apply_animation(50.0).unwrap();
    let child = scene.entity_named("child").unwrap().world.w_axis.truncate();
    assert_eq!(child, Vec3::new(4.0, 2.0, 0.0), "held at the last keyframe");
}

#[test]
fn box_animated_imports_its_two_channels() {
    let s = load(&support::model("BoxAnimated/glTF-Binary/BoxAnimated.glb")).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let [clip] = &s.animations[..] else {
        panic!("one clip: {:?}", s.animations);
    };
    assert_eq!(clip.channels.len(), 2);
    let channel = |p: Property| *clip.channels.iter().find(|c| c.property == p).unwrap();
    let (rotation, translation) = (channel(Property::Rotation), channel(Property::Translation));
    // Node 2 (the inner box) turns, node 0 (the root) moves.
    assert!(s.entities[rotation.entity].mesh.is_some());
    assert_eq!(s.entities[translation.entity].parent, None);
    let rs = &clip.samplers[rotation.sampler];
    assert_eq!(rs.interpolation, Interpolation::Linear);
    assert_eq!(rs.times, [1.25, 2.5]);
    let ts = &clip.samplers[translation.sampler];
    assert_eq!(ts.times, [0.0, 1.25, 2.5, 3.708_33]);
    assert_eq!(clip.duration(), 3.708_33);

    let at = |t: f32| {
        let poses = sample(clip, t);
        let pose = |e: usize| poses.iter().find(|(i, _)| *i == e).unwrap().1;
        (pose(translation.entity), pose(rotation.entity))
    };
    // Up 2.52 m over the first 1.25 s, held, then down by 3.70833 s.
    assert!(close(at(0.625).0.translation.y, 1.26, 1e-6));
    assert!(close(at(2.0).0.translation.y, 2.52, 1e-6));
    // 3.0 s is (3.0 - 2.5) / 1.20833 = 0.41379 of the way down.
    assert!(close(
        at(3.0).0.translation.y,
        2.52 * (1.0 - 0.5 / 1.208_33),
        1e-5
    ));
    assert_eq!(at(-1.0).0.translation, Vec3::ZERO);
    assert_eq!(at(10.0).0.translation, Vec3::ZERO);
    // The rotation: the identity until 1.25 s, half a turn about x from 2.5 s; halfway a
    // quarter turn about x.
    assert!(at(1.0).1.rotation.angle_between(Quat::IDENTITY) < 1e-6);
    assert!(close(
        at(3.0).1.rotation.angle_between(Quat::IDENTITY),
        2.0 * FRAC_PI_2,
        1e-5
    ));
    // The keyframes are 180 degrees apart, so either way round is as short: y turns to z
    // or to -z, and x stays.
    let half = at(1.875).1.rotation;
    assert!(
        close(half.angle_between(Quat::IDENTITY), FRAC_PI_2, 1e-5),
        "{half}"
    );
    assert!(close((half * Vec3::Y).z.abs(), 1.0, 1e-5), "{half}");
    assert!(((half * Vec3::X) - Vec3::X).length() < 1e-5, "{half}");

    // Applied, the inner box's world position follows its root up.
    let mut s = s;
    s.apply_animation(1.25).unwrap();
    let boxed = s.entities[rotation.entity].world.w_axis.truncate();
    assert!(close(boxed.y, 2.52, 1e-5), "{boxed}");
}

/// The triangle with a translation animation on its node, its times and values in
/// `anim.bin` beside it.
fn animated(
    test: &str,
    times: &[f32],
    values: &[[f32; 3]],
    edit: impl Fn(&mut serde_json::Value),
) -> Result<Scene, kiln_scene::SceneError> {
    let dir = scratch(test);
    let mut bin = Vec::new();
    for t in times {
        bin.extend_from_slice(&t.to_le_bytes());
    }
    for v in values.iter().flatten() {
        bin.extend_from_slice(&v.to_le_bytes());
    }
    std::fs::write(dir.join("anim.bin"), &bin).unwrap();
    let mut g = triangle_gltf();
    let buffers = g["buffers"].as_array_mut().unwrap();
    buffers.push(json!({"uri": "anim.bin", "byteLength": bin.len()}));
    let views = g["bufferViews"].as_array_mut().unwrap();
    views.push(json!({"buffer": 1, "byteOffset": 0, "byteLength": 4 * times.len()}));
    views
        .push(json!({"buffer": 1, "byteOffset": 4 * times.len(), "byteLength": 12 * values.len()}));
    let accessors = g["accessors"].as_array_mut().unwrap();
    accessors.push(
        json!({"bufferView": 2, "componentType": 5126, "count": times.len(), "type": "SCALAR"}),
    );
    accessors.push(
        json!({"bufferView": 3, "componentType": 5126, "count": values.len(), "type": "VEC3"}),
    );
    g["animations"] = json!([{
        "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
        "samplers": [{"input": 2, "output": 3, "interpolation": "LINEAR"}],
    }]);
    edit(&mut g);
    load(&write_gltf(&dir, "anim.gltf", &g))
}

#[test]
fn bad_animation_data_is_refused_with_a_clear_error() {
    let good = animated(
        "anim-good",
        &[0.0, 1.0],
        &[[0.0; 3], [1.0, 0.0, 0.0]],
        |_| {},
    )
    .unwrap();
    assert_eq!(good.animations[0].samplers[0].times, [0.0, 1.0]);

    let e = animated(
        "anim-order",
        &[1.0, 0.5],
        &[[0.0; 3], [1.0, 0.0, 0.0]],
        |_| {},
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("keyframe times must increase"),
        "{e}"
    );
    assert!(e.to_string().contains("animation 0 channel 0"), "{e}");

    let e = animated(
        "anim-count",
        &[0.0, 1.0],
        &[[0.0; 3], [1.0, 0.0, 0.0]],
        |g| {
            g["animations"][0]["samplers"][0]["interpolation"] = json!("CUBICSPLINE");
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("want 3 per keyframe"), "{e}");

    let e = animated(
        "anim-inf",
        &[0.0, 1.0],
        &[[0.0; 3], [f32::INFINITY, 0.0, 0.0]],
        |_| {},
    )
    .unwrap_err();
    assert!(matches!(e.kind, SceneErrorKind::NonFinite(_)), "{e}");

    // Rotation values must be VEC4: a VEC3 accessor would trip the `gltf` reader.
    let e = animated(
        "anim-format",
        &[0.0, 1.0],
        &[[0.0; 3], [1.0, 0.0, 0.0]],
        |g| {
            g["animations"][0]["channels"][0]["target"]["path"] = json!("rotation");
        },
    )
    .unwrap_err();
    assert!(e.to_string().contains("which glTF does not allow"), "{e}");
}
