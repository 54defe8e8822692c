//! A variant graph: one that `extends` a graph file and patches pass parameters, the form in
//! which a sweep renders each point and `kiln tune` writes its result. The variant is read
//! through `OverlayLoader` without being written to disk; the base and its own bases are
//! read from disk as usual (inside the same project root).

use kiln_graph::contained_read::{self, ReadRefusal};
use kiln_graph::{FsLoader, GraphLoader};
use std::path::{Path, PathBuf};

/// What a sweep or a tuned graph sets: a pass parameter, or a field of a resource's
/// declaration; a sweep also the graph itself (each value a graph file that extends the
/// input) or a field of the scene file.
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
pub enum Target {
    Param {
        pass: String,
        param: String,
    },
    Resource {
        resource: String,
        field: String,
    },
    /// `graph`: the graph each point extends, in place of the input.
    Graph,
    /// `scene:FIELD.FIELD...`: a field of the scene file, by its path of struct fields
    /// (`scene:environment.prefilter_samples`).
    Scene {
        path: Vec<String>,
    },
}

/// A pass, resource or field name: letters, digits, `_` and `-`.
fn is_name(s: &str) -> bool {
    !s.is_empty()
        && s.chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-')
}

impl Target {
    /// `PASS.PARAM`, `@RESOURCE.FIELD`, `graph` or `scene:FIELD.FIELD...`.
    pub fn parse(text: &str) -> Option<Target> {
        if text == "graph" {
            return Some(Target::Graph);
        }
        if let Some(rest) = text.strip_prefix("scene:") {
            let path: Vec<String> = rest.split('.').map(String::from).collect();
            return path
                .iter()
                .all(|s| is_name(s))
                .then_some(Target::Scene { path });
        }
        if let Some(rest) = text.strip_prefix('@') {
            let (resource, field) = rest.split_once('.')?;
            (is_name(resource) && is_name(field)).then(|| Target::Resource {
                resource: resource.to_string(),
                field: field.to_string(),
            })
        } else {
            let (pass, param) = text.split_once('.')?;
            (is_name(pass) && is_name(param)).then(|| Target::Param {
                pass: pass.to_string(),
                param: param.to_string(),
            })
        }
    }

    /// Whether its cost is paid per frame (passes, resources, the graph) rather than when
    /// the scene is built.
    pub fn is_per_frame(&self) -> bool {
        !matches!(self, Target::Scene { .. })
    }
}

impl std::fmt::Display for Target {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Target::Param { pass, param } => write!(f, "{pass}.{param}"),
            Target::Resource { resource, field } => write!(f, "@{resource}.{field}"),
            Target::Graph => write!(f, "graph"),
            Target::Scene { path } => write!(f, "scene:{}", path.join(".")),
        }
    }
}

/// A target and its value, written as graph text (`4`, `0.5`, `true`, `Fixed(1024, 1024)`).
#[derive(Clone, Debug, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
pub struct Setting {
    pub target: Target,
    pub value: String,
}

/// `pass.param=value ...`, for labels.
pub fn describe(settings: &[Setting]) -> String {
    let v: Vec<String> = settings
        .iter()
        .map(|s| format!("{}={}", s.target, s.value))
        .collect();
    v.join(" ")
}

/// The declarations of the resources `settings` change, as `(name, text)`: each one's
/// declaration in `graph` (or the base that makes it) with the fields set.
pub fn resource_declarations(
    graph: &Path,
    settings: &[Setting],
) -> Result<Vec<(String, String)>, String> {
    let mut changed: Vec<(&str, Vec<(&str, &str)>)> = Vec::new();
    for s in settings {
        if let Target::Resource { resource, field } = &s.target {
            match changed.iter_mut().find(|(r, _)| r == resource) {
                Some((_, fields)) => fields.push((field, &s.value)),
                None => changed.push((resource, vec![(field, &s.value)])),
            }
        }
    }
    if changed.is_empty() {
        return Ok(Vec::new());
    }
    let mut sources = kiln_graph::Sources::new();
    let mut diags = kiln_graph::Diagnostics::default();
    let desc = kiln_graph::load_graph(graph, &mut FsLoader, &mut sources, &mut diags)
        .ok_or_else(|| format!("{} does not load", graph.display()))?;
    changed
        .into_iter()
        .map(|(resource, fields)| {
            let declared = desc
                .resources
                .iter()
                .find(|r| &*r.name.value == resource)
                .ok_or_else(|| format!("the graph declares no resource `{resource}`"))?;
            let mut text = sources.slice(declared.span).to_string();
            for (field, value) in fields {
                text = kiln_graph::syntax::set(
                    &text,
                    &[kiln_graph::syntax::Step::Field(field.to_string())],
                    value,
                )
                .map_err(|e| format!("@{resource}.{field}={value}: {e}"))?;
            }
            Ok((resource.to_string(), text))
        })
        .collect()
}

