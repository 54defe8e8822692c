//! The text between two tokens, cut into pieces: blanks, line breaks, comments and the
//! punctuation among them. The rewriter reads these gaps to find the comma after an entry,
//! the line an entry stands on and the comments written above it.

use super::lexer::attribute_end;
use std::ops::Range;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PieceKind {
    /// Spaces, tabs, and a `\r` that ends no line.
    Blank,
    /// `\n` or `\r\n`.
    LineBreak,
    /// `// ...` up to, not including, the line break.
    LineComment,
    /// `/* ... */`, nested ones included.
    BlockComment,
    /// `#![...]`.
    Attribute,
    /// One of `,`, `:`, `(`, `)`, `[`, `]`, `{`, `}`.
    Punct(u8),
}

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Piece {
    pub kind: PieceKind,
    pub range: Range<usize>,
}

/// The pieces of `text[range]`, or `None` when the range holds anything else (a value, an
/// unterminated comment) or does not lie on character boundaries. The rewriter only asks
/// about gaps the parser has already read as trivia and punctuation.
pub fn pieces(text: &str, range: Range<usize>) -> Option<Vec<Piece>> {
    let bytes = text.as_bytes().get(range.clone())?;
    text.get(range.clone())?;
    let base = range.start;
    let mut out = Vec::new();
    let mut pos = 0;
    while pos < bytes.len() {
        let rest = &bytes[pos..];
        let (kind, len) = match rest {
            [b'\r', b'\n', ..] => (PieceKind::LineBreak, 2),
            [b'\n', ..] => (PieceKind::LineBreak, 1),
            [b' ' | b'\t' | b'\r', ..] => {
                let n = rest
                    .iter()
                    .enumerate()
                    .take_while(|&(i, &c)| {
                        matches!(c, b' ' | b'\t') || (c == b'\r' && rest.get(i + 1) != Some(&b'\n'))
                    })
                    .count();
                (PieceKind::Blank, n)
            }
            [b'/', b'/', ..] => {
                let line = rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len());
                let without_cr = if line > 0 && rest[line - 1] == b'\r' && line < rest.len() {
                    line - 1
                } else {
                    line
                };
                (PieceKind::LineComment, without_cr)
            }
            [b'/', b'*', ..] => (PieceKind::BlockComment, block_comment_len(rest)?),
            [b'#', b'!', b'[', ..] => {
                let line = rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len());
                (PieceKind::Attribute, attribute_end(&rest[..line])? + 1)
            }
            [
                c @ (b',' | b':' | b'(' | b')' | b'[' | b']' | b'{' | b'}'),
                ..,
            ] => (PieceKind::Punct(*c), 1),
            _ => return None,
        };
        out.push(Piece {
            kind,
            range: base + pos..base + pos + len,
        });
        pos += len;
    }
    Some(out)
}

fn block_comment_len(rest: &[u8]) -> Option<usize> {
    let mut depth = 0usize;
    let mut pos = 0;
    while pos < rest.len() {
        match &rest[pos..] {
            [b'/', b'*', ..] => {
                depth += 1;
                pos += 2;
            }
            [b'*', b'/', ..] => {
                depth = depth.checked_sub(1)?;
                pos += 2;
                if depth == 0 {
                    return Some(pos);
                }
            }
            _ => pos += 1,
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kinds(text: &str) -> Vec<PieceKind> {
        pieces(text, 0..text.len())
            .expect("trivia")
            .into_iter()
            .map(|p| p.kind)
            .collect()
    }

    #[test]
    fn cuts_blanks_breaks_comments_and_commas() {
        use PieceKind::*;
        assert_eq!(
            kinds(" , // note\r\n\t/* a /* b */ */\n"),
            [
                Blank,
                Punct(b','),
                Blank,
                LineComment,
                LineBreak,
                Blank,
                BlockComment,
                LineBreak
            ]
        );
        let p = pieces("x// c\r\n", 1..7).unwrap();
        assert_eq!(
            p[0].range,
            1..5,
            "the comment stops before the \\r of a CRLF"
        );
    }

    #[test]
    fn anything_but_trivia_is_refused() {
        assert_eq!(pieces("1", 0..1), None);
        assert_eq!(pieces("/* open", 0..7), None);
        assert_eq!(pieces("ü", 0..1), None, "not on a character boundary");
        assert_eq!(pieces("ab", 1..5), None, "out of range");
    }
}
