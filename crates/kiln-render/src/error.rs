//! Errors of the executor.

use std::fmt;

#[derive(Debug)]
pub enum RenderError {
    /// Passes whose kind (or shader) has no implementation: `(pass, what is missing)`.
    Unimplemented(Vec<(String, String)>),
    /// A pass implementation could not be created for this plan.
    Pass { pass: String, message: String },
}

impl fmt::Display for RenderError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RenderError::Unimplemented(missing) => {
                writeln!(
                    f,
                    "this graph cannot run yet: {} pass(es) have no implementation",
                    missing.len()
                )?;
                for (pass, what) in missing {
                    writeln!(f, "  {pass}: {what}")?;
                }
                write!(
                    f,
                    "remove or replace these passes (for example with a variant that removes them)"
                )
            }
            RenderError::Pass { pass, message } => write!(f, "pass `{pass}`: {message}"),
        }
    }
}

impl std::error::Error for RenderError {}
