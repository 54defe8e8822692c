//! Tokens of RON. Every token scan is linear in its length, so a 5 MB string or comment
//! costs one pass over it.

use crate::diagnostic::Diagnostic;
use crate::source::{FileId, Span};

#[derive(Clone, Debug, PartialEq)]
pub enum Token {
    Ident(String),
    Int(i64),
    Float(f64),
    Str(String),
    Punct(char),
    Eof,
}

impl Token {
    pub fn describe(&self) -> String {
        match self {
            Token::Ident(n) => format!("`{}`", truncate(n)),
            Token::Int(_) | Token::Float(_) => "a number".into(),
            Token::Str(_) => "a string".into(),
            Token::Punct(c) => format!("`{c}`"),
            Token::Eof => "the end of the file".into(),
        }
    }
}

fn truncate(s: &str) -> String {
    if s.chars().count() > 40 {
        format!("{}...", s.chars().take(40).collect::<String>())
    } else {
        s.to_string()
    }
}

pub struct Lexer<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    file: FileId,
}

type LexResult<T> = Result<T, Diagnostic>;

impl<'a> Lexer<'a> {
    pub fn new(text: &'a str, file: FileId) -> Self {
        Lexer {
            text,
            bytes: text.as_bytes(),
            pos: 0,
            file,
        }
    }

    fn span(&self, start: usize, end: usize) -> Span {
        Span::new(self.file, start, end)
    }

    /// The next token and its span, skipping whitespace, comments and `#![...]` attributes.
    pub fn next_token(&mut self) -> LexResult<(Token, Span)> {
        self.skip_trivia()?;
        let start = self.pos;
        let Some(&b) = self.bytes.get(self.pos) else {
            return Ok((Token::Eof, self.span(start, start)));
        };
        let token = match b {
            b'(' | b')' | b'[' | b']' | b'{' | b'}' | b',' | b':' => {
                self.pos += 1;
                Token::Punct(b as char)
            }
            b'"' => Token::Str(self.string()?),
            b'r' if matches!(self.bytes.get(self.pos + 1), Some(b'"' | b'#')) => {
                Token::Str(self.raw_string()?)
            }
            b'0'..=b'9' | b'-' | b'+' | b'.' => self.number()?,
            b'\'' => {
                return Err(Diagnostic::error(
                    "syntax",
                    self.span(start, start + 1),
                    "character literals are not used in graph files",
                )
                .with_hint("use a string in double quotes"));
            }
            _ if is_ident_start(self.peek_char()) => {
                while self.pos < self.bytes.len() && is_ident_continue(self.peek_char()) {
                    self.pos += self.peek_char().len_utf8();
                }
                Token::Ident(self.text[start..self.pos].to_string())
            }
            _ => {
                let c = self.peek_char();
                let shown = if c.is_control() {
                    format!("byte 0x{:02x}", b)
                } else {
                    format!("`{c}`")
                };
                return Err(Diagnostic::error(
                    "syntax",
                    self.span(start, start + c.len_utf8()),
                    format!("unexpected character {shown}"),
                )
                .with_hint(
                    "graph files are RON text: `Graph(name: ..., resources: {...}, passes: [...])`",
                ));
            }
        };
        Ok((token, self.span(start, self.pos)))
    }

    fn peek_char(&self) -> char {
        self.text[self.pos..].chars().next().unwrap_or('\0')
    }

