//! Pass implementations, registered by kind name. The executor refuses a plan with a pass
//! whose kind has no implementation, listing every one, rather than skipping it.

use crate::error::RenderError;
use crate::pass::{CreateContext, PassImpl};
use kiln_graph::plan::{Plan, PlannedPass};

/// Makes a pass's implementation for one plan: pipelines, bind groups and samplers are
/// created here, once, never per frame.
pub type PassFactory = fn(&CreateContext<'_>, &PlannedPass) -> Result<Box<dyn PassImpl>, String>;

#[derive(Default)]
pub struct Registry {
    kinds: Vec<(&'static str, PassFactory)>,
}

impl Registry {
    pub fn register(&mut self, kind: &'static str, factory: PassFactory) {
        self.kinds.retain(|(k, _)| *k != kind);
        self.kinds.push((kind, factory));
    }

    pub fn get(&self, kind: &str) -> Option<PassFactory> {
        self.kinds.iter().find(|(k, _)| *k == kind).map(|(_, f)| *f)
    }

    /// Every kept pass of the plan whose kind has no implementation.
    pub fn missing(&self, plan: &Plan) -> Vec<(String, String)> {
        plan.passes
            .iter()
            .filter(|p| self.get(p.kind).is_none())
            .map(|p| {
                (
                    p.name.to_string(),
                    format!("pass kind `{}` has no implementation yet", p.kind),
                )
            })
            .collect()
    }

    pub fn check(&self, plan: &Plan) -> Result<(), RenderError> {
        let missing = self.missing(plan);
        if missing.is_empty() {
            Ok(())
        } else {
            Err(RenderError::Unimplemented(missing))
        }
    }
}
