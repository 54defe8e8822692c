//! KHR_mesh_quantization: positions, normals, tangents and texture coordinates stored as
//! bytes and shorts. The file is written here from the extension's table of allowed types,
//! one interleaved buffer view holding every attribute of a triangle.

mod support;

use glam::{Vec2, Vec3, Vec4};
use serde_json::json;
use support::scratch;

/// Bytes per vertex: position i16x3 (+2 padding), normal i8x3 normalized (+1), uv0 u16x2
/// normalized, tangent i8x4 normalized, uv1 i8x2 normalized (+2): every element starts on
/// a 4-byte boundary, as glTF requires of vertex attributes.
const STRIDE: usize = 24;

const POSITIONS: [[i16; 3]; 3] = [[0, 0, 0], [1000, 0, 0], [0, -1000, 500]];
const NORMALS: [[i8; 3]; 3] = [[0, 0, 127], [0, 127, 0], [-128, 0, 0]];
const UV0: [[u16; 2]; 3] = [[0, 0], [65535, 0], [0, 32768]];
const TANGENTS: [[i8; 4]; 3] = [[127, 0, 0, 127], [0, 0, 127, -127], [127, 0, 0, 127]];
const UV1: [[i8; 2]; 3] = [[-127, 127], [-128, 0], [64, -64]];

fn vertex_bytes() -> Vec<u8> {
    let mut out = Vec::new();
    for v in 0..3 {
        for c in POSITIONS[v] {
            out.extend_from_slice(&c.to_le_bytes());
        }
        out.extend_from_slice(&[0, 0]);
        out.extend(NORMALS[v].iter().map(|&c| c as u8));
        out.push(0);
        for c in UV0[v] {
            out.extend_from_slice(&c.to_le_bytes());
        }
        out.extend(TANGENTS[v].iter().map(|&c| c as u8));
        out.extend(UV1[v].iter().map(|&c| c as u8));
        out.extend_from_slice(&[0, 0]);
    }
    assert_eq!(out.len(), 3 * STRIDE);
    out
}

/// The glTF with its accessors; `declared` lists the extension as used and required.
fn quantized_gltf(declared: bool) -> serde_json::Value {
    let accessor = |offset: usize, component: u32, kind: &str, normalized: bool| {
        json!({"bufferView": 0, "byteOffset": offset, "componentType": component,
               "normalized": normalized, "count": 3, "type": kind})
    };
    let (i8_, u16_, i16_) = (5120, 5123, 5122);
    let mut position = accessor(0, i16_, "VEC3", false);
    position["min"] = json!([0, -1000, 0]);
    position["max"] = json!([1000, 0, 500]);
    let mut g = json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "scale": [0.001, 0.001, 0.001]}],
        "meshes": [{"primitives": [{"attributes": {
            "POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2, "TANGENT": 3, "TEXCOORD_1": 4
        }}]}],
        "accessors": [
            position,
            accessor(8, i8_, "VEC3", true),
            accessor(12, u16_, "VEC2", true),
            accessor(16, i8_, "VEC4", true),
            accessor(20, i8_, "VEC2", true),
        ],
        "bufferViews": [{"buffer": 0, "byteLength": 3 * STRIDE, "byteStride": STRIDE,
                         "target": 34962}],
        "buffers": [{"uri": "q.bin", "byteLength": 3 * STRIDE}],
    });
    if declared {
        g["extensionsUsed"] = json!(["KHR_mesh_quantization"]);
        g["extensionsRequired"] = json!(["KHR_mesh_quantization"]);
    }
    g
}

/// Position offsets of a morph target, i16x3 padded to 8 bytes a vertex, then normal
/// offsets, i8x3 normalized padded to 4.
const POSITION_OFFSETS: [[i16; 3]; 3] = [[0, 0, 100], [-300, 0, 0], [0, 0, 0]];
const NORMAL_OFFSETS: [[i8; 3]; 3] = [[0, 127, -127], [0, 0, 0], [127, 0, 0]];

fn morph_bytes() -> Vec<u8> {
    let mut out = Vec::new();
    for p in POSITION_OFFSETS {
        for c in p {
            out.extend_from_slice(&c.to_le_bytes());
        }
        out.extend_from_slice(&[0, 0]);
    }
    for n in NORMAL_OFFSETS {
        out.extend(n.iter().map(|&c| c as u8));
        out.push(0);
    }
    out
}

