//! The shape of a `*.scene.ron` file, as serde reads it. Optional fields are `Option`s; the
//! defaults are applied in `build.rs`, in one place. docs/scene-format.md describes every
//! field.

use super::checked::{
    Finite, Fraction, IndexOfRefraction, NonNegative, Positive, PrefilterSamples, Ranged,
};
use crate::material::{Filter, Wrap};
use crate::procedural::MAX_RESOLUTION;
use serde::Deserialize;
use std::collections::BTreeMap;

#[derive(Debug, Deserialize)]
#[serde(rename = "Scene", deny_unknown_fields)]
pub struct SceneDesc {
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialDesc>,
    #[serde(default)]
    pub entities: Vec<EntityDesc>,
    pub environment: Option<EnvironmentDesc>,
    pub clouds: Option<CloudsDesc>,
    pub fog: Option<FogDesc>,
}

#[derive(Debug, Deserialize)]
#[serde(rename = "Entity", deny_unknown_fields)]
pub struct EntityDesc {
    pub name: String,
    pub translation: Option<[Finite; 3]>,
    pub rotation: Option<RotationDesc>,
    pub scale: Option<[Finite; 3]>,
    /// Turn -Z towards this point, in the parent's space.
    pub look_at: Option<[Finite; 3]>,
    pub mesh: Option<ShapeDesc>,
    /// A name in `materials`.
    pub material: Option<String>,
    /// A glTF or GLB file whose scene is added under this entity.
    pub model: Option<String>,
    pub light: Option<LightDesc>,
    pub camera: Option<CameraDesc>,
    #[serde(default)]
    pub children: Vec<EntityDesc>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum RotationDesc {
    /// x, y, z, w (normalized on load).
    Quat(Finite, Finite, Finite, Finite),
    /// Degrees.
    Euler {
        yaw: Option<Finite>,
        pitch: Option<Finite>,
        roll: Option<Finite>,
    },
}

pub type Resolution = Ranged<1, MAX_RESOLUTION>;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum ShapeDesc {
    Plane {
        size: Option<[Positive; 2]>,
        subdivisions: Option<Resolution>,
    },
    Cube {
        size: Option<[Positive; 3]>,
    },
    Sphere {
        radius: Option<Positive>,
        segments: Option<Ranged<3, MAX_RESOLUTION>>,
        rings: Option<Ranged<2, MAX_RESOLUTION>>,
    },
    Terrain {
        size: Option<[Positive; 2]>,
        resolution: Option<Resolution>,
        height: Option<NonNegative>,
        octaves: Option<Ranged<1, 16>>,
        seed: Option<u32>,
        frequency: Option<Positive>,
    },
}

#[derive(Debug, Deserialize)]
#[serde(rename = "Material", deny_unknown_fields)]
pub struct MaterialDesc {
    pub base_color: Option<[Fraction; 4]>,
    pub base_color_texture: Option<TextureDesc>,
    pub metallic: Option<Fraction>,
    pub roughness: Option<Fraction>,
    pub metallic_roughness_texture: Option<TextureDesc>,
    pub normal_texture: Option<TextureDesc>,
    pub normal_scale: Option<Finite>,
    pub occlusion_texture: Option<TextureDesc>,
    pub occlusion_strength: Option<Fraction>,
    pub emissive: Option<[NonNegative; 3]>,
    pub emissive_texture: Option<TextureDesc>,
    pub alpha_mode: Option<AlphaModeDesc>,
    pub double_sided: Option<bool>,
    /// `KHR_materials_ior`'s index of refraction.
    pub ior: Option<IndexOfRefraction>,
    /// `KHR_materials_specular`'s strength and tint (factors only).
    pub specular: Option<Fraction>,
    pub specular_color: Option<[NonNegative; 3]>,
    /// `KHR_materials_transmission`'s factor.
    pub transmission: Option<Fraction>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum AlphaModeDesc {
    Opaque,
    Mask { cutoff: Option<Fraction> },
    Blend,
}

#[derive(Debug, Deserialize)]
#[serde(rename = "Texture", deny_unknown_fields)]
pub struct TextureDesc {
    /// Relative to the scene file.
    pub path: String,
    pub uv_set: Option<Ranged<0, 1>>,
    pub sampler: Option<SamplerDesc>,
}

#[derive(Debug, Deserialize)]
#[serde(rename = "Sampler", deny_unknown_fields)]
pub struct SamplerDesc {
    pub wrap_u: Option<Wrap>,
    pub wrap_v: Option<Wrap>,
    pub mag_filter: Option<Filter>,
    pub min_filter: Option<Filter>,
    pub mipmaps: Option<MipmapDesc>,
}

#[derive(Clone, Copy, Debug, Deserialize)]
pub enum MipmapDesc {
    Off,
    Nearest,
    Linear,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum LightDesc {
    Directional {
        color: Option<[NonNegative; 3]>,
        /// Lux.
        illuminance: Option<NonNegative>,
        shadows: Option<ShadowsDesc>,
    },
    Point {
        color: Option<[NonNegative; 3]>,
        /// Candela.
        intensity: Option<NonNegative>,
        range: Option<Positive>,
    },
    Spot {
        color: Option<[NonNegative; 3]>,
        intensity: Option<NonNegative>,
        range: Option<Positive>,
        inner_cone_degrees: Option<NonNegative>,
        outer_cone_degrees: Option<Positive>,
    },
}

#[derive(Debug, Deserialize)]
#[serde(rename = "Shadows", deny_unknown_fields)]
pub struct ShadowsDesc {
    pub cascades: Option<Ranged<1, 8>>,
    pub split_lambda: Option<Fraction>,
    pub normal_bias: Option<NonNegative>,
    pub max_distance: Option<Positive>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum CameraDesc {
    Perspective {
        fov_y_degrees: Option<Positive>,
        near: Option<Positive>,
        /// Absent: an infinite far plane.
        far: Option<Positive>,
        aspect_ratio: Option<Positive>,
        reversed_z: Option<bool>,
    },
    Orthographic {
        xmag: Option<Positive>,
        ymag: Option<Positive>,
        near: Option<NonNegative>,
        far: Option<Positive>,
        reversed_z: Option<bool>,
    },
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum EnvironmentDesc {
    Sky {
        turbidity: Option<Positive>,
        ground_albedo: Option<[Fraction; 3]>,
        intensity: Option<NonNegative>,
    },
    /// An equirectangular Radiance `.hdr` file.
    Hdr {
        path: String,
        intensity: Option<NonNegative>,
        rotation_degrees: Option<Finite>,
        prefilter_samples: Option<PrefilterSamples>,
    },
}

#[derive(Debug, Deserialize)]
#[serde(rename = "Clouds", deny_unknown_fields)]
pub struct CloudsDesc {
    pub bottom: Option<Finite>,
    pub top: Option<Finite>,
    pub coverage: Option<Fraction>,
    pub density: Option<NonNegative>,
    pub shape_scale: Option<Positive>,
    pub detail_scale: Option<Positive>,
}

#[derive(Debug, Deserialize)]
#[serde(rename = "Fog", deny_unknown_fields)]
pub struct FogDesc {
    pub density: Option<NonNegative>,
    pub height_falloff: Option<NonNegative>,
    pub base_height: Option<Finite>,
    pub albedo: Option<[Fraction; 3]>,
}
