//! Cameras and their projection matrices, for wgpu's 0..1 depth range. Reversed-Z (near at
//! depth 1, far at 0) is the default: with a floating-point depth buffer it spreads
//! precision evenly over distance, and it allows an infinite far plane.

use glam::{Mat4, Vec3, Vec4};
use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Projection {
    Perspective {
        /// Vertical field of view, radians.
        fov_y: f32,
        /// Width over height; `None` uses the viewport's.
        aspect_ratio: Option<f32>,
        near: f32,
        /// `None`: an infinite far plane.
        far: Option<f32>,
        reversed_z: bool,
    },
    /// Half the view's width (`xmag`) and height (`ymag`), in metres, as in glTF.
    Orthographic {
        xmag: f32,
        ymag: f32,
        near: f32,
        far: f32,
        reversed_z: bool,
    },
}

impl Projection {
    /// Clip from view space (right-handed, looking down -Z). `viewport_aspect` (width over
    /// height) is used by a perspective camera that has no aspect ratio of its own.
    pub fn matrix(&self, viewport_aspect: f32) -> Mat4 {
        match *self {
            Projection::Perspective {
                fov_y,
                aspect_ratio,
                near,
                far,
                reversed_z,
            } => {
                let aspect = aspect_ratio.unwrap_or(viewport_aspect);
                let f = 1.0 / (fov_y * 0.5).tan();
                // Clip z and w for view-space z (negative in front of the camera).
                let (z_scale, z_offset) = match (far, reversed_z) {
                    // depth = near / -z: 1 at near, 0 at infinity.
                    (None, true) => (0.0, near),
                    // depth = 1 - near / -z.
                    (None, false) => (-1.0, -near),
                    (Some(far), reversed) => {
                        // Swapping near and far mirrors the depth range.
                        let (n, f) = if reversed { (far, near) } else { (near, far) };
                        let r = f / (n - f);
                        (r, r * n)
                    }
                };
                Mat4::from_cols(
                    Vec4::new(f / aspect, 0.0, 0.0, 0.0),
                    Vec4::new(0.0, f, 0.0, 0.0),
                    Vec4::new(0.0, 0.0, z_scale, -1.0),
                    Vec4::new(0.0, 0.0, z_offset, 0.0),
                )
            }
            Projection::Orthographic {
                xmag,
                ymag,
                near,
                far,
                reversed_z,
            } => {
                let (n, f) = if reversed_z { (far, near) } else { (near, far) };
                // depth = (-z - n) / (f - n).
                let r = 1.0 / (f - n);
                Mat4::from_cols(
                    Vec4::new(1.0 / xmag, 0.0, 0.0, 0.0),
                    Vec4::new(0.0, 1.0 / ymag, 0.0, 0.0),
                    Vec4::new(0.0, 0.0, -r, 0.0),
                    Vec4::new(0.0, 0.0, -n * r, 1.0),
                )
            }
        }
    }

    /// Whether near maps to depth 1 and far to 0.
    pub fn reversed_z(&self) -> bool {
        match *self {
            Projection::Perspective { reversed_z, .. }
            | Projection::Orthographic { reversed_z, .. } => reversed_z,
        }
    }