/// The triangle with one morph target in a second buffer, at full weight.
fn with_morph_target(mut g: serde_json::Value) -> serde_json::Value {
    let accessors = g["accessors"].as_array_mut().unwrap();
    accessors.push(
        json!({"bufferView": 1, "componentType": 5122, "count": 3, "type": "VEC3",
                          "min": [-300, 0, 0], "max": [0, 0, 100]}),
    );
    accessors.push(
        json!({"bufferView": 2, "componentType": 5120, "normalized": true,
                          "count": 3, "type": "VEC3"}),
    );
    let views = g["bufferViews"].as_array_mut().unwrap();
    views.push(json!({"buffer": 1, "byteOffset": 0, "byteLength": 24, "byteStride": 8}));
    views.push(json!({"buffer": 1, "byteOffset": 24, "byteLength": 12, "byteStride": 4}));
    g["buffers"]
        .as_array_mut()
        .unwrap()
        .push(json!({"uri": "m.bin", "byteLength": 36}));
    g["meshes"][0]["primitives"][0]["targets"] = json!([{"POSITION": 5, "NORMAL": 6}]);
    g["meshes"][0]["weights"] = json!([1.0]);
    g
}

fn write(test: &str, gltf: &serde_json::Value) -> std::path::PathBuf {
    let dir = scratch(test);
    std::fs::write(dir.join("q.bin"), vertex_bytes()).unwrap();
    std::fs::write(dir.join("m.bin"), morph_bytes()).unwrap();
    let path = dir.join("q.gltf");
    std::fs::write(&path, serde_json::to_vec_pretty(gltf).unwrap()).unwrap();
    path
}

#[test]
fn quantized_attributes_are_read_as_the_extension_defines_them() {
    let scene =
        kiln_scene::load(&write("read", &quantized_gltf(true))).unwrap_or_else(|e| panic!("{e}"));
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    let p = &scene.meshes[0].primitives[0];
    // Integers that are not normalized keep their value; the node's scale places them.
    assert_eq!(
        p.positions,
        [
            Vec3::ZERO,
            Vec3::new(1000.0, 0.0, 0.0),
            Vec3::new(0.0, -1000.0, 500.0)
        ]
    );
    // Signed normalized: c / 127, and -128 clamps to -1.
    assert_eq!(p.normals, [Vec3::Z, Vec3::Y, Vec3::NEG_X]);
    assert_eq!(
        p.tangents,
        [
            Vec4::new(1.0, 0.0, 0.0, 1.0),
            Vec4::new(0.0, 0.0, 1.0, -1.0),
            Vec4::new(1.0, 0.0, 0.0, 1.0)
        ]
    );
    // Unsigned normalized: c / 65535.
    assert_eq!(
        p.uv0.as_deref().unwrap(),
        [Vec2::ZERO, Vec2::X, Vec2::new(0.0, 32768.0 / 65535.0)]
    );
    assert_eq!(
        p.uv1.as_deref().unwrap(),
        [
            Vec2::new(-1.0, 1.0),
            Vec2::new(-1.0, 0.0),
            Vec2::new(64.0 / 127.0, -64.0 / 127.0)
        ]
    );
}

#[test]
fn quantized_attributes_without_the_extension_are_refused_with_its_name() {
    let error = kiln_scene::load(&write("undeclared", &quantized_gltf(false)))
        .expect_err("shorts as positions need the extension")
        .to_string();
    assert!(
        error.contains("POSITION") && error.contains("unless the file uses KHR_mesh_quantization"),
        "{error}"
    );
}

#[test]
fn formats_the_extension_does_not_allow_are_refused_even_with_it() {
    // Normals must be normalized; as plain bytes they would be read as lengths of up to 127.
    let mut g = quantized_gltf(true);
    g["accessors"][1]["normalized"] = json!(false);
    let error = kiln_scene::load(&write("plain-normals", &g))
        .expect_err("plain byte normals")
        .to_string();
    assert!(
        error.contains("NORMAL") && !error.contains("unless"),
        "{error}"
    );
    // Unsigned shorts are not allowed for normals at all.
    let mut g = quantized_gltf(true);
    g["accessors"][1]["componentType"] = json!(5123);
    let error = kiln_scene::load(&write("ushort-normals", &g))
        .expect_err("unsigned normals")
        .to_string();
    assert!(error.contains("NORMAL"), "{error}");
}

#[test]
fn quantized_morph_target_offsets_are_read_as_the_extension_defines_them() {
    let scene = kiln_scene::load(&write("morph", &with_morph_target(quantized_gltf(true))))
        .unwrap_or_else(|e| panic!("{e}"));
    let target = &scene.meshes[0].primitives[0].morph_targets[0];
    assert_eq!(
        target.positions.as_deref().unwrap(),
        [
            Vec3::new(0.0, 0.0, 100.0),
            Vec3::new(-300.0, 0.0, 0.0),
            Vec3::ZERO
        ]
    );
    assert_eq!(
        target.normals.as_deref().unwrap(),
        [Vec3::new(0.0, 1.0, -1.0), Vec3::ZERO, Vec3::X]
    );
    // Plain bytes as normal offsets are not allowed even with it.
    let mut g = with_morph_target(quantized_gltf(true));
    g["accessors"][6]["normalized"] = json!(false);
    let error = kiln_scene::load(&write("morph-plain-normals", &g))
        .expect_err("plain byte normal offsets")
        .to_string();
    assert!(
        error.contains("morph target 0's NORMAL offsets") && !error.contains("allowed only"),
        "{error}"
    );
}
