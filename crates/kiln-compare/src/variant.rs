//! A variant graph: one that `extends` a graph file and patches pass parameters, the form in
//! which a sweep renders each point and `kiln tune` writes its result. The variant is read
//! through `OverlayLoader` without being written to disk; the base and its own bases are
//! read from disk as usual (inside the same project root).

use kiln_graph::contained_read::{self, ReadRefusal};
use kiln_graph::{FsLoader, GraphLoader};
use std::path::{Path, PathBuf};

/// One parameter set on one pass: the value is written as graph text (`4`, `0.5`,
/// `true`, `U32(1)`).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
pub struct ParamSetting {
    pub pass: String,
    pub param: String,
    pub value: String,
}

/// The text of a graph named `name` that extends `base` (a file name in the same folder)
/// and sets `settings`.
pub fn variant_text(base: &str, name: &str, comment: &str, settings: &[ParamSetting]) -> String {
    let mut passes: Vec<&str> = settings.iter().map(|s| s.pass.as_str()).collect();
    passes.sort_unstable();
    passes.dedup();
    let quote = kiln_graph::syntax::string_literal;
    let mut text = format!(
        "// {comment}\nGraph(\n    extends: {},\n    name: {},\n    overrides: {{\n",
        quote(base),
        quote(name)
    );
    for pass in passes {
        let params: Vec<String> = settings
            .iter()
            .filter(|s| s.pass == pass)
            .map(|s| format!("{}: {}", quote(&s.param), s.value))
            .collect();
        text.push_str(&format!(
            "        {}: Patch(params: {{{}}}),\n",
            quote(pass),
            params.join(", ")
        ));
    }
    text.push_str("    },\n)\n");
    text
}

/// Reads one graph file from memory and everything else from disk, with the file system's
/// containment rules.
pub struct OverlayLoader {
    pub path: PathBuf,
    pub text: String,
    disk: FsLoader,
}

impl OverlayLoader {
    pub fn new(path: PathBuf, text: String) -> OverlayLoader {
        OverlayLoader {
            path,
            text,
            disk: FsLoader,
        }
    }

    fn is_overlay(&self, path: &Path) -> bool {
        contained_read::fold(path) == contained_read::fold(&self.path)
    }
}

impl GraphLoader for OverlayLoader {
    fn read(&mut self, path: &Path) -> std::io::Result<Vec<u8>> {
        if self.is_overlay(path) {
            Ok(self.text.clone().into_bytes())
        } else {
            self.disk.read(path)
        }
    }

    fn identity(&mut self, path: &Path) -> PathBuf {
        if self.is_overlay(path) {
            // Not on disk: canonicalize its folder, which is.
            let folder = self.path.parent().unwrap_or(Path::new("."));
            let folder = std::fs::canonicalize(folder).unwrap_or_else(|_| folder.to_path_buf());
            folder.join(self.path.file_name().unwrap_or_default())
        } else {
            self.disk.identity(path)
        }
    }

    fn default_root(&mut self, graph: &Path) -> PathBuf {
        self.disk.default_root(graph)
    }

    fn read_named(&mut self, path: &Path, max_bytes: u64) -> Result<Vec<u8>, ReadRefusal> {
        if self.is_overlay(path) {
            Ok(self.text.clone().into_bytes())
        } else {
            self.disk.read_named(path, max_bytes)
        }
    }

    fn read_inside(
        &mut self,
        path: &Path,
        root: &Path,
        max_bytes: u64,
    ) -> Result<Vec<u8>, ReadRefusal> {
        self.disk.read_inside(path, root, max_bytes)
    }
}

/// Where a variant of `graph` is read from: beside it, so its `extends` names the base by
/// file name and stays inside the same root.
pub fn variant_path(graph: &Path, suffix: &str) -> PathBuf {
    let stem = graph
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let stem = stem.strip_suffix(".graph.ron").unwrap_or(&stem).to_string();
    graph.with_file_name(format!("{stem}.{suffix}.graph.ron"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_variant_groups_its_settings_by_pass() {
        let text = variant_text(
            "forward_plus.graph.ron",
            "fp_tuned",
            "tuned",
            &[
                ParamSetting {
                    pass: "gtao".into(),
                    param: "slices".into(),
                    value: "2".into(),
                },
                ParamSetting {
                    pass: "clouds".into(),
                    param: "steps".into(),
                    value: "32".into(),
                },
                ParamSetting {
                    pass: "gtao".into(),
                    param: "steps".into(),
                    value: "4".into(),
                },
            ],
        );
        assert!(
            text.contains("\"clouds\": Patch(params: {\"steps\": 32}),"),
            "{text}"
        );
        assert!(
            text.contains("\"gtao\": Patch(params: {\"slices\": 2, \"steps\": 4}),"),
            "{text}"
        );
        kiln_graph::syntax::parse(&text, kiln_graph::source::FileId(0)).expect("it parses");
    }
}
