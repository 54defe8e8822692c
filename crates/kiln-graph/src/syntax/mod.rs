//! Reading RON text into a tree of [`Value`]s that keeps the span of every name and value,
//! and editing that text in place ([`rewrite`]).
//!
//! The `ron` crate deserializes straight into Rust types and keeps no positions for values,
//! but every Kiln diagnostic must point at the exact name or number it is about. So graph
//! files are read by this small span-keeping reader, and the tests check it against `ron`
//! on the same inputs. The same spans let [`rewrite`] change one value of a file and leave
//! every other byte as the user wrote it.

mod layout;
mod lexer;
pub mod literal;
mod parser;
pub mod path;
mod placement;
pub mod rewrite;
mod tree_edit;
mod trivia;
mod value;

pub use literal::{float_literal, is_field_name, string_literal};
pub use parser::{MAX_DEPTH, parse};
pub use path::Step;
pub use rewrite::{RewriteError, insert, remove, set};
pub use value::{Field, Value, ValueKind};
