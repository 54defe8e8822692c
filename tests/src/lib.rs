//! Helpers shared by the workspace-level tests.

use std::path::PathBuf;

/// The repository root.
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every shipped graph file, sorted.
pub fn shipped_graphs() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(root().join("graphs"))
        .expect("graphs/ exists")
        .map(|e| e.expect("readable").path())
        .filter(|p| p.to_string_lossy().ends_with(".graph.ron"))
        .collect();
    out.sort();
    out
}
