//! The document the editor edits: the graph file's text, the scene file's text and the
//! canvas layout. It is all the undo history stores, so it holds no GPU state and nothing
//! derived; everything else is rebuilt from it.

use crate::layout_file::NodeLayout;
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, PartialEq)]
pub struct Document {
    pub graph: String,
    /// `None` when the scene is a glTF file, which the editor shows but does not edit.
    pub scene: Option<String>,
    pub layout: NodeLayout,
}

/// Where the document lives on disk.
#[derive(Clone, Debug, PartialEq)]
pub struct DocumentFiles {
    pub graph: PathBuf,
    pub scene: PathBuf,
}

impl DocumentFiles {
    /// The sidecar file the canvas positions are kept in, next to the graph, so that the
    /// graph file itself holds only the frame: `forward_plus.graph.ron` keeps its layout
    /// in `forward_plus.layout.ron`.
    pub fn layout(&self) -> PathBuf {
        layout_path(&self.graph)
    }

    /// The recovery file unsaved edits are autosaved to.
    pub fn recovery(&self) -> PathBuf {
        crate::recovery::recovery_path(&self.graph)
    }

    pub fn scene_is_text(&self) -> bool {
        is_scene_text(&self.scene)
    }
}

pub fn layout_path(graph: &Path) -> PathBuf {
    let name = graph
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let stem = name
        .strip_suffix(".graph.ron")
        .or_else(|| name.strip_suffix(".ron"))
        .unwrap_or(&name);
    graph.with_file_name(format!("{stem}.layout.ron"))
}

/// Scene files the editor can write back: `*.scene.ron`, not glTF.
pub fn is_scene_text(path: &Path) -> bool {
    path.extension().is_some_and(|e| e == "ron")
}
