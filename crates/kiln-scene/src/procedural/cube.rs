//! A box with 24 vertices: each face has its own normals and a full 0..1 UV square.

use crate::mesh::VertexData;
use glam::{Vec2, Vec3};

/// Centred on the origin, `size` along each axis.
pub fn cube(size: Vec3) -> VertexData {
    let half = size * 0.5;
    // (normal, u axis, v axis) with u x v = normal, so the corner order below is
    // counter-clockwise seen from outside.
    let faces = [
        (Vec3::X, Vec3::NEG_Z, Vec3::Y),
        (Vec3::NEG_X, Vec3::Z, Vec3::Y),
        (Vec3::Y, Vec3::X, Vec3::NEG_Z),
        (Vec3::NEG_Y, Vec3::X, Vec3::Z),
        (Vec3::Z, Vec3::X, Vec3::Y),
        (Vec3::NEG_Z, Vec3::NEG_X, Vec3::Y),
    ];
    let mut d = VertexData::default();
    let (mut normals, mut uv0) = (Vec::new(), Vec::new());
    for (n, u, v) in faces {
        let base = d.positions.len() as u32;
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            d.positions.push((n + u * a + v * b) * half);
            normals.push(n);
            // Image rows run down, so v = 0 is the face's top edge.
            uv0.push(Vec2::new((a + 1.0) * 0.5, (1.0 - b) * 0.5));
        }
        d.indices
            .extend_from_slice(&[base, base + 1, base + 2, base, base + 2, base + 3]);
    }
    d.normals = Some(normals);
    d.uv0 = Some(uv0);
    d
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::procedural::test_support::all_triangles_face_out;

    #[test]
    fn box_is_closed_and_faces_out() {
        let d = cube(Vec3::new(2.0, 4.0, 6.0));
        assert_eq!(d.positions.len(), 24);
        assert_eq!(d.indices.len(), 36);
        assert!(all_triangles_face_out(&d, Vec3::ZERO));
        let max = d.positions.iter().fold(Vec3::MIN, |m, p| m.max(*p));
        assert_eq!(max, Vec3::new(1.0, 2.0, 3.0));
        // Each normal is the face's outward axis.
        for (p, n) in d.positions.iter().zip(d.normals.unwrap()) {
            assert!((p * n).max_element() > 0.0);
        }
    }
}
