//! Where things are in the text of a container: its brackets, the text of each entry, the
//! comma after it, the lines it stands on and their indentation. All positions are byte
//! offsets into the document the [`Value`] was parsed from.

use super::lexer::{Lexer, Token};
use super::trivia::{Piece, PieceKind, pieces};
use super::value::{Value, ValueKind};
use crate::source::FileId;
use std::ops::Range;

/// The text layout of a list, tuple, map or struct.
pub struct Container {
    /// Just after the opening bracket.
    pub open_end: usize,
    /// The closing bracket.
    pub close: usize,
    /// Each entry's text: an element, `key: value` or `name: value`.
    pub entries: Vec<Range<usize>>,
}

impl Container {
    /// The layout of `value`, or `None` when it holds no entries by nature (a number, a
    /// name) or its spans do not fit the text.
    pub fn of(text: &str, value: &Value) -> Option<Container> {
        let start = value.span.start as usize;
        let end = value.span.end as usize;
        let (name, entries): (Option<usize>, Vec<Range<usize>>) = match &value.kind {
            ValueKind::List(items) => (None, items.iter().map(span_of).collect()),
            ValueKind::Tuple { name, items } => (
                name.as_ref().map(|n| n.span.end as usize),
                items.iter().map(span_of).collect(),
            ),
            ValueKind::Struct { name, fields } => (
                name.as_ref().map(|n| n.span.end as usize),
                fields
                    .iter()
                    .map(|f| f.name.span.start as usize..f.value.span.end as usize)
                    .collect(),
            ),
            ValueKind::Map(entries) => (
                None,
                entries
                    .iter()
                    .map(|(k, v)| k.span.start as usize..v.span.end as usize)
                    .collect(),
            ),
            _ => return None,
        };
        let close = end.checked_sub(1)?;
        if !matches!(text.as_bytes().get(close), Some(b')' | b']' | b'}')) {
            return None;
        }
        let open_end = match name {
            None => start + 1,
            // `Name /* c */ (`: the bracket is the first `(` after the name.
            Some(name_end) => {
                let limit = entries.first().map_or(close, |e| e.start);
                pieces(text, name_end..limit)?
                    .into_iter()
                    .find(|p| p.kind == PieceKind::Punct(b'('))?
                    .range
                    .end
            }
        };
        if open_end > close || entries.iter().any(|e| e.start < open_end || e.end > close) {
            return None;
        }
        Some(Container {
            open_end,
            close,
            entries,
        })
    }

    /// Where the gap after entry `i` ends: the next entry, or the closing bracket.
    fn gap_end(&self, i: usize) -> usize {
        self.entries.get(i + 1).map_or(self.close, |e| e.start)
    }

    /// Where the gap before entry `i` starts: after the previous entry's comma, or the
    /// opening bracket.
    fn gap_start(&self, text: &str, i: usize) -> Option<usize> {
        match i.checked_sub(1) {
            None => Some(self.open_end),
            Some(prev) => Some(
                self.comma_after(text, prev)?
                    .map_or(self.entries[prev].end, |c| c.end),
            ),
        }
    }

    /// The comma after entry `i`, if it has one. `None` when the gap cannot be read.
    pub fn comma_after(&self, text: &str, i: usize) -> Option<Option<Range<usize>>> {
        let entry = self.entries.get(i)?;
        let gap = pieces(text, entry.end..self.gap_end(i))?;
        Some(
            gap.into_iter()
                .find(|p| p.kind == PieceKind::Punct(b','))
                .map(|p| p.range),
        )
    }

    /// Where the line after entry `i` begins, when the entry (with its comma and an
    /// optional `// comment`) is the last thing on its line.
    pub fn line_end_after(&self, text: &str, i: usize) -> Option<usize> {
        let from = self
            .comma_after(text, i)?
            .map_or(self.entries.get(i)?.end, |c| c.end);
        let gap = pieces(text, from..self.gap_end(i))?;
        for piece in gap {
            match piece.kind {
                PieceKind::Blank | PieceKind::LineComment => {}
                PieceKind::LineBreak => return Some(piece.range.end),
                _ => return None,
            }
        }
        None
    }

    /// Where entry `i`'s block of lines begins: the start of the `//` comment lines written
    /// directly above it (no blank line between), or the start of its own line. `None`
    /// when the entry shares its line with something before it.
    pub fn block_start(&self, text: &str, i: usize) -> Option<usize> {
        let entry = self.entries.get(i)?;
        if !begins_line(text, entry.start) {
            return None;
        }
        let own_line = line_start(text, entry.start);
        let gap_start = self.gap_start(text, i)?;
        if own_line <= gap_start {
            // The entry's line begins before the gap: it follows the opening bracket or
            // the previous entry on the same line.
            return None;
        }
        let gap = pieces(text, gap_start..own_line)?;
        let lines = gap.split(|p| p.kind == PieceKind::LineBreak);
        // The first segment is the rest of the line the gap starts on: it belongs to what
        // stands there. Every later segment is a whole line.
        let whole_lines: Vec<&[Piece]> = lines.skip(1).collect();
        let mut start = own_line;
        // The last segment is empty: the gap ends at the start of the entry's line.
        for line in whole_lines.iter().rev().skip(1) {
            let is_comment_line = match line {
                [comment] => comment.kind == PieceKind::LineComment,
                [blank, comment] => {
                    blank.kind == PieceKind::Blank && comment.kind == PieceKind::LineComment
                }
                _ => false,
            };
            if !is_comment_line {
                break;
            }
            start = line_start(text, line[0].range.start);
        }
        Some(start)
    }
}

