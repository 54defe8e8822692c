//! Errors of the executor.

use std::fmt;

#[derive(Debug)]
pub enum RenderError {
    /// Passes whose kind (or shader) has no implementation: `(pass, what is missing)`.
    Unimplemented(Vec<(String, String)>),
    /// A pass implementation could not be created for this plan.
    Pass { pass: String, message: String },
    /// Resources the device cannot hold: `(resource, why)`.
    Limits(Vec<(String, String)>),
    /// wgpu refused something the executor asked for: `during` says what it was doing
    /// (realizing the plan, creating a pass, a frame); wgpu's message names the labelled
    /// object, which is the pass.
    Wgpu { during: String, message: String },
    /// The device is gone; nothing more can run on it.
    DeviceLost(String),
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
            RenderError::Limits(list) => {
                writeln!(
                    f,
                    "this device cannot hold {} resource(s) of the plan:",
                    list.len()
                )?;
                for (resource, why) in list {
                    writeln!(f, "  {resource}: {why}")?;
                }
                write!(f, "compile with `--limits downlevel` or make them smaller")
            }
            RenderError::Wgpu { during, message } => {
                write!(f, "wgpu refused this {during}: {message}")
            }
            RenderError::DeviceLost(why) => write!(f, "the GPU device was lost: {why}"),
            RenderError::Viewport { plan, view } => write!(
                f,
                "the view is {}x{} but the plan was compiled for {}x{}; re-plan at the view's size",
                view.0, view.1, plan.0, plan.1
            ),
        }
    }
}

impl std::error::Error for RenderError {}
