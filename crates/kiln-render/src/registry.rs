//! Pass implementations, registered by kind name. The executor refuses a plan with a pass
//! whose kind has no implementation, listing every one, rather than skipping it.

use crate::error::RenderError;
use crate::generic::GenericShaders;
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

    /// Every kept pass of the plan that cannot run: its kind has no implementation, or it
    /// is a generic pass whose shader does not exist or did not check cleanly.
    pub fn missing(&self, plan: &Plan, shaders: &GenericShaders) -> Vec<(String, String)> {
        plan.passes
            .iter()
            .filter_map(|p| {
                if self.get(p.kind).is_none() {
                    return Some((
                        p.name.to_string(),
                        format!("pass kind `{}` has no implementation yet", p.kind),
                    ));
                }
                if matches!(p.kind, "compute" | "fullscreen")
                    && shaders.interface(&p.name).is_none()
                {
                    let shader = p.shader.as_deref().unwrap_or("?");
                    return Some((
                        p.name.to_string(),
                        format!("shader `{shader}` is missing or does not check against the graph"),
                    ));
                }
                None
            })
            .collect()
    }

    pub fn check(&self, plan: &Plan, shaders: &GenericShaders) -> Result<(), RenderError> {
        let missing = self.missing(plan, shaders);
        if missing.is_empty() {
            Ok(())
        } else {
            Err(RenderError::Unimplemented(missing))
        }
    }
}
