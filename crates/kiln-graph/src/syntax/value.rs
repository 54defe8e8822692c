//! The span-keeping value tree.

use crate::source::{Span, Spanned};

#[derive(Clone, Debug, PartialEq)]
pub struct Value {
    pub kind: ValueKind,
    pub span: Span,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Field {
    pub name: Spanned<String>,
    pub value: Value,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ValueKind {
    Bool(bool),
    Int(i64),
    Float(f64),
    Str(String),
    /// A bare name: a unit enum variant such as `Output` or `Sampled`.
    Ident(String),
    /// `Name(a, b)` or `(a, b)`.
    Tuple {
        name: Option<Spanned<String>>,
        items: Vec<Value>,
    },
    /// `Name(a: 1, b: 2)` or `(a: 1, b: 2)`.
    Struct {
        name: Option<Spanned<String>>,
        fields: Vec<Field>,
    },
    List(Vec<Value>),
    Map(Vec<(Value, Value)>),
}

impl Value {
    /// A short description of what was found, for "expected X, found Y" messages.
    pub fn describe(&self) -> String {
        match &self.kind {
            ValueKind::Bool(_) => "a boolean".into(),
            ValueKind::Int(_) => "an integer".into(),
            ValueKind::Float(_) => "a float".into(),
            ValueKind::Str(_) => "a string".into(),
            ValueKind::Ident(n) => format!("`{n}`"),
            ValueKind::Tuple { name: Some(n), .. } | ValueKind::Struct { name: Some(n), .. } => {
                format!("`{}(...)`", n.value)
            }
            ValueKind::Tuple { .. } => "a tuple".into(),
            ValueKind::Struct { .. } => "a struct".into(),
            ValueKind::List(_) => "a list".into(),
            ValueKind::Map(_) => "a map".into(),
        }
    }

    /// The variant name of an enum-like value: `Foo`, `Foo(..)` or `Foo(a: ..)`.
    pub fn variant_name(&self) -> Option<&Spanned<String>> {
        match &self.kind {
            ValueKind::Tuple { name, .. } | ValueKind::Struct { name, .. } => name.as_ref(),
            _ => None,
        }
    }

    pub fn as_f64(&self) -> Option<f64> {
        match self.kind {
            ValueKind::Int(i) => Some(i as f64),
            ValueKind::Float(f) => Some(f),
            _ => None,
        }
    }
}
