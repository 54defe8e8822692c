//! The posing reference against hand-worked values: a column of two quads whose upper joint
//! turns 90 degrees (with a morph target, u8 joints and normalized u8 weights), SimpleSkin
//! with its joint a quarter turn round, and SimpleMorph's weights at and between keyframes.
//! The importer's conservative posed box must hold the reference's vertices.

#[path = "../../kiln-scene/tests/support/bend_model.rs"]
mod bend_model;

use glam::DVec3;
use kiln_reference::skinning::pose_node;
use std::path::PathBuf;

fn shared(model: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../../shared/assets/gltf")
        .join(model)
}

fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("kiln-reference-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn assert_near(got: DVec3, want: [f64; 3], what: &str) {
    assert!(
        (got - DVec3::from(want)).length() < 1e-6,
        "{what}: got {got}, want {want:?}"
    );
}

#[test]
fn the_column_bends_at_its_upper_joint_after_the_morph() {
    let path = bend_model::write(&scratch("bend"));
    for (time, want) in [
        (1.0, bend_model::BENT),
        (3.0, bend_model::BENT),
        (0.5, bend_model::STRAIGHT),
    ] {
        let [p] = &pose_node(&path, 0, time).unwrap()[..] else {
            panic!("one primitive");
        };
        assert_eq!(p.positions.len(), 6);
        for (i, w) in want.iter().enumerate() {
            assert_near(p.positions[i], *w, &format!("t = {time}, vertex {i}"));
        }
    }
}

/// SimpleSkin at 1 s: the upper joint (node 2, 1 m up) is turned 90 degrees about +z
/// (quaternion (0, 0, 0.707, 0.707), normalized). Vertex 8 (-0.5, 2, 0) follows it alone:
/// (0, 1, 0) + Rz90 (-0.5, 1, 0) = (-1, 0.5, 0). Vertex 4 (-0.5, 1, 0) is half and half:
/// (-0.5, 1, 0) and (0, 1, 0) + Rz90 (-0.5, 0, 0) = (0, 0.5, 0), so (-0.25, 0.75, 0). The
/// root vertices 0 and 1 stay.
#[test]
fn simple_skin_at_one_second() {
    let [p] = &pose_node(&shared("SimpleSkin/glTF/SimpleSkin.gltf"), 0, 1.0).unwrap()[..] else {
        panic!("one primitive");
    };
    assert_near(p.positions[8], [-1.0, 0.5, 0.0], "vertex 8");
    assert_near(p.positions[4], [-0.25, 0.75, 0.0], "vertex 4");
    assert_near(p.positions[0], [-0.5, 0.0, 0.0], "vertex 0");
    // At 0 s the rotation is the identity: the bind pose.
    let [p] = &pose_node(&shared("SimpleSkin/glTF/SimpleSkin.gltf"), 0, 0.0).unwrap()[..] else {
        panic!("one primitive");
    };
    assert_near(p.positions[8], [-0.5, 2.0, 0.0], "vertex 8 at rest");
}

/// SimpleMorph: the triangle's apex (0.5, 0.5, 0) moves by (-1, 1, 0) with target 0 and
/// (1, 1, 0) with target 1. The weights are (0, 0), (0, 1), (1, 1), (1, 0), (0, 0) at 0..4 s.
#[test]
fn simple_morph_weights_at_and_between_keyframes() {
    let path = shared("SimpleMorph/glTF/SimpleMorph.gltf");
    for (time, apex) in [
        (0.0, [0.5, 0.5, 0.0]),
        (1.0, [1.5, 1.5, 0.0]),
        (2.0, [0.5, 2.5, 0.0]),
        // Weights (0.5, 1): 0.5 - 0.5 + 1, 0.5 + 0.5 + 1.
        (1.5, [1.0, 2.0, 0.0]),
        (3.0, [-0.5, 1.5, 0.0]),
    ] {
        let [p] = &pose_node(&path, 0, time).unwrap()[..] else {
            panic!("one primitive");
        };
        assert_near(p.positions[2], apex, &format!("apex at {time} s"));
        assert_near(p.positions[0], [0.0, 0.0, 0.0], "base");
    }
}

/// The importer's posed box (a cheap conservative bound used for culling and shadow
/// fitting) holds every vertex the reference poses, at times across the clips.
#[test]
fn the_importers_posed_bounds_hold_the_reference_vertices() {
    let bend = bend_model::write(&scratch("bounds"));
    for path in [
        shared("SimpleSkin/glTF/SimpleSkin.gltf"),
        shared("SimpleMorph/glTF/SimpleMorph.gltf"),
        bend,
    ] {
        let mut scene = kiln_scene::load(&path).unwrap();
        for step in 0..12 {
            let time = step as f32 * 0.5;
            scene.apply_animation(time).unwrap();
            let entity = (0..scene.entities.len())
                .find(|&e| scene.is_deformed(e))
                .expect("a deformed entity");
            let b = scene
                .posed_mesh_bounds(entity)
                .unwrap()
                .transformed(&scene.entities[entity].world);
            let node = 0;
            for p in &pose_node(&path, node, time as f64).unwrap()[0].positions {
                let inside = (0..3)
                    .all(|k| p[k] >= b.min[k] as f64 - 1e-5 && p[k] <= b.max[k] as f64 + 1e-5);
                assert!(inside, "{}: {p} outside {b:?} at {time} s", path.display());
            }
        }
    }
}
