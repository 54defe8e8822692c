//! naga_oil's errors as diagnostics that point into the file the error is in, whether that
//! is the shader itself or a file it imports. naga_oil reports offsets into its processed
//! copy of the file, with the module's index in the high bits; [`map_offset`] takes them
//! back to the file as written.

use crate::decoration::undecorate_text;
use crate::shader_span::{ShaderDiagnostic, ShaderSpan};
use crate::text_map::map_offset;
use naga_oil::compose::{Composer, ComposerError, ComposerErrorInner, ErrSource};
use std::error::Error;
use std::ops::Range;

/// naga_oil keeps a module's index above this many bits of a span offset.
const SPAN_SHIFT: u32 = 21;
const OFFSET_MASK: usize = (1 << SPAN_SHIFT) - 1;

/// The original text of a shader file, by its path below the shader root.
pub trait OriginalText {
    fn original_text(&self, path: &str) -> Option<&str>;
}

pub fn composer_error(
    error: &ComposerError,
    composer: &Composer,
    files: &dyn OriginalText,
) -> ShaderDiagnostic {
    let (path, processed, start_offset, module_index) = match &error.source {
        ErrSource::Constructing {
            path,
            source,
            offset,
        } => (path.clone(), source.clone(), *offset, Some(0)),
        ErrSource::Module { name, offset, .. } => match composer.module_sets.get(name) {
            Some(def) => (
                def.file_path.clone(),
                error.source.source(composer).into_owned(),
                *offset,
                composer
                    .module_index
                    .iter()
                    .find(|(_, n)| *n == name)
                    .map(|(i, _)| *i),
            ),
            None => (String::new(), String::new(), 0, None),
        },
    };
    let Some(original) = files.original_text(&path) else {
        return ShaderDiagnostic::global(
            "shader-compose",
            undecorate_text(&error.inner.to_string()),
        );
    };
    // An offset in naga_oil's text (`local`: already relative to the processed file) to a
    // span in the file as written.
    let place = |local: Range<usize>| {
        let start = map_offset(&processed, original, local.start);
        let end = map_offset(&processed, original, local.end).max(start);
        ShaderSpan::new(&path, start..end)
    };
    // A span naga reported while parsing this file alone: relative to naga_oil's text.
    let parse_place = |span: naga::Span| {
        let range = span.to_range()?;
        Some(place(
            range.start.saturating_sub(start_offset)..range.end.saturating_sub(start_offset),
        ))
    };
    // A span of the composed module, when it lies in this file: the module's index is in
    // the high bits.
    let naga_place = |span: naga::Span| {
        let range = span.to_range()?;
        let index = range.start >> SPAN_SHIFT;
        if module_index.is_some_and(|m| m != index) {
            return None;
        }
        let local = (range.start & OFFSET_MASK).saturating_sub(start_offset)
            ..(range.end & OFFSET_MASK).saturating_sub(start_offset);
        Some(place(local))
    };
    let at = |pos: usize| place(pos..pos);
    let file_start = ShaderSpan::new(&path, 0..0);

    match &error.inner {
        ComposerErrorInner::WgslParseError(e) => {
            let mut labels = e.labels();
            let primary = labels.next();
            let mut d = ShaderDiagnostic::error(
                "shader-parse",
                primary
                    .and_then(|(s, _)| parse_place(s))
                    .unwrap_or(file_start),
                undecorate_text(e.message()),
            );
            if let Some((_, text)) = primary
                && !text.is_empty()
                && text != e.message()
            {
                d.message = format!("{}: {}", d.message, undecorate_text(text));
            }
            for (span, text) in labels {
                if let Some(p) = parse_place(span) {
                    d = d.with_label(p, undecorate_text(text));
                }
            }
            let notes: Vec<String> = e.notes().map(undecorate_text).collect();
            if !notes.is_empty() {
                d = d.with_hint(notes.join("; "));
            }
            d
        }
        ComposerErrorInner::ShaderValidationError(e)
        | ComposerErrorInner::HeaderValidationError(e) => {
            // The innermost span in this file is the most precise place.
            let place = e
                .spans()
                .filter_map(|(s, _)| naga_place(*s))
                .last()
                .unwrap_or(file_start);
            ShaderDiagnostic::error("shader-invalid", place, validation_message(e.as_inner()))
        }
        ComposerErrorInner::ImportNotFound(name, pos) => ShaderDiagnostic::error(
            "missing-import",
            at(*pos),
            format!(
                "`{name}` is not a shader module: there is no `{}` in the shader folder",
                crate::module_path::module_file(name)
            ),
        ),
        ComposerErrorInner::ImportParseError(message, pos) => ShaderDiagnostic::error(
            "shader-import",
            at(*pos),
            format!("invalid `#import`: {message}"),
        )
        .with_hint("write `#import common::color`, then use `color::name`"),
        ComposerErrorInner::NotEnoughEndIfs(pos)
        | ComposerErrorInner::TooManyEndIfs(pos)
        | ComposerErrorInner::ElseWithoutCondition(pos)
        | ComposerErrorInner::UnknownShaderDef { pos, .. }
        | ComposerErrorInner::UnknownShaderDefOperator { pos, .. }
        | ComposerErrorInner::InvalidShaderDefComparisonValue { pos, .. }
        | ComposerErrorInner::OverrideNotVirtual { pos, .. }
        | ComposerErrorInner::GlslInvalidVersion(pos)
        | ComposerErrorInner::DefineInModule(pos)
        | ComposerErrorInner::InvalidShaderDefDefinitionValue { pos, .. }
        | ComposerErrorInner::InvalidWgslDirective { position: pos, .. } => {
            ShaderDiagnostic::error(
                "shader-preprocess",
                at(*pos),
                undecorate_text(&error.inner.to_string()),
            )
        }
        ComposerErrorInner::DecorationInSource(range) => ShaderDiagnostic::error(
            "shader-preprocess",
            place(range.clone()),
            "names containing `X_naga_oil_mod_X` are reserved for imported items",
        ),
        ComposerErrorInner::InvalidIdentifier { at: span, .. } => ShaderDiagnostic::error(
            "shader-import",
            naga_place(*span).unwrap_or(file_start),
            undecorate_text(&error.inner.to_string()),
        ),
        other => ShaderDiagnostic::error(
            "shader-compose",
            file_start,
            undecorate_text(&other.to_string()),
        ),
    }
}

/// A validation error with its chain of causes, which say what is actually wrong
/// ("Entry point fs_main is invalid: the `return` expression does not match ...").
pub fn validation_message(error: &naga::valid::ValidationError) -> String {
    let mut parts = vec![error.to_string()];
    let mut source = error.source();
    while let Some(s) = source {
        parts.push(s.to_string());
        source = s.source();
    }
    undecorate_text(&parts.join(": "))
}
