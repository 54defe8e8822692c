//! Reading RON text into a tree of [`Value`]s that keeps the span of every name and value.
//!
//! The `ron` crate deserializes straight into Rust types and keeps no positions for values,
//! but every Kiln diagnostic must point at the exact name or number it is about. So graph
//! files are read by this small span-keeping reader, and the tests check it against `ron`
//! on the same inputs.

mod lexer;
mod parser;
mod value;

pub use parser::{MAX_DEPTH, parse};
pub use value::{Field, Value, ValueKind};
