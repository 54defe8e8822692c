//! Where a file declares its globals, structs, struct members and functions. naga keeps no
//! spans for struct members, and the spans it keeps for composed modules are relative to
//! text naga_oil generated; this scan of the file itself gives each name's exact place.

use std::ops::Range;

#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Declared {
    pub name: String,
    /// The name as written.
    pub span: Range<usize>,
}

#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct StructDeclared {
    pub name: String,
    pub span: Range<usize>,
    pub members: Vec<Declared>,
}

/// Module-scope declarations of one file, in source order. Both branches of an `#ifdef`
/// are seen; lookups take the first.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Declarations {
    pub globals: Vec<Declared>,
    pub structs: Vec<StructDeclared>,
    pub functions: Vec<Declared>,
}

impl Declarations {
    pub fn global(&self, name: &str) -> Option<&Declared> {
        self.globals.iter().find(|d| d.name == name)
    }

    pub fn structure(&self, name: &str) -> Option<&StructDeclared> {
        self.structs.iter().find(|d| d.name == name)
    }

    pub fn function(&self, name: &str) -> Option<&Declared> {
        self.functions.iter().find(|d| d.name == name)
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Word(Range<usize>),
    Punct(u8, usize),
}

pub fn scan_declarations(text: &str) -> Declarations {
    let tokens = tokenize(text);
    let word = |i: usize| match tokens.get(i) {
        Some(Token::Word(r)) => Some(&text[r.clone()]),
        _ => None,
    };
    let punct = |i: usize| match tokens.get(i) {
        Some(Token::Punct(c, _)) => Some(*c),
        _ => None,
    };
    let declared = |i: usize| match tokens.get(i) {
        Some(Token::Word(r)) => Some(Declared {
            name: text[r.clone()].to_string(),
            span: r.clone(),
        }),
        _ => None,
    };

    let mut out = Declarations::default();
    let mut depth = 0usize;
    let mut i = 0;
    while i < tokens.len() {
        match (&tokens[i], depth) {
            (Token::Punct(b'{', _), _) => depth += 1,
            (Token::Punct(b'}', _), _) => depth = depth.saturating_sub(1),
            (Token::Word(_), 0) if i == 0 || punct(i - 1) != Some(b'@') => match word(i) {
                Some("var") => {
                    let mut k = i + 1;
                    if punct(k) == Some(b'<') {
                        k = skip_balanced(&tokens, k, b'<', b'>');
                    }
                    if let Some(d) = declared(k) {
                        out.globals.push(d);
                    }
                    i = k;
                }
                Some("fn") => {
                    if let Some(d) = declared(i + 1) {
                        out.functions.push(d);
                    }
                    i += 1;
                }
                Some("struct") => {
                    let Some(name) = declared(i + 1) else {
                        i += 1;
                        continue;
                    };
                    let mut structure = StructDeclared {
                        name: name.name,
                        span: name.span,
                        members: Vec::new(),
                    };
                    let mut k = i + 2;
                    if punct(k) == Some(b'{') {
                        k += 1;
                        // Inside the body, a name followed by `:` is a member; attributes
                        // and the angle brackets and parentheses of types are skipped.
                        while k < tokens.len() && punct(k) != Some(b'}') {
                            match (&tokens[k], punct(k + 1)) {
                                (Token::Punct(b'@', _), _) => {
                                    k += 2;
                                    if punct(k) == Some(b'(') {
                                        k = skip_balanced(&tokens, k, b'(', b')');
                                    }
                                    continue;
                                }
                                (Token::Punct(b'<', _), _) => {
                                    k = skip_balanced(&tokens, k, b'<', b'>');
                                    continue;
                                }
                                (Token::Word(_), Some(b':')) => {
                                    if let Some(d) = declared(k) {
                                        structure.members.push(d);
                                    }
                                }
                                _ => {}
                            }
                            k += 1;
                        }
                    }
                    out.structs.push(structure);
                    i = k;
                    continue;
                }
                _ => {}
            },
            _ => {}
        }
        i += 1;
    }
    out
}

/// The index just past the bracket that closes the one at `open_at`.
fn skip_balanced(tokens: &[Token], open_at: usize, open: u8, close: u8) -> usize {
    let mut depth = 0usize;
    let mut k = open_at;
    while k < tokens.len() {
        if let Token::Punct(c, _) = tokens[k] {
            if c == open {
                depth += 1;
            } else if c == close {
                depth -= 1;
                if depth == 0 {
                    return k + 1;
                }
            } else if c == b';' || c == b'{' || c == b'}' {
                // A stray bracket: stop at the end of the declaration.
                return k;
            }
        }
        k += 1;
    }
    k
}

/// Words and single punctuation bytes, without comments, directive lines (`#import ...`)
/// or whitespace. `a::b` is read as one word followed by punctuation, which is all the
/// declaration scan needs.
fn tokenize(text: &str) -> Vec<Token> {
    let bytes = text.as_bytes();
    let mut tokens = Vec::new();
    let mut i = 0;
    let mut line_start = true;
    while i < bytes.len() {
        let b = bytes[i];
        if b == b'\n' {
            line_start = true;
            i += 1;
        } else if b.is_ascii_whitespace() {
            i += 1;
        } else if (b == b'#' && line_start) || bytes[i..].starts_with(b"//") {
            // Directive lines (`#import ...`) and line comments.
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
        } else if bytes[i..].starts_with(b"/*") {
            let mut depth = 0;
            while i < bytes.len() {
                if bytes[i..].starts_with(b"/*") {
                    depth += 1;
                    i += 2;
                } else if bytes[i..].starts_with(b"*/") {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
        } else if b.is_ascii_alphanumeric() || b == b'_' {
            let start = i;
            while i < bytes.len() && (bytes[i].is_ascii_alphanumeric() || bytes[i] == b'_') {
                i += 1;
            }
            tokens.push(Token::Word(start..i));
            line_start = false;
        } else {
            if b.is_ascii() {
                tokens.push(Token::Punct(b, i));
            }
            i += 1;
            line_start = false;
        }
    }
    tokens
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = r#"#import common::color
// var commented: f32;
/* struct Hidden { a: f32 } /* nested */ */
struct Params {
    @align(16) exposure_ev: f32,
    weights: array<vec4<f32>, 2>,
    operator_: u32,
}
@group(0) @binding(0) var scene: texture_2d<f32>;
@group(1) @binding(0) var<uniform> params: Params;
var<private> seed: u32;
@fragment
fn fs_main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    var local: f32 = 1.0;
    return vec4(local);
}
"#;

    #[test]
    fn finds_module_scope_names() {
        let d = scan_declarations(TEXT);
        let names = |v: &[Declared]| v.iter().map(|d| d.name.clone()).collect::<Vec<_>>();
        assert_eq!(names(&d.globals), ["scene", "params", "seed"]);
        assert_eq!(names(&d.functions), ["fs_main"]);
        assert_eq!(d.structs.len(), 1);
        assert_eq!(
            names(&d.structs[0].members),
            ["exposure_ev", "weights", "operator_"]
        );
        let scene = d.global("scene").unwrap();
        assert_eq!(&TEXT[scene.span.clone()], "scene");
        let member = &d.structure("Params").unwrap().members[2];
        assert_eq!(&TEXT[member.span.clone()], "operator_");
    }

    #[test]
    fn survives_truncated_text() {
        for end in 0..TEXT.len() {
            if TEXT.is_char_boundary(end) {
                scan_declarations(&TEXT[..end]);
            }
        }
    }
}
