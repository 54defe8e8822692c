//! The graph text compiled for the scene and the viewport: its desc (with spans, for the
//! canvas and the inspector), its plan, its shaders, and every diagnostic.

use kiln_graph::desc::GraphDesc;
use kiln_graph::{CompileOptions, Diagnostic, Diagnostics, Plan, SceneFeatures, Sources};
use kiln_render::generic::GenericShaders;
use kiln_shader::ShaderLibrary;
use std::path::{Path, PathBuf};

pub struct CompiledGraph {
    /// `None` when the text does not parse.
    pub desc: Option<GraphDesc>,
    /// `None` when it has errors.
    pub plan: Option<Plan>,
    pub shaders: GenericShaders,
    pub diagnostics: Vec<Diagnostic>,
    pub sources: Sources,
}

impl CompiledGraph {
    pub fn compile(
        graph_path: &Path,
        text: &str,
        features: SceneFeatures,
        size: (u32, u32),
        captures: &[String],
        library: &mut ShaderLibrary,
    ) -> CompiledGraph {
        let mut sources = Sources::new();
        let mut diags = Diagnostics::default();
        let name = graph_path.to_string_lossy();
        let desc = kiln_graph::parse_graph_text(&name, text, &mut sources, &mut diags);
        let options = CompileOptions {
            width: size.0.max(1),
            height: size.1.max(1),
            features,
            capture: captures.to_vec(),
            ..CompileOptions::default()
        };
        let mut plan = desc
            .as_ref()
            .and_then(|d| kiln_graph::compile(d, &options, &mut diags));
        let shaders = match &desc {
            Some(d) => GenericShaders::load(d, library, &mut sources, &mut diags),
            None => GenericShaders::default(),
        };
        diags.sort();
        if diags.items.iter().any(|d| d.is_error()) {
            plan = None;
        }
        CompiledGraph {
            desc,
            plan,
            shaders,
            diagnostics: diags.items,
            sources,
        }
    }

    pub fn errors(&self) -> impl Iterator<Item = &Diagnostic> {
        self.diagnostics.iter().filter(|d| d.is_error())
    }

    /// Every file this graph was read from: the graph, its bases and its shaders.
    pub fn files(&self) -> Vec<PathBuf> {
        self.sources
            .files()
            .map(|(_, f)| PathBuf::from(&f.name))
            .collect()
    }

    /// A diagnostic as `file:line:col: message`.
    pub fn describe(&self, d: &Diagnostic) -> String {
        match d.span {
            Some(span) => {
                let file = self.sources.get(span.file);
                let (line, col) = file.line_col(span.start);
                format!("{}:{line}:{col}: {}", file.name, d.message)
            }
            None => d.message.clone(),
        }
    }
}
