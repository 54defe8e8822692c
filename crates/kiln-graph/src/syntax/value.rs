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

    /// Whether `other` holds the same content, wherever the text of each lies: the spans are
    /// not compared, floats are compared bit for bit.
    pub fn same_content(&self, other: &Value) -> bool {
        let same_name = |x: &Option<Spanned<String>>, y: &Option<Spanned<String>>| {
            x.as_ref().map(|n| &n.value) == y.as_ref().map(|n| &n.value)
        };
        let same_items = |x: &[Value], y: &[Value]| {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| p.same_content(q))
        };
        match (&self.kind, &other.kind) {
            (ValueKind::Bool(x), ValueKind::Bool(y)) => x == y,
            (ValueKind::Int(x), ValueKind::Int(y)) => x == y,
            (ValueKind::Float(x), ValueKind::Float(y)) => x.to_bits() == y.to_bits(),
            (ValueKind::Str(x), ValueKind::Str(y)) | (ValueKind::Ident(x), ValueKind::Ident(y)) => {
                x == y
            }
            (
                ValueKind::Tuple { name, items },
                ValueKind::Tuple {
                    name: n2,
                    items: i2,
                },
            ) => same_name(name, n2) && same_items(items, i2),
            (
                ValueKind::Struct { name, fields },
                ValueKind::Struct {
                    name: n2,
                    fields: f2,
                },
            ) => {
                same_name(name, n2)
                    && fields.len() == f2.len()
                    && fields.iter().zip(f2).all(|(f, g)| {
                        f.name.value == g.name.value && f.value.same_content(&g.value)
                    })
            }
            (ValueKind::List(x), ValueKind::List(y)) => same_items(x, y),
            (ValueKind::Map(x), ValueKind::Map(y)) => {
                x.len() == y.len()
                    && x.iter()
                        .zip(y)
                        .all(|((k, v), (k2, v2))| k.same_content(k2) && v.same_content(v2))
            }
            _ => false,
        }
    }

    /// The value of a struct's field, for callers that walk a file's tree (the editor
    /// finds a pass or an entity to rewrite).
    pub fn field(&self, name: &str) -> Option<&Value> {
        match &self.kind {
            ValueKind::Struct { fields, .. } => fields
                .iter()
                .find(|f| f.name.value == name)
                .map(|f| &f.value),
            _ => None,
        }
    }

    /// The items of a list; none for any other value.
    pub fn list_items(&self) -> &[Value] {
        match &self.kind {
            ValueKind::List(items) => items,
            _ => &[],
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
