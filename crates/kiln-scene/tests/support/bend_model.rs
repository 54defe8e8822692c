//! A small skinned and morphed glTF written for tests, whose posed vertices are worked out
//! by hand. Shared by the CPU reference's tests and the GPU pre-pass's.
//!
//! Six vertices in three rows, a 1 m square column of two quads: (0,0,0) (1,0,0) on the
//! root joint, (0,1,0) (1,1,0) weighted 0.2 root / 0.8 upper joint, (0,2,0) (1,2,0) on the
//! upper joint. Joints are u8, weights normalized u8 (51 and 204 of 255). The upper joint
//! sits 1 m up; a STEP animation turns it 90 degrees about +z at t = 1 s. One morph target
//! moves the top-right vertex 1 m along +x, at the mesh's default weight of 0.5. The mesh's
//! node is moved 5 m along +x, which skinning must ignore.
//!
//! Posed at t >= 1 s (morph, then skin): (0,0,0) (1,0,0); (0,1,0) and 0.2 (1,1,0) + 0.8
//! (0,2,0) = (0.2,1.8,0); (-1,1,0) and, morphed to (1.5,2,0) first, (-1,2.5,0). Before 1 s,
//! the bind pose with the morph: the top-right vertex at (1.5,2,0).

// Each test file uses some of these.
#![allow(dead_code)]

use std::path::{Path, PathBuf};

/// The posed positions at t >= 1 s, per vertex, worked out by hand (see the module notes).
pub const BENT: [[f64; 3]; 6] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [0.2, 1.8, 0.0],
    [-1.0, 1.0, 0.0],
    [-1.0, 2.5, 0.0],
];

/// The same before 1 s: the bind pose with the morph target at half weight.
pub const STRAIGHT: [[f64; 3]; 6] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [0.0, 1.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 2.0, 0.0],
    [1.5, 2.0, 0.0],
];

fn f32s(out: &mut Vec<u8>, values: &[f32]) {
    for v in values {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

/// Writes `bend.gltf` and `bend.bin` into `dir`, with `joints` as the vertices' JOINTS_0
/// (so a test can name a joint the skin lacks); returns the glTF's path.
pub fn write_with_joints(dir: &Path, joints: [[u8; 4]; 6]) -> PathBuf {
    let mut bin = Vec::new();
    f32s(
        &mut bin,
        &[
            0., 0., 0., 1., 0., 0., 0., 1., 0., 1., 1., 0., 0., 2., 0., 1., 2., 0.,
        ],
    );
    for i in [0u16, 1, 3, 0, 3, 2, 2, 3, 5, 2, 5, 4] {
        bin.extend_from_slice(&i.to_le_bytes());
    }
    for j in joints {
        bin.extend_from_slice(&j);
    }
    for w in [
        [255u8, 0, 0, 0],
        [255, 0, 0, 0],
        [51, 204, 0, 0],
        [51, 204, 0, 0],
        [0, 255, 0, 0],
        [0, 255, 0, 0],
    ] {
        bin.extend_from_slice(&w);
    }
    let mut ibm = [0f32; 32];
    for (k, m) in ibm.chunks_mut(16).enumerate() {
        m.copy_from_slice(
            &glam::Mat4::from_translation(glam::Vec3::new(0.0, -(k as f32), 0.0)).to_cols_array(),
        );
    }
    f32s(&mut bin, &ibm);
    f32s(&mut bin, &[0.0, 1.0]);
    let h = std::f32::consts::FRAC_1_SQRT_2;
    f32s(&mut bin, &[0., 0., 0., 1., 0., 0., h, h]);
    f32s(
        &mut bin,
        &[
            0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 0., 1., 0., 0.,
        ],
    );
    assert_eq!(bin.len(), 384);
    let json = r#"{
  "asset": {"version": "2.0"},
  "scene": 0,
  "scenes": [{"nodes": [0, 1]}],
  "nodes": [
    {"name": "column", "mesh": 0, "skin": 0, "translation": [5.0, 0.0, 0.0]},
    {"name": "root joint", "children": [2]},
    {"name": "upper joint", "translation": [0.0, 1.0, 0.0]}
  ],
  "meshes": [{"weights": [0.5], "primitives": [{
    "attributes": {"POSITION": 0, "JOINTS_0": 2, "WEIGHTS_0": 3},
    "targets": [{"POSITION": 7}],
    "indices": 1
  }]}],
  "skins": [{"joints": [1, 2], "inverseBindMatrices": 4, "skeleton": 1}],
  "animations": [{
    "channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}}],
    "samplers": [{"input": 5, "output": 6, "interpolation": "STEP"}]
  }],
  "accessors": [
    {"bufferView": 0, "componentType": 5126, "count": 6, "type": "VEC3", "min": [0, 0, 0], "max": [1, 2, 0]},
    {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"},
    {"bufferView": 2, "componentType": 5121, "count": 6, "type": "VEC4"},
    {"bufferView": 3, "componentType": 5121, "normalized": true, "count": 6, "type": "VEC4"},
    {"bufferView": 4, "componentType": 5126, "count": 2, "type": "MAT4"},
    {"bufferView": 5, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
    {"bufferView": 6, "componentType": 5126, "count": 2, "type": "VEC4"},
    {"bufferView": 7, "componentType": 5126, "count": 6, "type": "VEC3", "min": [0, 0, 0], "max": [1, 0, 0]}
  ],
  "bufferViews": [
    {"buffer": 0, "byteOffset": 0, "byteLength": 72},
    {"buffer": 0, "byteOffset": 72, "byteLength": 24},
    {"buffer": 0, "byteOffset": 96, "byteLength": 24},
    {"buffer": 0, "byteOffset": 120, "byteLength": 24},
    {"buffer": 0, "byteOffset": 144, "byteLength": 128},
    {"buffer": 0, "byteOffset": 272, "byteLength": 8},
    {"buffer": 0, "byteOffset": 280, "byteLength": 32},
    {"buffer": 0, "byteOffset": 312, "byteLength": 72}
  ],
  "buffers": [{"uri": "bend.bin", "byteLength": 384}]
}"#;
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("bend.bin"), bin).unwrap();
    let path = dir.join("bend.gltf");
    std::fs::write(&path, json).unwrap();
    path
}

/// [`write_with_joints`] with the joints the weights describe.
pub fn write(dir: &Path) -> PathBuf {
    write_with_joints(
        dir,
        [
            [0, 0, 0, 0],
            [0, 0, 0, 0],
            [0, 1, 0, 0],
            [0, 1, 0, 0],
            [0, 1, 0, 0],
            [0, 1, 0, 0],
        ],
    )
}