    fn skip_trivia(&mut self) -> LexResult<()> {
        loop {
            let rest = &self.bytes[self.pos..];
            match rest {
                [b' ' | b'\t' | b'\n' | b'\r', ..] => self.pos += 1,
                [b'/', b'/', ..] => {
                    self.pos += rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len());
                }
                [b'/', b'*', ..] => self.block_comment()?,
                [b'#', b'!', b'[', ..] => {
                    // `#![enable(...)]` extensions: skipped, they change nothing here. One
                    // ends on its own line, so a missing `]` is reported there rather than
                    // at whatever `]` comes next in the file.
                    let start = self.pos;
                    let line = &rest[..rest.iter().position(|&c| c == b'\n').unwrap_or(rest.len())];
                    match attribute_end(line) {
                        Some(end) => self.pos += end + 1,
                        None => {
                            let shown = line.trim_ascii_end().len().max(3);
                            return Err(Diagnostic::error(
                                "syntax",
                                self.span(start, start + shown),
                                "unterminated `#![...]` attribute",
                            )
                            .with_hint("close it on the same line: `#![enable(implicit_some)]`"));
                        }
                    }
                }
                _ => return Ok(()),
            }
        }
    }

    fn block_comment(&mut self) -> LexResult<()> {
        let start = self.pos;
        let mut depth = 0usize;
        while self.pos < self.bytes.len() {
            match &self.bytes[self.pos..] {
                [b'/', b'*', ..] => {
                    depth += 1;
                    self.pos += 2;
                }
                [b'*', b'/', ..] => {
                    depth -= 1;
                    self.pos += 2;
                    if depth == 0 {
                        return Ok(());
                    }
                }
                _ => self.pos += 1,
            }
        }
        Err(Diagnostic::error(
            "syntax",
            self.span(start, start + 2),
            "unterminated block comment",
        )
        .with_hint("close it with `*/`"))
    }

    fn string(&mut self) -> LexResult<String> {
        let start = self.pos;
        self.pos += 1;
        let mut out = String::new();
        loop {
            let rest = &self.text[self.pos..];
            // Copy the run up to the next quote or escape in one go.
            let run = rest.find(['"', '\\']).unwrap_or(rest.len());
            out.push_str(&rest[..run]);
            self.pos += run;
            match self.bytes.get(self.pos) {
                None => {
                    return Err(Diagnostic::error(
                        "syntax",
                        self.span(start, start + 1),
                        "unterminated string",
                    )
                    .with_hint("close the string with `\"`"));
                }
                Some(b'"') => {
                    self.pos += 1;
                    return Ok(out);
                }
                Some(_) => out.push(self.escape()?),
            }
        }
    }

    fn escape(&mut self) -> LexResult<char> {
        let start = self.pos;
        self.pos += 1;
        let c = self.peek_char();
        self.pos += c.len_utf8();
        let bad = |l: &Self| {
            Diagnostic::error("syntax", l.span(start, l.pos), "invalid escape in string")
                .with_hint("valid escapes are \\n \\r \\t \\\\ \\\" \\0 and \\u{XXXX}")
        };
        Ok(match c {
            'n' => '\n',
            'r' => '\r',
            't' => '\t',
            '\\' => '\\',
            '"' => '"',
            '\'' => '\'',
            '0' => '\0',
            'u' => {
                if self.bytes.get(self.pos) != Some(&b'{') {
                    return Err(bad(self));
                }
                let close = self.text[self.pos..]
                    .find('}')
                    .filter(|&i| i <= 8)
                    .ok_or_else(|| bad(self))?;
                let hex = &self.text[self.pos + 1..self.pos + close];
                self.pos += close + 1;
                u32::from_str_radix(hex, 16)
                    .ok()
                    .and_then(char::from_u32)
                    .ok_or_else(|| bad(self))?
            }
            _ => return Err(bad(self)),
        })
    }

    fn raw_string(&mut self) -> LexResult<String> {
        let start = self.pos;
        self.pos += 1;
        let hashes = self.bytes[self.pos..]
            .iter()
            .take_while(|&&c| c == b'#')
            .count();
        self.pos += hashes;
        if self.bytes.get(self.pos) != Some(&b'"') {
            return Err(Diagnostic::error(
                "syntax",
                self.span(start, self.pos),
                "expected `\"` to open a raw string",
            ));
        }
        self.pos += 1;
        let terminator = format!("\"{}", "#".repeat(hashes));
        match self.text[self.pos..].find(&terminator) {
            Some(end) => {
                let s = self.text[self.pos..self.pos + end].to_string();
                self.pos += end + terminator.len();
                Ok(s)
            }
            None => Err(Diagnostic::error(
                "syntax",
                self.span(start, start + 2),
                "unterminated raw string",
            )),
        }
    }

    fn number(&mut self) -> LexResult<Token> {
        let start = self.pos;
        if matches!(self.bytes[self.pos], b'-' | b'+') {
            self.pos += 1;
        }
        let radix = match &self.bytes[self.pos..] {
            [b'0', b'x', ..] => 16,
            [b'0', b'b', ..] => 2,
            [b'0', b'o', ..] => 8,
            _ => 10,
        };
        if radix != 10 {
            self.pos += 2;
            let digits_start = self.pos;
            while self.pos < self.bytes.len()
                && (self.bytes[self.pos].is_ascii_alphanumeric() || self.bytes[self.pos] == b'_')
            {
                self.pos += 1;
            }
            let digits: String = self.text[digits_start..self.pos]
                .chars()
                .filter(|&c| c != '_')
                .collect();
            let negative = self.bytes[start] == b'-';
            return self.integer(start, &digits, radix, negative);
        }
        let mut is_float = false;
        while let Some(&c) = self.bytes.get(self.pos) {
            match c {
                b'0'..=b'9' | b'_' => self.pos += 1,
                b'.' if !is_float => {
                    is_float = true;
                    self.pos += 1;
                }
                b'e' | b'E' => {
                    is_float = true;
                    self.pos += 1;
                    if matches!(self.bytes.get(self.pos), Some(b'-' | b'+')) {
                        self.pos += 1;
                    }
                }
                _ => break,
            }
        }
        // `inf`, `NaN` after a sign.
        if self.pos == start + 1 && matches!(self.bytes[start], b'-' | b'+') {
            return Err(self.bad_number(start));
        }
        let literal: String = self.text[start..self.pos]
            .chars()
            .filter(|&c| c != '_')
            .collect();
        if is_float {
            literal
                .parse::<f64>()
                .map(Token::Float)
                .map_err(|_| self.bad_number(start))
        } else {
            let negative = literal.starts_with('-');
            let digits = literal.trim_start_matches(['-', '+']);
            self.integer(start, digits, 10, negative)
        }
    }

    /// A signed 64-bit integer from its digits, the same way in every radix: the magnitude is
    /// read as u64, so `-0x8000_0000_0000_0000` is `i64::MIN` as `-9223372036854775808` is.
    fn integer(&self, start: usize, digits: &str, radix: u32, negative: bool) -> LexResult<Token> {
        if digits.is_empty() || !digits.chars().all(|c| c.is_digit(radix)) {
            return Err(self.bad_number(start));
        }
        let magnitude = u64::from_str_radix(digits, radix).ok();
        let value = magnitude.and_then(|m| {
            if negative {
                0i64.checked_sub_unsigned(m)
            } else {
                i64::try_from(m).ok()
            }
        });
        match value {
            Some(v) => Ok(Token::Int(v)),
            None => {
                let why = if magnitude.is_some() {
                    "integer is outside the signed 64-bit range of graph files, -2^63 to 2^63-1"
                } else {
                    "integer does not fit in 64 bits"
                };
                Err(Diagnostic::error("number-too-large", self.span(start, self.pos), why)
                    .with_hint("sizes and counts in graph files are far smaller than this; check for a typo"))
            }
        }
    }

    fn bad_number(&self, start: usize) -> Diagnostic {
        Diagnostic::error(
            "syntax",
            self.span(start, self.pos.max(start + 1)),
            "invalid number",
        )
    }
}

/// In a line that starts with `#![`, the index of the `]` that closes it: the first one
/// outside parentheses.
pub(super) fn attribute_end(line: &[u8]) -> Option<usize> {
    let mut depth = 0usize;
    for (i, &c) in line.iter().enumerate().skip(3) {
        match c {
            b'(' => depth += 1,
            b')' => depth = depth.saturating_sub(1),
            b']' if depth == 0 => return Some(i),
            _ => {}
        }
    }
    None
}

fn is_ident_start(c: char) -> bool {
    c.is_alphabetic() || c == '_'
}

fn is_ident_continue(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}
