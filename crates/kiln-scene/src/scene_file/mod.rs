//! `*.scene.ron`: scenes as RON text. The format is described, with an example for
//! every construct, in docs/scene-format.md.

mod build;
mod checked;
mod desc;
mod locate;

use crate::error::{Position, SceneError, SceneErrorKind};
use crate::guard::catch_panic;
use crate::progress::LoadProgress;
use crate::scene::Scene;
use ron::extensions::Extensions;
use std::path::Path;

/// Reads and builds a scene file. Paths inside it are relative to its folder.
pub fn load_scene_file(path: &Path) -> Result<Scene, SceneError> {
    load_scene_file_with_progress(path, &LoadProgress::default())
}

/// [`load_scene_file`], counting its work in `progress`.
pub fn load_scene_file_with_progress(
    path: &Path,
    progress: &LoadProgress,
) -> Result<Scene, SceneError> {
    let bytes = std::fs::read(path).map_err(|e| SceneError::new(path, SceneErrorKind::Read(e)))?;
    let text = String::from_utf8(bytes).map_err(|e| {
        SceneError::new(
            path,
            SceneErrorKind::Ron(format!("the file is not UTF-8 text: {e}")),
        )
    })?;
    parse_scene_text_with_progress(&text, path, progress)
}

/// Builds a scene from scene-file text; `path` names it in errors and anchors its relative
/// paths.
pub fn parse_scene_text(text: &str, path: &Path) -> Result<Scene, SceneError> {
    parse_scene_text_with_progress(text, path, &LoadProgress::default())
}

/// [`parse_scene_text`], counting its work (the files it reads) in `progress`.
pub fn parse_scene_text_with_progress(
    text: &str,
    path: &Path,
    progress: &LoadProgress,
) -> Result<Scene, SceneError> {
    // `Some(...)` may be left out around optional values.
    let options = ron::Options::default().with_default_extension(Extensions::IMPLICIT_SOME);
    let desc = catch_panic(|| options.from_str::<desc::SceneDesc>(text))
        .map_err(|m| SceneError::new(path, SceneErrorKind::Panicked(m)))?
        .map_err(|e| {
            let message = e.code.to_string();
            let position = Position {
                line: e.span.start.line,
                column: e.span.start.col,
            };
            let kind = if message.contains(checked::NOT_FINITE) {
                SceneErrorKind::NonFinite(message)
            } else {
                SceneErrorKind::Ron(message)
            };
            SceneError::at(path, Some(position), kind)
        })?;
    build::build(desc, text, path, progress)
}
