//! Diagnostics as rustc-style text (codespan-reporting), a JSON array, or GitHub Actions
//! annotations.

use super::control_chars::{escape_controls, mask_controls};
use crate::diagnostic::{Diagnostic, Severity};
use crate::source::Sources;
use codespan_reporting::diagnostic::{Diagnostic as CsDiagnostic, Label, Severity as CsSeverity};
use codespan_reporting::files::SimpleFiles;
use codespan_reporting::term;
use serde::Serialize;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DiagnosticFormat {
    Human,
    Json,
    Github,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JsonDiagnostic {
    pub severity: Severity,
    pub code: String,
    pub message: String,
    pub file: Option<String>,
    pub line: Option<usize>,
    pub column: Option<usize>,
    pub end_line: Option<usize>,
    pub end_column: Option<usize>,
    pub hint: Option<String>,
}

pub fn to_json_diagnostic(d: &Diagnostic, sources: &Sources) -> JsonDiagnostic {
    let (file, start, end) = match d.span {
        Some(s) => {
            let f = sources.get(s.file);
            (
                Some(f.name.clone()),
                Some(f.line_col(s.start)),
                Some(f.line_col(s.end)),
            )
        }
        None => (None, None, None),
    };
    JsonDiagnostic {
        severity: d.severity,
        code: d.code.to_string(),
        message: d.message.clone(),
        file,
        line: start.map(|s| s.0),
        column: start.map(|s| s.1),
        end_line: end.map(|e| e.0),
        end_column: end.map(|e| e.1),
        hint: d.hint.clone(),
    }
}

pub fn render_diagnostics(
    diags: &[Diagnostic],
    sources: &Sources,
    format: DiagnosticFormat,
) -> String {
    match format {
        DiagnosticFormat::Json => {
            let items: Vec<JsonDiagnostic> = diags
                .iter()
                .map(|d| to_json_diagnostic(d, sources))
                .collect();
            serde_json::to_string_pretty(&items).expect("plain data") + "\n"
        }
        DiagnosticFormat::Github => diags.iter().map(|d| github_line(d, sources)).collect(),
        DiagnosticFormat::Human => human(diags, sources),
    }
}

fn github_line(d: &Diagnostic, sources: &Sources) -> String {
    let j = to_json_diagnostic(d, sources);
    let level = if d.is_error() { "error" } else { "warning" };
    let mut msg = format!("{} [{}]", escape_controls(&d.message), d.code);
    if let Some(h) = &d.hint {
        msg.push_str(&format!(" (hint: {})", escape_controls(h)));
    }
    // Annotation values must stay on one line; GitHub decodes these escapes.
    let msg = msg
        .replace('%', "%25")
        .replace('\r', "%0D")
        .replace('\n', "%0A");
    match (j.file, j.line, j.column) {
        (Some(f), Some(l), Some(c)) => {
            let f = escape_controls(&f)
                .replace('%', "%25")
                .replace('\n', "%0A")
                .replace(',', "%2C")
                .replace(':', "%3A");
            format!(
                "::{level} file={f},line={l},col={c},endLine={},endColumn={}::{msg}\n",
                j.end_line.unwrap_or(l),
                j.end_column.unwrap_or(c)
            )
        }
        _ => format!("::{level}::{msg}\n"),
    }
}

fn human(diags: &[Diagnostic], sources: &Sources) -> String {
    let mut files = SimpleFiles::new();
    let ids: Vec<usize> = sources
        .files()
        .map(|(_, f)| {
            files.add(
                escape_controls(&f.name).into_owned(),
                mask_controls(&f.text).into_owned(),
            )
        })
        .collect();
    let config = term::Config::default();
    let mut out = String::new();
    for d in diags {
        let severity = if d.is_error() {
            CsSeverity::Error
        } else {
            CsSeverity::Warning
        };
        let mut cs = CsDiagnostic::new(severity)
            .with_message(escape_controls(&d.message))
            .with_code(d.code);
        let mut labels = Vec::new();
        if let Some(s) = d.span {
            labels.push(Label::primary(
                ids[s.file.0 as usize],
                s.start as usize..s.end as usize,
            ));
        }
        for (s, text) in &d.labels {
            labels.push(
                Label::secondary(ids[s.file.0 as usize], s.start as usize..s.end as usize)
                    .with_message(escape_controls(text)),
            );
        }
        cs = cs.with_labels(labels);
        if let Some(h) = &d.hint {
            cs = cs.with_notes(vec![format!("help: {}", escape_controls(h))]);
        }
        match term::emit_into_string(&config, &files, &cs) {
            Ok(s) => out.push_str(&s),
            Err(_) => out.push_str(&format!(
                "{}: {}\n",
                if d.is_error() { "error" } else { "warning" },
                escape_controls(&d.message)
            )),
        }
    }
    out
}
