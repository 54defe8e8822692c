//! One entry point for every scene file type, chosen by the file name.

use crate::error::{SceneError, SceneErrorKind};
use crate::gltf_import::load_gltf_with_progress;
use crate::progress::LoadProgress;
use crate::scene::Scene;
use crate::scene_file::load_scene_file_with_progress;
use std::path::Path;

/// Loads a `*.scene.ron` (any `.ron`), `.gltf` or `.glb` file.
pub fn load(path: &Path) -> Result<Scene, SceneError> {
    load_with_progress(path, &LoadProgress::default())
}

/// [`load`], counting its work in `progress` for a window that shows it.
pub fn load_with_progress(path: &Path, progress: &LoadProgress) -> Result<Scene, SceneError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default();
    if name.ends_with(".ron") {
        load_scene_file_with_progress(path, progress)
    } else if name.ends_with(".gltf") || name.ends_with(".glb") {
        load_gltf_with_progress(path, progress)
    } else {
        Err(SceneError::new(path, SceneErrorKind::UnknownFileType))
    }
}
