//! Local transforms: translation, rotation and scale, composed as T * R * S (the glTF order).

use glam::{Mat3, Mat4, Quat, Vec3};

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    pub translation: Vec3,
    pub rotation: Quat,
    pub scale: Vec3,
}

impl Default for Transform {
    fn default() -> Self {
        Transform {
            translation: Vec3::ZERO,
            rotation: Quat::IDENTITY,
            scale: Vec3::ONE,
        }
    }
}

impl Transform {
    pub fn matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }
}

/// The rotation that points an object's -Z axis (the glTF forward for cameras and lights)
/// from `eye` at `target`, keeping its +Y as close to `up` as possible. `None` when `eye` and
/// `target` coincide.
pub fn look_at_rotation(eye: Vec3, target: Vec3, up: Vec3) -> Option<Quat> {
    let forward = (target - eye).try_normalize()?;
    // Looking straight along `up` leaves "right" undefined; any other up then works.
    let up = if forward.cross(up).length_squared() < 1e-8 {
        if forward.cross(Vec3::Z).length_squared() < 1e-8 {
            Vec3::X
        } else {
            Vec3::Z
        }
    } else {
        up
    };
    let right = forward.cross(up).normalize();
    let true_up = right.cross(forward);
    Some(Quat::from_mat3(&Mat3::from_cols(right, true_up, -forward)).normalize())
}

/// `q` scaled to unit length; `None` for a zero or non-finite quaternion.
pub fn normalized_quat(q: Quat) -> Option<Quat> {
    let len = q.length();
    (len.is_finite() && len > 1e-12).then(|| q / len)
}

/// Yaw about +Y, then pitch about the new +X, then roll about the new +Z, in degrees. A
/// pitch of -30 tilts the view (-Z) 30 degrees down.
pub fn euler_degrees(yaw: f32, pitch: f32, roll: f32) -> Quat {
    Quat::from_euler(
        glam::EulerRot::YXZ,
        yaw.to_radians(),
        pitch.to_radians(),
        roll.to_radians(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn look_at_points_minus_z_at_the_target() {
        let eye = Vec3::new(3.0, 4.0, 5.0);
        let q = look_at_rotation(eye, Vec3::ZERO, Vec3::Y).unwrap();
        let forward = q * Vec3::NEG_Z;
        assert!((forward - (-eye).normalize()).length() < 1e-5);
        // +Y stays upward.
        assert!((q * Vec3::Y).y > 0.0);
        // Straight down works too.
        let q = look_at_rotation(Vec3::new(0.0, 10.0, 0.0), Vec3::ZERO, Vec3::Y).unwrap();
        assert!((q * Vec3::NEG_Z - Vec3::NEG_Y).length() < 1e-5);
        assert!(look_at_rotation(eye, eye, Vec3::Y).is_none());
    }

    #[test]
    fn euler_pitch_tilts_down() {
        let q = euler_degrees(0.0, -30.0, 0.0);
        let f = q * Vec3::NEG_Z;
        assert!((f.y - (-0.5)).abs() < 1e-5, "{f}");
        let q = euler_degrees(90.0, 0.0, 0.0);
        assert!((q * Vec3::NEG_Z - Vec3::NEG_X).length() < 1e-5);
    }

    #[test]
    fn matrix_is_translation_rotation_scale() {
        let t = Transform {
            translation: Vec3::new(1.0, 2.0, 3.0),
            rotation: Quat::from_rotation_z(std::f32::consts::FRAC_PI_2),
            scale: Vec3::splat(2.0),
        };
        let p = t.matrix().transform_point3(Vec3::X);
        assert!((p - Vec3::new(1.0, 4.0, 3.0)).length() < 1e-5);
    }
}
