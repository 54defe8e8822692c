//! Helpers shared by the integration tests: check a graph written inline against shaders
//! held in memory, and read diagnostics back as (file, line, column).

#![allow(dead_code)]

use kiln_graph::diagnostic::Diagnostic;
use kiln_graph::report::{DiagnosticFormat, render_diagnostics};
use kiln_graph::source::Span;
use kiln_graph::{Diagnostics, Sources, parse_graph_text};
use kiln_shader::{MemoryShaderFiles, PassInterface, ShaderLibrary, check_graph};

pub struct Checked {
    pub diags: Diagnostics,
    pub sources: Sources,
    pub interfaces: Vec<PassInterface>,
}

impl Checked {
    /// The only diagnostic with this code; fails listing all of them otherwise.
    pub fn one(&self, code: &str) -> &Diagnostic {
        let found: Vec<&Diagnostic> = self.diags.items.iter().filter(|d| d.code == code).collect();
        assert_eq!(found.len(), 1, "one `{code}` expected:\n{}", self.render());
        found[0]
    }

    pub fn codes(&self) -> Vec<&'static str> {
        self.diags.items.iter().map(|d| d.code).collect()
    }

    pub fn render(&self) -> String {
        render_diagnostics(&self.diags.items, &self.sources, DiagnosticFormat::Human)
    }

    /// File name, 1-based line and column of a span's start.
    pub fn at(&self, span: Span) -> (String, usize, usize) {
        let file = self.sources.get(span.file);
        let (line, col) = file.line_col(span.start);
        (file.name.clone(), line, col)
    }

    pub fn text(&self, span: Span) -> &str {
        self.sources.slice(span)
    }

    pub fn interface(&self, pass: &str) -> &PassInterface {
        self.interfaces
            .iter()
            .find(|i| i.pass == pass)
            .unwrap_or_else(|| panic!("no interface for `{pass}`:\n{}", self.render()))
    }
}

/// Check `graph` (RON text) against `shaders` (path, text).
pub fn check(graph: &str, shaders: &[(&str, &str)]) -> Checked {
    let mut files = MemoryShaderFiles::new();
    for (path, text) in shaders {
        files.insert(path, text);
    }
    let mut library = ShaderLibrary::with_files(files);
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = parse_graph_text("test.graph.ron", graph, &mut sources, &mut diags)
        .unwrap_or_else(|| panic!("graph parses: {diags:?}"));
    let interfaces = check_graph(&desc, &mut library, &mut sources, &mut diags);
    Checked {
        diags,
        sources,
        interfaces,
    }
}

/// 1-based line and column of the first occurrence of `needle` in `text`.
pub fn find(text: &str, needle: &str) -> (usize, usize) {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` in text"));
    let line = text[..at].matches('\n').count() + 1;
    let col = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

/// A graph with one generic pass; `resources` and `pass` are RON fragments.
pub fn graph(resources: &str, pass: &str) -> String {
    format!(
        r#"Graph(
    name: "test",
    output: "ldr",
    resources: {{
        "ldr": Texture(format: Rgba8UnormSrgb),
        {resources}
    }},
    passes: [
        {pass},
    ],
)"#
    )
}
