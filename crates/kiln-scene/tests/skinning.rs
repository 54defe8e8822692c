//! Skins and morph targets on import: SimpleSkin's joints and influences, SimpleMorph's
//! default and animated weights, the hand-made column model (u8 joints, normalized u8
//! weights, a morph target), the `Skinning` feature, and hostile files, each refused with a
//! clear error or skipped with a warning.

#[path = "support/bend_model.rs"]
mod bend_model;
mod support;

use glam::{Mat4, Vec3, Vec4};
use kiln_graph::SceneFeature;
use kiln_scene::animation::Property;
use kiln_scene::mesh::deform::SkinWeights;
use kiln_scene::{Scene, SceneError, load};
use std::path::PathBuf;
use support::{model, scratch};

#[test]
fn simple_skin_has_two_joints_and_normalized_influences() {
    let s = load(&model("SimpleSkin/glTF/SimpleSkin.gltf")).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let [skin] = &s.skins[..] else {
        panic!("one skin: {:?}", s.skins)
    };
    assert_eq!(skin.joints.len(), 2);
    assert_eq!(s.entities[0].skin, Some(0));
    assert_eq!(
        skin.inverse_bind[1],
        Mat4::from_translation(Vec3::new(0.0, -1.0, 0.0))
    );
    let p = &s.meshes[0].primitives[0];
    let w = p.skin.as_ref().unwrap();
    assert_eq!(w.used_joints, [0, 1]);
    assert!(!w.unweighted);
    assert!(
        w.weights
            .iter()
            .all(|w| (w.element_sum() - 1.0).abs() < 1e-6)
    );
    // No normals in the file: flat, so each of the 8 triangles has its own vertices.
    assert!(p.flat_normals);
    assert_eq!(w.joints.len(), 24);
    assert!(s.features().has(SceneFeature::Skinning));
    assert!(s.is_deformed(0));
    let still = load(&model("Box/glTF-Binary/Box.glb")).unwrap();
    assert!(!still.features().has(SceneFeature::Skinning));
    // In the bind pose (0 s) every joint matrix is the identity; at 1 s the upper joint's
    // is a quarter turn about z around (0, 1, 0).
    let mut s = s;
    s.apply_animation(0.0).unwrap();
    for m in s.joint_matrices(0) {
        assert!(m.abs_diff_eq(Mat4::IDENTITY, 1e-6), "{m}");
    }
    s.apply_animation(1.0).unwrap();
    let upper = s.joint_matrices(0)[1];
    let moved = upper.transform_point3(Vec3::new(-0.5, 2.0, 0.0));
    assert!(
        (moved - Vec3::new(-1.0, 0.5, 0.0)).length() < 1e-5,
        "{moved}"
    );
}

#[test]
fn simple_morph_weights_start_at_the_meshs_and_follow_the_clip() {
    let mut s = load(&model("SimpleMorph/glTF/SimpleMorph.gltf")).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let p = &s.meshes[0].primitives[0];
    assert_eq!(p.morph_targets.len(), 2);
    let apex_offset = |t: usize| p.morph_targets[t].positions.as_ref().unwrap()[2];
    assert_eq!(apex_offset(0), Vec3::new(-1.0, 1.0, 0.0));
    assert_eq!(apex_offset(1), Vec3::new(1.0, 1.0, 0.0));
    assert_eq!(
        s.entities[0].morph_weights,
        [0.5, 0.5],
        "the mesh's weights"
    );
    assert!(s.features().has(SceneFeature::Skinning));
    let clip = &s.animations[0];
    assert_eq!(clip.channels.len(), 1);
    assert_eq!(clip.channels[0].property, Property::Weights { first: 0 });
    for (time, want) in [
        (0.0, [0.0, 0.0]),
        (1.0, [0.0, 1.0]),
        (1.5, [0.5, 1.0]),
        (2.0, [1.0, 1.0]),
        (3.25, [0.75, 0.0]),
        (9.0, [0.0, 0.0]),
    ] {
        s.apply_animation(time).unwrap();
        assert_eq!(s.entities[0].morph_weights, want, "at {time} s");
    }
}

#[test]
fn the_column_reads_u8_joints_normalized_weights_and_a_morph_target() {
    let path = bend_model::write(&scratch("column"));
    let s = load(&path).unwrap();
    assert!(s.warnings.is_empty(), "{:?}", s.warnings);
    let p = &s.meshes[0].primitives[0];
    let w = p.skin.as_ref().unwrap();
    // Normals are made flat: 4 triangles of 3 vertices; the third triangle's first corner
    // is vertex 2, weighted 51 / 255 and 204 / 255.
    assert_eq!(w.joints[6], [0, 1, 0, 0]);
    assert!((w.weights[6] - Vec4::new(0.2, 0.8, 0.0, 0.0)).length() < 1e-6);
    assert_eq!(s.entities[0].morph_weights, [0.5]);
    assert_eq!(
        s.entities[0].world.w_axis.truncate(),
        Vec3::new(5.0, 0.0, 0.0)
    );
}

