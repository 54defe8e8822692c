//! The same edits as the rewriter's, made on the value tree instead of the text, and the
//! comparison of two trees by content. The rewriter checks each result by reading it back
//! and comparing it with the tree the edit should give: text that reads as anything else
//! (a comment in the new value that swallows the comma after it, say) is refused.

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

/// Whether two trees hold the same content, wherever their text lies.
pub fn same(a: &Value, b: &Value) -> bool {
    let same_name = |x: &Option<Spanned<String>>, y: &Option<Spanned<String>>| {
        x.as_ref().map(|n| &n.value) == y.as_ref().map(|n| &n.value)
    };
    let same_items =
        |x: &[Value], y: &[Value]| x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same(p, q));
    match (&a.kind, &b.kind) {
        (ValueKind::Bool(x), ValueKind::Bool(y)) => x == y,
        (ValueKind::Int(x), ValueKind::Int(y)) => x == y,
        (ValueKind::Float(x), ValueKind::Float(y)) => x.to_bits() == y.to_bits(),
        (ValueKind::Str(x), ValueKind::Str(y)) | (ValueKind::Ident(x), ValueKind::Ident(y)) => {
            x == y
        }
        (
            ValueKind::Tuple { name, items },
            ValueKind::Tuple {
                name: name_b,
                items: items_b,
            },
        ) => same_name(name, name_b) && same_items(items, items_b),
        (
            ValueKind::Struct { name, fields },
            ValueKind::Struct {
                name: name_b,
                fields: fields_b,
            },
        ) => {
            same_name(name, name_b)
                && fields.len() == fields_b.len()
                && fields
                    .iter()
                    .zip(fields_b)
                    .all(|(f, g)| f.name.value == g.name.value && same(&f.value, &g.value))
        }
        (ValueKind::List(x), ValueKind::List(y)) => same_items(x, y),
        (ValueKind::Map(x), ValueKind::Map(y)) => {
            x.len() == y.len()
                && x.iter()
                    .zip(y)
                    .all(|((k, v), (k2, v2))| same(k, k2) && same(v, v2))
        }
        _ => false,
    }
}
