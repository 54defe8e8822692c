//! A regular grid in the xz plane, optionally displaced in y: the plane and the terrain.

use crate::mesh::VertexData;
use glam::{Vec2, Vec3};

/// `cells.0 x cells.1` quads over `size`, centred on the origin, heights from `height(x, z)`.
/// u runs along +x and v along +z, both 0 to 1. Normals come from central differences of
/// the heights, so they match the surface that is drawn.
pub fn grid(size: Vec2, cells: (u32, u32), height: impl Fn(Vec2) -> f32) -> VertexData {
    let (nx, nz) = (cells.0.max(1) as usize, cells.1.max(1) as usize);
    let (cols, rows) = (nx + 1, nz + 1);
    let at = |i: usize, j: usize| {
        Vec2::new(
            (i as f32 / nx as f32 - 0.5) * size.x,
            (j as f32 / nz as f32 - 0.5) * size.y,
        )
    };
    let mut heights = Vec::with_capacity(cols * rows);
    let mut positions = Vec::with_capacity(cols * rows);
    let mut uv0 = Vec::with_capacity(cols * rows);
    for j in 0..rows {
        for i in 0..cols {
            let xz = at(i, j);
            let h = height(xz);
            heights.push(h);
            positions.push(Vec3::new(xz.x, h, xz.y));
            uv0.push(Vec2::new(i as f32 / nx as f32, j as f32 / nz as f32));
        }
    }
    let h = |i: usize, j: usize| heights[j * cols + i];
    let mut normals = Vec::with_capacity(cols * rows);
    for j in 0..rows {
        for i in 0..cols {
            // One-sided differences at the border.
            let (i0, i1) = (i.saturating_sub(1), (i + 1).min(nx));
            let (j0, j1) = (j.saturating_sub(1), (j + 1).min(nz));
            let dhdx = (h(i1, j) - h(i0, j)) / (at(i1, j).x - at(i0, j).x);
            let dhdz = (h(i, j1) - h(i, j0)) / (at(i, j1).y - at(i, j0).y);
            normals.push(Vec3::new(-dhdx, 1.0, -dhdz).normalize());
        }
    }
    let mut indices = Vec::with_capacity(nx * nz * 6);
    for j in 0..nz {
        for i in 0..nx {
            let a = (j * cols + i) as u32;
            let b = a + cols as u32; // one row further along +z
            let (c, d) = (a + 1, b + 1);
            // Counter-clockwise seen from +y.
            indices.extend_from_slice(&[a, b, c, c, b, d]);
        }
    }
    VertexData {
        positions,
        normals: Some(normals),
        uv0: Some(uv0),
        indices,
        ..Default::default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_grid_faces_up_with_unit_uvs() {
        let d = grid(Vec2::new(4.0, 2.0), (4, 2), |_| 0.0);
        assert_eq!(d.positions.len(), 15);
        assert_eq!(d.indices.len(), 4 * 2 * 6);
        assert!(d.normals.as_ref().unwrap().iter().all(|n| *n == Vec3::Y));
        for t in d.indices.chunks(3) {
            let p = |k: usize| d.positions[t[k] as usize];
            assert!((p(1) - p(0)).cross(p(2) - p(0)).y > 0.0);
        }
        assert_eq!(d.positions[0], Vec3::new(-2.0, 0.0, -1.0));
        assert_eq!(*d.positions.last().unwrap(), Vec3::new(2.0, 0.0, 1.0));
        assert_eq!(d.uv0.as_ref().unwrap()[14], Vec2::ONE);
    }

    #[test]
    fn slope_normals_match_the_gradient() {
        // y = 0.5 x: the normal leans back against +x.
        let d = grid(Vec2::splat(2.0), (8, 8), |p| 0.5 * p.x);
        let expected = Vec3::new(-0.5, 1.0, 0.0).normalize();
        assert!(
            d.normals
                .unwrap()
                .iter()
                .all(|n| (*n - expected).length() < 1e-5)
        );
    }
}