/// An edit of a glTF's JSON that makes it hostile.
type JsonEdit = Box<dyn FnOnce(&mut serde_json::Value)>;

fn bend_json(dir: &std::path::Path) -> (PathBuf, serde_json::Value) {
    let path = bend_model::write(dir);
    let json = serde_json::from_slice(&std::fs::read(&path).unwrap()).unwrap();
    (path, json)
}

fn load_edited(test: &str, edit: impl FnOnce(&mut serde_json::Value)) -> Result<Scene, SceneError> {
    let (path, mut json) = bend_json(&scratch(test));
    edit(&mut json);
    std::fs::write(&path, serde_json::to_vec(&json).unwrap()).unwrap();
    load(&path)
}

fn error_of(test: &str, edit: impl FnOnce(&mut serde_json::Value)) -> String {
    match load_edited(test, edit) {
        Ok(_) => panic!("{test}: the file must be refused"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn hostile_skins_and_morphs_are_refused_with_clear_errors() {
    let dir = scratch("joint-beyond");
    let path = bend_model::write_with_joints(
        &dir,
        [
            [0, 0, 0, 0],
            [0, 0, 0, 0],
            [0, 5, 0, 0],
            [0, 1, 0, 0],
            [0, 1, 0, 0],
            [0, 1, 0, 0],
        ],
    );
    let e = load(&path).unwrap_err().to_string();
    assert!(
        e.contains("gives weight to joint 5, but skin 0 has 2 joints"),
        "{e}"
    );

    let cases: Vec<(&str, JsonEdit, &str)> = vec![
        (
            "joints-without-weights",
            Box::new(|j| {
                j["meshes"][0]["primitives"][0]["attributes"]
                    .as_object_mut()
                    .unwrap()
                    .remove("WEIGHTS_0");
            }),
            "JOINTS_0 and WEIGHTS_0 must come together",
        ),
        (
            "short-joints",
            Box::new(|j| j["accessors"][2]["count"] = 5.into()),
            "JOINTS_0 have 5 entries but there are 6 positions",
        ),
        (
            "too-many-targets",
            Box::new(|j| {
                let targets: Vec<serde_json::Value> = (0..65)
                    .map(|_| serde_json::json!({"POSITION": 7}))
                    .collect();
                j["meshes"][0]["primitives"][0]["targets"] = targets.into();
                j["meshes"][0]["weights"] = vec![0.0; 65].into();
            }),
            "65 morph targets; at most 64 are supported",
        ),
        (
            "node-weights",
            Box::new(|j| j["nodes"][0]["weights"] = vec![0.1, 0.2].into()),
            "2 morph weights for a mesh with 1 morph targets",
        ),
        (
            "mesh-weights",
            Box::new(|j| j["meshes"][0]["weights"] = vec![0.1, 0.2, 0.3].into()),
            "3 default weights for 1 morph targets",
        ),
        (
            "few-inverse-binds",
            Box::new(|j| j["accessors"][4]["count"] = 1.into()),
            "1 inverse bind matrices for 2 joints",
        ),
        (
            "int-target",
            Box::new(|j| {
                j["accessors"][7]["componentType"] = 5123.into();
                j["accessors"][7]["normalized"] = true.into();
            }),
            "morph target 0's POSITION offsets are U16 Vec3 (normalized), which glTF does not allow",
        ),
        (
            "weights-channel-count",
            Box::new(|j| {
                j["accessors"]
                    .as_array_mut()
                    .unwrap()
                    .push(serde_json::json!({"bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR"}));
                j["animations"][0]["samplers"]
                    .as_array_mut()
                    .unwrap()
                    .push(serde_json::json!({"input": 5, "output": 8}));
                j["animations"][0]["channels"].as_array_mut().unwrap().push(
                    serde_json::json!({"sampler": 1, "target": {"node": 0, "path": "weights"}}),
                );
            }),
            "2 keyframe times and 1 morph targets need 2 weights, but there are 3",
        ),
        (
            "weights-channel-format",
            Box::new(|j| {
                j["animations"][0]["samplers"]
                    .as_array_mut()
                    .unwrap()
                    .push(serde_json::json!({"input": 5, "output": 6}));
                j["animations"][0]["channels"].as_array_mut().unwrap().push(
                    serde_json::json!({"sampler": 1, "target": {"node": 0, "path": "weights"}}),
                );
            }),
            "its weights are F32 Vec4, which glTF does not allow",
        ),
    ];
    for (test, edit, want) in cases {
        let e = error_of(test, edit);
        assert!(e.contains(want), "{test}: {e}");
        assert!(
            e.contains("bend.gltf"),
            "{test}: the error names the file: {e}"
        );
    }
}

#[test]
fn what_cannot_be_posed_is_skipped_with_a_warning() {
    // A weights channel aimed at a node without morph targets.
    let s = load_edited("weights-on-joint", |j| {
        j["animations"][0]["channels"][0]["target"] =
            serde_json::json!({"node": 1, "path": "weights"});
    })
    .unwrap();
    assert_eq!(s.warnings.len(), 1, "{:?}", s.warnings);
    assert!(
        s.warnings[0]
            .message
            .contains("animates the morph weights of node 1, whose mesh has no morph targets"),
        "{:?}",
        s.warnings
    );
    // A skin on a mesh without influences draws it unskinned.
    let s = load_edited("skin-without-influences", |j| {
        let a = j["meshes"][0]["primitives"][0]["attributes"]
            .as_object_mut()
            .unwrap();
        a.remove("JOINTS_0");
        a.remove("WEIGHTS_0");
    })
    .unwrap();
    assert!(
        s.warnings[0]
            .message
            .contains("has skin 0 but its mesh has no JOINTS_0")
    );
    assert_eq!(s.entities[0].skin, None);
    // Still morphed, so still posed.
    assert!(s.features().has(SceneFeature::Skinning));
}

#[test]
fn influences_are_checked_and_normalized() {
    let w = SkinWeights::new(
        vec![[0, 1, 0, 0], [2, 0, 0, 0]],
        vec![Vec4::new(1.0, 3.0, 0.0, 0.0), Vec4::ZERO],
        "p",
    )
    .unwrap();
    assert_eq!(w.weights[0], Vec4::new(0.25, 0.75, 0.0, 0.0));
    assert!(w.unweighted, "the second vertex has no weight");
    assert_eq!(w.used_joints, [0, 1], "joint 2 carries no weight");
    let e = SkinWeights::new(vec![[0; 4]], vec![Vec4::new(1.0, -0.5, 0.0, 0.0)], "p").unwrap_err();
    assert!(e.contains("must be finite and not negative"), "{e}");
}

/// A model placed twice in a scene file shares its meshes but not its nodes: each placement
/// gets a skin of its own, aimed at its own joint entities, and both pose alike in their
/// meshes' space.
#[test]
fn each_placement_of_a_skinned_model_gets_its_own_skin() {
    let dir = scratch("placed-twice");
    let model = bend_model::write(&dir);
    let text = format!(
        r#"Scene(entities: [
    Entity(name: "left", translation: (-3.0, 0.0, 0.0), model: {:?}),
    Entity(name: "right", translation: (3.0, 0.0, 0.0), model: {:?}),
])"#,
        model.display().to_string(),
        model.display().to_string()
    );
    let path = dir.join("twice.scene.ron");
    std::fs::write(&path, text).unwrap();
    let mut s = load(&path).unwrap();
    assert_eq!(s.meshes.len(), 1, "the mesh is shared");
    assert_eq!(s.skins.len(), 2);
    assert_ne!(s.skins[0].joints, s.skins[1].joints);
    s.apply_animation(1.0).unwrap();
    let skinned: Vec<usize> = (0..s.entities.len())
        .filter(|&e| s.entities[e].skin.is_some())
        .collect();
    assert_eq!(skinned.len(), 2);
    let (a, b) = (s.joint_matrices(skinned[0]), s.joint_matrices(skinned[1]));
    for (x, y) in a.iter().zip(&b) {
        assert!(x.abs_diff_eq(*y, 1e-5), "{x} vs {y}");
    }
    // The top-left vertex (0, 2, 0) on the upper joint, turned a quarter: (-1, 1, 0) from
    // each placement, whatever the mesh node's own 5 m offset (which skinning ignores).
    for (entity, x) in [(skinned[0], -3.0), (skinned[1], 3.0)] {
        let world = s.entities[entity].world;
        let top = world.transform_point3(
            s.joint_matrices(entity)[1].transform_point3(Vec3::new(0.0, 2.0, 0.0)),
        );
        assert!(
            (top - Vec3::new(x - 1.0, 1.0, 0.0)).length() < 1e-5,
            "{top}"
        );
    }
}
