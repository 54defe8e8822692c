//! Frustum culling of world-space boxes against a view's clip transform.

use glam::{Mat4, Vec3, Vec4};

/// The side planes and the near plane of a view (the far plane may be at infinity), each
/// as (normal, distance) with the inside where `dot(n, p) + d >= 0`.
#[derive(Clone, Debug)]
pub struct Frustum {
    planes: [Vec4; 5],
}

impl Frustum {
    /// For clip spaces with x, y in -w..w and depth 0..w (reversed-Z: near at w).
    pub fn from_clip(clip_from_world: Mat4, reversed_z: bool) -> Frustum {
        let m = clip_from_world.transpose();
        let (r0, r1, r2, r3) = (m.x_axis, m.y_axis, m.z_axis, m.w_axis);
        // Near: z <= w when reversed (near maps to 1), z >= 0 otherwise.
        let near = if reversed_z { r3 - r2 } else { r2 };
        let normalize = |p: Vec4| p / p.truncate().length().max(1e-20);
        Frustum {
            planes: [r3 + r0, r3 - r0, r3 + r1, r3 - r1, near].map(normalize),
        }
    }

    pub fn intersects_box(&self, min: Vec3, max: Vec3) -> bool {
        self.planes.iter().all(|p| {
            // The box corner furthest along the plane normal.
            let corner = Vec3::new(
                if p.x >= 0.0 { max.x } else { min.x },
                if p.y >= 0.0 { max.y } else { min.y },
                if p.z >= 0.0 { max.z } else { min.z },
            );
            p.truncate().dot(corner) + p.w >= 0.0
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes_in_front_are_kept_and_behind_culled() {
        let view = glam::camera::rh::view::look_at_mat4(Vec3::ZERO, Vec3::NEG_Z, Vec3::Y);
        // Reversed-Z infinite perspective, as kiln-scene builds it.
        let f = 1.0 / (0.5f32).tan();
        let proj = Mat4::from_cols(
            Vec4::new(f, 0.0, 0.0, 0.0),
            Vec4::new(0.0, f, 0.0, 0.0),
            Vec4::new(0.0, 0.0, 0.0, -1.0),
            Vec4::new(0.0, 0.0, 0.1, 0.0),
        );
        let fr = Frustum::from_clip(proj * view, true);
        assert!(fr.intersects_box(Vec3::new(-1.0, -1.0, -11.0), Vec3::new(1.0, 1.0, -9.0)));
        assert!(
            !fr.intersects_box(Vec3::new(-1.0, -1.0, 9.0), Vec3::new(1.0, 1.0, 11.0)),
            "behind the camera"
        );
        assert!(
            !fr.intersects_box(Vec3::new(50.0, -1.0, -11.0), Vec3::new(52.0, 1.0, -9.0)),
            "far to the right"
        );
        assert!(
            fr.intersects_box(Vec3::new(-1.0, -1.0, -1e6), Vec3::new(1.0, 1.0, -1e6 + 1.0)),
            "no far plane"
        );
    }
}
