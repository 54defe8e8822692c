//! The same edits as the rewriter's, made on the value tree instead of the text. The
//! rewriter reads each result back and compares it with the tree these give
//! ([`Value::same_content`]): text that reads as anything else (a comment in the new value
//! that swallows the comma after it, say) is refused.

use super::path::{Step, entry_index, walk_mut};
use super::rewrite::RewriteError;
use super::value::{Field, Value, ValueKind};
use crate::source::{FileId, Span, Spanned};

/// A new entry of a container, as the tree holds it.
pub enum NewEntry {
    Element(Value),
    Field(String, Value),
    Key(String, Value),
}

fn no_span() -> Span {
    Span::new(FileId(0), 0, 0)
}

/// Replace the value at `path` by `new`.
pub fn replace(root: &mut Value, path: &[Step], new: Value) -> Result<(), RewriteError> {
    *walk_mut(root, path)? = new;
    Ok(())
}

/// Put `entry` at `index` of the container at `path`.
pub fn insert(
    root: &mut Value,
    path: &[Step],
    index: usize,
    entry: NewEntry,
) -> Result<(), RewriteError> {
    let container = walk_mut(root, path)?;
    let kind = std::mem::replace(&mut container.kind, ValueKind::Bool(false));
    container.kind = match (kind, entry) {
        (ValueKind::List(mut items), NewEntry::Element(v)) if index <= items.len() => {
            items.insert(index, v);
            ValueKind::List(items)
        }
        (ValueKind::Map(mut entries), NewEntry::Key(key, v)) if index <= entries.len() => {
            let key = Value {
                kind: ValueKind::Str(key),
                span: no_span(),
            };
            entries.insert(index, (key, v));
            ValueKind::Map(entries)
        }
        (ValueKind::Struct { name, mut fields }, NewEntry::Field(field, value))
            if index <= fields.len() =>
        {
            fields.insert(
                index,
                Field {
                    name: Spanned::new(field, no_span()),
                    value,
                },
            );
            ValueKind::Struct { name, fields }
        }
        // `Name()` gains its first field.
        (ValueKind::Tuple { name, items }, NewEntry::Field(field, value)) if items.is_empty() => {
            ValueKind::Struct {
                name,
                fields: vec![Field {
                    name: Spanned::new(field, no_span()),
                    value,
                }],
            }
        }
        (kind, _) => {
            let found = Value {
                kind,
                span: no_span(),
            }
            .describe();
            return Err(RewriteError::WrongKind {
                path: super::path::path_text(path),
                expected: "a container for this entry",
                found,
            });
        }
    };
    Ok(())
}

/// Take out the entry the last step of `path` names.
pub fn remove(root: &mut Value, path: &[Step]) -> Result<(), RewriteError> {
    let Some((_, parent_path)) = path.split_last() else {
        return Err(RewriteError::EmptyPath);
    };
    let parent = walk_mut(root, parent_path)?;
    let index = entry_index(parent, path)?.ok_or_else(|| RewriteError::NotFound {
        path: super::path::path_text(path),
    })?;
    match &mut parent.kind {
        ValueKind::List(items) | ValueKind::Tuple { items, .. } => {
            items.remove(index);
        }
        ValueKind::Map(entries) => {
            entries.remove(index);
        }
        ValueKind::Struct { name, fields } => {
            fields.remove(index);
            // A struct without fields reads back as an empty tuple, `Name()`.
            if fields.is_empty() {
                parent.kind = ValueKind::Tuple {
                    name: name.take(),
                    items: Vec::new(),
                };
            }
        }
        _ => {}
    }
    Ok(())
}
