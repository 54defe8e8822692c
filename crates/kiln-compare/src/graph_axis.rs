//! The `graph=a.graph.ron,b.graph.ron` axis of a sweep: each value a graph file that
//! extends the input graph (or is the input), such as one that rewires a chain so the
//! compiler culls part of it. Each file is checked before anything is rendered: it must be
//! readable under the rules for a graph named on the command line (a regular file within
//! the size limit), load with its bases inside its project root, and have the input among
//! the files its `extends` chain reads.

use crate::rendered::Failure;
use kiln_graph::{Diagnostics, FsLoader, Sources};
use std::path::Path;

/// Check one value of a graph axis against the input graph.
pub fn check(point: &Path, input: &Path) -> Result<(), Failure> {
    let what = format!("--sweep graph={}", point.display());
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let loaded = kiln_graph::load_graph(point, &mut FsLoader, &mut sources, &mut diags);
    if loaded.is_none() || diags.has_errors() {
        let (report, io) = crate::rendered::error_report(&diags, &sources);
        let text = format!("{what}: {report}");
        return Err(if io {
            Failure::Environment(text)
        } else {
            Failure::Input(text)
        });
    }
    let input_id = std::fs::canonicalize(input)
        .map_err(|e| Failure::Environment(format!("cannot read `{}`: {e}", input.display())))?;
    let reaches_input = sources
        .files()
        .any(|(_, file)| std::fs::canonicalize(&file.name).is_ok_and(|id| id == input_id));
    if !reaches_input {
        return Err(Failure::Input(format!(
            "{what}: the graph does not extend `{}`; each value of a graph axis is a graph \
             file whose `extends` chain reaches the input graph",
            input.display()
        )));
    }
    Ok(())
}

/// How a graph file is labelled in a plot: its file name without `.graph.ron`.
pub fn label(path: &str) -> String {
    let name = Path::new(path)
        .file_name()
        .map_or_else(|| path.to_string(), |n| n.to_string_lossy().into_owned());
    name.strip_suffix(".graph.ron").unwrap_or(&name).to_string()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::PathBuf;

    fn repo() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
    }

    #[test]
    fn a_graph_that_extends_the_input_passes_and_others_are_refused() {
        let input = repo().join("graphs/forward_plus.graph.ron");
        check(&repo().join("docs/sweeps/bloom/levels_3.graph.ron"), &input).unwrap();
        // The input itself is a point of its own axis.
        check(&input, &input).unwrap();
        // Another graph that does not extend it.
        let other = check(&repo().join("graphs/minimal.graph.ron"), &input).unwrap_err();
        assert_eq!(other.exit_code(), 1);
        assert!(
            other.message().contains("does not extend"),
            "{}",
            other.message()
        );
        // A missing file is an unreadable input.
        let missing = check(&repo().join("graphs/nope.graph.ron"), &input).unwrap_err();
        assert_eq!(missing.exit_code(), 2, "{}", missing.message());
        assert!(missing.message().contains("nope.graph.ron"));
    }

    #[test]
    fn labels_are_file_names() {
        assert_eq!(label("docs/sweeps/bloom/levels_3.graph.ron"), "levels_3");
        assert_eq!(label("x.ron"), "x.ron");
    }
}
