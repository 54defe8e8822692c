//! Errors of the executor.

use std::fmt;

#[derive(Debug)]
pub enum RenderError {
    /// Passes whose kind (or shader) has no implementation: `(pass, what is missing)`.
    Unimplemented(Vec<(String, String)>),
    /// A pass implementation could not be created for this plan.
    Pass { pass: String, message: String },
    /// A frame was asked for at another size than the plan's.
    Viewport { plan: (u32, u32), view: (u32, u32) },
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
            RenderError::Viewport { plan, view } => write!(
                f,
                "the view is {}x{} but the plan was compiled for {}x{}; re-plan at the view's size",
                view.0, view.1, plan.0, plan.1
            ),
        }
    }
}

impl std::error::Error for RenderError {}
