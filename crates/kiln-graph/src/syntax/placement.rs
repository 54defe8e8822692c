//! Where the rewriter puts an inserted entry and what a removed entry takes with it, so that
//! an edit follows the style of the container it touches.
//!
//! - A container written one entry per line (the entry next to the edit begins its line)
//!   gains a line of its own, indented like its siblings, with a comma after it when the
//!   container's last entry has one. Insertion before an entry goes above the `//` comment
//!   lines attached to it.
//! - Any other container gains `, entry` after the previous entry, on the same line.
//! - An empty container written over several lines gains a line indented one level deeper
//!   than its closing bracket; an empty one on one line gains the bare entry.
//! - An entry that stands alone on its lines is removed with those lines: its comma, a
//!   `// comment` after it on its last line, and the `//` comment lines directly above it
//!   (no blank line between), which describe it. Any other entry is removed with one comma
//!   and the blanks after it.

use super::layout::{Container, begins_line, deeper, indent_at, line_break, line_start, reindent};
use super::trivia::{PieceKind, pieces};
use std::ops::Range;

/// Replace `range` of the text by the string.
pub type Edit = (Range<usize>, String);

/// The edits that insert `entry` (RON text of one entry) as entry `index` of `c`. `None`
/// when the container's text cannot be read as the parser read it.
pub fn insertion(text: &str, c: &Container, index: usize, entry: &str) -> Option<Vec<Edit>> {
    let nl = line_break(text);
    let n = c.entries.len();
    if index > n {
        return None;
    }
    if n == 0 {
        let gap = pieces(text, c.open_end..c.close)?;
        let spans_lines = gap.iter().any(|p| p.kind == PieceKind::LineBreak);
        if spans_lines && begins_line(text, c.close) {
            let indent = deeper(indent_at(text, c.close));
            let at = line_start(text, c.close);
            let laid_out = reindent(entry, &indent, nl);
            return Some(vec![(at..at, format!("{indent}{laid_out},{nl}"))]);
        }
        let laid_out = reindent(entry, indent_at(text, c.open_end), nl);
        return Some(vec![(c.open_end..c.open_end, laid_out)]);
    }
    if index < n {
        if let Some(at) = c.block_start(text, index) {
            let indent = indent_at(text, c.entries[index].start);
            let laid_out = reindent(entry, indent, nl);
            return Some(vec![(at..at, format!("{indent}{laid_out},{nl}"))]);
        }
    } else {
        let last = n - 1;
        if let (Some(_), Some(after)) = (c.block_start(text, last), c.line_end_after(text, last)) {
            let end = c.entries[last].end;
            let indent = indent_at(text, c.entries[last].start);
            let laid_out = reindent(entry, indent, nl);
            let mut edits = Vec::new();
            let trailing = if c.comma_after(text, last)?.is_some() {
                ","
            } else {
                edits.push((end..end, ",".to_string()));
                ""
            };
            edits.push((after..after, format!("{indent}{laid_out}{trailing}{nl}")));
            return Some(edits);
        }
    }
    if index > 0 {
        let prev = &c.entries[index - 1];
        let laid_out = reindent(entry, indent_at(text, prev.start), nl);
        Some(vec![(prev.end..prev.end, format!(", {laid_out}"))])
    } else {
        let first = &c.entries[0];
        let laid_out = reindent(entry, indent_at(text, first.start), nl);
        Some(vec![(first.start..first.start, format!("{laid_out}, "))])
    }
}

/// The edits that remove entry `index` of `c`. `None` when the container's text cannot be
/// read as the parser read it.
pub fn removal(text: &str, c: &Container, index: usize) -> Option<Vec<Edit>> {
    let n = c.entries.len();
    let entry = c.entries.get(index)?.clone();
    let comma = c.comma_after(text, index)?;
    let is_last = index + 1 == n;
    if let (Some(start), Some(end)) = (c.block_start(text, index), c.line_end_after(text, index)) {
        let mut edits = vec![(start..end, String::new())];
        // The last entry of a container written without a trailing comma: the entry that
        // becomes last loses its comma too.
        if is_last
            && comma.is_none()
            && index > 0
            && let Some(prev_comma) = c.comma_after(text, index - 1)?
        {
            edits.push((prev_comma, String::new()));
        }
        return Some(edits);
    }
    let range = match comma {
        Some(comma) if !is_last => {
            let blanks = pieces(text, comma.end..c.entries[index + 1].start)?
                .into_iter()
                .take_while(|p| p.kind == PieceKind::Blank)
                .last()
                .map_or(comma.end, |p| p.range.end);
            entry.start..blanks
        }
        // The last entry goes with the comma before it, so that a trailing comma stays.
        _ if index > 0 => c.entries[index - 1].end..entry.end,
        Some(comma) => entry.start..comma.end,
        None => entry,
    };
    Some(vec![(range, String::new())])
}
