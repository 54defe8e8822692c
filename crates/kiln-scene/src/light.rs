//! Lights. Units follow KHR_lights_punctual: directional illuminance in lux, point and spot
//! intensity in candela.

use glam::Vec3;
use serde::Serialize;

/// Cascaded shadow maps for the sun.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct ShadowSettings {
    /// Number of cascades, 1 to 8.
    pub cascades: u32,
    /// Blend between uniform (0) and logarithmic (1) cascade splits.
    pub split_lambda: f32,
    /// Width and height of each cascade's shadow map, in texels.
    pub resolution: u32,
    /// Constant depth bias, in depth units of the shadow map.
    pub depth_bias: f32,
    /// Offset along the surface normal, in texels.
    pub normal_bias: f32,
    /// How far from the camera the last cascade reaches, in metres.
    pub max_distance: f32,
}

impl Default for ShadowSettings {
    fn default() -> Self {
        ShadowSettings {
            cascades: 4,
            split_lambda: 0.75,
            resolution: 2048,
            depth_bias: 0.002,
            normal_bias: 1.0,
            max_distance: 150.0,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum LightKind {
    /// The sun: parallel light along `direction`.
    Directional { shadows: Option<ShadowSettings> },
    /// `range`: where the light may be cut off; `None` is unlimited (inverse square only).
    Point { range: Option<f32> },
    /// Cone angles in radians from the axis: full intensity inside `inner_cone`, none
    /// outside `outer_cone`.
    Spot {
        range: Option<f32>,
        inner_cone: f32,
        outer_cone: f32,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Light {
    pub name: String,
    /// The entity the light is attached to.
    pub entity: usize,
    pub kind: LightKind,
    /// Linear RGB.
    pub color: Vec3,
    pub intensity: f32,
    /// World-space position of the entity (meaningless for directional lights).
    pub position: Vec3,
    /// World-space unit direction the light shines in: the entity's -Z axis.
    pub direction: Vec3,
}

impl Light {
    pub fn kind_name(&self) -> &'static str {
        match self.kind {
            LightKind::Directional { .. } => "directional",
            LightKind::Point { .. } => "point",
            LightKind::Spot { .. } => "spot",
        }
    }

    pub fn is_local(&self) -> bool {
        !matches!(self.kind, LightKind::Directional { .. })
    }
}
