//! Cascaded shadow maps for the sun: split distances by the lambda scheme, one orthographic
//! view per cascade fitted around the bounding sphere of its slice of the camera frustum, and
//! snapped to whole shadow texels so the cascades do not shimmer as the camera moves.

use crate::scene_gpu::GpuScene;
use crate::view::ViewState;
use glam::{Mat4, Vec3, Vec4};
use kiln_scene::camera::Projection;

#[derive(Clone, Copy, Debug)]
pub struct CascadeSettings {
    pub count: u32,
    pub split_lambda: f32,
    pub max_distance: f32,
    pub resolution: u32,
    pub stabilize: bool,
    /// Offset along the normal when the map is sampled, in texels of the first cascade.
    pub normal_bias: f32,
}

impl CascadeSettings {
    /// These settings with what the scene's sun asks for: each field it gives wins.
    pub fn with_scene(mut self, scene: Option<kiln_scene::light::ShadowSettings>) -> Self {
        if let Some(s) = scene {
            self.count = s.cascades.unwrap_or(self.count);
            self.split_lambda = s.split_lambda.unwrap_or(self.split_lambda);
            self.max_distance = s.max_distance.unwrap_or(self.max_distance);
            self.normal_bias = s.normal_bias.unwrap_or(self.normal_bias);
        }
        self
    }
}

#[derive(Clone, Debug)]
pub struct Cascades {
    /// Clip space of each cascade: x, y in -1..1 and depth 0..1 (standard, near = 0).
    pub light_from_world: Vec<Mat4>,
    /// Far edge of each cascade, as distance along the camera's forward axis.
    pub splits: Vec<f32>,
    /// World-space size of one shadow texel in each cascade.
    pub texel_size: Vec<f32>,
    /// Offset along the normal when sampled, in texels of the first cascade.
    pub normal_bias: f32,
}

/// Split distances between `near` and `far`: lambda 0 is uniform, 1 logarithmic.
pub fn split_distances(near: f32, far: f32, count: u32, lambda: f32) -> Vec<f32> {
    (1..=count)
        .map(|i| {
            let t = i as f32 / count as f32;
            let log = near * (far / near).powf(t);
            let uniform = near + (far - near) * t;
            lambda * log + (1.0 - lambda) * uniform
        })
        .collect()
}

/// Right-handed orthographic projection to depth 0..1.
fn orthographic(half: f32, near: f32, far: f32) -> Mat4 {
    let d = far - near;
    Mat4::from_cols(
        Vec4::new(1.0 / half, 0.0, 0.0, 0.0),
        Vec4::new(0.0, 1.0 / half, 0.0, 0.0),
        Vec4::new(0.0, 0.0, -1.0 / d, 0.0),
        Vec4::new(0.0, 0.0, -near / d, 1.0),
    )
}

