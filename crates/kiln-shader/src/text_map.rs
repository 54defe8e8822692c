//! naga_oil parses a processed copy of each file: directives blanked out, imported names
//! replaced by longer decorated names. Every line stays on its line, so an offset in the
//! copy maps back to the same line of the file; within a line, identifiers are matched one
//! for one, which puts the column back where the original name starts.

/// The offset in `original` that corresponds to `offset` in `processed`.
pub fn map_offset(processed: &str, original: &str, offset: usize) -> usize {
    let offset = floor_char_boundary(processed, offset.min(processed.len()));
    let line = processed[..offset].matches('\n').count();
    let processed_line_start = processed[..offset].rfind('\n').map_or(0, |i| i + 1);
    let column = offset - processed_line_start;
    let processed_line = line_at(processed, processed_line_start);

    let Some(original_line_start) = nth_line_start(original, line) else {
        return original.len();
    };
    let original_line = line_at(original, original_line_start);
    let mapped = map_column(processed_line.as_bytes(), original_line.as_bytes(), column);
    original_line_start + floor_char_boundary(original_line, mapped.min(original_line.len()))
}

fn line_at(text: &str, start: usize) -> &str {
    let rest = &text[start..];
    &rest[..rest.find('\n').unwrap_or(rest.len())]
}

fn nth_line_start(text: &str, line: usize) -> Option<usize> {
    if line == 0 {
        return Some(0);
    }
    text.match_indices('\n').nth(line - 1).map(|(i, _)| i + 1)
}

/// Walk both lines word by word: a word is an identifier, possibly a `a::b` path, so a
/// decorated name in the copy lines up with the path written in the file.
fn map_column(processed: &[u8], original: &[u8], column: usize) -> usize {
    let (mut i, mut j) = (0, 0);
    while i < column && i < processed.len() {
        if is_word_byte(processed[i]) && j < original.len() && is_word_byte(original[j]) {
            let processed_end = word_end(processed, i);
            let original_end = word_end(original, j);
            if column < processed_end {
                return (j + (column - i)).min(original_end);
            }
            i = processed_end;
            j = original_end;
        } else {
            i += 1;
            j += 1;
        }
    }
    j + column.saturating_sub(i)
}

fn is_word_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'_'
}

fn word_end(text: &[u8], mut k: usize) -> usize {
    while k < text.len() {
        if is_word_byte(text[k]) {
            k += 1;
        } else if text[k] == b':'
            && text.get(k + 1) == Some(&b':')
            && text.get(k + 2).is_some_and(|b| is_word_byte(*b))
        {
            k += 2;
        } else {
            break;
        }
    }
    k
}

fn floor_char_boundary(text: &str, mut offset: usize) -> usize {
    while offset > 0 && !text.is_char_boundary(offset) {
        offset -= 1;
    }
    offset
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn identical_lines_map_to_themselves() {
        let text = "fn a() {}\nfn b() { return 1; }\n";
        for offset in 0..text.len() {
            assert_eq!(map_offset(text, text, offset), offset);
        }
    }

    #[test]
    fn decorated_names_line_up_with_paths() {
        let original = "#import common::tonemap\nlet x = tonemap::aces(c) + y;\n";
        let processed = "                       \nlet x = acesX_naga_oil_mod_XMNXW23LPNY5DU5DPNZSW2YLQX(c) + y;\n";
        let y_processed = processed.rfind('y').unwrap();
        let y_original = original.rfind('y').unwrap();
        assert_eq!(map_offset(processed, original, y_processed), y_original);
        let call = processed.find("aces").unwrap();
        assert_eq!(
            map_offset(processed, original, call),
            original.find("tonemap::aces").unwrap()
        );
    }

    #[test]
    fn offsets_past_the_end_are_clamped() {
        assert_eq!(map_offset("ab\ncd\nef", "ab\ncd", 7), 5);
    }
}
