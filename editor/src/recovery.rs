//! Autosave: unsaved edits are written to a recovery file beside the graph, so a crash or a
//! kill loses at most the last few seconds. On start the editor offers to recover from it.
//! The file is written atomically, so a kill during an autosave leaves the previous
//! recovery file whole.

use crate::document::{Document, DocumentFiles};
use crate::layout_file::NodeLayout;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

pub fn recovery_path(graph: &Path) -> PathBuf {
    let name = graph
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    graph.with_file_name(format!(".{name}.kiln-recovery"))
}

/// What a recovery file holds: the unsaved document and the files it belongs to.
#[derive(Debug, PartialEq, Serialize, Deserialize)]
struct RecoveryFile {
    graph_path: PathBuf,
    scene_path: PathBuf,
    graph: String,
    scene: Option<String>,
    layout: NodeLayout,
}

pub fn write(files: &DocumentFiles, doc: &Document) -> std::io::Result<()> {
    let file = RecoveryFile {
        graph_path: files.graph.clone(),
        scene_path: files.scene.clone(),
        graph: doc.graph.clone(),
        scene: doc.scene.clone(),
        layout: doc.layout.clone(),
    };
    let text = ron::ser::to_string(&file).map_err(std::io::Error::other)?;
    crate::save::write_atomic(&files.recovery(), text.as_bytes())
}

/// The document of a recovery file left for these files, if there is one that reads.
pub fn read(files: &DocumentFiles) -> Option<Result<Document, String>> {
    let path = files.recovery();
    let text = std::fs::read_to_string(&path).ok()?;
    let file: RecoveryFile = match ron::from_str(&text) {
        Ok(f) => f,
        Err(e) => return Some(Err(format!("{}: {e}", path.display()))),
    };
    if file.scene_path != files.scene {
        return Some(Err(format!(
            "{} was saved for the scene {}, not {}",
            path.display(),
            file.scene_path.display(),
            files.scene.display()
        )));
    }
    Some(Ok(Document {
        graph: file.graph,
        scene: file.scene,
        layout: file.layout,
    }))
}

pub fn discard(files: &DocumentFiles) {
    let _ = std::fs::remove_file(files.recovery());
}
