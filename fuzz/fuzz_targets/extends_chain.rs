#![no_main]

//! `extends` chains over a fuzzed set of files held in memory: no real file system is
//! touched. The input is split at 0xFF bytes into up to four files: the graph loaded,
//! two bases beside and below it, and one outside its folder, which every read must
//! refuse. Each is parsed and composed, the result compiled, and every output form
//! rendered; nothing may panic, and a diagnostic may never show the outside file.

use kiln_graph::report::{plan_to_dot, plan_to_text, render_diagnostics, DiagnosticFormat};
use kiln_graph::{compile, load_graph, CompileOptions, Diagnostics, GraphLoader, Sources};
use libfuzzer_sys::fuzz_target;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

const NAMES: [&str; 4] = [
    "root/g.graph.ron",
    "root/a.graph.ron",
    "root/dir/b.graph.ron",
    "outside.graph.ron",
];

/// The bytes of the file outside the root start with this, so a leak is easy to see.
const OUTSIDE_MARK: &str = "OUTSIDE-BYTES";

struct Files(HashMap<PathBuf, Vec<u8>>);

impl GraphLoader for Files {
    fn read(&mut self, path: &Path) -> std::io::Result<Vec<u8>> {
        let folded = kiln_graph::contained_read::fold(path).unwrap_or_else(|| path.to_path_buf());
        self.0
            .get(&folded)
            .cloned()
            .ok_or_else(|| std::io::Error::from(std::io::ErrorKind::NotFound))
    }
}

fuzz_target!(|data: &[u8]| {
    let mut files = HashMap::new();
    for (i, part) in data.split(|&b| b == 0xFF).take(NAMES.len()).enumerate() {
        let mut bytes = part.to_vec();
        if i == 3 {
            bytes.splice(0..0, OUTSIDE_MARK.bytes());
        }
        files.insert(PathBuf::from(NAMES[i]), bytes);
    }
    let mut loader = Files(files);
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let plan = load_graph(Path::new(NAMES[0]), &mut loader, &mut sources, &mut diags)
        .and_then(|desc| compile(&desc, &CompileOptions::default(), &mut diags));
    for format in [DiagnosticFormat::Human, DiagnosticFormat::Json, DiagnosticFormat::Github] {
        let out = render_diagnostics(&diags.items, &sources, format);
        assert!(!out.contains(OUTSIDE_MARK), "a diagnostic shows the outside file");
    }
    if let Some(plan) = plan {
        let _ = plan_to_text(&plan);
        let _ = plan_to_dot(&plan);
        let _ = plan.to_json();
    }
});
