//! What the ray-cast tests share: scenes from text or from the shipped files, and the
//! analytic geometry they are checked against.

// Each test file uses some of these.
#![allow(dead_code)]

use glam::DVec3;
use kiln_reference::triangles::Triangle;
use kiln_scene::scene::Scene;
use std::path::Path;

pub fn root() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// A scene from its text; it must reference no file.
pub fn scene(text: &str) -> Scene {
    kiln_scene::parse_scene_text(text, Path::new("test.scene.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
}

pub fn courtyard() -> Scene {
    kiln_scene::load(&root().join("assets/scenes/courtyard.scene.ron"))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The two triangles of the rectangle `corner + s·u + t·v`, s and t in [0, 1], facing
/// u × v.
pub fn rectangle(corner: DVec3, u: DVec3, v: DVec3) -> [Triangle; 2] {
    [
        Triangle::new(corner, corner + u, corner + u + v),
        Triangle::new(corner, corner + u + v, corner + v),
    ]
}

/// A floor y = 0 over x >= 0 and a wall x = 0 over y >= 0 rising from its edge, both
/// `size` metres wide along z and out from the corner line: a 90° concave corner along
/// the z axis, as good as infinite for points within a metre of the corner.
pub fn corner(size: f64) -> Vec<Triangle> {
    tilted_corner(size, 90f64.to_radians())
}

/// The corner with its wall at `angle` from the floor, measured through the open side
/// (90° upright, more leaning outwards).
pub fn tilted_corner(size: f64, angle: f64) -> Vec<Triangle> {
    let z0 = DVec3::new(0.0, 0.0, -size / 2.0);
    let along = DVec3::new(0.0, 0.0, size);
    let out = DVec3::new(angle.cos(), angle.sin(), 0.0) * size;
    let mut t = rectangle(z0, along, DVec3::X * size).to_vec();
    // The wall faces the floor's side.
    t.extend(rectangle(z0, out, along));
    t
}