fn span_of(v: &Value) -> Range<usize> {
    v.span.start as usize..v.span.end as usize
}

/// The start of the line holding `pos`.
pub fn line_start(text: &str, pos: usize) -> usize {
    let before = text.as_bytes().get(..pos).unwrap_or(text.as_bytes());
    before
        .iter()
        .rposition(|&c| c == b'\n')
        .map_or(0, |i| i + 1)
}

/// Whether only blanks stand between the start of the line and `pos`.
pub fn begins_line(text: &str, pos: usize) -> bool {
    let from = line_start(text, pos);
    text.as_bytes()
        .get(from..pos)
        .is_some_and(|b| b.iter().all(|&c| matches!(c, b' ' | b'\t')))
}

/// The blanks at the start of the line holding `pos`.
pub fn indent_at(text: &str, pos: usize) -> &str {
    let from = line_start(text, pos);
    let rest = text.get(from..).unwrap_or("");
    let n = rest
        .bytes()
        .take_while(|&c| matches!(c, b' ' | b'\t'))
        .count();
    &rest[..n]
}

/// The line break the document uses: `\r\n` when it has any, else `\n`.
pub fn line_break(text: &str) -> &'static str {
    if text.contains("\r\n") { "\r\n" } else { "\n" }
}

/// One level of indentation below `indent`: a tab under tabs, else four spaces.
pub fn deeper(indent: &str) -> String {
    if indent.ends_with('\t') {
        format!("{indent}\t")
    } else {
        format!("{indent}    ")
    }
}

/// `value` (RON text of one value) laid out to start at a position whose line is indented
/// by `indent`: its own common indentation after the first line is replaced by `indent`,
/// and its line breaks become `line_break`. Line breaks inside strings are left as they
/// are, since they are part of the string.
pub fn reindent(value: &str, indent: &str, line_break: &str) -> String {
    let mut cuts = Vec::new();
    let mut in_string = string_ranges(value).into_iter().peekable();
    for (i, c) in value.bytes().enumerate() {
        while in_string.peek().is_some_and(|r| r.end <= i) {
            in_string.next();
        }
        if c == b'\n' && !in_string.peek().is_some_and(|r| r.contains(&i)) {
            cuts.push(i);
        }
    }
    if cuts.is_empty() {
        return value.to_string();
    }
    let mut lines = Vec::with_capacity(cuts.len() + 1);
    let mut from = 0;
    for &cut in &cuts {
        lines.push(
            value[from..cut]
                .strip_suffix('\r')
                .unwrap_or(&value[from..cut]),
        );
        from = cut + 1;
    }
    lines.push(&value[from..]);
    let blanks = |l: &str| l.bytes().take_while(|&c| matches!(c, b' ' | b'\t')).count();
    let common = lines[1..]
        .iter()
        .filter(|l| !l.trim().is_empty())
        .map(|l| blanks(l))
        .min()
        .unwrap_or(0);
    let mut out = String::from(lines[0]);
    for line in &lines[1..] {
        out.push_str(line_break);
        if !line.trim().is_empty() {
            out.push_str(indent);
            out.push_str(&line[common.min(blanks(line))..]);
        }
    }
    out
}

/// Byte ranges of the string tokens in `text` (all of them, or those before a lexing
/// error).
fn string_ranges(text: &str) -> Vec<Range<usize>> {
    let mut lexer = Lexer::new(text, FileId(0));
    let mut out = Vec::new();
    while let Ok((token, span)) = lexer.next_token() {
        match token {
            Token::Eof => break,
            Token::Str(_) => out.push(span.start as usize..span.end as usize),
            _ => {}
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::parse;

    fn layout(text: &str) -> Container {
        Container::of(text, &parse(text, FileId(0)).unwrap()).unwrap()
    }

    #[test]
    fn finds_brackets_entries_and_commas() {
        let text = "Pass /* c */ (a: 1, b: [2] , )";
        let c = layout(text);
        assert_eq!(&text[c.open_end - 1..c.open_end], "(");
        assert_eq!(c.close, text.len() - 1);
        assert_eq!(&text[c.entries[1].clone()], "b: [2]");
        assert_eq!(c.comma_after(text, 1).unwrap(), Some(27..28));
        assert_eq!(c.comma_after(text, 0).unwrap(), Some(18..19));
    }

    #[test]
    fn block_start_takes_attached_comment_lines_only() {
        let text = "[\n  1, // one\n\n  // not attached\n\n  // attached\n  // too\n  2,\n]";
        let c = layout(text);
        let start = c.block_start(text, 1).unwrap();
        assert!(text[start..].starts_with("  // attached"));
        let first = c.block_start(text, 0).unwrap();
        assert_eq!(first, 2, "the first entry's line starts after `[`");
        assert_eq!(layout("[1, 2]").block_start("[1, 2]", 1), None);
    }

    #[test]
    fn reindent_replaces_common_indent_and_keeps_strings() {
        let v = "Pass(\n        a: 1,\n    )";
        assert_eq!(reindent(v, "\t", "\r\n"), "Pass(\r\n\t    a: 1,\r\n\t)");
        let s = "(a: r\"x\n  y\",\n b: 2)";
        assert_eq!(reindent(s, "  ", "\n"), "(a: r\"x\n  y\",\n  b: 2)");
    }
}
