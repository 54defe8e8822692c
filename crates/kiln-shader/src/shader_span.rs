//! Places in shader files, kept by path rather than by [`FileId`]: a [`ShaderLibrary`]
//! caches what it found across runs, while each run has its own [`Sources`] table. A span is
//! turned into a graph-crate [`Span`] when a diagnostic is reported, adding the file to that
//! run's table the first time.
//!
//! [`ShaderLibrary`]: crate::ShaderLibrary

use kiln_graph::diagnostic::{Diagnostic, Severity};
use kiln_graph::source::{FileId, Sources, Span};
use serde::{Deserialize, Serialize};

/// A byte range in a shader file, by the file's path below the shader root.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct ShaderSpan {
    pub file: String,
    pub start: u32,
    pub end: u32,
}

impl ShaderSpan {
    pub fn new(file: &str, range: std::ops::Range<usize>) -> Self {
        let clamp = |v: usize| u32::try_from(v).unwrap_or(u32::MAX);
        ShaderSpan {
            file: file.to_string(),
            start: clamp(range.start),
            end: clamp(range.end.max(range.start)),
        }
    }
}

/// Where a diagnostic points: into a shader file, or into the graph (already a [`Span`]).
#[derive(Clone, Debug, PartialEq)]
pub enum Place {
    Shader(ShaderSpan),
    Graph(Span),
}

impl From<ShaderSpan> for Place {
    fn from(s: ShaderSpan) -> Self {
        Place::Shader(s)
    }
}

impl From<Span> for Place {
    fn from(s: Span) -> Self {
        Place::Graph(s)
    }
}

/// A diagnostic whose places may lie in shader files.
#[derive(Clone, Debug, PartialEq)]
pub struct ShaderDiagnostic {
    pub severity: Severity,
    pub code: &'static str,
    pub message: String,
    pub place: Option<Place>,
    pub labels: Vec<(Place, String)>,
    pub hint: Option<String>,
}

impl ShaderDiagnostic {
    pub fn error(code: &'static str, place: impl Into<Place>, message: impl Into<String>) -> Self {
        ShaderDiagnostic {
            severity: Severity::Error,
            code,
            message: message.into(),
            place: Some(place.into()),
            labels: Vec::new(),
            hint: None,
        }
    }

    pub fn warning(
        code: &'static str,
        place: impl Into<Place>,
        message: impl Into<String>,
    ) -> Self {
        ShaderDiagnostic {
            severity: Severity::Warning,
            ..Self::error(code, place, message)
        }
    }

    /// An error with no place, such as a shader file that cannot be read.
    pub fn global(code: &'static str, message: impl Into<String>) -> Self {
        ShaderDiagnostic {
            place: None,
            ..Self::error(code, Place::Graph(Span::new(FileId(0), 0, 0)), message)
        }
    }

    pub fn with_label(mut self, place: impl Into<Place>, text: impl Into<String>) -> Self {
        self.labels.push((place.into(), text.into()));
        self
    }

    pub fn with_hint(mut self, hint: impl Into<String>) -> Self {
        self.hint = Some(hint.into());
        self
    }

    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// Resolves shader paths to their display name and text, for adding them to [`Sources`].
pub trait ShaderTexts {
    fn display_and_text(&self, path: &str) -> Option<(&str, &str)>;
}

/// The [`Diagnostic`] a run reports: shader places become spans in `sources`. A place in a
/// file the library no longer holds is dropped rather than pointing at the wrong text.
pub fn to_diagnostic(
    d: &ShaderDiagnostic,
    texts: &dyn ShaderTexts,
    sources: &mut Sources,
) -> Diagnostic {
    let mut resolve = |p: &Place| -> Option<Span> {
        match p {
            Place::Graph(span) => Some(*span),
            Place::Shader(s) => {
                let (display, text) = texts.display_and_text(&s.file)?;
                let file = file_id(sources, display, text);
                Some(Span::new(file, s.start as usize, s.end as usize))
            }
        }
    };
    let span = d.place.as_ref().and_then(&mut resolve);
    let labels = d
        .labels
        .iter()
        .filter_map(|(p, text)| resolve(p).map(|s| (s, text.clone())))
        .collect();
    Diagnostic {
        severity: d.severity,
        code: d.code,
        message: d.message.clone(),
        span,
        labels,
        hint: d.hint.clone(),
    }
}

/// The id of a file in `sources`, added when it is not there yet. A file edited since it was
/// added is added again, so old diagnostics keep pointing at the text they were about.
pub fn file_id(sources: &mut Sources, display: &str, text: &str) -> FileId {
    let existing = sources
        .files()
        .find(|(_, f)| f.name == display && f.text == text)
        .map(|(id, _)| id);
    existing.unwrap_or_else(|| sources.add(display, text))
}
