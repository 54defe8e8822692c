//! Tangents for primitives that come without them, with MikkTSpace (the tangent space
//! normal maps are baked in by Blender, Substance and glTF tools), then made exactly
//! orthonormal to the normal.

use bevy_mikktspace::{Geometry, TangentSpace, generate_tangents};
use glam::{Vec2, Vec3, Vec4};

/// One tangent per vertex: xyz is a unit vector orthogonal to the normal, w is +1 or -1
/// (the bitangent is `cross(normal, tangent) * w`, as in glTF). Without UVs there is no
/// texture direction to follow, so the tangent is any unit vector orthogonal to the normal.
pub fn generate(
    positions: &[Vec3],
    normals: &[Vec3],
    uvs: Option<&[Vec2]>,
    indices: &[u32],
) -> Vec<Vec4> {
    let mut raw = vec![None; positions.len()];
    if let Some(uvs) = uvs {
        let mut geometry = MikkGeometry {
            positions,
            normals,
            uvs,
            indices,
            tangents: &mut raw,
        };
        // The error type has no variants: generation cannot fail.
        let _ = generate_tangents(&mut geometry);
    }
    raw.iter()
        .zip(normals)
        .map(|(t, &n)| orthonormal_tangent(n, *t))
        .collect()
}

/// Gram-Schmidt against the normal. MikkTSpace leaves vertices of degenerate UV triangles
/// without a tangent, and rounds the rest only approximately orthogonal.
fn orthonormal_tangent(normal: Vec3, tangent: Option<Vec4>) -> Vec4 {
    if let Some(t) = tangent {
        let xyz = t.truncate();
        if let Some(d) = (xyz - normal * normal.dot(xyz)).try_normalize() {
            let w = if t.w < 0.0 { -1.0 } else { 1.0 };
            return d.extend(w);
        }
    }
    normal.any_orthonormal_vector().extend(1.0)
}

struct MikkGeometry<'a> {
    positions: &'a [Vec3],
    normals: &'a [Vec3],
    uvs: &'a [Vec2],
    indices: &'a [u32],
    tangents: &'a mut [Option<Vec4>],
}

impl MikkGeometry<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.indices[face * 3 + vert] as usize
    }
}

impl Geometry for MikkGeometry<'_> {
    fn num_faces(&self) -> usize {
        self.indices.len() / 3
    }

    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }

    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.positions[self.vertex(face, vert)].to_array()
    }

    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.normals[self.vertex(face, vert)].to_array()
    }

    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        self.uvs[self.vertex(face, vert)].to_array()
    }

    fn set_tangent(&mut self, tangent_space: Option<TangentSpace>, face: usize, vert: usize) {
        // A vertex shared by several faces gets the same tangent from each unless it sits on
        // a UV seam, where the mesh should have split it; the last face wins then.
        if let Some(ts) = tangent_space {
            let v = self.vertex(face, vert);
            self.tangents[v] = Some(Vec4::from_array(ts.tangent_encoded()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quad_tangent_follows_u() {
        // A quad in the xy plane facing +z, u along +x and v along +y.
        let p = [Vec3::ZERO, Vec3::X, Vec3::new(1.0, 1.0, 0.0), Vec3::Y];
        let n = [Vec3::Z; 4];
        let uv = [Vec2::ZERO, Vec2::X, Vec2::ONE, Vec2::Y];
        let t = generate(&p, &n, Some(&uv), &[0, 1, 2, 0, 2, 3]);
        for t in &t {
            assert!((t.truncate() - Vec3::X).length() < 1e-5, "{t}");
            // bitangent = cross(n, t) * w must be +v = +y.
            assert!((n[0].cross(t.truncate()) * t.w - Vec3::Y).length() < 1e-5);
        }
        // Mirrored u flips the handedness.
        let mirrored = [Vec2::X, Vec2::ZERO, Vec2::Y, Vec2::ONE];
        let t = generate(&p, &n, Some(&mirrored), &[0, 1, 2, 0, 2, 3]);
        for t in &t {
            assert!((t.truncate() + Vec3::X).length() < 1e-5, "{t}");
            assert_eq!(t.w, -1.0);
        }
    }

    #[test]
    fn degenerate_and_missing_uvs_still_give_orthonormal_tangents() {
        let p = [Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(5.0, 5.0, 5.0)];
        let n = [Vec3::Z, Vec3::Z, Vec3::Z, Vec3::new(0.0, 0.6, 0.8)];
        for uvs in [Some(&[Vec2::ZERO; 4][..]), None] {
            // Vertex 3 belongs to no triangle.
            let t = generate(&p, &n, uvs, &[0, 1, 2]);
            for (t, n) in t.iter().zip(n) {
                assert!((t.truncate().length() - 1.0).abs() < 1e-5);
                assert!(t.truncate().dot(n).abs() < 1e-5);
                assert!(t.w == 1.0 || t.w == -1.0);
            }
        }
    }
}
