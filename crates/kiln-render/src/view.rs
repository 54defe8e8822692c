//! The view a frame is rendered from. A `FrameView` is given to every `Executor::render`;
//! everything that depends on the camera (culling, cascade fits, blended draw order, the
//! view uniforms) is derived from it each frame, never frozen when passes are created.

use crate::frustum::Frustum;
use crate::scene_gpu::GpuScene;
use glam::{Mat4, UVec2, Vec2, Vec3};
use kiln_scene::camera::Projection;

/// One frame's camera and timing, chosen by the caller (a CLI, an editor viewport, a test).
#[derive(Clone, Debug, PartialEq)]
pub struct FrameView {
    /// The camera's rigid transform: its position, and its orientation looking down -Z.
    pub world_from_view: Mat4,
    pub projection: Projection,
    /// Sub-pixel offset of the projection, in pixels (for temporal techniques).
    pub jitter: Vec2,
    /// The size rendered at, in pixels. It must be the plan's size.
    pub viewport: UVec2,
    /// Multiplies scene-linear radiance before it is written to HDR targets.
    pub exposure: f32,
    /// Seconds since the view started.
    pub time: f32,
    pub frame_index: u64,
    /// The previous frame's matrices; `None` on the first frame, where the current ones
    /// stand in for them.
    pub previous: Option<ViewMatrices>,
}

/// The matrices of one view, without jitter applied.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewMatrices {
    pub view_from_world: Mat4,
    pub clip_from_view: Mat4,
    pub clip_from_world: Mat4,
}

impl FrameView {
    /// The scene's own view at a viewport: its camera and its metered exposure.
    pub fn of_scene(scene: &GpuScene, width: u32, height: u32) -> FrameView {
        FrameView {
            world_from_view: scene.camera.world_from_view,
            projection: scene.camera.projection,
            jitter: Vec2::ZERO,
            viewport: UVec2::new(width, height),
            exposure: scene.exposure,
            time: 0.0,
            frame_index: 0,
            previous: None,
        }
    }

    /// A view at a viewport with no scene: an identity camera, exposure 1.
    pub fn without_scene(width: u32, height: u32) -> FrameView {
        FrameView {
            world_from_view: Mat4::IDENTITY,
            projection: Projection::perspective(60f32.to_radians(), 0.1),
            jitter: Vec2::ZERO,
            viewport: UVec2::new(width, height),
            exposure: 1.0,
            time: 0.0,
            frame_index: 0,
            previous: None,
        }
    }

    pub fn position(&self) -> Vec3 {
        self.world_from_view.w_axis.truncate()
    }

    pub fn forward(&self) -> Vec3 {
        self.world_from_view
            .transform_vector3(Vec3::NEG_Z)
            .normalize_or_zero()
    }

    pub fn aspect(&self) -> f32 {
        self.viewport.x as f32 / self.viewport.y.max(1) as f32
    }

    pub fn matrices(&self) -> ViewMatrices {
        let view_from_world = self.world_from_view.inverse();
        let clip_from_view = self.projection.matrix(self.aspect());
        ViewMatrices {
            view_from_world,
            clip_from_view,
            clip_from_world: clip_from_view * view_from_world,
        }
    }

    /// Move on to the next frame: the current matrices become the previous ones.
    pub fn advance(&mut self, seconds: f32) {
        self.previous = Some(self.matrices());
        self.frame_index += 1;
        self.time += seconds;
    }
}

/// What the passes of one frame read of the view, derived once per frame.
#[derive(Clone, Debug)]
pub struct ViewState {
    pub view: FrameView,
    pub matrices: ViewMatrices,
    /// `matrices.clip_from_world` with the jitter applied: what rasterizes.
    pub jittered_clip_from_world: Mat4,
    pub previous: ViewMatrices,
    pub position: Vec3,
    pub forward: Vec3,
    pub reversed_z: bool,
    /// The camera's frustum, for culling the scene's draws.
    pub frustum: Frustum,
}

impl ViewState {
    pub fn new(view: &FrameView) -> ViewState {
        let matrices = view.matrices();
        let size = view.viewport.as_vec2().max(Vec2::ONE);
        // A translation in clip space by 2 * jitter / size * w: the picture moves by
        // `jitter` pixels after the perspective divide, for any projection.
        let offset = 2.0 * view.jitter / size;
        let jitter = Mat4::from_translation(Vec3::new(offset.x, -offset.y, 0.0));
        let reversed_z = view.projection.reversed_z();
        ViewState {
            view: view.clone(),
            matrices,
            jittered_clip_from_world: if view.jitter == Vec2::ZERO {
                matrices.clip_from_world
            } else {
                jitter * matrices.clip_from_world
            },
            previous: view.previous.unwrap_or(matrices),
            position: view.position(),
            forward: view.forward(),
            reversed_z,
            frustum: Frustum::from_clip(matrices.clip_from_world, reversed_z),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec4;

    fn view() -> FrameView {
        FrameView {
            world_from_view: Mat4::from_translation(Vec3::new(0.0, 1.0, 5.0)),
            projection: Projection::perspective(1.0, 0.1),
            jitter: Vec2::ZERO,
            viewport: UVec2::new(200, 100),
            exposure: 1.0,
            time: 0.0,
            frame_index: 0,
            previous: None,
        }
    }

    fn pixel(clip_from_world: Mat4, world: Vec3, size: Vec2) -> Vec2 {
        let c = clip_from_world * world.extend(1.0);
        let ndc = Vec2::new(c.x, c.y) / c.w;
        Vec2::new((ndc.x * 0.5 + 0.5) * size.x, (0.5 - ndc.y * 0.5) * size.y)
    }

    #[test]
    fn jitter_moves_the_picture_by_that_many_pixels() {
        let mut v = view();
        v.jitter = Vec2::new(0.25, -0.5);
        let s = ViewState::new(&v);
        let size = Vec2::new(200.0, 100.0);
        for p in [Vec3::new(0.3, 1.2, 0.0), Vec3::new(-2.0, 0.0, -20.0)] {
            let moved = pixel(s.jittered_clip_from_world, p, size)
                - pixel(s.matrices.clip_from_world, p, size);
            assert!((moved - v.jitter).length() < 1e-3, "{moved}");
        }
    }

    #[test]
    fn advancing_keeps_the_previous_matrices() {
        let mut v = view();
        assert_eq!(
            ViewState::new(&v).previous.clip_from_world,
            v.matrices().clip_from_world
        );
        let before = v.matrices();
        v.advance(1.0 / 60.0);
        v.world_from_view = Mat4::from_translation(Vec3::new(1.0, 1.0, 5.0));
        let s = ViewState::new(&v);
        assert_eq!(s.previous, before);
        assert_ne!(s.matrices.clip_from_world, before.clip_from_world);
        assert_eq!(v.frame_index, 1);
        // A point straight ahead of the camera is at the center of the new view.
        let c = s.matrices.clip_from_world * Vec4::new(1.0, 1.0, -3.0, 1.0);
        assert!((c.x / c.w).abs() < 1e-6 && (c.y / c.w).abs() < 1e-6);
    }
}
