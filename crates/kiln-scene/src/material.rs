//! PBR metallic-roughness materials, as in glTF 2.0.

use glam::{Mat2, Vec2, Vec3, Vec4};
use serde::{Deserialize, Serialize};

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum AlphaMode {
    Opaque,
    /// Fragments with alpha below `cutoff` are discarded; the rest are opaque.
    Mask {
        cutoff: f32,
    },
    /// Alpha blended: drawn after opaque geometry, sorted.
    Blend,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Wrap {
    Repeat,
    MirroredRepeat,
    ClampToEdge,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Filter {
    Nearest,
    Linear,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Sampler {
    pub wrap_u: Wrap,
    pub wrap_v: Wrap,
    pub mag_filter: Filter,
    pub min_filter: Filter,
    /// `None`: sample the top level only, no mipmaps.
    pub mipmap_filter: Option<Filter>,
}

impl Default for Sampler {
    /// Repeat, trilinear: what glTF leaves to the implementation when a sampler is absent.
    fn default() -> Self {
        Sampler {
            wrap_u: Wrap::Repeat,
            wrap_v: Wrap::Repeat,
            mag_filter: Filter::Linear,
            min_filter: Filter::Linear,
            mipmap_filter: Some(Filter::Linear),
        }
    }
}

/// glTF's `KHR_texture_transform`: where a texture slot reads, as an affine map of the
/// mesh's UVs. The texture is read at `offset + R(rotation) * (scale * uv)`, the
/// extension's `T * R * S`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct UvTransform {
    pub offset: Vec2,
    /// Radians, as the extension defines them: see [`UvTransform::linear`].
    pub rotation: f32,
    pub scale: Vec2,
}

impl UvTransform {
    pub const IDENTITY: UvTransform = UvTransform {
        offset: Vec2::ZERO,
        rotation: 0.0,
        scale: Vec2::ONE,
    };

    /// The linear part, `R * S`, with the extension's rotation matrix
    /// `[[cos, sin], [-sin, cos]]` (rows): exactly the identity for the identity transform.
    pub fn linear(&self) -> Mat2 {
        let (sin, cos) = self.rotation.sin_cos();
        let rotation = Mat2::from_cols(Vec2::new(cos, -sin), Vec2::new(sin, cos));
        rotation * Mat2::from_diagonal(self.scale)
    }

    /// The UV at which the texture is read for the mesh's `uv`.
    pub fn apply(&self, uv: Vec2) -> Vec2 {
        self.linear() * uv + self.offset
    }
}

impl Default for UvTransform {
    fn default() -> Self {
        UvTransform::IDENTITY
    }
}

/// A texture used by a material: which texture, which UV set, where in it, how to sample it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct TextureSlot {
    /// Index into `Scene::textures`.
    pub texture: usize,
    /// The UV set read, after `KHR_texture_transform`'s texCoord override.
    pub uv_set: u32,
    pub transform: UvTransform,
    pub sampler: Sampler,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Material {
    pub name: String,
    /// Linear RGBA, multiplied with the base color texture.
    pub base_color_factor: Vec4,
    /// sRGB.
    pub base_color_texture: Option<TextureSlot>,
    pub metallic_factor: f32,
    pub roughness_factor: f32,
    /// Linear; roughness in G, metallic in B (glTF packing).
    pub metallic_roughness_texture: Option<TextureSlot>,
    /// Linear, tangent space.
    pub normal_texture: Option<TextureSlot>,
    pub normal_scale: f32,
    /// Linear; occlusion in R.
    pub occlusion_texture: Option<TextureSlot>,
    pub occlusion_strength: f32,
    /// Linear RGB, multiplied with the emissive texture.
    pub emissive_factor: Vec3,
    /// `KHR_materials_emissive_strength`: multiplies the emission beyond the factor's [0, 1].
    pub emissive_strength: f32,
    /// sRGB.
    pub emissive_texture: Option<TextureSlot>,
    pub alpha_mode: AlphaMode,
    pub double_sided: bool,
    /// `KHR_materials_unlit`: the surface shows its base color (factor, texture and vertex
    /// color) as is; lights, metallic-roughness, normal, occlusion and emission are ignored.
    pub unlit: bool,
    /// `KHR_materials_ior` and `KHR_materials_specular`: the dielectric part's reflectance.
    pub specular: Specular,
    /// `KHR_materials_transmission` and `KHR_materials_volume`: light through the surface.
    pub transmission: Transmission,
}

/// The reflectance of a material's dielectric part (`KHR_materials_ior`,
/// `KHR_materials_specular`): at normal incidence
/// `min(((ior - 1) / (ior + 1))^2 * color, 1) * strength`, at grazing incidence `strength`,
/// where `color` is the color factor times the color texture and `strength` the factor times
/// the strength texture. The defaults give glTF's plain 4% and 100%.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Specular {
    /// The index of refraction: at least 1, or 0, glTF's way of asking for a reflectance of 1
    /// at normal incidence (from specular-glossiness conversions).
    pub ior: f32,
    /// The strength of the dielectric's specular reflection, in [0, 1].
    pub factor: f32,
    /// Linear; the strength in A.
    pub texture: Option<TextureSlot>,
    /// Linear RGB, at least 0: tints the reflectance at normal incidence.
    pub color_factor: Vec3,
    /// sRGB; the tint in RGB.
    pub color_texture: Option<TextureSlot>,
}

impl Default for Specular {
    fn default() -> Self {
        Specular {
            ior: 1.5,
            factor: 1.0,
            texture: None,
            color_factor: Vec3::ONE,
            color_texture: None,
        }
    }
}

impl Specular {
    /// The Fresnel reflectance at normal incidence of a dielectric of this index of
    /// refraction, seen from air: `((ior - 1) / (ior + 1))^2`, and 1 for the special `ior` 0.
    /// Worked in f64 and rounded once, so that 1.5 gives the f32 nearest 0.04 (in f32 it
    /// would come out one unit in the last place above).
    pub fn f0_of_ior(&self) -> f32 {
        let ior = f64::from(self.ior);
        let r = (ior - 1.0) / (ior + 1.0);
        (r * r) as f32
    }
}

/// How much light passes through a material, and what the volume behind the surface takes
/// from it (`KHR_materials_transmission`, `KHR_materials_volume`). Drawn in the transparent
/// pass: see `docs/scene-format.md`, "Reflectance and transmission", for the
/// approximation.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Transmission {
    /// The fraction of the dielectric part's light that is transmitted, in [0, 1].
    pub factor: f32,
    /// Linear; the fraction in R.
    pub texture: Option<TextureSlot>,
    /// The volume's thickness under the surface in the mesh's units, at least 0 (0: a thin
    /// wall, which takes nothing).
    pub thickness_factor: f32,
    /// Linear; the thickness in G, times the factor.
    pub thickness_texture: Option<TextureSlot>,
    /// The distance light travels in the volume before only `attenuation_color` of it is
    /// left: positive, infinite for no attenuation.
    pub attenuation_distance: f32,
    /// Linear RGB in [0, 1].
    pub attenuation_color: Vec3,
}

