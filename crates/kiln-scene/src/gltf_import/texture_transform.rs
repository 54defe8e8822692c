//! `KHR_texture_transform` on a texture reference: which UV set it reads, and the affine
//! map applied to those UVs. Every number must be finite, as for node transforms.

use crate::error::{SceneError, SceneErrorKind};
use crate::material::UvTransform;
use glam::Vec2;
use gltf::json::extensions::texture::TextureTransform;
use std::path::Path;

/// Where a texture slot reads.
pub struct Placement {
    pub uv_set: u32,
    pub transform: UvTransform,
}

/// The placement of a plain texture info (base color, metallic-roughness, emissive).
pub fn info_placement(
    info: &gltf::texture::Info,
    path: &Path,
    what: &str,
) -> Result<Placement, SceneError> {
    match info.texture_transform() {
        Some(t) => checked(
            t.tex_coord().unwrap_or(info.tex_coord()),
            UvTransform {
                offset: Vec2::from(t.offset()),
                rotation: t.rotation(),
                scale: Vec2::from(t.scale()),
            },
            path,
            what,
        ),
        None => Ok(Placement {
            uv_set: info.tex_coord(),
            transform: UvTransform::IDENTITY,
        }),
    }
}

/// The placement from the extension's JSON object, for the texture references whose
/// extension the `gltf` crate leaves unparsed (normal and occlusion textures).
pub fn placement_from_json(
    tex_coord: u32,
    json: Option<&serde_json::Value>,
    path: &Path,
    what: &str,
) -> Result<Placement, SceneError> {
    let Some(json) = json else {
        return Ok(Placement {
            uv_set: tex_coord,
            transform: UvTransform::IDENTITY,
        });
    };
    let t: TextureTransform = serde_json::from_value(json.clone()).map_err(|e| {
        SceneError::new(
            path,
            SceneErrorKind::Gltf(format!("{what}: bad KHR_texture_transform: {e}")),
        )
    })?;
    checked(
        t.tex_coord.unwrap_or(tex_coord),
        UvTransform {
            offset: Vec2::from(t.offset.0),
            rotation: t.rotation.0,
            scale: Vec2::from(t.scale.0),
        },
        path,
        what,
    )
}

fn checked(
    uv_set: u32,
    transform: UvTransform,
    path: &Path,
    what: &str,
) -> Result<Placement, SceneError> {
    let UvTransform {
        offset,
        rotation,
        scale,
    } = transform;
    if !offset.is_finite() || !rotation.is_finite() || !scale.is_finite() {
        return Err(SceneError::new(
            path,
            SceneErrorKind::NonFinite(format!(
                "{what}: KHR_texture_transform is not finite (offset {offset}, rotation {rotation}, scale {scale})"
            )),
        ));
    }
    Ok(Placement { uv_set, transform })
}
