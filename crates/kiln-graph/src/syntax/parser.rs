//! Recursive-descent parser from tokens to [`Value`]s, with a nesting limit so that deep
//! input is an error rather than a stack overflow.

use super::lexer::{Lexer, Token};
use super::value::{Field, Value, ValueKind};
use crate::diagnostic::Diagnostic;
use crate::source::{FileId, Span, Spanned};
use std::collections::VecDeque;

/// Deepest nesting of brackets accepted. Real graphs nest about 6 deep.
pub const MAX_DEPTH: usize = 64;

/// Parse one RON document. Syntax errors stop the parse: the first one is returned.
pub fn parse(text: &str, file: FileId) -> Result<Value, Diagnostic> {
    let mut p = Parser {
        lexer: Lexer::new(text, file),
        ahead: VecDeque::new(),
        depth: 0,
    };
    let (first, first_span) = p.peek(0)?.clone();
    if first == Token::Eof {
        return Err(Diagnostic::error("empty-file", first_span, "the file is empty")
            .with_hint("a graph file holds one `Graph(name: ..., output: ..., resources: {...}, passes: [...])`"));
    }
    let value = p.value()?;
    let (tok, span) = p.next()?;
    if tok != Token::Eof {
        return Err(Diagnostic::error(
            "syntax",
            span,
            format!("expected the end of the file, found {}", tok.describe()),
        )
        .with_hint("a graph file holds exactly one value"));
    }
    Ok(value)
}

struct Parser<'a> {
    lexer: Lexer<'a>,
    ahead: VecDeque<(Token, Span)>,
    depth: usize,
}

type ParseResult<T> = Result<T, Diagnostic>;

impl Parser<'_> {
    fn peek(&mut self, n: usize) -> ParseResult<&(Token, Span)> {
        while self.ahead.len() <= n {
            let t = self.lexer.next_token()?;
            self.ahead.push_back(t);
        }
        Ok(&self.ahead[n])
    }

    fn next(&mut self) -> ParseResult<(Token, Span)> {
        self.peek(0)?;
        Ok(self.ahead.pop_front().expect("just filled"))
    }

    fn enter(&mut self, span: Span) -> ParseResult<()> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(Diagnostic::error(
                "too-deep",
                span,
                format!("nesting deeper than {MAX_DEPTH} levels"),
            )
            .with_hint(
                "graph files nest a few levels; this looks like generated or corrupt input",
            ));
        }
        Ok(())
    }

    fn value(&mut self) -> ParseResult<Value> {
        let (tok, span) = self.next()?;
        match tok {
            Token::Int(v) => Ok(Value {
                kind: ValueKind::Int(v),
                span,
            }),
            Token::Float(v) => Ok(Value {
                kind: ValueKind::Float(v),
                span,
            }),
            Token::Str(s) => Ok(Value {
                kind: ValueKind::Str(s),
                span,
            }),
            Token::Ident(name) => match name.as_str() {
                "true" | "false" => Ok(Value {
                    kind: ValueKind::Bool(name == "true"),
                    span,
                }),
                _ if self.peek(0)?.0 == Token::Punct('(') => {
                    let open = self.next()?.1;
                    self.parens(Some(Spanned::new(name, span)), open)
                }
                _ => Ok(Value {
                    kind: ValueKind::Ident(name),
                    span,
                }),
            },
            Token::Punct('(') => self.parens(None, span),
            Token::Punct('[') => self.list(span),
            Token::Punct('{') => self.map(span),
            Token::Eof => Err(unexpected_eof(span, "a value")),
            other => Err(Diagnostic::error(
                "syntax",
                span,
                format!("expected a value, found {}", other.describe()),
            )),
        }
    }

    /// After an item inside brackets: `,` continues, `close` ends (left for the caller).
    fn separator(&mut self, open: Span, close: char) -> ParseResult<()> {
        // Compared in place: cloning the token would copy every string and name.
        let (tok, _) = self.peek(0)?;
        if *tok == Token::Punct(',') {
            self.next()?;
            return Ok(());
        }
        if *tok == Token::Punct(close) {
            return Ok(());
        }
        let (tok, span) = self.peek(0)?.clone();
        let d = if tok == Token::Eof {
            unexpected_eof(span, &format!("`,` or `{close}`"))
        } else {
            Diagnostic::error(
                "syntax",
                span,
                format!("expected `,` or `{close}`, found {}", tok.describe()),
            )
        };
        Err(d.with_label(open, "opened here"))
    }

    /// The closing bracket if it is next. The end of the file here is reported at the
    /// bracket that was left open.
    fn closing(&mut self, open: Span, close: char) -> ParseResult<Option<Span>> {
        let (tok, span) = self.peek(0)?;
        if *tok == Token::Eof {
            return Err(unexpected_eof(*span, &format!("a value or `{close}`"))
                .with_label(open, "opened here"));
        }
        if self.peek(0)?.0 == Token::Punct(close) {
            self.depth -= 1;
            return Ok(Some(self.next()?.1));
        }
        Ok(None)
    }

    /// After `(`, with an optional name before it: a tuple `(a, b)` or a struct `(a: 1)`.
    fn parens(&mut self, name: Option<Spanned<String>>, open: Span) -> ParseResult<Value> {
        self.enter(open)?;
        let start = name.as_ref().map_or(open, |n| n.span);
        let mut items = Vec::new();
        let mut fields = Vec::new();
        loop {
            if let Some(close) = self.closing(open, ')')? {
                let kind = if fields.is_empty() {
                    ValueKind::Tuple { name, items }
                } else {
                    ValueKind::Struct { name, fields }
                };
                return Ok(Value {
                    kind,
                    span: start.to(close),
                });
            }
            let is_field =
                matches!(self.peek(0)?.0, Token::Ident(_)) && self.peek(1)?.0 == Token::Punct(':');
            if is_field {
                let (tok, span) = self.next()?;
                if !items.is_empty() {
                    return Err(Diagnostic::error(
                        "syntax",
                        span,
                        "a named field after positional values",
                    )
                    .with_label(open, "in this group")
                    .with_hint("use either `(a, b)` or `(x: a, y: b)`"));
                }
                self.next()?; // the colon
                let Token::Ident(field_name) = tok else {
                    unreachable!("checked to be an ident")
                };
                let value = self.value()?;
                fields.push(Field {
                    name: Spanned::new(field_name, span),
                    value,
                });
            } else {
                if !fields.is_empty() {
                    let span = self.peek(0)?.1;
                    return Err(Diagnostic::error("syntax", span, "expected `name: value`")
                        .with_label(open, "in this struct"));
                }
                items.push(self.value()?);
            }
            self.separator(open, ')')?;
        }
    }

    fn list(&mut self, open: Span) -> ParseResult<Value> {
        self.enter(open)?;
        let mut items = Vec::new();
        loop {
            if let Some(close) = self.closing(open, ']')? {
                return Ok(Value {
                    kind: ValueKind::List(items),
                    span: open.to(close),
                });
            }
            items.push(self.value()?);
            self.separator(open, ']')?;
        }
    }

    fn map(&mut self, open: Span) -> ParseResult<Value> {
        self.enter(open)?;
        let mut entries = Vec::new();
        loop {
            if let Some(close) = self.closing(open, '}')? {
                return Ok(Value {
                    kind: ValueKind::Map(entries),
                    span: open.to(close),
                });
            }
            let key = self.value()?;
            let (tok, span) = self.next()?;
            if tok != Token::Punct(':') {
                let d = if tok == Token::Eof {
                    unexpected_eof(span, "`:`")
                } else {
                    Diagnostic::error(
                        "syntax",
                        span,
                        format!("expected `:` after a map key, found {}", tok.describe()),
                    )
                };
                return Err(d.with_label(open, "in this map"));
            }
            let value = self.value()?;
            entries.push((key, value));
            self.separator(open, '}')?;
        }
    }
}

