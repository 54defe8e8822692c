//! The viewport's camera: orbit about a point, or fly. It starts at the scene's camera and
//! is the editor's own afterwards, so looking around never edits the scene.

use glam::{Mat4, Quat, Vec3};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CameraMode {
    /// Drag to turn about the target, scroll to move closer.
    Orbit,
    /// Drag to look, WASD/QE to move.
    Fly,
}

#[derive(Clone, Debug, PartialEq)]
pub struct ViewportCamera {
    pub mode: CameraMode,
    pub position: Vec3,
    /// Radians about +Y; 0 looks down -Z.
    pub yaw: f32,
    /// Radians above the horizon.
    pub pitch: f32,
    /// Distance to the orbit target along the view direction.
    pub distance: f32,
    /// Metres per second when flying.
    pub speed: f32,
}

const PITCH_LIMIT: f32 = 1.55;

impl ViewportCamera {
    /// The camera a scene's `world_from_view` describes, orbiting a point `distance` ahead.
    pub fn from_world_from_view(world_from_view: Mat4, distance: f32) -> ViewportCamera {
        let (_, rotation, position) = world_from_view.to_scale_rotation_translation();
        let forward = rotation * Vec3::NEG_Z;
        let pitch = forward.y.clamp(-1.0, 1.0).asin();
        let yaw = (-forward.x).atan2(-forward.z);
        ViewportCamera {
            mode: CameraMode::Orbit,
            position,
            yaw,
            pitch,
            distance: distance.max(0.1),
            speed: (distance * 0.5).max(1.0),
        }
    }

    pub fn rotation(&self) -> Quat {
        Quat::from_rotation_y(self.yaw) * Quat::from_rotation_x(self.pitch)
    }

    pub fn forward(&self) -> Vec3 {
        self.rotation() * Vec3::NEG_Z
    }

    pub fn target(&self) -> Vec3 {
        self.position + self.forward() * self.distance
    }

    pub fn world_from_view(&self) -> Mat4 {
        Mat4::from_rotation_translation(self.rotation(), self.position)
    }

    /// Turn by a drag of `dx`, `dy` radians. Orbiting keeps the target fixed; flying keeps
    /// the position.
    pub fn turn(&mut self, dx: f32, dy: f32) {
        let target = self.target();
        self.yaw -= dx;
        self.pitch = (self.pitch - dy).clamp(-PITCH_LIMIT, PITCH_LIMIT);
        if self.mode == CameraMode::Orbit {
            self.position = target - self.forward() * self.distance;
        }
    }

    /// Scroll: orbiting moves closer to the target by a factor; flying changes the speed.
    pub fn zoom(&mut self, steps: f32) {
        let factor = 0.9f32.powf(steps);
        match self.mode {
            CameraMode::Orbit => {
                let target = self.target();
                self.distance = (self.distance * factor).clamp(0.05, 1e5);
                self.position = target - self.forward() * self.distance;
            }
            CameraMode::Fly => self.speed = (self.speed / factor).clamp(0.01, 1e4),
        }
    }

    /// Fly by `local` (x right, y up, z back) for `seconds`.
    pub fn fly(&mut self, local: Vec3, seconds: f32) {
        self.position += self.rotation() * local * self.speed * seconds;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scene_camera_comes_back_as_it_was() {
        let world_from_view = Mat4::from_rotation_translation(
            Quat::from_euler(glam::EulerRot::YXZ, 0.6, -0.3, 0.0),
            Vec3::new(3.0, 2.0, 5.0),
        );
        let camera = ViewportCamera::from_world_from_view(world_from_view, 6.0);
        let back = camera.world_from_view();
        assert!(
            back.abs_diff_eq(world_from_view, 1e-5),
            "{back} != {world_from_view}"
        );
    }

    #[test]
    fn orbiting_keeps_the_target() {
        let mut camera = ViewportCamera::from_world_from_view(
            Mat4::from_translation(Vec3::new(0.0, 1.0, 4.0)),
            4.0,
        );
        let target = camera.target();
        camera.turn(0.7, -0.3);
        assert!(camera.target().abs_diff_eq(target, 1e-4));
        assert!(camera.position.distance(target) > 3.99);
        camera.turn(0.0, 10.0);
        assert!(camera.pitch >= -PITCH_LIMIT);
    }
}
