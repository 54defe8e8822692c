//! The fuzz target `extends_chain`'s harness, on stable and in CI: random `extends` chains
//! over a set of files in memory, one of them outside the graph's folder. Nothing panics,
//! nothing outside is read, and no diagnostic shows the outside file.

use kiln_graph::report::{DiagnosticFormat, render_diagnostics};
use kiln_graph::synthetic::Rng;
use kiln_graph::{CompileOptions, Diagnostics, GraphLoader, Sources, compile, load_graph};
use proptest::prelude::*;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

const OUTSIDE_MARK: &str = "OUTSIDE-BYTES";

struct Files {
    files: HashMap<PathBuf, String>,
    read: Vec<PathBuf>,
}

impl GraphLoader for Files {
    fn read(&mut self, path: &Path) -> std::io::Result<Vec<u8>> {
        let folded = kiln_graph::contained_read::fold(path).unwrap_or_else(|| path.to_path_buf());
        self.read.push(folded.clone());
        self.files
            .get(&folded)
            .map(|t| t.clone().into_bytes())
            .ok_or_else(|| std::io::Error::from(std::io::ErrorKind::NotFound))
    }
}

const BASE: &str = r#"Graph(name: "base", output: "ldr", resources: {"ldr": Texture(format: Rgba8Unorm), "hdr": Texture(format: Rgba16Float)},
    passes: [Pass(name: "draw", kind: "fullscreen", shader: "d.wgsl", writes: {"hdr": Color(DontCare)}),
             Pass(name: "tonemap", kind: "fullscreen", shader: "t.wgsl", reads: {"hdr": Sampled}, writes: {"ldr": Color(DontCare)})])"#;

/// A variant of one of the targets, with a random change.
fn variant(rng: &mut Rng, target: &str) -> String {
    let change = match rng.below(5) {
        0 => r#"remove_passes: ["draw"],"#,
        1 => r#"overrides: {"draw": Patch(when: Has(Fog))},"#,
        2 => r#"name: "v","#,
        3 => r#"resources: {"hdr": Texture(format: Rgba8Unorm)},"#,
        _ => "",
    };
    format!("Graph(extends: \"{target}\", {change})")
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn extends_chains_in_memory_stay_inside_and_never_panic(seed in any::<u64>()) {
        let mut rng = Rng::new(seed);
        let targets = ["a.graph.ron", "dir/b.graph.ron", "../b.graph.ron", "../outside.graph.ron", "g.graph.ron", "/abs.graph.ron", "dir/../a.graph.ron"];
        let mut files = HashMap::new();
        for name in ["root/g.graph.ron", "root/a.graph.ron", "root/dir/b.graph.ron"] {
            let target = targets[rng.below(targets.len())];
            let text = if rng.chance(30) { BASE.to_string() } else { variant(&mut rng, target) };
            files.insert(PathBuf::from(name), text);
        }
        files.insert(PathBuf::from("outside.graph.ron"), format!("{OUTSIDE_MARK} {BASE}"));
        let mut loader = Files { files, read: Vec::new() };
        let mut sources = Sources::new();
        let mut diags = Diagnostics::default();
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
            load_graph(Path::new("root/g.graph.ron"), &mut loader, &mut sources, &mut diags)
                .and_then(|d| compile(&d, &CompileOptions::default(), &mut diags))
        }));
        prop_assert!(result.is_ok(), "panicked");
        prop_assert!(loader.read.iter().all(|p| p.starts_with("root")), "read {:?}", loader.read);
        for format in [DiagnosticFormat::Human, DiagnosticFormat::Github, DiagnosticFormat::Json] {
            let out = render_diagnostics(&diags.items, &sources, format);
            prop_assert!(!out.contains(OUTSIDE_MARK), "{out}");
        }
        for d in diags.items.iter().filter(|d| d.is_error()) {
            prop_assert!(d.span.is_some(), "unspanned: {d:?}");
        }
    }
}
