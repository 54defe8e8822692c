//! A UV sphere: a grid of `segments` x `rings` wrapped around the y axis, with a duplicated
//! seam column so the UVs run 0 to 1 without wrapping.

use crate::mesh::VertexData;
use glam::{Vec2, Vec3};
use std::f32::consts::{PI, TAU};

/// `segments` (at least 3) around y, `rings` (at least 2) from the +y pole to the -y pole.
/// u runs eastward (from +z towards +x), v from the north pole (0) to the south pole (1).
pub fn uv_sphere(radius: f32, segments: u32, rings: u32) -> VertexData {
    let (segments, rings) = (segments.max(3), rings.max(2));
    let cols = segments + 1;
    let mut d = VertexData::default();
    let (mut normals, mut uv0) = (Vec::new(), Vec::new());
    for j in 0..=rings {
        let v = j as f32 / rings as f32;
        let theta = v * PI;
        for i in 0..=segments {
            let u = i as f32 / segments as f32;
            let phi = u * TAU;
            let n = Vec3::new(
                theta.sin() * phi.sin(),
                theta.cos(),
                theta.sin() * phi.cos(),
            );
            d.positions.push(n * radius);
            normals.push(n);
            uv0.push(Vec2::new(u, v));
        }
    }
    for j in 0..rings {
        for i in 0..segments {
            let a = j * cols + i; // upper left seen from outside
            let b = a + 1; // upper right
            let c = a + cols; // lower left
            let e = c + 1; // lower right
            // The triangles that would touch a pole with two corners have no area.
            if j != rings - 1 {
                d.indices.extend_from_slice(&[a, c, e]);
            }
            if j != 0 {
                d.indices.extend_from_slice(&[a, e, b]);
            }
        }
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
    fn sphere_counts_radius_and_winding() {
        let d = uv_sphere(2.0, 16, 8);
        assert_eq!(d.positions.len(), 17 * 9);
        // Each band has 2 triangles per segment except the two polar bands.
        assert_eq!(d.indices.len() / 3, 16 * (2 * 8 - 2));
        assert!(d.positions.iter().all(|p| (p.length() - 2.0).abs() < 1e-5));
        assert!(all_triangles_face_out(&d, Vec3::ZERO));
        let normals = d.normals.unwrap();
        assert!(
            d.positions
                .iter()
                .zip(&normals)
                .all(|(p, n)| (*p / 2.0 - *n).length() < 1e-6)
        );
    }
}
