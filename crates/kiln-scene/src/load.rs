//! One entry point for every scene file type, chosen by the file name.

use crate::error::{SceneError, SceneErrorKind};
use crate::gltf_import::load_gltf;
use crate::scene::Scene;
use crate::scene_file::load_scene_file;
use std::path::Path;

/// Loads a `*.scene.ron` (any `.ron`), `.gltf` or `.glb` file.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if name.ends_with(".ron") {
        load_scene_file(path)
    } else if name.ends_with(".gltf") || name.ends_with(".glb") {
        load_gltf(path)
    } else {
        Err(SceneError::new(path, SceneErrorKind::UnknownFileType))
    }
}
