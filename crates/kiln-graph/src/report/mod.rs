//! Output forms: diagnostics (human, JSON, GitHub annotations) and plans (text, DOT).

mod control_chars;
mod diagnostics;
mod diff_text;
mod dot;
mod text;

pub use control_chars::{escape_controls, escape_name, mask_controls};
pub use diagnostics::{DiagnosticFormat, JsonDiagnostic, render_diagnostics};
pub use diff_text::diff_to_text;
pub use dot::plan_to_dot;
pub use text::plan_to_text;
