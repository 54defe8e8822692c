//! Parameters of generic passes. The graph literal sets a parameter's type (the rules of
//! `docs/graph-format.md`); the shader declares the same parameter as a member of its
//! `params` uniform struct. This module holds the literal typing and the uniform's layout,
//! which the executor packs into a buffer.

use kiln_graph::desc::ParamLiteral;
use serde::{Deserialize, Serialize};

/// A parameter value, typed by its literal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ParamValue {
    Bool(bool),
    U32(u32),
    I32(i32),
    F32(f32),
    /// A 2- to 4-tuple of numbers: `vecN<f32>`.
    Vec(Vec<f32>),
}

impl ParamValue {
    /// The type the literal gives the parameter, as WGSL spells it.
    pub fn wgsl_type(&self) -> String {
        match self {
            ParamValue::Bool(_) => "bool".into(),
            ParamValue::U32(_) => "u32".into(),
            ParamValue::I32(_) => "i32".into(),
            ParamValue::F32(_) => "f32".into(),
            ParamValue::Vec(v) => format!("vec{}<f32>", v.len()),
        }
    }
}

/// The typed value of a generic pass's parameter literal, or `None` for a literal the graph
/// compiler already rejects (names, strings, out-of-range numbers).
pub fn typed_literal(literal: &ParamLiteral) -> Option<ParamValue> {
    use kiln_graph::compile::validate::{ParamValue as Graph, generic_literal_value};
    Some(match generic_literal_value(literal)? {
        Graph::Bool(b) => ParamValue::Bool(b),
        Graph::U32(x) => ParamValue::U32(x),
        Graph::I32(x) => ParamValue::I32(x),
        Graph::F32(x) => ParamValue::F32(x),
        Graph::Vec(v) => ParamValue::Vec(v),
        Graph::Enum(_) => return None,
    })
}

/// The WGSL types a `params` member may have.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ParamMemberType {
    U32,
    I32,
    F32,
    Vec2F32,
    Vec3F32,
    Vec4F32,
}

impl ParamMemberType {
    pub fn wgsl(self) -> &'static str {
        match self {
            ParamMemberType::U32 => "u32",
            ParamMemberType::I32 => "i32",
            ParamMemberType::F32 => "f32",
            ParamMemberType::Vec2F32 => "vec2<f32>",
            ParamMemberType::Vec3F32 => "vec3<f32>",
            ParamMemberType::Vec4F32 => "vec4<f32>",
        }
    }

    /// Whether a value of this literal type can be stored in the member. `bool` is not
    /// host-shareable in WGSL, so boolean parameters are `u32` members holding 0 or 1.
    pub fn accepts(self, value: &ParamValue) -> bool {
        matches!(
            (self, value),
            (
                ParamMemberType::U32,
                ParamValue::U32(_) | ParamValue::Bool(_)
            ) | (ParamMemberType::I32, ParamValue::I32(_))
                | (ParamMemberType::F32, ParamValue::F32(_))
        ) || matches!((self, value), (ParamMemberType::Vec2F32, ParamValue::Vec(v)) if v.len() == 2)
            || matches!((self, value), (ParamMemberType::Vec3F32, ParamValue::Vec(v)) if v.len() == 3)
            || matches!((self, value), (ParamMemberType::Vec4F32, ParamValue::Vec(v)) if v.len() == 4)
    }

    /// How to write a literal of this type in a graph file.
    pub fn literal_hint(self) -> &'static str {
        match self {
            ParamMemberType::U32 => "a non-negative integer (`4`, `U32(4)`) or `true`/`false`",
            ParamMemberType::I32 => "`I32(n)` or a negative integer",
            ParamMemberType::F32 => "a float (`0.5`, `1.0`) or `F32(n)`",
            ParamMemberType::Vec2F32 => "a pair of numbers such as `(0.0, 1.0)`",
            ParamMemberType::Vec3F32 => "a triple of numbers such as `(0.0, 0.0, 1.0)`",
            ParamMemberType::Vec4F32 => "four numbers such as `(0.0, 0.0, 0.0, 1.0)`",
        }
    }
}