    pub fn kind_name(&self) -> &'static str {
        match self {
            Projection::Perspective { .. } => "perspective",
            Projection::Orthographic { .. } => "orthographic",
        }
    }

    /// Checks that the parameters make a usable matrix: finite, near in front of the camera,
    /// far beyond near, a field of view between 0 and 180 degrees.
    pub fn check(&self) -> Result<(), String> {
        let finite = |name: &str, v: f32| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(format!("{name} is not finite ({v})"))
            }
        };
        match *self {
            Projection::Perspective {
                fov_y,
                aspect_ratio,
                near,
                far,
                ..
            } => {
                finite("the field of view", fov_y)?;
                finite("near", near)?;
                if !(fov_y > 0.0 && fov_y < std::f32::consts::PI) {
                    return Err(format!(
                        "the vertical field of view must be between 0 and 180 degrees, not {}",
                        fov_y.to_degrees()
                    ));
                }
                if near <= 0.0 {
                    return Err(format!("near must be greater than 0, not {near}"));
                }
                if let Some(a) = aspect_ratio {
                    finite("the aspect ratio", a)?;
                    if a <= 0.0 {
                        return Err(format!("the aspect ratio must be positive, not {a}"));
                    }
                }
                if let Some(far) = far {
                    finite("far", far)?;
                    if far <= near {
                        return Err(format!("far ({far}) must be beyond near ({near})"));
                    }
                }
            }
            Projection::Orthographic {
                xmag,
                ymag,
                near,
                far,
                ..
            } => {
                for (name, v) in [("xmag", xmag), ("ymag", ymag), ("near", near), ("far", far)] {
                    finite(name, v)?;
                }
                if xmag == 0.0 || ymag == 0.0 {
                    return Err("xmag and ymag must not be 0".to_string());
                }
                if near < 0.0 || far <= near {
                    return Err(format!(
                        "need 0 <= near < far, not near {near} and far {far}"
                    ));
                }
            }
        }
        Ok(())
    }

    /// A perspective projection with reversed-Z and an infinite far plane.
    pub fn perspective(fov_y: f32, near: f32) -> Projection {
        Projection::Perspective {
            fov_y,
            aspect_ratio: None,
            near,
            far: None,
            reversed_z: true,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Camera {
    pub name: String,
    /// The entity the camera is attached to.
    pub entity: usize,
    pub projection: Projection,
    /// The entity's world transform: the camera looks down its -Z axis.
    pub world_from_view: Mat4,
}

impl Camera {
    pub fn view_matrix(&self) -> Mat4 {
        self.world_from_view.inverse()
    }

    pub fn position(&self) -> Vec3 {
        self.world_from_view.w_axis.truncate()
    }

    pub fn forward(&self) -> Vec3 {
        self.world_from_view
            .transform_vector3(Vec3::NEG_Z)
            .normalize_or_zero()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Depth after the perspective divide of a view-space point on the axis at `distance`.
    fn depth(m: Mat4, distance: f32) -> f32 {
        let clip = m * Vec4::new(0.0, 0.0, -distance, 1.0);
        clip.z / clip.w
    }

    #[test]
    fn reversed_infinite_perspective_maps_near_to_one_and_infinity_to_zero() {
        let m = Projection::perspective(60f32.to_radians(), 0.1).matrix(16.0 / 9.0);
        assert!((depth(m, 0.1) - 1.0).abs() < 1e-6);
        assert!(depth(m, 1e30).abs() < 1e-6);
        // Infinitely far along the axis: w = 0 direction (0, 0, -1, 0).
        let dir = m * Vec4::new(0.0, 0.0, -1.0, 0.0);
        assert_eq!(dir.z, 0.0);
        // Depth falls monotonically with distance and never goes below 0.
        let mut last = 1.0;
        for d in [0.2, 1.0, 10.0, 1e3, 1e6, 1e9] {
            let z = depth(m, d);
            assert!(z < last && z > 0.0, "{d}: {z}");
            last = z;
        }
    }

    #[test]
    fn finite_and_forward_z_variants() {
        let reversed = Projection::Perspective {
            fov_y: 1.0,
            aspect_ratio: Some(1.5),
            near: 0.5,
            far: Some(100.0),
            reversed_z: true,
        }
        .matrix(1.0);
        assert!((depth(reversed, 0.5) - 1.0).abs() < 1e-6);
        assert!(depth(reversed, 100.0).abs() < 1e-6);
        let forward = Projection::Perspective {
            fov_y: 1.0,
            aspect_ratio: None,
            near: 0.5,
            far: None,
            reversed_z: false,
        }
        .matrix(1.0);
        assert!(depth(forward, 0.5).abs() < 1e-6);
        assert!((depth(forward, 1e30) - 1.0).abs() < 1e-6);
        // The aspect ratio of the camera wins over the viewport's.
        let a = reversed * Vec4::new(1.0, 1.0, -1.0, 1.0);
        assert!((a.y / a.x - 1.5).abs() < 1e-5);
    }

    #[test]
    fn orthographic_reversed_depth() {
        let m = Projection::Orthographic {
            xmag: 2.0,
            ymag: 1.0,
            near: 0.01,
            far: 100.0,
            reversed_z: true,
        }
        .matrix(1.0);
        assert!((depth(m, 0.01) - 1.0).abs() < 1e-6);
        assert!(depth(m, 100.0).abs() < 1e-6);
        let edge = m * Vec4::new(2.0, 1.0, -5.0, 1.0);
        assert!((edge.x - 1.0).abs() < 1e-6 && (edge.y - 1.0).abs() < 1e-6);
    }
}
