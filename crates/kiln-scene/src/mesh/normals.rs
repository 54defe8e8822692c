//! Normals for primitives that have none. The glTF specification asks for flat normals
//! then, so every triangle gets its own three vertices.

use glam::Vec3;

/// One value per index: the vertex data of an unindexed copy of the mesh.
pub fn unweld<T: Copy>(values: &[T], indices: &[u32]) -> Vec<T> {
    indices.iter().map(|&i| values[i as usize]).collect()
}

/// Face normals of an unindexed triangle list (three positions per triangle), repeated for
/// each corner. Counter-clockwise triangles face the viewer. A triangle with no area gets +Y
/// so that every normal has unit length.
pub fn flat_normals(unindexed_positions: &[Vec3]) -> Vec<Vec3> {
    unindexed_positions
        .chunks_exact(3)
        .flat_map(|t| {
            let n = (t[1] - t[0])
                .cross(t[2] - t[0])
                .try_normalize()
                .unwrap_or(Vec3::Y);
            [n; 3]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn flat_normals_follow_winding() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ZERO, Vec3::Y, Vec3::X];
        let n = flat_normals(&p);
        assert_eq!(&n[0..3], &[Vec3::Z; 3]);
        assert_eq!(&n[3..6], &[Vec3::NEG_Z; 3]);
        let degenerate = flat_normals(&[Vec3::ZERO, Vec3::X, Vec3::X * 2.0]);
        assert_eq!(degenerate[0], Vec3::Y);
    }

    #[test]
    fn unweld_repeats_shared_vertices() {
        assert_eq!(
            unweld(&[10, 20, 30], &[0, 1, 2, 2, 1, 0]),
            [10, 20, 30, 30, 20, 10]
        );
    }
}
