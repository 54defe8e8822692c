//! Edits of RON text that keep everything they do not touch: comments, order, blank lines
//! and the layout of every other value stay byte for byte. The editor saves a changed
//! parameter or a new pass this way, so a user's graph or scene file reads as they wrote
//! it, plus the edit.
//!
//! Each function parses the text, finds the value at a [`Step`] path through the span-keeping
//! tree, and splices new text into the spans it found: [`set`] replaces a value's span (or
//! inserts a struct field or map entry that is absent), [`insert`] adds a list element and
//! [`remove`] takes out an element, entry or field. [`super::placement`] says where new
//! entries go and what a removed one takes with it. The result is read back and compared
//! with the tree the edit should give; anything else is an error, never text.

use super::layout::{Container, indent_at, line_break, reindent};
use super::literal::{is_field_name, string_literal};
use super::parser::parse;
use super::path::{Step, entry_index, entry_value, path_text, walk};
use super::placement::{Edit, insertion, removal};
use super::tree_edit::{self, NewEntry};
use super::value::Value;
use crate::source::FileId;
use std::fmt;

/// Why an edit was refused. The text is then left as it was.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum RewriteError {
    /// The text to edit does not parse.
    Unreadable { offset: usize, message: String },
    /// The new value is not exactly one RON value.
    BadValue(String),
    /// A struct field name that is not an identifier.
    BadFieldName(String),
    /// Nothing at this path: a field or key that is absent, before the last step.
    NotFound { path: String },
    /// A step that does not fit the value it meets, such as an index into a map.
    WrongKind {
        path: String,
        expected: &'static str,
        found: String,
    },
    /// An index past the end of its list or tuple.
    IndexOutOfRange { path: String, len: usize },
    /// An insertion into a list past one after its end.
    InsertOutOfRange { path: String, index: usize, len: usize },
    /// [`remove`] with an empty path: the document itself cannot be removed.
    EmptyPath,
    /// The edited text would read back as something else than the edit: a new value whose
    /// `// comment` swallows the text after it, or nesting deeper than the parser takes.
    WouldNotReadBack(String),
    /// Text longer than the 4 GiB that spans can address.
    TooLarge,
}

impl fmt::Display for RewriteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RewriteError::Unreadable { offset, message } => {
                write!(f, "the text does not parse (at byte {offset}): {message}")
            }
            RewriteError::BadValue(why) => write!(f, "the new value is not one RON value: {why}"),
            RewriteError::BadFieldName(name) => {
                write!(f, "`{name}` cannot be a field name: it is not an identifier")
            }
            RewriteError::NotFound { path } => write!(f, "nothing at `{path}`"),
            RewriteError::WrongKind {
                path,
                expected,
                found,
            } => write!(f, "`{path}` needs {expected}, but there is {found}"),
            RewriteError::IndexOutOfRange { path, len } => {
                write!(f, "`{path}` is out of range: there are {len} elements")
            }
            RewriteError::InsertOutOfRange { path, index, len } => write!(
                f,
                "cannot insert at {index} into `{path}`: it has {len} elements"
            ),
            RewriteError::EmptyPath => write!(f, "the whole document cannot be removed"),
            RewriteError::WouldNotReadBack(why) => {
                write!(f, "the edited text would not read back as the edit: {why}")
            }
            RewriteError::TooLarge => write!(f, "the text is larger than 4 GiB"),
        }
    }
}

impl std::error::Error for RewriteError {}

/// Replace the value at `path` with `new_value` (RON text of one value), or, when the last
/// step names a struct field or map key that is absent, add that field or entry at the end
/// of its container. A multi-line value is re-indented to the line it lands on. Returns the
/// new text.
pub fn set(text: &str, path: &[Step], new_value: &str) -> Result<String, RewriteError> {
    let doc = read_document(text)?;
    let (value_text, value) = read_value(new_value)?;
    let mut expected = doc.clone();
    let Some((last, parent_path)) = path.split_last() else {
        return finish(text, &[replacement(text, &doc, value_text)], &value);
    };
    let parent = walk(&doc, parent_path)?;
    match entry_index(parent, path)? {
        Some(index) => {
            let old = entry_value(parent, index).ok_or_else(|| not_found(path))?;
            tree_edit::replace(&mut expected, path, value)?;
            finish(text, &[replacement(text, old, value_text)], &expected)
        }
        None => {
            let (entry_text, entry) = match last {
                Step::Field(name) if is_field_name(name) => {
                    (format!("{name}: {value_text}"), NewEntry::Field(name.clone(), value))
                }
                Step::Field(name) => return Err(RewriteError::BadFieldName(name.clone())),
                Step::Key(key) => (
                    format!("{}: {value_text}", string_literal(key)),
                    NewEntry::Key(key.clone(), value),
                ),
                Step::Index(_) => return Err(not_found(path)),
            };
            let layout = container(text, parent, parent_path)?;
            let at = layout.entries.len();
            tree_edit::insert(&mut expected, parent_path, at, entry)?;
            let edits = insertion(text, &layout, at, &entry_text).ok_or_else(|| odd(path))?;
            finish(text, &edits, &expected)
        }
    }
}

