//! Primary rays of a pinhole camera, in f64: the ray through a pixel's center, built from
//! the camera's field of view and placement, without any projection matrix. A GPU frame
//! rasterized through the executor's matrices can then be checked pixel by pixel.

use glam::{DMat4, DVec3};

/// A perspective camera as a scene describes it.
#[derive(Clone, Copy, Debug)]
pub struct Pinhole {
    /// The camera's rigid transform; it looks down its -Z axis with +Y up.
    pub world_from_view: DMat4,
    /// Vertical field of view, radians.
    pub fov_y: f64,
    /// Width over height of the image.
    pub aspect: f64,
}

impl Pinhole {
    /// The scene's first camera, seen through a `width` x `height` image: the aspect ratio
    /// is the camera's own when it has one, else the image's, as the raster pass takes it.
    /// `None` when the scene has no camera or it is orthographic.
    pub fn of_scene(scene: &kiln_scene::scene::Scene, width: u32, height: u32) -> Option<Pinhole> {
        let camera = scene.cameras.first()?;
        let kiln_scene::camera::Projection::Perspective {
            fov_y,
            aspect_ratio,
            ..
        } = camera.projection
        else {
            return None;
        };
        Some(Pinhole {
            world_from_view: camera.world_from_view.as_dmat4(),
            fov_y: f64::from(fov_y),
            aspect: aspect_ratio.map_or(f64::from(width) / f64::from(height), f64::from),
        })
    }

    pub fn eye(&self) -> DVec3 {
        self.world_from_view.w_axis.truncate()
    }

    /// The unit direction through the center of pixel (x, y) of a `width` x `height`
    /// image, rows from the top: the center of pixel (x, y) is at (x + 0.5, y + 0.5) in
    /// image coordinates, where (0, 0) is the top-left corner of the image.
    pub fn ray(&self, x: u32, y: u32, width: u32, height: u32) -> DVec3 {
        let half_h = (self.fov_y * 0.5).tan();
        let half_w = half_h * self.aspect;
        let sx = ((f64::from(x) + 0.5) / f64::from(width)) * 2.0 - 1.0;
        let sy = 1.0 - ((f64::from(y) + 0.5) / f64::from(height)) * 2.0;
        self.world_from_view
            .transform_vector3(DVec3::new(sx * half_w, sy * half_h, -1.0))
            .normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_center_ray_looks_ahead_and_the_corner_rays_span_the_field_of_view() {
        let cam = Pinhole {
            world_from_view: DMat4::from_translation(DVec3::new(1.0, 2.0, 3.0)),
            fov_y: 90f64.to_radians(),
            aspect: 2.0,
        };
        // An even image has no center pixel; a 1x1 image does.
        assert!((cam.ray(0, 0, 1, 1) - DVec3::NEG_Z).length() < 1e-12);
        // With 90 degrees the edge of the image is at 45 degrees vertically: the top row's
        // center tends to (0, 1, -1)/sqrt(2) as the image grows.
        let top = cam.ray(500, 0, 1001, 100_001);
        assert!((top - DVec3::new(0.0, 1.0, -1.0).normalize()).length() < 1e-4);
        let right = cam.ray(200_001 - 1, 0, 200_001, 1);
        assert!((right - DVec3::new(2.0, 0.0, -1.0).normalize()).length() < 1e-4);
    }
}
