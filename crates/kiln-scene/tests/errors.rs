//! Bad input gives a typed error naming the file (with line and column for scene files),
//! never a panic. Each bad input is built here, in a scratch folder.

mod support;

use kiln_scene::{Position, SceneError, SceneErrorKind, load, parse_scene_text};
use serde_json::json;
use std::path::{Path, PathBuf};
use support::{scratch, triangle_bin, triangle_gltf, write_gltf};

fn load_err(path: &Path) -> SceneError {
    match load(path) {
        Ok(_) => panic!("{} should not load", path.display()),
        Err(e) => e,
    }
}

/// Loads `gltf` (with a good `tri.bin`) from a scratch folder and returns the error.
fn gltf_err(test: &str, gltf: &serde_json::Value) -> (PathBuf, SceneError) {
    let dir = scratch(test);
    let path = write_gltf(&dir, "bad.gltf", gltf);
    let e = load_err(&path);
    assert_eq!(e.file, path, "the error names the file");
    assert!(
        e.to_string().starts_with(&path.display().to_string()),
        "{e}"
    );
    (path, e)
}

#[test]
fn the_triangle_fixture_itself_loads() {
    let dir = scratch("good-triangle");
    let scene = load(&write_gltf(&dir, "tri.gltf", &triangle_gltf())).unwrap();
    let p = &scene.meshes[0].primitives[0];
    assert_eq!(p.triangle_count(), 1);
    assert!(p.normals.iter().all(|n| *n == glam::Vec3::Z));
    assert!(scene.warnings.is_empty());
}

#[test]
fn missing_files() {
    let dir = scratch("missing");
    for name in ["nothing.scene.ron", "nothing.gltf", "nothing.glb"] {
        let e = load_err(&dir.join(name));
        assert!(matches!(e.kind, SceneErrorKind::Read(_)), "{e}");
        assert!(e.is_unreadable_input());
        assert!(e.to_string().contains(name), "{e}");
    }
    // A buffer the glTF refers to.
    let path = dir.join("tri.gltf");
    std::fs::write(&path, serde_json::to_vec(&triangle_gltf()).unwrap()).unwrap();
    let e = load_err(&path);
    match &e.kind {
        SceneErrorKind::MissingFile { what, path, .. } => {
            assert_eq!(what, "buffer 0");
            assert!(path.ends_with("tri.bin"));
        }
        other => panic!("{other:?}"),
    }
    assert!(
        !e.is_unreadable_input(),
        "the glTF was read; its contents are at fault"
    );
    assert!(e.to_string().contains("tri.bin"), "{e}");
    // An image the glTF refers to.
    let mut gltf = triangle_gltf();
    gltf["images"] = json!([{"uri": "gone.png"}]);
    gltf["textures"] = json!([{"source": 0}]);
    gltf["materials"][0]["pbrMetallicRoughness"] = json!({"baseColorTexture": {"index": 0}});
    let (_, e) = gltf_err("missing-image", &gltf);
    assert!(
        matches!(&e.kind, SceneErrorKind::MissingFile { path, .. } if path.ends_with("gone.png")),
        "{e}"
    );
    // Not a scene at all.
    let e = load_err(&dir.join("notes.txt"));
    assert!(matches!(e.kind, SceneErrorKind::UnknownFileType));
}

