//! The material extensions that change how a surface reflects and transmits light:
//! `KHR_materials_ior`, `KHR_materials_specular`, `KHR_materials_transmission` and
//! `KHR_materials_volume`. Every number is checked against the range its extension's schema
//! gives, so that a hostile file gets an error naming the material and the property instead
//! of a NaN or a negative reflectance on the GPU.

use crate::error::{SceneError, SceneErrorKind};
use crate::material::{Specular, TextureSlot, Transmission};
use crate::texture::ColorSpace;
use glam::Vec3;
use std::path::Path;

/// Turns a texture reference of the named slot into a scene texture slot.
pub type SlotReader<'s, 'a> =
    dyn FnMut(gltf::texture::Info<'a>, &str, ColorSpace) -> Result<TextureSlot, SceneError> + 's;

fn out_of_range(
    path: &Path,
    label: &str,
    what: &str,
    value: impl std::fmt::Debug,
    range: &str,
) -> SceneError {
    SceneError::new(
        path,
        SceneErrorKind::Gltf(format!("{label}: {what} is {value:?}, not {range}")),
    )
}

fn check(
    ok: bool,
    path: &Path,
    label: &str,
    what: &str,
    value: impl std::fmt::Debug,
    range: &str,
) -> Result<(), SceneError> {
    if ok {
        Ok(())
    } else {
        Err(out_of_range(path, label, what, value, range))
    }
}

fn unit(v: f32) -> bool {
    (0.0..=1.0).contains(&v)
}

/// The dielectric reflectance of material `m` (`label` names it in errors).
pub fn specular<'a>(
    m: &gltf::Material<'a>,
    path: &Path,
    label: &str,
    slot: &mut SlotReader<'_, 'a>,
) -> Result<Specular, SceneError> {
    let mut out = Specular::default();
    if let Some(ior) = m.ior() {
        // The schema allows 0 (a reflectance of 1, from specular-glossiness conversions) or
        // at least 1: below 1 the surface would be less dense than the air around it.
        check(
            ior == 0.0 || (ior.is_finite() && ior >= 1.0),
            path,
            label,
            "KHR_materials_ior ior",
            ior,
            "0 or a finite number of at least 1",
        )?;
        out.ior = ior;
    }
    if let Some(s) = m.specular() {
        let factor = s.specular_factor();
        check(
            unit(factor),
            path,
            label,
            "KHR_materials_specular specularFactor",
            factor,
            "in [0, 1]",
        )?;
        let color = s.specular_color_factor();
        check(
            color.iter().all(|c| c.is_finite() && *c >= 0.0),
            path,
            label,
            "KHR_materials_specular specularColorFactor",
            color,
            "three finite numbers of at least 0",
        )?;
        out.factor = factor;
        out.color_factor = Vec3::from(color);
        out.texture = s
            .specular_texture()
            .map(|t| slot(t, "specularTexture", ColorSpace::Linear))
            .transpose()?;
        out.color_texture = s
            .specular_color_texture()
            .map(|t| slot(t, "specularColorTexture", ColorSpace::Srgb))
            .transpose()?;
    }
    Ok(out)
}

/// The light that passes through material `m`, and its volume's attenuation.
pub fn transmission<'a>(
    m: &gltf::Material<'a>,
    path: &Path,
    label: &str,
    slot: &mut SlotReader<'_, 'a>,
) -> Result<Transmission, SceneError> {
    let mut out = Transmission::default();
    if let Some(t) = m.transmission() {
        let factor = t.transmission_factor();
        check(
            unit(factor),
            path,
            label,
            "KHR_materials_transmission transmissionFactor",
            factor,
            "in [0, 1]",
        )?;
        out.factor = factor;
        out.texture = t
            .transmission_texture()
            .map(|t| slot(t, "transmissionTexture", ColorSpace::Linear))
            .transpose()?;
    }
    if let Some(v) = m.volume() {
        let thickness = v.thickness_factor();
        check(
            thickness.is_finite() && thickness >= 0.0,
            path,
            label,
            "KHR_materials_volume thicknessFactor",
            thickness,
            "a finite number of at least 0",
        )?;
        let distance = v.attenuation_distance();
        // Infinite, the default, is no attenuation.
        check(
            distance > 0.0,
            path,
            label,
            "KHR_materials_volume attenuationDistance",
            distance,
            "a positive number",
        )?;
        let color = v.attenuation_color();
        check(
            color.iter().all(|c| unit(*c)),
            path,
            label,
            "KHR_materials_volume attenuationColor",
            color,
            "three numbers in [0, 1]",
        )?;
        out.thickness_factor = thickness;
        out.attenuation_distance = distance;
        out.attenuation_color = Vec3::from(color);
        out.thickness_texture = v
            .thickness_texture()
            .map(|t| slot(t, "thicknessTexture", ColorSpace::Linear))
            .transpose()?;
    }
    Ok(out)
}
