//! Helpers shared by the integration tests.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// `../shared/assets` of the repository.
pub fn assets() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/assets")
}

pub fn model(relative: &str) -> PathBuf {
    assets().join("gltf").join(relative)
}

/// `assets/scenes` of the repository.
pub fn scenes() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/scenes")
}

/// A fresh, empty folder for one test.
pub fn scratch(test: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("kiln-scene-{}-{test}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The bytes of `tri.bin`: three positions (0,0,0), (1,0,0), (0,1,0), then u16 indices
/// 0, 1, 2 and two bytes of padding.
pub fn triangle_bin(indices: [u16; 3]) -> Vec<u8> {
    let mut out = Vec::new();
    for p in [[0.0f32, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]] {
        for c in p {
            out.extend_from_slice(&c.to_le_bytes());
        }
    }
    for i in indices {
        out.extend_from_slice(&i.to_le_bytes());
    }
    out.extend_from_slice(&[0, 0]);
    out
}

/// A one-triangle glTF with an external buffer `tri.bin`, as JSON to edit.
pub fn triangle_gltf() -> serde_json::Value {
    serde_json::json!({
        "asset": {"version": "2.0"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0, "name": "tri"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1, "material": 0}]}],
        "materials": [{"name": "m"}],
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
             "min": [0.0, 0.0, 0.0], "max": [1.0, 1.0, 0.0]},
            {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}
        ],
        "bufferViews": [
            {"buffer": 0, "byteOffset": 0, "byteLength": 36},
            {"buffer": 0, "byteOffset": 36, "byteLength": 6}
        ],
        "buffers": [{"uri": "tri.bin", "byteLength": 44}]
    })
}

/// Writes `gltf` as `name` and a good `tri.bin` into `dir`; returns the glTF's path.
pub fn write_gltf(dir: &Path, name: &str, gltf: &serde_json::Value) -> PathBuf {
    std::fs::write(dir.join("tri.bin"), triangle_bin([0, 1, 2])).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_vec_pretty(gltf).unwrap()).unwrap();
    path
}

/// A valid 2x2 RGBA PNG.
pub fn png_2x2() -> Vec<u8> {
    let img = image::RgbaImage::from_raw(2, 2, (0..16).map(|i| (i * 16) as u8).collect()).unwrap();
    let mut out = std::io::Cursor::new(Vec::new());
    img.write_to(&mut out, image::ImageFormat::Png).unwrap();
    out.into_inner()
}

/// Unit length within `eps`.
pub fn is_unit(v: glam::Vec3, eps: f32) -> bool {
    (v.length() - 1.0).abs() < eps
}
