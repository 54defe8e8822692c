//! Edits of RON text that keep everything they do not touch: comments, order, blank lines
//! and the layout of every other value stay byte for byte. The editor saves a changed
//! parameter or a new pass this way, so a user's graph or scene file reads as they wrote
//! it, plus the edit.
//!
//! Each function parses the text, finds the value at a [`Step`] path through the span-keeping
//! tree, and splices new text into the spans it found: [`set`] replaces a value's span (or
//! inserts a struct field or map entry that is absent), [`insert`] adds a list element and
//! [`remove`] takes out an element, entry or field. `placement.rs` says where new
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
    InsertOutOfRange {
        path: String,
        index: usize,
        len: usize,
    },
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
                write!(
                    f,
                    "`{name}` cannot be a field name: it is not an identifier"
                )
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
                Step::Field(name) if is_field_name(name) => (
                    format!("{name}: {value_text}"),
                    NewEntry::Field(name.clone(), value),
                ),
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
    RewriteError::WouldNotReadBack(format!(
        "the text around `{}` is unexpected",
        path_text(path)
    ))
}

/// Apply `edits` to `text`, read the result back and hold it to `expected`.
fn finish(text: &str, edits: &[Edit], expected: &Value) -> Result<String, RewriteError> {
    let out = splice(text, edits)?;
    match parse(&out, FileId(0)) {
        Ok(back) if back.same_content(expected) => Ok(out),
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
    let mut out =
        String::with_capacity(text.len() + edits.iter().map(|e| e.1.len()).sum::<usize>());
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

#[cfg(test)]
mod tests {
    use super::*;

    fn field(name: &str) -> Step {
        Step::Field(name.into())
    }

    fn key(k: &str) -> Step {
        Step::Key(k.into())
    }

    #[test]
    fn set_replaces_only_the_value() {
        let text = "(a: 1, // one\n b: [2, 3])";
        assert_eq!(
            set(text, &[field("b"), Step::Index(1)], "4.5").unwrap(),
            "(a: 1, // one\n b: [2, 4.5])"
        );
        assert_eq!(set(text, &[], "7").unwrap(), "7");
    }

    #[test]
    fn single_line_containers_gain_entries_on_their_line() {
        let text = "(m: {\"a\": 1, \"b\": 2})";
        assert_eq!(
            set(text, &[field("m"), key("c")], "3").unwrap(),
            "(m: {\"a\": 1, \"b\": 2, \"c\": 3})"
        );
        assert_eq!(
            set("(m: {\"a\": 1,})", &[field("m"), key("c")], "3").unwrap(),
            "(m: {\"a\": 1, \"c\": 3,})"
        );
        assert_eq!(
            insert("[1, 2]", &[], 0, "0").unwrap(),
            "[0, 1, 2]",
            "before the first element"
        );
        assert_eq!(insert("[1, 2]", &[], 1, "9").unwrap(), "[1, 9, 2]");
        assert_eq!(insert("[1, 2]", &[], 2, "9").unwrap(), "[1, 2, 9]");
    }

    #[test]
    fn empty_containers_gain_their_first_entry() {
        assert_eq!(
            set("(m: {})", &[field("m"), key("k")], "1").unwrap(),
            "(m: {\"k\": 1})"
        );
        assert_eq!(insert("[]", &[], 0, "1").unwrap(), "[1]");
        assert_eq!(
            set(
                "(mesh: Cube())",
                &[field("mesh"), field("size")],
                "(1.0, 2.0, 3.0)"
            )
            .unwrap(),
            "(mesh: Cube(size: (1.0, 2.0, 3.0)))"
        );
        assert_eq!(
            insert("(l: [\n    // none yet\n  ])", &[field("l")], 0, "1").unwrap(),
            "(l: [\n    // none yet\n      1,\n  ])"
        );
    }

    #[test]
    fn multi_line_containers_gain_a_line_like_their_siblings() {
        let text = "Pass(\n    name: \"a\",\n    kind: \"b\",\n)\n";
        assert_eq!(
            set(text, &[field("group")], "\"g\"").unwrap(),
            "Pass(\n    name: \"a\",\n    kind: \"b\",\n    group: \"g\",\n)\n"
        );
        let bare = "Pass(\n    name: \"a\",\n    kind: \"b\" // no comma\n)";
        assert_eq!(
            set(bare, &[field("group")], "\"g\"").unwrap(),
            "Pass(\n    name: \"a\",\n    kind: \"b\", // no comma\n    group: \"g\"\n)",
            "no trailing comma: the old last entry gains one, the new one has none"
        );
        let list = "[\n  1,\n  // two\n  2,\n]";
        assert_eq!(
            insert(list, &[], 1, "9").unwrap(),
            "[\n  1,\n  9,\n  // two\n  2,\n]",
            "above the comment attached to the entry it goes before"
        );
    }

    #[test]
    fn multi_line_values_take_the_indentation_of_their_place() {
        let text = "(\n    passes: [\n        A(x: 1),\n    ],\n)";
        let pass = "B(\n    x: 2,\n    y: [\n        3,\n    ],\n)";
        assert_eq!(
            insert(text, &[field("passes")], 1, pass).unwrap(),
            "(\n    passes: [\n        A(x: 1),\n        B(\n            x: 2,\n            y: [\n                3,\n            ],\n        ),\n    ],\n)"
        );
    }

    #[test]
    fn crlf_files_gain_crlf_lines() {
        let text = "[\r\n    1,\r\n]\r\n";
        assert_eq!(
            insert(text, &[], 1, "(\n  a: 2,\n)").unwrap(),
            "[\r\n    1,\r\n    (\r\n      a: 2,\r\n    ),\r\n]\r\n"
        );
    }

    #[test]
    fn removal_takes_the_lines_and_comments_of_an_entry_alone_on_them() {
        let text = "[\n    1,\n\n    // about two\n    2, // two\n    3,\n]";
        assert_eq!(
            remove(text, &[Step::Index(1)]).unwrap(),
            "[\n    1,\n\n    3,\n]"
        );
        let bare = "[\n    1,\n    2\n]";
        assert_eq!(remove(bare, &[Step::Index(1)]).unwrap(), "[\n    1\n]");
    }

    #[test]
    fn removal_inline_takes_one_comma() {
        assert_eq!(remove("[1, 2, 3]", &[Step::Index(0)]).unwrap(), "[2, 3]");
        assert_eq!(remove("[1, 2, 3]", &[Step::Index(1)]).unwrap(), "[1, 3]");
        assert_eq!(remove("[1, 2, 3]", &[Step::Index(2)]).unwrap(), "[1, 2]");
        assert_eq!(remove("[1, 2, 3,]", &[Step::Index(2)]).unwrap(), "[1, 2,]");
        assert_eq!(remove("[1]", &[Step::Index(0)]).unwrap(), "[]");
        assert_eq!(remove("[1,]", &[Step::Index(0)]).unwrap(), "[]");
        assert_eq!(remove("P(a: 1, b: 2)", &[field("a")]).unwrap(), "P(b: 2)");
        assert_eq!(remove("P(a: 1)", &[field("a")]).unwrap(), "P()");
        assert_eq!(
            remove("{\"a\": 1, \"b\": 2}", &[key("b")]).unwrap(),
            "{\"a\": 1}"
        );
    }

    #[test]
    fn refusals_say_why() {
        let text = "(a: [1], m: {\"k\": 1})";
        assert_eq!(
            set(text, &[field("a"), Step::Index(3)], "1"),
            Err(RewriteError::IndexOutOfRange {
                path: ".a[3]".into(),
                len: 1
            })
        );
        assert!(matches!(
            set(text, &[field("nope"), field("x")], "1"),
            Err(RewriteError::NotFound { .. })
        ));
        assert!(matches!(
            set(text, &[field("m"), Step::Index(0)], "1"),
            Err(RewriteError::WrongKind { .. })
        ));
        assert!(matches!(
            set(text, &[field("a")], "1 2"),
            Err(RewriteError::BadValue(_))
        ));
        assert!(matches!(
            set(text, &[field("a")], ""),
            Err(RewriteError::BadValue(_))
        ));
        assert!(matches!(
            set(text, &[field("b c")], "1"),
            Err(RewriteError::BadFieldName(_))
        ));
        assert!(matches!(
            insert(text, &[field("a")], 2, "1"),
            Err(RewriteError::InsertOutOfRange { .. })
        ));
        assert!(matches!(
            insert(text, &[field("m")], 0, "1"),
            Err(RewriteError::WrongKind { .. })
        ));
        assert_eq!(remove(text, &[]), Err(RewriteError::EmptyPath));
        assert!(matches!(
            set("(a: ", &[], "1"),
            Err(RewriteError::Unreadable { .. })
        ));
        // A trailing comment in the new value would swallow `, m: ...`.
        assert!(matches!(
            set(text, &[field("a")], "[2] // c"),
            Err(RewriteError::WouldNotReadBack(_))
        ));
        let shown = set(text, &[field("a"), Step::Index(3)], "1")
            .unwrap_err()
            .to_string();
        assert!(shown.contains(".a[3]"), "{shown}");
    }
}
