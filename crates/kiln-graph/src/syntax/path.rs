//! Paths into a value tree: `passes[3].params["exposure_ev"]` as a list of [`Step`]s, and
//! the walk that follows one.

use super::literal::string_literal;
use super::rewrite::RewriteError;
use super::value::{Value, ValueKind};
use std::fmt;

/// One step of a path into a RON value tree.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Step {
    /// A field of a struct: `name: value`.
    Field(String),
    /// An element of a list or a tuple, from 0.
    Index(usize),
    /// The entry of a map whose key is this string. The first such entry, should a file
    /// repeat a key.
    Key(String),
}

impl fmt::Display for Step {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Step::Field(name) => write!(f, ".{name}"),
            Step::Index(i) => write!(f, "[{i}]"),
            Step::Key(key) => write!(f, "[{}]", string_literal(key)),
        }
    }
}

/// A path as text, for messages: `.passes[3].params["exposure_ev"]`, or `the document`.
pub fn path_text(path: &[Step]) -> String {
    if path.is_empty() {
        return "the document".into();
    }
    path.iter().map(Step::to_string).collect()
}

/// Which entry of `container` the last step of `path` names: `Some(index)`, or `None`
/// when it names a struct field or map key that is absent. An empty `Name()` counts as a
/// struct with no fields, since that is how a struct whose fields are all defaulted reads.
pub fn entry_index(container: &Value, path: &[Step]) -> Result<Option<usize>, RewriteError> {
    let Some(step) = path.last() else {
        return Ok(None);
    };
    let wrong = |expected: &'static str| RewriteError::WrongKind {
        path: path_text(path),
        expected,
        found: container.describe(),
    };
    match (step, &container.kind) {
        (Step::Field(name), ValueKind::Struct { fields, .. }) => {
            Ok(fields.iter().position(|f| f.name.value == *name))
        }
        (Step::Field(_), ValueKind::Tuple { items, .. }) if items.is_empty() => Ok(None),
        (Step::Field(_), _) => Err(wrong("a struct")),
        (Step::Key(key), ValueKind::Map(entries)) => Ok(entries
            .iter()
            .position(|(k, _)| matches!(&k.kind, ValueKind::Str(s) if s == key))),
        (Step::Key(_), _) => Err(wrong("a map")),
        (Step::Index(i), ValueKind::List(items) | ValueKind::Tuple { items, .. }) => {
            if *i < items.len() {
                Ok(Some(*i))
            } else {
                Err(RewriteError::IndexOutOfRange {
                    path: path_text(path),
                    len: items.len(),
                })
            }
        }
        (Step::Index(_), _) => Err(wrong("a list or tuple")),
    }
}

/// The value of entry `index`: the element, the map entry's value or the field's value.
pub fn entry_value(container: &Value, index: usize) -> Option<&Value> {
    match &container.kind {
        ValueKind::List(items) | ValueKind::Tuple { items, .. } => items.get(index),
        ValueKind::Struct { fields, .. } => fields.get(index).map(|f| &f.value),
        ValueKind::Map(entries) => entries.get(index).map(|(_, v)| v),
        _ => None,
    }
}

pub fn entry_value_mut(container: &mut Value, index: usize) -> Option<&mut Value> {
    match &mut container.kind {
        ValueKind::List(items) | ValueKind::Tuple { items, .. } => items.get_mut(index),
        ValueKind::Struct { fields, .. } => fields.get_mut(index).map(|f| &mut f.value),
        ValueKind::Map(entries) => entries.get_mut(index).map(|(_, v)| v),
        _ => None,
    }
}

/// The value at `path`.
pub fn walk<'v>(root: &'v Value, path: &[Step]) -> Result<&'v Value, RewriteError> {
    let mut here = root;
    for depth in 1..=path.len() {
        let index = entry_index(here, &path[..depth])?.ok_or_else(|| RewriteError::NotFound {
            path: path_text(&path[..depth]),
        })?;
        here = entry_value(here, index).ok_or_else(|| RewriteError::NotFound {
            path: path_text(&path[..depth]),
        })?;
    }
    Ok(here)
}

/// The value at `path`, to change.
pub fn walk_mut<'v>(root: &'v mut Value, path: &[Step]) -> Result<&'v mut Value, RewriteError> {
    let mut here = root;
    for depth in 1..=path.len() {
        let not_found = || RewriteError::NotFound {
            path: path_text(&path[..depth]),
        };
        let index = entry_index(here, &path[..depth])?.ok_or_else(not_found)?;
        here = entry_value_mut(here, index).ok_or_else(not_found)?;
    }
    Ok(here)
}