impl Default for Transmission {
    fn default() -> Self {
        Transmission {
            factor: 0.0,
            texture: None,
            thickness_factor: 0.0,
            thickness_texture: None,
            attenuation_distance: f32::INFINITY,
            attenuation_color: Vec3::ONE,
        }
    }
}

impl Transmission {
    /// Whether any light passes: such materials are drawn with the blended ones.
    pub fn transmits(&self) -> bool {
        self.factor > 0.0
    }
}

impl Material {
    /// The glTF default material (specification section 3.9.6): white, fully metallic,
    /// fully rough. Used for glTF primitives that name no material.
    pub fn gltf_default() -> Material {
        Material {
            name: "glTF default".to_string(),
            base_color_factor: Vec4::ONE,
            base_color_texture: None,
            metallic_factor: 1.0,
            roughness_factor: 1.0,
            metallic_roughness_texture: None,
            normal_texture: None,
            normal_scale: 1.0,
            occlusion_texture: None,
            occlusion_strength: 1.0,
            emissive_factor: Vec3::ZERO,
            emissive_strength: 1.0,
            emissive_texture: None,
            alpha_mode: AlphaMode::Opaque,
            double_sided: false,
            unlit: false,
            specular: Specular::default(),
            transmission: Transmission::default(),
        }
    }

    /// The material of scene-file meshes that name none: a light grey dielectric.
    pub fn scene_default() -> Material {
        Material {
            name: "default".to_string(),
            base_color_factor: Vec4::new(0.8, 0.8, 0.8, 1.0),
            metallic_factor: 0.0,
            roughness_factor: 0.5,
            ..Material::gltf_default()
        }
    }

    /// Whether the material is drawn with the blended ones, after opaque geometry: alpha
    /// mode Blend, or transmission, where what is behind shows through.
    pub fn drawn_blended(&self) -> bool {
        self.alpha_mode == AlphaMode::Blend || self.transmission.transmits()
    }

    pub fn textures(&self) -> impl Iterator<Item = &TextureSlot> {
        [
            &self.base_color_texture,
            &self.metallic_roughness_texture,
            &self.normal_texture,
            &self.occlusion_texture,
            &self.emissive_texture,
            &self.specular.texture,
            &self.specular.color_texture,
            &self.transmission.texture,
            &self.transmission.thickness_texture,
        ]
        .into_iter()
        .flatten()
    }
}
