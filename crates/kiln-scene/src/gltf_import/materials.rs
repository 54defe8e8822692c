//! glTF materials to scene materials, decoding their textures.

use super::GltfFile;
use super::images::ImageCache;
use super::material_extensions;
use super::texture_transform::{Placement, info_placement, placement_from_json};
use crate::error::SceneError;
use crate::material::{AlphaMode, Filter, Material, Sampler, TextureSlot, Wrap};
use crate::scene::Scene;
use crate::texture::ColorSpace;
use glam::{Vec3, Vec4};

/// Adds every material of the file; returns their scene indices in file order.
pub fn import(file: &GltfFile, scene: &mut Scene) -> Result<Vec<usize>, SceneError> {
    let mut images = ImageCache::default();
    let mut indices = Vec::new();
    for m in file.document.materials() {
        let material = convert(file, &m, &mut images, scene)?;
        scene.materials.push(material);
        indices.push(scene.materials.len() - 1);
    }
    images.decode_pending(file, scene, file.decode_threads)?;
    images.count_unused_as_done(file);
    Ok(indices)
}

fn convert<'a>(
    file: &'a GltfFile,
    m: &gltf::Material<'a>,
    images: &mut ImageCache,
    scene: &mut Scene,
) -> Result<Material, SceneError> {
    let pbr = m.pbr_metallic_roughness();
    let label = match m.name() {
        Some(name) => format!("material {} (`{name}`)", m.index().unwrap_or(0)),
        None => format!("material {}", m.index().unwrap_or(0)),
    };
    let mut slot = |texture: gltf::Texture, placement: Placement, color_space: ColorSpace| {
        let index = images.texture(file, texture.source(), color_space, scene)?;
        Ok::<_, SceneError>(TextureSlot {
            texture: index,
            uv_set: placement.uv_set,
            transform: placement.transform,
            sampler: sampler(&texture.sampler()),
        })
    };
    let placement = |slot_name: &str, tex_coord: u32, json: Option<&serde_json::Value>| {
        placement_from_json(tex_coord, json, file.path, &format!("{label} {slot_name}"))
    };
    // The `gltf` crate reads the extension only on plain texture infos: the normal and
    // occlusion textures' copy is read from their JSON.
    let normal = m.normal_texture();
    let normal_texture = match &normal {
        Some(t) => Some(slot(
            t.texture(),
            placement(
                "normalTexture",
                t.tex_coord(),
                t.extension_value("KHR_texture_transform"),
            )?,
            ColorSpace::Linear,
        )?),
        None => None,
    };
    let occlusion = m.occlusion_texture();
    let occlusion_texture = match &occlusion {
        Some(t) => Some(slot(
            t.texture(),
            placement(
                "occlusionTexture",
                t.tex_coord(),
                t.extension_value("KHR_texture_transform"),
            )?,
            ColorSpace::Linear,
        )?),
        None => None,
    };
    // Every other slot is a plain texture info.
    let mut info_slot = |t: gltf::texture::Info<'a>, slot_name: &str, color_space: ColorSpace| {
        let at = info_placement(&t, file.path, &format!("{label} {slot_name}"))?;
        slot(t.texture(), at, color_space)
    };
    let base_color_texture = pbr
        .base_color_texture()
        .map(|t| info_slot(t, "baseColorTexture", ColorSpace::Srgb))
        .transpose()?;
    let metallic_roughness_texture = pbr
        .metallic_roughness_texture()
        .map(|t| info_slot(t, "metallicRoughnessTexture", ColorSpace::Linear))
        .transpose()?;
    let emissive_texture = m
        .emissive_texture()
        .map(|t| info_slot(t, "emissiveTexture", ColorSpace::Srgb))
        .transpose()?;
    let specular = material_extensions::specular(m, file.path, &label, &mut info_slot)?;
    let transmission = material_extensions::transmission(m, file.path, &label, &mut info_slot)?;
    let emissive_strength = m.emissive_strength().unwrap_or(1.0);
    if !emissive_strength.is_finite() || emissive_strength < 0.0 {
        return Err(SceneError::new(
            file.path,
            crate::error::SceneErrorKind::Gltf(format!(
                "{label}: KHR_materials_emissive_strength is {emissive_strength}, not a finite number of at least 0"
            )),
        ));
    }
    let alpha_mode = match m.alpha_mode() {
        gltf::material::AlphaMode::Opaque => AlphaMode::Opaque,
        gltf::material::AlphaMode::Mask => AlphaMode::Mask {
            cutoff: m.alpha_cutoff().unwrap_or(0.5),
        },
        gltf::material::AlphaMode::Blend => AlphaMode::Blend,
    };
    Ok(Material {
        name: m.name().map_or_else(
            || format!("material {}", m.index().unwrap_or(0)),
            str::to_string,
        ),
        base_color_factor: Vec4::from(pbr.base_color_factor()),
        base_color_texture,
        metallic_factor: pbr.metallic_factor(),
        roughness_factor: pbr.roughness_factor(),
        metallic_roughness_texture,
        normal_texture,
        normal_scale: normal.as_ref().map_or(1.0, |n| n.scale()),
        occlusion_texture,
        occlusion_strength: occlusion.as_ref().map_or(1.0, |o| o.strength()),
        emissive_factor: Vec3::from(m.emissive_factor()),
        emissive_strength,
        emissive_texture,
        alpha_mode,
        double_sided: m.double_sided(),
        unlit: m.unlit(),
        specular,
        transmission,
    })
}

fn sampler(s: &gltf::texture::Sampler) -> Sampler {
    use gltf::texture::{MagFilter, MinFilter, WrappingMode};
    let wrap = |w: WrappingMode| match w {
        WrappingMode::ClampToEdge => Wrap::ClampToEdge,
        WrappingMode::MirroredRepeat => Wrap::MirroredRepeat,
        WrappingMode::Repeat => Wrap::Repeat,
    };
    let mag_filter = match s.mag_filter() {
        Some(MagFilter::Nearest) => Filter::Nearest,
        Some(MagFilter::Linear) | None => Filter::Linear,
    };
    let (min_filter, mipmap_filter) = match s.min_filter() {
        Some(MinFilter::Nearest) => (Filter::Nearest, None),
        Some(MinFilter::Linear) => (Filter::Linear, None),
        Some(MinFilter::NearestMipmapNearest) => (Filter::Nearest, Some(Filter::Nearest)),
        Some(MinFilter::LinearMipmapNearest) => (Filter::Linear, Some(Filter::Nearest)),
        Some(MinFilter::NearestMipmapLinear) => (Filter::Nearest, Some(Filter::Linear)),
        Some(MinFilter::LinearMipmapLinear) | None => (Filter::Linear, Some(Filter::Linear)),
    };
    Sampler {
        wrap_u: wrap(s.wrap_s()),
        wrap_v: wrap(s.wrap_t()),
        mag_filter,
        min_filter,
        mipmap_filter,
    }
}