/// The text of a graph named `name` that extends `base` (a path from the variant's folder)
/// and sets `settings`; `resources` are the changed declarations (`resource_declarations`).
pub fn variant_text(
    base: &str,
    name: &str,
    comment: &str,
    settings: &[Setting],
    resources: &[(String, String)],
) -> String {
    let mut passes: Vec<&str> = settings
        .iter()
        .filter_map(|s| match &s.target {
            Target::Param { pass, .. } => Some(pass.as_str()),
            _ => None,
        })
        .collect();
    passes.sort_unstable();
    passes.dedup();
    let quote = kiln_graph::syntax::string_literal;
    let mut text = format!(
        "// {comment}\nGraph(\n    extends: {},\n    name: {},\n",
        quote(base),
        quote(name)
    );
    if !resources.is_empty() {
        text.push_str("    resources: {\n");
        for (resource, declaration) in resources {
            text.push_str(&format!("        {}: {declaration},\n", quote(resource)));
        }
        text.push_str("    },\n");
    }
    text.push_str("    overrides: {\n");
    for pass in passes {
        let params: Vec<String> = settings
            .iter()
            .filter_map(|s| match &s.target {
                Target::Param { pass: p, param } if p == pass => {
                    Some(format!("{}: {}", quote(param), s.value))
                }
                _ => None,
            })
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
    fn a_variant_groups_its_settings_by_pass_and_redeclares_resources() {
        let param = |pass: &str, param: &str, value: &str| Setting {
            target: Target::Param {
                pass: pass.into(),
                param: param.into(),
            },
            value: value.into(),
        };
        let text = variant_text(
            "forward_plus.graph.ron",
            "fp_tuned",
            "tuned",
            &[
                param("gtao", "slices", "2"),
                param("clouds", "steps", "32"),
                param("gtao", "steps", "4"),
            ],
            &[(
                "shadow_map".into(),
                "Texture(format: Depth32Float, size: Fixed(1024, 1024), layers: 2)".into(),
            )],
        );
        assert!(
            text.contains("\"clouds\": Patch(params: {\"steps\": 32}),"),
            "{text}"
        );
        assert!(
            text.contains("\"gtao\": Patch(params: {\"slices\": 2, \"steps\": 4}),"),
            "{text}"
        );
        assert!(
            text.contains(
                "\"shadow_map\": Texture(format: Depth32Float, size: Fixed(1024, 1024), layers: 2),"
            ),
            "{text}"
        );
        kiln_graph::syntax::parse(&text, kiln_graph::source::FileId(0)).expect("it parses");
    }

    #[test]
    fn a_resource_field_is_set_in_its_declaration_from_the_base() {
        let graph =
            Path::new(env!("CARGO_MANIFEST_DIR")).join("../../graphs/forward_plus.graph.ron");
        let declared = resource_declarations(
            &graph,
            &[
                Setting {
                    target: Target::Resource {
                        resource: "shadow_map".into(),
                        field: "layers".into(),
                    },
                    value: "2".into(),
                },
                Setting {
                    target: Target::Resource {
                        resource: "shadow_map".into(),
                        field: "size".into(),
                    },
                    value: "Fixed(1024, 1024)".into(),
                },
            ],
        )
        .unwrap();
        assert_eq!(
            declared,
            vec![(
                "shadow_map".to_string(),
                "Texture(format: Depth32Float, size: Fixed(1024, 1024), layers: 2)".to_string()
            )]
        );
        let missing = Setting {
            target: Target::Resource {
                resource: "nope".into(),
                field: "layers".into(),
            },
            value: "2".into(),
        };
        assert!(resource_declarations(&graph, &[missing]).is_err());
    }
}