/// Where the value of one `params` member comes from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ParamSource {
    /// The pass's parameter of this name.
    Graph(ParamValue),
    /// Not set by the pass: zero.
    Zero,
    /// `has_<binding>`: 1 when the pass binds a resource there this frame, 0 when the
    /// binding gets its default (the input is optional and defaulted, or the pass does not
    /// provide it at all).
    Presence {
        binding: u32,
        /// The resource the pass binds there, if any.
        resource: Option<String>,
    },
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParamMember {
    pub name: String,
    pub offset: u32,
    pub size: u32,
    pub ty: ParamMemberType,
    pub source: ParamSource,
}

/// The `params` uniform of one pass: its layout (naga's layouter) and each member's value.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParamsLayout {
    pub group: u32,
    pub binding: u32,
    /// The struct's size in bytes, the uniform buffer's size.
    pub size: u32,
    pub members: Vec<ParamMember>,
}

impl ParamsLayout {
    pub fn member(&self, name: &str) -> Option<&ParamMember> {
        self.members.iter().find(|m| m.name == name)
    }

    /// The uniform buffer's bytes (little-endian, as WebGPU reads them). `is_bound` says
    /// whether a resource is bound this frame, for the `has_` members.
    pub fn pack(&self, is_bound: &dyn Fn(&str) -> bool) -> Vec<u8> {
        let mut bytes = vec![0u8; self.size as usize];
        for m in &self.members {
            let words: Vec<[u8; 4]> = match &m.source {
                ParamSource::Zero => continue,
                ParamSource::Presence { resource, .. } => {
                    let bound = resource.as_deref().is_some_and(is_bound);
                    vec![u32::from(bound).to_le_bytes()]
                }
                ParamSource::Graph(v) => match v {
                    ParamValue::Bool(b) => vec![u32::from(*b).to_le_bytes()],
                    ParamValue::U32(x) => vec![x.to_le_bytes()],
                    ParamValue::I32(x) => vec![x.to_le_bytes()],
                    ParamValue::F32(x) => vec![x.to_le_bytes()],
                    ParamValue::Vec(v) => v.iter().map(|x| x.to_le_bytes()).collect(),
                },
            };
            for (i, word) in words.iter().enumerate() {
                let at = m.offset as usize + 4 * i;
                if let Some(dst) = bytes.get_mut(at..at + 4) {
                    dst.copy_from_slice(word);
                }
            }
        }
        bytes
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kiln_graph::desc::ParamType;

    #[test]
    fn literals_type_as_the_graph_format_says() {
        assert_eq!(
            typed_literal(&ParamLiteral::Int(3)),
            Some(ParamValue::U32(3))
        );
        assert_eq!(
            typed_literal(&ParamLiteral::Int(-3)),
            Some(ParamValue::I32(-3))
        );
        assert_eq!(typed_literal(&ParamLiteral::Int(-5_000_000_000)), None);
        assert_eq!(
            typed_literal(&ParamLiteral::Typed(ParamType::F32, 1.0)),
            Some(ParamValue::F32(1.0))
        );
        assert_eq!(
            typed_literal(&ParamLiteral::Typed(ParamType::U32, 1.5)),
            None
        );
        assert_eq!(
            typed_literal(&ParamLiteral::Vector(vec![1.0, 2.0])),
            Some(ParamValue::Vec(vec![1.0, 2.0]))
        );
        assert_eq!(typed_literal(&ParamLiteral::Name("AgX".into())), None);
    }

    #[test]
    fn members_accept_their_literals_only() {
        assert!(ParamMemberType::U32.accepts(&ParamValue::Bool(true)));
        assert!(!ParamMemberType::F32.accepts(&ParamValue::U32(1)));
        assert!(!ParamMemberType::I32.accepts(&ParamValue::U32(1)));
        assert!(ParamMemberType::Vec3F32.accepts(&ParamValue::Vec(vec![0.0; 3])));
        assert!(!ParamMemberType::Vec3F32.accepts(&ParamValue::Vec(vec![0.0; 4])));
    }
}
