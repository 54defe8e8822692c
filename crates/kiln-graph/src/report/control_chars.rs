//! Control characters from a graph (a name with ESC, NUL or BEL in it, a stray carriage
//! return) must not reach a terminal or a CI log as they are: they could clear or recolour
//! the screen, or forge lines of GitHub annotation output. Text a diagnostic prints is
//! escaped here, and so is every name the text and DOT plans print; the JSON formats need
//! nothing, as JSON escapes them itself.

use std::borrow::Cow;

/// Whether `c` is escaped: C0 and C1 controls other than tab and newline, DEL, and the
/// Unicode bidirectional overrides, which reorder what a terminal shows.
fn is_hostile(c: char) -> bool {
    (c.is_control() && c != '\t' && c != '\n')
        || matches!(c, '\u{202A}'..='\u{202E}' | '\u{2066}'..='\u{2069}')
}

/// Each hostile character as `\u{1b}`, the way a graph file would write it.
pub fn escape_controls(text: &str) -> Cow<'_, str> {
    escape_where(text, is_hostile)
}

/// [`escape_controls`] for a name printed inside a line of a plan: a newline is escaped
/// too, so that a name cannot start a line of its own.
pub fn escape_name(text: &str) -> Cow<'_, str> {
    escape_where(text, |c| is_hostile(c) || c == '\n')
}

fn escape_where(text: &str, escaped: impl Fn(char) -> bool) -> Cow<'_, str> {
    if !text.chars().any(&escaped) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len() + 8);
    for c in text.chars() {
        if escaped(c) {
            out.push_str(&format!("\\u{{{:x}}}", c as u32));
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

/// Source text for a snippet: each hostile character becomes as many `?` as it has bytes,
/// so every byte offset (and so every span) still points at the same place. A `\r` before
/// `\n` is a line ending and stays.
pub fn mask_controls(text: &str) -> Cow<'_, str> {
    if !text.chars().any(is_hostile) {
        return Cow::Borrowed(text);
    }
    let mut out = String::with_capacity(text.len());
    let mut chars = text.chars().peekable();
    while let Some(c) = chars.next() {
        if c == '\r' && chars.peek() == Some(&'\n') {
            out.push(c);
        } else if is_hostile(c) {
            out.extend(std::iter::repeat_n('?', c.len_utf8()));
        } else {
            out.push(c);
        }
    }
    Cow::Owned(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_what_a_terminal_would_act_on() {
        assert_eq!(escape_controls("a\u{1b}[2Jb"), "a\\u{1b}[2Jb");
        assert_eq!(escape_controls("nul\0bel\u{7}"), "nul\\u{0}bel\\u{7}");
        assert_eq!(escape_controls("cr\rdel\u{7f}"), "cr\\u{d}del\\u{7f}");
        assert_eq!(escape_controls("\u{202e}txt"), "\\u{202e}txt");
        assert_eq!(escape_controls("tab\tnewline\n"), "tab\tnewline\n");
        assert_eq!(escape_name("a\nb\u{1b}"), "a\\u{a}b\\u{1b}");
    }

    #[test]
    fn masking_keeps_byte_offsets() {
        for text in ["a\u{1b}b", "x\u{85}y", "\u{202e}z", "line\r\nnext\rend"] {
            let masked = mask_controls(text);
            assert_eq!(masked.len(), text.len(), "{text:?}");
            let without_line_ends = masked.replace("\r\n", "\n");
            assert!(!without_line_ends.chars().any(is_hostile), "{masked:?}");
        }
        assert_eq!(mask_controls("line\r\nnext"), "line\r\nnext");
    }
}