/// Remove the list or tuple element, map entry or struct field at `path`. When it stands
/// alone on its lines, those lines go with it, with a `// comment` after it on its last
/// line and the `//` comment lines directly above it (no blank line between): they describe
/// it. Otherwise it goes with one comma and the blanks after that.
pub fn remove(text: &str, path: &[Step]) -> Result<String, RewriteError> {
    let doc = read_document(text)?;
    let Some((_, parent_path)) = path.split_last() else {
        return Err(RewriteError::EmptyPath);
    };
    let parent = walk(&doc, parent_path)?;
    let index = entry_index(parent, path)?.ok_or_else(|| not_found(path))?;
    let layout = container(text, parent, parent_path)?;
    let mut expected = doc.clone();
    tree_edit::remove(&mut expected, path)?;
    let edits = removal(text, &layout, index).ok_or_else(|| odd(path))?;
    finish(text, &edits, &expected)
}

/// Insert `new_value` into the list at `list_path` as its element `index`; `index` equal to
/// the length appends.
pub fn insert(
    text: &str,
    list_path: &[Step],
    index: usize,
    new_value: &str,
) -> Result<String, RewriteError> {
    let doc = read_document(text)?;
    let (value_text, value) = read_value(new_value)?;
    let list = walk(&doc, list_path)?;
    let layout = match &list.kind {
        super::ValueKind::List(_) => container(text, list, list_path)?,
        _ => {
            return Err(RewriteError::WrongKind {
                path: path_text(list_path),
                expected: "a list",
                found: list.describe(),
            });
        }
    };
    let len = layout.entries.len();
    if index > len {
        return Err(RewriteError::InsertOutOfRange {
            path: path_text(list_path),
            index,
            len,
        });
    }
    let mut expected = doc.clone();
    tree_edit::insert(&mut expected, list_path, index, NewEntry::Element(value))?;
    let edits = insertion(text, &layout, index, value_text).ok_or_else(|| odd(list_path))?;
    finish(text, &edits, &expected)
}

fn read_document(text: &str) -> Result<Value, RewriteError> {
    if u32::try_from(text.len()).is_err() {
        return Err(RewriteError::TooLarge);
    }
    parse(text, FileId(0)).map_err(|d| RewriteError::Unreadable {
        offset: d.span.map_or(0, |s| s.start as usize),
        message: d.message,
    })
}

/// The new value's text without the blank lines around it, and its tree.
fn read_value(new_value: &str) -> Result<(&str, Value), RewriteError> {
    let trimmed = new_value.trim_matches([' ', '\t', '\r', '\n']);
    if u32::try_from(trimmed.len()).is_err() {
        return Err(RewriteError::TooLarge);
    }
    let value = parse(trimmed, FileId(0)).map_err(|d| RewriteError::BadValue(d.message))?;
    Ok((trimmed, value))
}

fn container(text: &str, value: &Value, path: &[Step]) -> Result<Container, RewriteError> {
    Container::of(text, value).ok_or_else(|| RewriteError::WrongKind {
        path: path_text(path),
        expected: "a list, tuple, map or struct",
        found: value.describe(),
    })
}

/// The edit that puts `value_text` in place of `old`, laid out for the line it starts on.
fn replacement(text: &str, old: &Value, value_text: &str) -> Edit {
    let range = old.span.start as usize..old.span.end as usize;
    let laid_out = reindent(value_text, indent_at(text, range.start), line_break(text));
    (range, laid_out)
}

fn not_found(path: &[Step]) -> RewriteError {
    RewriteError::NotFound {
        path: path_text(path),
    }
}

/// The container's text did not read as the parser read it; not expected from parsed text.
fn odd(path: &[Step]) -> RewriteError {
    RewriteError::WouldNotReadBack(format!("the text around `{}` is unexpected", path_text(path)))
}

/// Apply `edits` to `text`, read the result back and hold it to `expected`.
fn finish(text: &str, edits: &[Edit], expected: &Value) -> Result<String, RewriteError> {
    let out = splice(text, edits)?;
    match parse(&out, FileId(0)) {
        Ok(back) if tree_edit::same(&back, expected) => Ok(out),
        Ok(_) => Err(RewriteError::WouldNotReadBack(
            "it reads as a different value (a `//` comment in the new value swallows the text after it?)"
                .into(),
        )),
        Err(d) => Err(RewriteError::WouldNotReadBack(d.message)),
    }
}

/// `text` with each edit's range replaced by its string. The ranges must not overlap.
fn splice(text: &str, edits: &[Edit]) -> Result<String, RewriteError> {
    let mut sorted: Vec<&Edit> = edits.iter().collect();
    sorted.sort_by_key(|(range, _)| (range.start, range.end));
    let mut out = String::with_capacity(text.len() + edits.iter().map(|e| e.1.len()).sum::<usize>());
    let mut at = 0;
    for (range, with) in sorted {
        let kept = text
            .get(at..range.start)
            .filter(|_| range.start <= range.end && text.get(range.clone()).is_some())
            .ok_or_else(|| RewriteError::WouldNotReadBack("overlapping edits".into()))?;
        out.push_str(kept);
        out.push_str(with);
        at = range.end;
    }
    out.push_str(&text[at..]);
    Ok(out)
}
