//! Finding where a value sits in the scene text, for errors found after parsing (an unknown
//! material name, a missing file): serde keeps no positions.

use crate::error::Position;

/// The position of the first `key: "value"` in `text` (any whitespace around the colon),
/// pointing at the opening quote.
pub fn string_value(text: &str, key: &str, value: &str) -> Option<Position> {
    let quoted = format!("\"{value}\"");
    let mut from = 0;
    while let Some(found) = text[from..].find(&quoted) {
        let at = from + found;
        let before = text[..at].trim_end();
        if let Some(rest) = before.strip_suffix(':')
            && ends_with_word(rest.trim_end(), key)
        {
            return Some(position_of(text, at));
        }
        from = at + quoted.len();
    }
    None
}

/// The position of the first `key:` in `text`.
pub fn key(text: &str, key: &str) -> Option<Position> {
    let mut from = 0;
    while let Some(found) = text[from..].find(key) {
        let at = from + found;
        let after = text[at + key.len()..].trim_start();
        if after.starts_with(':') && ends_with_word(&text[..at + key.len()], key) {
            return Some(position_of(text, at));
        }
        from = at + key.len();
    }
    None
}

/// `text` ends with `word`, and `word` is not the tail of a longer identifier.
fn ends_with_word(text: &str, word: &str) -> bool {
    text.strip_suffix(word).is_some_and(|head| {
        !head
            .chars()
            .next_back()
            .is_some_and(|c| c.is_alphanumeric() || c == '_')
    })
}

/// Line and column (in characters), both from 1.
pub fn position_of(text: &str, byte: usize) -> Position {
    let head = &text[..byte];
    let line = head.matches('\n').count() + 1;
    let line_start = head.rfind('\n').map_or(0, |i| i + 1);
    Position {
        line,
        column: head[line_start..].chars().count() + 1,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_values_after_their_key() {
        let text = "Entity(\n  name: \"red\",\n  material:  \"red\",\n  base_material: \"blue\", material: \"blue\")";
        assert_eq!(
            string_value(text, "material", "red"),
            Some(Position {
                line: 3,
                column: 14
            })
        );
        assert_eq!(
            string_value(text, "name", "red"),
            Some(Position { line: 2, column: 9 })
        );
        // `base_material` is not `material`.
        assert_eq!(
            string_value(text, "material", "blue"),
            Some(Position {
                line: 4,
                column: 36
            })
        );
        assert_eq!(string_value(text, "model", "red"), None);
        assert_eq!(key(text, "material"), Some(Position { line: 3, column: 3 }));
    }
}
