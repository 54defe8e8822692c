//! Opening a glTF or GLB file: parse, then the checks the `gltf` crate either skips or can
//! panic on, then its own validation.

use crate::error::{SceneError, SceneErrorKind};
use crate::guard::catch_panic;
use gltf::json;
use std::path::Path;

/// The extensions this loader implements. A file that requires any other is refused.
pub const SUPPORTED_EXTENSIONS: &[&str] = &[
    "KHR_lights_punctual",
    "KHR_materials_emissive_strength",
    "KHR_materials_ior",
    "KHR_materials_specular",
    "KHR_materials_transmission",
    "KHR_materials_unlit",
    "KHR_materials_volume",
    "KHR_mesh_quantization",
    "KHR_texture_transform",
];

/// Parses and validates the file's JSON; `blob` is the GLB binary chunk, if any.
pub fn open(bytes: &[u8], path: &Path) -> Result<(gltf::Document, Option<Vec<u8>>), SceneError> {
    let parsed = catch_panic(|| gltf::Gltf::from_slice_without_validation(bytes))
        .map_err(|m| SceneError::new(path, SceneErrorKind::Panicked(m)))?
        .map_err(|e| SceneError::new(path, SceneErrorKind::Gltf(e.to_string())))?;
    let gltf::Gltf { document, blob } = parsed;
    let mut root = document.into_json();
    check_required_extensions(&root, path)?;
    // The `gltf` crate's validation refuses required extensions it has no parser of its own
    // for (KHR_materials_specular and KHR_materials_volume in 1.4, although it reads them;
    // KHR_mesh_quantization, which this loader reads itself): every required extension is
    // one this loader implements by now, so the list has done its work.
    root.extensions_required
        .retain(|e| json::extensions::ENABLED_EXTENSIONS.contains(&e.as_str()));
    check_position_accessors(&root, path)?;
    let document = catch_panic(|| gltf::Document::from_json(root))
        .map_err(|m| SceneError::new(path, SceneErrorKind::Panicked(m)))?
        .map_err(|e| validation_error(e, path))?;
    Ok((document, blob))
}

fn check_required_extensions(root: &json::Root, path: &Path) -> Result<(), SceneError> {
    let unsupported: Vec<String> = root
        .extensions_required
        .iter()
        .filter(|e| !SUPPORTED_EXTENSIONS.contains(&e.as_str()))
        .cloned()
        .collect();
    if unsupported.is_empty() {
        Ok(())
    } else {
        Err(SceneError::new(
            path,
            SceneErrorKind::UnsupportedExtensions(unsupported),
        ))
    }
}

/// The `gltf` crate's validation indexes the accessor list with each primitive's POSITION
/// index unchecked, so an index past the end would panic there; report it first.
fn check_position_accessors(root: &json::Root, path: &Path) -> Result<(), SceneError> {
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, primitive) in mesh.primitives.iter().enumerate() {
            let position = json::validation::Checked::Valid(json::mesh::Semantic::Positions);
            if let Some(index) = primitive.attributes.get(&position)
                && index.value() >= root.accessors.len()
            {
                return Err(SceneError::new(
                    path,
                    SceneErrorKind::OutOfRange(format!(
                        "meshes[{m}].primitives[{p}].attributes.POSITION is accessor {} but the file has {} accessors",
                        index.value(),
                        root.accessors.len()
                    )),
                ));
            }
        }
    }
    Ok(())
}

fn validation_error(error: gltf::Error, path: &Path) -> SceneError {
    use json::validation::Error as V;
    let gltf::Error::Validation(problems) = error else {
        return SceneError::new(path, SceneErrorKind::Gltf(error.to_string()));
    };
    let describe = |(at, e): &(json::Path, V)| {
        let what = match e {
            V::IndexOutOfBounds => "index out of range",
            V::Invalid => "invalid value",
            V::Missing => "missing",
            V::Oversize => "too large",
            V::Unsupported => "unsupported",
        };
        format!("`{at}`: {what}")
    };
    let out_of_range: Vec<String> = problems
        .iter()
        .filter(|(_, e)| matches!(e, V::IndexOutOfBounds))
        .map(|(at, _)| format!("`{at}` points past the end of its list"))
        .collect();
    if !out_of_range.is_empty() {
        return SceneError::new(path, SceneErrorKind::OutOfRange(out_of_range.join("; ")));
    }
    let all: Vec<String> = problems.iter().map(describe).collect();
    SceneError::new(path, SceneErrorKind::Gltf(all.join("; ")))
}
