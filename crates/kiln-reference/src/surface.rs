//! The surface a pixel shows: where the primary ray through the pixel's center first meets
//! a drawn face, and the face's geometric normal there.

use crate::bvh::{Bvh, Sides};
use crate::camera::Pinhole;
use glam::DVec3;

/// A point on a surface, seen from the camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfacePoint {
    pub position: DVec3,
    /// The triangle's unit geometric normal, turned towards the camera (a double-sided
    /// face seen from behind shows its back).
    pub normal: DVec3,
    /// Distance from the eye, metres.
    pub distance: f64,
}

impl SurfacePoint {
    /// Where secondary rays start: `position` moved off the surface along `normal`, far
    /// enough that the rounding of `position` (relative 2⁻⁵² per coordinate, a few ulps
    /// after the hit's arithmetic) never puts the start behind the surface, and close
    /// enough to change no distance a reference measures: 1e-9 of the larger of the
    /// coordinates' magnitude and the distance from the eye (whose rounding the hit
    /// inherits), at least 1e-9 m; 1 µm at 1 km.
    pub fn ray_origin(&self) -> DVec3 {
        let scale = self
            .position
            .abs()
            .max_element()
            .max(self.distance)
            .max(1.0);
        self.position + self.normal * (1e-9 * scale)
    }
}

/// The surface at pixel (x, y) of a `width` x `height` image through `camera`, or `None`
/// where the ray meets nothing the rasterizer draws (single-sided faces seen from behind
/// are culled, as the raster pipelines cull them). The camera's near plane is not applied:
/// a surface nearer than it shows here, where the raster frame clips it.
pub fn primary_hit(
    bvh: &Bvh,
    camera: &Pinhole,
    (x, y): (u32, u32),
    width: u32,
    height: u32,
) -> Option<SurfacePoint> {
    let eye = camera.eye();
    let direction = camera.ray(x, y, width, height);
    let hit = bvh.closest_hit(eye, direction, 0.0, f64::INFINITY, Sides::Drawn)?;
    let normal = bvh.triangles()[hit.triangle].normal().normalize();
    Some(SurfacePoint {
        position: eye + direction * hit.t,
        normal: if hit.front { normal } else { -normal },
        distance: hit.t,
    })
}