/// The cascades for one frame's view. `None` when the scene has no sun or the camera is
/// not a perspective one.
pub fn fit(scene: &GpuScene, settings: &CascadeSettings, view: &ViewState) -> Option<Cascades> {
    let sun = scene.sun?;
    let Projection::Perspective {
        fov_y,
        aspect_ratio,
        near,
        ..
    } = view.view.projection
    else {
        return None;
    };
    let aspect = aspect_ratio.unwrap_or(view.view.aspect());
    let count = settings.count.clamp(1, 8);
    let splits = split_distances(
        near,
        settings.max_distance.max(near * 2.0),
        count,
        settings.split_lambda,
    );
    let view_from_world = view.matrices.view_from_world;
    let world_from_view = view_from_world.inverse();
    let (ty, tx) = ((fov_y * 0.5).tan(), (fov_y * 0.5).tan() * aspect);
    let to_sun = sun.to_sun.normalize_or(Vec3::Y);
    let up = if to_sun.y.abs() > 0.99 {
        Vec3::Z
    } else {
        Vec3::Y
    };
    let scene_radius = (scene.bounds_max - scene.bounds_min).length() * 0.5;
    let scene_center = (scene.bounds_max + scene.bounds_min) * 0.5;
    let mut out = Cascades {
        light_from_world: Vec::new(),
        splits: splits.clone(),
        texel_size: Vec::new(),
        normal_bias: settings.normal_bias,
    };
    let mut start = near;
    for &end in &splits {
        // The slice's bounding sphere, in world space.
        let corner = |d: f32, sx: f32, sy: f32| {
            world_from_view.transform_point3(Vec3::new(sx * tx * d, sy * ty * d, -d))
        };
        let corners = [
            corner(start, -1.0, -1.0),
            corner(start, 1.0, -1.0),
            corner(start, -1.0, 1.0),
            corner(start, 1.0, 1.0),
            corner(end, -1.0, -1.0),
            corner(end, 1.0, -1.0),
            corner(end, -1.0, 1.0),
            corner(end, 1.0, 1.0),
        ];
        let mut center = corners.iter().copied().sum::<Vec3>() / 8.0;
        let mut radius = corners
            .iter()
            .map(|c| (*c - center).length())
            .fold(0.0, f32::max);
        if settings.stabilize {
            // A radius that does not change with the view direction, rounded up.
            radius = (radius * 16.0).ceil() / 16.0;
        }
        let texel = 2.0 * radius / settings.resolution.max(1) as f32;
        let light_view = glam::camera::rh::view::look_to_mat4(Vec3::ZERO, -to_sun, up);
        if settings.stabilize {
            // Snap the center to whole texels in light space.
            let c = light_view.transform_point3(center);
            let snapped = Vec3::new(
                (c.x / texel).floor() * texel,
                (c.y / texel).floor() * texel,
                c.z,
            );
            center = light_view.inverse().transform_point3(snapped);
        }
        // Depth covers every caster of the scene between the sun and the slice.
        let extent = radius + (scene_center - center).length() + scene_radius;
        let eye = center + to_sun * extent;
        let sun_view = glam::camera::rh::view::look_to_mat4(eye, -to_sun, up);
        out.light_from_world
            .push(orthographic(radius, 0.0, 2.0 * extent) * sun_view);
        out.texel_size.push(texel);
        start = end;
    }
    Some(out)
}

/// Up to eight cascades as the shaders' uniforms hold them (`Shadows` in
/// scene/lighting.wgsl, `Cascades` in common/cascades.wgsl): eight matrices, the identity past
/// the last cascade, then eight far splits, 0 past it.
pub fn write_matrices_and_splits(
    b: &mut crate::scene_gpu::bytes::Bytes,
    matrices: &[Mat4],
    splits: &[f32],
) {
    for i in 0..8 {
        b.mat4(matrices.get(i).copied().unwrap_or(Mat4::IDENTITY));
    }
    let mut padded = [0.0f32; 8];
    padded[..splits.len().min(8)].copy_from_slice(&splits[..splits.len().min(8)]);
    b.f32s(&padded);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lambda_blends_uniform_and_logarithmic_splits() {
        let uniform = split_distances(1.0, 101.0, 4, 0.0);
        assert_eq!(uniform, [26.0, 51.0, 76.0, 101.0]);
        let log = split_distances(1.0, 100.0, 2, 1.0);
        assert!((log[0] - 10.0).abs() < 1e-4 && (log[1] - 100.0).abs() < 1e-3);
    }

    #[test]
    fn orthographic_maps_the_box_to_clip_space() {
        let m = orthographic(2.0, 0.0, 10.0);
        let near = m * Vec4::new(2.0, -2.0, 0.0, 1.0);
        let far = m * Vec4::new(0.0, 0.0, -10.0, 1.0);
        assert_eq!((near.x, near.y, near.z), (1.0, -1.0, 0.0));
        assert!((far.z - 1.0).abs() < 1e-6);
    }
}