#[test]
fn unsupported_required_extension() {
    let mut gltf = triangle_gltf();
    gltf["extensionsUsed"] = json!(["KHR_draco_mesh_compression", "KHR_lights_punctual"]);
    gltf["extensionsRequired"] = json!(["KHR_draco_mesh_compression", "KHR_lights_punctual"]);
    let (_, e) = gltf_err("required-ext", &gltf);
    match &e.kind {
        SceneErrorKind::UnsupportedExtensions(names) => {
            assert_eq!(names, &["KHR_draco_mesh_compression"])
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string().contains("`KHR_draco_mesh_compression`"),
        "{e}"
    );
    assert!(e.to_string().contains("extensionsRequired"), "{e}");
    // Used but not required: a warning naming it, and the file loads.
    let mut gltf = triangle_gltf();
    gltf["extensionsUsed"] = json!(["KHR_materials_clearcoat", "KHR_texture_transform"]);
    let dir = scratch("used-ext");
    let scene = load(&write_gltf(&dir, "used.gltf", &gltf)).unwrap();
    assert_eq!(scene.warnings.len(), 1, "{:?}", scene.warnings);
    assert!(
        scene.warnings[0]
            .message
            .contains("`KHR_materials_clearcoat` is not supported"),
        "{:?}",
        scene.warnings
    );
    // Required extensions that are supported are fine, and warn about nothing.
    for ext in [
        "KHR_lights_punctual",
        "KHR_texture_transform",
        "KHR_materials_unlit",
        "KHR_materials_emissive_strength",
        "KHR_materials_ior",
        "KHR_materials_specular",
        "KHR_materials_transmission",
        "KHR_materials_volume",
        "KHR_mesh_quantization",
    ] {
        let mut gltf = triangle_gltf();
        gltf["extensionsUsed"] = json!([ext]);
        gltf["extensionsRequired"] = json!([ext]);
        let scene = load(&write_gltf(&dir, "supported.gltf", &gltf))
            .unwrap_or_else(|e| panic!("{ext}: {e}"));
        assert!(scene.warnings.is_empty(), "{ext}: {:?}", scene.warnings);
    }
}

/// The triangle with a material whose `slot` (a texture reference of `texture_info`'s
/// shape) carries `transform` as its KHR_texture_transform; the image is never read.
fn with_texture_transform(slot: &str, transform: serde_json::Value) -> serde_json::Value {
    let mut g = triangle_gltf();
    g["extensionsUsed"] = json!(["KHR_texture_transform"]);
    g["images"] = json!([{"uri": "never-read.png"}]);
    g["textures"] = json!([{"source": 0}]);
    let info = json!({"index": 0, "extensions": {"KHR_texture_transform": transform}});
    if slot == "baseColorTexture" {
        g["materials"][0]["pbrMetallicRoughness"] = json!({ slot: info });
    } else {
        g["materials"][0][slot] = info;
    }
    g
}

#[test]
fn bad_texture_transforms_and_emissive_strengths() {
    // 1e39 overflows f32 to infinity.
    for slot in ["baseColorTexture", "normalTexture", "occlusionTexture"] {
        let g = with_texture_transform(slot, json!({"offset": [1e39, 0.0]}));
        let (_, e) = gltf_err(&format!("transform-{slot}"), &g);
        assert!(
            matches!(e.kind, SceneErrorKind::NonFinite(_)),
            "{slot}: {e}"
        );
        assert!(e.to_string().contains(slot), "{slot}: {e}");
        assert!(e.to_string().contains("KHR_texture_transform"), "{e}");
    }
    // The normal texture's copy is parsed by the importer: a wrong type is an error too.
    let g = with_texture_transform("normalTexture", json!({"rotation": "quarter"}));
    let (_, e) = gltf_err("transform-type", &g);
    assert!(matches!(e.kind, SceneErrorKind::Gltf(_)), "{e}");
    assert!(e.to_string().contains("normalTexture"), "{e}");

    let mut g = triangle_gltf();
    g["extensionsUsed"] = json!(["KHR_materials_emissive_strength"]);
    g["materials"][0]["extensions"] =
        json!({"KHR_materials_emissive_strength": {"emissiveStrength": -2.0}});
    let (_, e) = gltf_err("emissive-strength", &g);
    assert!(e.to_string().contains("emissive_strength"), "{e}");
}

fn assert_out_of_range(test: &str, gltf: &serde_json::Value, mentions: &str) {
    let (_, e) = gltf_err(test, gltf);
    match &e.kind {
        SceneErrorKind::OutOfRange(m) => assert!(m.contains(mentions), "{test}: {m}"),
        other => panic!("{test}: expected an out-of-range error, got {other:?}: {e}"),
    }
}

#[test]
fn out_of_range_indices() {
    let mut g = triangle_gltf();
    g["meshes"][0]["primitives"][0]["material"] = json!(3);
    assert_out_of_range("material-index", &g, "material");

    // The `gltf` crate's own validation would index the accessor list with this unchecked.
    let mut g = triangle_gltf();
    g["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = json!(7);
    assert_out_of_range("position-accessor", &g, "POSITION is accessor 7");

    let mut g = triangle_gltf();
    g["meshes"][0]["primitives"][0]["indices"] = json!(9);
    assert_out_of_range("index-accessor", &g, "indices");

    let mut g = triangle_gltf();
    g["accessors"][0]["bufferView"] = json!(5);
    assert_out_of_range("buffer-view-index", &g, "bufferView");

    let mut g = triangle_gltf();
    g["nodes"][0]["mesh"] = json!(2);
    assert_out_of_range("mesh-index", &g, "mesh");

    let mut g = triangle_gltf();
    g["scenes"][0]["nodes"] = json!([0, 4]);
    assert_out_of_range("node-index", &g, "nodes");

    // Byte ranges, which the `gltf` crate does not check.
    let mut g = triangle_gltf();
    g["accessors"][0]["count"] = json!(30);
    assert_out_of_range(
        "accessor-past-view",
        &g,
        "reads past the end of buffer view 0",
    );

    let mut g = triangle_gltf();
    g["bufferViews"][1]["byteOffset"] = json!(40);
    assert_out_of_range("view-past-buffer", &g, "buffer view 1 covers bytes 40..46");

    // An index value past the vertex count.
    let dir = scratch("index-value");
    let path = write_gltf(&dir, "bad.gltf", &triangle_gltf());
    std::fs::write(dir.join("tri.bin"), triangle_bin([0, 1, 9])).unwrap();
    let e = load_err(&path);
    assert!(
        matches!(&e.kind, SceneErrorKind::OutOfRange(m) if m.contains("index 2 is 9 but there are only 3 vertices")),
        "{e}"
    );
}

#[test]
fn malformed_gltf_structure() {
    // The buffer is shorter than declared.
    let mut g = triangle_gltf();
    g["buffers"][0]["byteLength"] = json!(4000);
    let (_, e) = gltf_err("short-buffer", &g);
    assert!(
        matches!(&e.kind, SceneErrorKind::Gltf(m) if m.contains("declares 4000 bytes")),
        "{e}"
    );

    // An attribute format glTF does not allow (the `gltf` reader would hit `unreachable!`).
    let mut g = triangle_gltf();
    g["accessors"][0]["type"] = json!("VEC2");
    g["meshes"][0]["primitives"][0]["attributes"] = json!({"POSITION": 0, "COLOR_0": 0});
    let (_, e) = gltf_err("color-vec2", &g);
    assert!(matches!(&e.kind, SceneErrorKind::Gltf(_)), "{e}");

    // A node that is its own grandchild.
    let mut g = triangle_gltf();
    g["nodes"] = json!([{"mesh": 0, "children": [1]}, {"children": [0]}]);
    let (_, e) = gltf_err("cycle", &g);
    assert!(e.to_string().contains("cycle"), "{e}");

    // A spot light without its cone parameters.
    let mut g = triangle_gltf();
    g["extensionsUsed"] = json!(["KHR_lights_punctual"]);
    g["extensions"] = json!({"KHR_lights_punctual": {"lights": [{"type": "spot"}]}});
    g["nodes"][0]["extensions"] = json!({"KHR_lights_punctual": {"light": 0}});
    let (_, e) = gltf_err("spot", &g);
    assert!(
        matches!(
            e.kind,
            SceneErrorKind::Gltf(_) | SceneErrorKind::Panicked(_)
        ),
        "{e}"
    );

    // Not JSON.
    let dir = scratch("not-json");
    let path = dir.join("x.gltf");
    std::fs::write(&path, b"{ \"asset\": ").unwrap();
    let e = load_err(&path);
    assert!(matches!(e.kind, SceneErrorKind::Gltf(_)), "{e}");
}

/// A change to the triangle fixture.
type Edit = fn(&mut serde_json::Value);

/// Inputs on which the `gltf` crate's readers panic (an unwrap, a stride assertion, an
/// integer underflow, an `unreachable!`) are reported as what is wrong with the file.
#[test]
fn reader_traps_are_plain_errors() {
    let cases: [(&str, Edit, &str); 5] = [
        (
            "camera-type",
            |g| {
                g["cameras"] =
                    json!([{"type": "orthographic", "perspective": {"yfov": 1.0, "znear": 0.1}}]);
                g["nodes"][0]["camera"] = json!(0);
            },
            "camera 0: its `type` names a projection",
        ),
        (
            "sparse-zero",
            |g| {
                g["accessors"][0]["sparse"] = json!({"count": 0,
                    "indices": {"bufferView": 1, "componentType": 5123}, "values": {"bufferView": 0}});
            },
            "sparse count of 0",
        ),
        (
            "small-stride",
            |g| g["bufferViews"][0]["byteStride"] = json!(4),
            "byteStride of 4",
        ),
        (
            "image-without-mime-type",
            |g| {
                g["images"] = json!([{"bufferView": 0}]);
                g["textures"] = json!([{"source": 0}]);
                g["materials"][0]["emissiveTexture"] = json!({"index": 0});
            },
            "image 0 is in a buffer view but has no mimeType",
        ),
        (
            "texcoord-vec3",
            |g| g["meshes"][0]["primitives"][0]["attributes"]["TEXCOORD_0"] = json!(0),
            "TEXCOORD_0 has an accessor of F32 Vec3",
        ),
    ];
    for (test, edit, mentions) in cases {
        let mut g = triangle_gltf();
        edit(&mut g);
        let (_, e) = gltf_err(test, &g);
        assert!(
            matches!(&e.kind, SceneErrorKind::Gltf(m) if m.contains(mentions)),
            "{test}: {e}"
        );
    }
}

#[test]
fn bad_image() {
    let mut g = triangle_gltf();
    g["images"] = json!([{"uri": "bad.png", "name": "broken"}]);
    g["textures"] = json!([{"source": 0}]);
    g["materials"][0]["pbrMetallicRoughness"] = json!({"baseColorTexture": {"index": 0}});
    let dir = scratch("bad-image");
    let path = write_gltf(&dir, "bad.gltf", &g);
    // A PNG signature and header, then garbage.
    let mut png = support::png_2x2();
    let keep = 20;
    for b in &mut png[keep..] {
        *b = b.wrapping_mul(31).wrapping_add(7);
    }
    std::fs::write(dir.join("bad.png"), &png).unwrap();
    let e = load_err(&path);
    match &e.kind {
        SceneErrorKind::BadImage { image, .. } => assert!(image.contains("bad.png"), "{image}"),
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string().contains("bad.gltf") && e.to_string().contains("broken"),
        "{e}"
    );
    // The same image, good, loads and decodes.
    std::fs::write(dir.join("bad.png"), support::png_2x2()).unwrap();
    let scene = load(&path).unwrap();
    assert_eq!((scene.textures[0].width, scene.textures[0].height), (2, 2));
}

#[test]
fn non_finite_gltf_transforms() {
    // JSON has no NaN, but 1e39 overflows f32 to infinity.
    let mut g = triangle_gltf();
    g["nodes"][0]["matrix"] = json!([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1e39, 0, 0, 1]);
    let (_, e) = gltf_err("inf-matrix", &g);
    assert!(
        matches!(&e.kind, SceneErrorKind::NonFinite(m) if m.contains("node 0 (`tri`)")),
        "{e}"
    );
    let mut g = triangle_gltf();
    g["nodes"][0]["translation"] = json!([0, -1e39, 0]);
    let (_, e) = gltf_err("inf-translation", &g);
    assert!(matches!(e.kind, SceneErrorKind::NonFinite(_)), "{e}");
    // Finite on every node but infinite once composed.
    let mut g = triangle_gltf();
    g["nodes"] = json!([{"scale": [1e30, 1e30, 1e30], "children": [1]}, {"mesh": 0, "scale": [1e30, 1e30, 1e30]}]);
    let (_, e) = gltf_err("inf-world", &g);
    assert!(matches!(e.kind, SceneErrorKind::NonFinite(_)), "{e}");
}

fn ron_err(text: &str) -> SceneError {
    let path = Path::new("test.scene.ron");
    match parse_scene_text(text, path) {
        Ok(_) => panic!("should not load:\n{text}"),
        Err(e) => {
            assert_eq!(e.file, path);
            e
        }
    }
}

#[test]
fn scene_file_errors_have_line_and_column() {
    let e = ron_err(
        "Scene(\n    entities: [\n        Entity(name: \"a\", translation: (0.0, NaN, 0.0)),\n    ],\n)",
    );
    assert!(matches!(e.kind, SceneErrorKind::NonFinite(_)), "{e}");
    assert_eq!(
        e.position,
        Some(Position {
            line: 3,
            column: 46
        })
    );
    assert!(
        e.to_string()
            .starts_with("test.scene.ron:3:46: not a finite number"),
        "{e}"
    );

    let e = ron_err("Scene(entities: [Entity(name: \"a\",\n  scale: (1, 1, inf))])");
    assert!(matches!(e.kind, SceneErrorKind::NonFinite(_)), "{e}");
    assert_eq!(e.position.unwrap().line, 2);

    let e = ron_err(
        "Scene(\n  entities: [\n    Entity(name: \"a\", rotation: Quat(0, 0, NaN, 1)),\n  ],\n)",
    );
    assert!(matches!(e.kind, SceneErrorKind::NonFinite(_)), "{e}");
    assert_eq!(e.position.unwrap().line, 3);

    // Syntax.
    let e = ron_err("Scene(\n  entities: [\n    Entity(name: \"a\"\n  ],\n)");
    assert!(matches!(e.kind, SceneErrorKind::Ron(_)), "{e}");
    assert_eq!(e.position.unwrap().line, 4);

    // A misspelt field names the field and where it is.
    let e = ron_err("Scene(\n  entities: [Entity(name: \"a\", translaton: (1, 2, 3))],\n)");
    assert_eq!(
        e.position,
        Some(Position {
            line: 2,
            column: 32
        })
    );
    assert!(e.to_string().contains("`translaton`"), "{e}");

    // A value out of range, at the value.
    let e = ron_err("Scene(entities: [Entity(name: \"s\",\n  mesh: Sphere(segments: 2))])");
    assert_eq!(e.position.unwrap().line, 2);
    assert!(
        e.to_string()
            .contains("expected an integer from 3 to 4096, found 2"),
        "{e}"
    );
    // Prefilter sample counts out of range, or a tuple of the wrong length, at the value
    // (the map is never read: the file fails to parse first).
    for (samples, wanted) in [
        ("0", "expected a sample count from 1 to 1024, found 0"),
        ("1025", "expected a sample count from 1 to 1024, found 1025"),
        ("-3", "expected a sample count from 1 to 1024, found -3"),
        ("(16, 32, 0, 48, 48)", "found 0"),
        ("(16, 32, 48)", "a tuple of 5 of them"),
        ("(16, 32, 48, 48, 48, 48)", "a tuple of 5 of them"),
        ("32.5", "a tuple of 5 of them"),
    ] {
        let e = ron_err(&format!(
            "Scene(\n  environment: Hdr(path: \"x.hdr\",\n    prefilter_samples: {samples}),\n)"
        ));
        assert!(matches!(e.kind, SceneErrorKind::Ron(_)), "{samples}: {e}");
        assert_eq!(e.position.map(|p| p.line), Some(3), "{samples}: {e}");
        assert!(e.to_string().contains(wanted), "{samples}: {e}");
    }
    let e = ron_err("Scene(materials: {\"m\": Material(roughness: 1.5)})");
    assert!(e.to_string().contains("from 0 to 1"), "{e}");
    // The reflectance fields: an index of refraction between 0 and 1, a negative specular
    // color, a transmission above 1.
    let e = ron_err("Scene(materials: {\"m\": Material(\n  ior: 0.5)})");
    assert_eq!(e.position.unwrap().line, 2);
    assert!(
        e.to_string()
            .contains("0 or a number of at least 1, found 0.5"),
        "{e}"
    );
    let e = ron_err("Scene(materials: {\"m\": Material(specular_color: (1, -1, 1))})");
    assert!(e.to_string().contains("at least 0"), "{e}");
    let e = ron_err("Scene(materials: {\"m\": Material(transmission: 1.5)})");
    assert!(e.to_string().contains("from 0 to 1"), "{e}");

    // Unknown material, with a suggestion, at the reference.
    let e = ron_err(
        "Scene(\n  materials: {\"stone\": Material()},\n  entities: [Entity(name: \"a\", mesh: Cube(),\n    material: \"stnoe\")],\n)",
    );
    assert_eq!(
        e.position,
        Some(Position {
            line: 4,
            column: 15
        })
    );
    assert!(
        e.to_string()
            .contains("unknown material `stnoe`; did you mean `stone`?"),
        "{e}"
    );

    // Rules across fields point at the entity.
    let e = ron_err(
        "Scene(entities: [\n  Entity(name: \"cam\", rotation: Euler(yaw: 3), look_at: (0, 0, -1)),\n])",
    );
    assert_eq!(
        e.position,
        Some(Position {
            line: 2,
            column: 16
        })
    );
    assert!(e.to_string().contains("not both"), "{e}");
    let e = ron_err(
        "Scene(entities: [Entity(name: \"spot\", light: Spot(inner_cone_degrees: 30, outer_cone_degrees: 20))])",
    );
    assert!(e.to_string().contains("inner < outer"), "{e}");
    let e = ron_err("Scene(clouds: Clouds(bottom: 3000, top: 1000))");
    assert!(e.to_string().contains("above its bottom"), "{e}");
    let e =
        ron_err("Scene(entities: [Entity(name: \"c\", camera: Perspective(fov_y_degrees: 200))])");
    assert!(e.to_string().contains("between 0 and 180"), "{e}");
}

#[test]
fn scene_file_references() {
    let dir = scratch("references");
    std::fs::write(dir.join("good.png"), support::png_2x2()).unwrap();
    std::fs::write(dir.join("bad.png"), b"\x89PNG\r\n\x1a\nnot really").unwrap();

    // A missing texture: the scene file and the place, and the missing path.
    let scene = dir.join("missing-texture.scene.ron");
    std::fs::write(
        &scene,
        "Scene(\n  materials: {\n    \"m\": Material(base_color_texture: Texture(path: \"nope.png\")),\n  },\n)",
    )
    .unwrap();
    let e = load_err(&scene);
    assert!(
        matches!(&e.kind, SceneErrorKind::MissingFile { path, .. } if path.ends_with("nope.png")),
        "{e}"
    );
    assert_eq!(
        e.position,
        Some(Position {
            line: 3,
            column: 53
        })
    );
    assert!(!e.is_unreadable_input());

    // A corrupt texture.
    let scene = dir.join("bad-texture.scene.ron");
    std::fs::write(
        &scene,
        "Scene(materials: {\"m\": Material(normal_texture: Texture(path: \"bad.png\"))})",
    )
    .unwrap();
    let e = load_err(&scene);
    assert!(matches!(e.kind, SceneErrorKind::BadImage { .. }), "{e}");
    assert!(
        e.to_string().contains("bad.png") && e.to_string().contains("bad-texture.scene.ron:1:"),
        "{e}"
    );

    // A missing model.
    let scene = dir.join("missing-model.scene.ron");
    std::fs::write(
        &scene,
        "Scene(entities: [Entity(name: \"m\", model: \"gone.glb\")])",
    )
    .unwrap();
    let e = load_err(&scene);
    assert!(
        matches!(&e.kind, SceneErrorKind::MissingFile { what, .. } if what == "model"),
        "{e}"
    );
    assert_eq!(
        e.position,
        Some(Position {
            line: 1,
            column: 43
        })
    );

    // An error inside a model names the model and where the scene refers to it.
    let mut g = triangle_gltf();
    g["meshes"][0]["primitives"][0]["material"] = json!(8);
    write_gltf(&dir, "broken.gltf", &g);
    let scene = dir.join("broken-model.scene.ron");
    std::fs::write(
        &scene,
        "Scene(entities: [\n  Entity(name: \"m\", model: \"broken.gltf\"),\n])",
    )
    .unwrap();
    let e = load_err(&scene);
    assert!(e.file.ends_with("broken.gltf"));
    assert!(matches!(e.kind, SceneErrorKind::OutOfRange(_)));
    let from = e.referenced_from.as_deref().unwrap();
    assert_eq!(from.scene, scene);
    assert_eq!(
        from.position,
        Some(Position {
            line: 2,
            column: 28
        })
    );
    assert!(e.to_string().contains("referenced from"), "{e}");

    // A missing HDR environment.
    let scene = dir.join("missing-hdr.scene.ron");
    std::fs::write(&scene, "Scene(environment: Hdr(path: \"sky.hdr\"))").unwrap();
    let e = load_err(&scene);
    assert!(
        matches!(&e.kind, SceneErrorKind::MissingFile { what, .. } if what == "environment map"),
        "{e}"
    );

    // Not UTF-8.
    let scene = dir.join("binary.scene.ron");
    std::fs::write(&scene, [0xff, 0xfe, 0x00]).unwrap();
    assert!(matches!(load_err(&scene).kind, SceneErrorKind::Ron(_)));
}

/// Cut and scrambled copies of real files: every one either loads or fails with an error
/// about the file. A panic would fail the test.
#[test]
fn damaged_files_never_panic() {
    let dir = scratch("damaged");
    kiln_scene::guard::silence_caught_panics();
    let sources = [
        (support::model("Box/glTF-Binary/Box.glb"), "glb"),
        (support::model("Box/glTF-Embedded/Box.gltf"), "gltf"),
        (support::scenes().join("courtyard.scene.ron"), "scene.ron"),
    ];
    let mut tried = 0;
    for (source, ext) in sources {
        let good = std::fs::read(&source).unwrap();
        let mut inputs: Vec<Vec<u8>> = (1..24)
            .map(|k| good[..good.len() * k / 24].to_vec())
            .collect();
        for k in 0..24 {
            let mut bytes = good.clone();
            let at = (bytes.len() * (2 * k + 1)) / 48;
            for b in &mut bytes[at..(at + 8).min(good.len())] {
                *b ^= 0xa5;
            }
            inputs.push(bytes);
        }
        for (i, bytes) in inputs.iter().enumerate() {
            let path = dir.join(format!("damaged{i}.{ext}"));
            std::fs::write(&path, bytes).unwrap();
            if let Err(e) = load(&path) {
                assert_eq!(e.file, path, "{e}");
            }
            tried += 1;
        }
    }
    assert_eq!(tried, 3 * 47);
}