fn unexpected_eof(span: Span, expected: &str) -> Diagnostic {
    Diagnostic::error(
        "truncated",
        span,
        format!("unexpected end of file, expected {expected}"),
    )
    .with_hint("the file looks truncated: close every `(`, `[` and `{`")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(text: &str) -> Result<Value, Diagnostic> {
        parse(text, FileId(0))
    }

    #[test]
    fn reads_structs_tuples_maps_and_lists() {
        let v = p(r#"Graph(a: 1, b: [1.5, "x"], c: {"k": Fixed(2, 3)}, d: Output, e: (1, 2))"#)
            .unwrap();
        let ValueKind::Struct { name, fields } = v.kind else {
            panic!("not a struct")
        };
        assert_eq!(name.unwrap().value, "Graph");
        let names: Vec<&str> = fields.iter().map(|f| f.name.value.as_str()).collect();
        assert_eq!(names, ["a", "b", "c", "d", "e"]);
        assert_eq!(fields[0].value.kind, ValueKind::Int(1));
        assert_eq!(fields[3].value.kind, ValueKind::Ident("Output".into()));
    }

    #[test]
    fn keeps_spans_of_values() {
        let text = "Graph(name: \"x\", n: 42)";
        let v = p(text).unwrap();
        let ValueKind::Struct { fields, .. } = v.kind else {
            panic!()
        };
        let s = fields[1].value.span;
        assert_eq!(&text[s.start as usize..s.end as usize], "42");
        assert_eq!(
            &text[fields[1].name.span.start as usize..fields[1].name.span.end as usize],
            "n"
        );
    }

    #[test]
    fn comments_trailing_commas_and_escapes() {
        let v = p("/* a /* nested */ */ [1, 2, // c\n \"a\\n\\u{41}\",]").unwrap();
        let ValueKind::List(items) = v.kind else {
            panic!()
        };
        assert_eq!(items[2].kind, ValueKind::Str("a\nA".into()));
    }

    #[test]
    fn empty_and_truncated_files_are_errors() {
        assert_eq!(p("  // nothing\n").unwrap_err().code, "empty-file");
        let e = p("Graph(name: \"x\", passes: [").unwrap_err();
        assert_eq!(e.code, "truncated");
        assert!(!e.labels.is_empty(), "points at the open bracket");
    }

    #[test]
    fn deep_nesting_is_an_error_not_a_crash() {
        let text = "[".repeat(100_000);
        assert_eq!(p(&text).unwrap_err().code, "too-deep");
    }

    #[test]
    fn huge_integer_is_an_error() {
        assert_eq!(
            p("123456789012345678901234567890").unwrap_err().code,
            "number-too-large"
        );
    }
}
