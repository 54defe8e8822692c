//! `kiln scene` and `kiln compile --scene`.

mod support;

use support::{code, kiln, scratch, stderr, stdout};

#[test]
fn courtyard_summary() {
    let o = kiln(&["scene", "assets/scenes/courtyard.scene.ron"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    for line in [
        "scene `assets/scenes/courtyard.scene.ron`",
        "  entities     18",
        "  meshes       12 (12 primitives, 14 instances)",
        "  materials    9",
        "  textures     1",
        "  lights       5 (1 directional, 3 point, 1 spot)",
        "  cameras      1 (1 perspective, 0 orthographic)",
        "  environment  sky",
        "  volumes      none",
        "  bounds       (-15.000, 0.000, -15.000) .. (15.000, 3.500, 15.000)",
        "  features     local_lights, sun, sun_shadows",
        "  warnings     0",
    ] {
        assert!(text.contains(line), "missing `{line}` in\n{text}");
    }
    assert!(text.contains("  vertices     ") && text.contains("  triangles    "));
}

#[test]
fn json_summary_parses() {
    let o = kiln(&[
        "scene",
        "--format",
        "json",
        "assets/scenes/helmets.scene.ron",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json summary");
    assert_eq!(v["lights"]["point"], 5);
    assert_eq!(v["lights"]["directional"], 1);
    assert_eq!(v["cameras"]["perspective"], 1);
    assert_eq!(v["environment"], "map 1024x512");
    assert_eq!(
        v["features"],
        serde_json::json!([
            "local_lights",
            "sun",
            "sun_shadows",
            "transparency",
            "environment_map"
        ])
    );
    assert!(v["triangles"].as_u64().unwrap() > 100_000);
    assert_eq!(v["bounds"]["min"].as_array().unwrap().len(), 3);
    // Every extension its models use is read (the lamp's KHR_materials_transmission too).
    let warnings = v["warnings"].as_array().unwrap();
    assert!(warnings.is_empty(), "{warnings:?}");
}

#[test]
fn gltf_files_are_summarized_too() {
    let o = kiln(&[
        "scene",
        "../shared/assets/gltf/MeshPrimitiveModes/glTF/MeshPrimitiveModes.gltf",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(text.contains("  triangles    16"), "{text}");
    assert!(text.contains("  warnings     4"), "{text}");
    assert!(
        text.contains("warning: ") && text.contains("POINTS primitives are not drawn"),
        "{text}"
    );
    let o = kiln(&["scene", "../shared/assets/gltf/Box/glTF-Binary/Box.glb"]);
    assert!(stdout(&o).contains("bounds       (-0.500, -0.500, -0.500) .. (0.500, 0.500, 0.500)"));
}

#[test]
fn bad_files_exit_1_naming_the_file() {
    let bad = scratch(
        "bad.scene.ron",
        b"Scene(\n  entities: [Entity(name: \"a\", translation: (0, NaN, 0))],\n)",
    );
    let o = kiln(&["scene", bad.to_str().unwrap()]);
    assert_eq!(code(&o), 1);
    let err = stderr(&o);
    assert!(err.contains(&format!("{}:2:", bad.display())), "{err}");
    assert!(err.contains("not a finite number"), "{err}");
    assert!(stdout(&o).is_empty());

    // A glTF whose material index is past the end: an error, not a crash.
    let gltf = scratch(
        "bad.gltf",
        br#"{"asset": {"version": "2.0"}, "meshes": [{"primitives": [{"attributes": {"POSITION": 4}, "material": 2}]}]}"#,
    );
    let o = kiln(&["scene", "--format", "json", gltf.to_str().unwrap()]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("bad.gltf") && stderr(&o).contains("index out of range"),
        "{}",
        stderr(&o)
    );
    assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));

    // Garbage with a glTF name.
    let junk = scratch("junk.glb", b"glTF\x02\x00\x00\x00\xff\xff\xff\xff");
    let o = kiln(&["scene", junk.to_str().unwrap()]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("junk.glb"));

    // A scene that refers to a missing model is an error in the scene: 1, like a bad
    // `extends` in `kiln validate`.
    let dangling = scratch(
        "dangling.scene.ron",
        b"Scene(entities: [Entity(name: \"m\", model: \"nowhere.glb\")])",
    );
    let o = kiln(&["scene", dangling.to_str().unwrap()]);
    assert_eq!(code(&o), 1);
    assert!(
        stderr(&o).contains("nowhere.glb") && stderr(&o).contains("dangling.scene.ron:1:43"),
        "{}",
        stderr(&o)
    );
}

#[test]
fn unreadable_file_exits_2_like_validate() {
    let o = kiln(&["scene", "no/such/file.scene.ron"]);
    assert_eq!(code(&o), 2);
    assert!(
        stderr(&o).contains("no/such/file.scene.ron"),
        "{}",
        stderr(&o)
    );
    let o = kiln(&[
        "compile",
        "graphs/forward_plus.graph.ron",
        "--scene",
        "no/such.glb",
    ]);
    assert_eq!(code(&o), 2);
    assert_eq!(
        code(&kiln(&[
            "scene",
            "assets/scenes/courtyard.scene.ron",
            "--format",
            "xml"
        ])),
        2
    );
}

#[test]
fn compile_with_the_courtyard_culls_what_it_lacks() {
    let o = kiln(&[
        "compile",
        "graphs/forward_plus.graph.ron",
        "--scene",
        "assets/scenes/courtyard.scene.ron",
        "--size",
        "640x360",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(
        text.contains("features: local_lights, sun, sun_shadows"),
        "{text}"
    );
    // The courtyard has local lights and a shadowed sun, but no skins, fog, clouds or
    // blending.
    let culled: Vec<&str> = text
        .split("\nculled\n")
        .nth(1)
        .expect("a culled section")
        .lines()
        .take_while(|l| l.starts_with("  "))
        .map(str::trim)
        .collect();
    assert_eq!(
        culled,
        [
            "skinning: scene has no skinned or morphed meshes",
            "transparent: scene has no transparent materials",
            "fog_inject: scene has no fog",
            "fog_integrate: scene has no fog",
            "clouds: scene has no clouds",
        ]
    );
    assert!(text.contains("light_cull") && text.contains("shadows [shadow_cascades]"));

    // Same plan as naming the features by hand.
    let by_hand = kiln(&[
        "compile",
        "graphs/forward_plus.graph.ron",
        "--features",
        "local_lights,sun,sun_shadows",
        "--size",
        "640x360",
    ]);
    assert_eq!(o.stdout, by_hand.stdout);

    // The helmets need every pass but the volumes.
    let o = kiln(&[
        "compile",
        "graphs/forward_plus.graph.ron",
        "--scene",
        "assets/scenes/helmets.scene.ron",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(!text.contains("transparent: scene has no"), "{text}");
    assert!(text.contains("clouds: scene has no clouds"));
}

#[test]
fn scene_and_features_together_are_refused() {
    let o = kiln(&[
        "compile",
        "graphs/forward_plus.graph.ron",
        "--scene",
        "assets/scenes/courtyard.scene.ron",
        "--features",
        "sun",
    ]);
    assert_eq!(code(&o), 2);
    assert!(stderr(&o).contains("cannot be used with"), "{}", stderr(&o));
}

#[test]
fn compile_with_a_bad_scene_exits_1() {
    let bad = scratch("broken.scene.ron", b"Scene(entities: [Entity(name: 3)])");
    let o = kiln(&[
        "compile",
        "graphs/minimal.graph.ron",
        "--scene",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 1);
    assert!(stderr(&o).contains("broken.scene.ron:1:"), "{}", stderr(&o));
    assert!(stdout(&o).is_empty());
}
