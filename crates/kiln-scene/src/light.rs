//! Lights. Units follow KHR_lights_punctual: directional illuminance in lux, point and spot
//! intensity in candela.

use glam::Vec3;
use serde::Serialize;

/// The sun's cascaded shadows as the scene asks for them. Each field given here wins over
/// the graph's shadow pass; a field left out (`None`) is the pass's parameter. The shadow
/// map's size and the rasterizer's depth bias are the graph's alone: they shape the
/// map's texture and the pass's pipeline.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct ShadowSettings {
    /// Number of cascades, 1 to 8; at most the shadow map's layers are drawn.
    pub cascades: Option<u32>,
    /// Blend between uniform (0) and logarithmic (1) cascade splits.
    pub split_lambda: Option<f32>,
    /// Offset along the surface normal when the map is sampled, in texels of the first
    /// cascade.
    pub normal_bias: Option<f32>,
    /// How far from the camera the last cascade reaches, in metres.
    pub max_distance: Option<f32>,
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
