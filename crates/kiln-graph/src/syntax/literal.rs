//! RON text for single values: what the rewriter writes when a caller hands it a number or a
//! name rather than text. Each literal reads back through [`super::parse`] as exactly the
//! value it was made from.

use super::lexer::{Lexer, Token};
use crate::source::FileId;

/// The shortest RON text that reads back as exactly `x`, always with a `.` or an exponent so
/// that it stays a float: `1.0`, `0.25`, `1e-7`, `-0.0`. `None` for NaN and the infinities,
/// which graph and scene files cannot spell.
pub fn float_literal(x: f64) -> Option<String> {
    if !x.is_finite() {
        return None;
    }
    // `Debug` prints the shortest digits that round-trip, and keeps a `.0` or an exponent
    // on whole numbers, which `Display` drops (`1`) or spells out in full (`1e300`).
    Some(format!("{x:?}"))
}

/// `s` in double quotes, with `\`, `"` and control characters escaped the way the lexer
/// reads them back.
pub fn string_literal(s: &str) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push('"');
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\r' => out.push_str("\\r"),
            '\t' => out.push_str("\\t"),
            '\0' => out.push_str("\\0"),
            c if c.is_control() => out.push_str(&format!("\\u{{{:x}}}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}

/// Whether `name` can stand as a struct field name: the lexer reads it as one identifier.
pub fn is_field_name(name: &str) -> bool {
    let mut lexer = Lexer::new(name, FileId(0));
    match lexer.next_token() {
        Ok((Token::Ident(read), span)) => {
            read == name && span.start == 0 && matches!(lexer.next_token(), Ok((Token::Eof, _)))
        }
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::syntax::{ValueKind, parse};

    fn read(text: &str) -> ValueKind {
        parse(text, FileId(0)).expect("literal parses").kind
    }

    #[test]
    fn floats_stay_floats_and_round_trip() {
        for x in [
            1.0,
            0.25,
            1e-7,
            -0.0,
            1e300,
            5e-324,
            f64::MAX,
            0.1 + 0.2,
            -150.0,
        ] {
            let text = float_literal(x).unwrap();
            let ValueKind::Float(back) = read(&text) else {
                panic!("{text} is not read as a float")
            };
            assert_eq!(back.to_bits(), x.to_bits(), "{text}");
        }
        assert_eq!(float_literal(1.0).unwrap(), "1.0");
        assert_eq!(float_literal(1e-7).unwrap(), "1e-7");
        assert_eq!(float_literal(f64::NAN), None);
        assert_eq!(float_literal(f64::NEG_INFINITY), None);
    }

    #[test]
    fn strings_round_trip_through_escapes() {
        for s in [
            "plain",
            "quote \" and \\ back",
            "line\nbreak\r\t\0",
            "\u{7}bell",
            "ünï 😀",
            "",
        ] {
            assert_eq!(read(&string_literal(s)), ValueKind::Str(s.into()));
        }
    }

    #[test]
    fn field_names_are_single_identifiers() {
        assert!(is_field_name("split_lambda"));
        assert!(is_field_name("größe"));
        for bad in ["", "a b", "1a", "a:", "\"a\"", " a", "a//"] {
            assert!(!is_field_name(bad), "{bad:?}");
        }
    }
}
