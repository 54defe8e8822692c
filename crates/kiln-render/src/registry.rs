//! Pass implementations, registered by kind name. The executor refuses a plan with a pass
//! whose kind has no implementation, listing every one, rather than skipping it.

use crate::error::RenderError;
use crate::generic::GenericShaders;
use crate::pass::{CreateContext, PassImpl};
use kiln_graph::plan::{Plan, PlannedPass};

/// Makes a pass's implementation for one plan: pipelines, bind groups and samplers are
/// created here, once, never per frame.
pub type PassFactory = fn(&CreateContext<'_>, &PlannedPass) -> Result<Box<dyn PassImpl>, String>;

/// What an implementation of a kind supports of what its schema allows: a pass that asks
/// for more is refused before anything is created, and listed with every other pass that
/// cannot run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contract {
    /// The most color attachments it writes.
    pub max_colors: usize,
    /// The slots it reads; binding another is refused rather than ignored.
    pub slots: &'static [&'static str],
}

#[derive(Default)]
pub struct Registry {
    kinds: Vec<(&'static str, PassFactory, Contract)>,
}

impl Registry {
    pub fn register(&mut self, kind: &'static str, factory: PassFactory, contract: Contract) {
        self.kinds.retain(|(k, _, _)| *k != kind);
        self.kinds.push((kind, factory, contract));
    }

    pub fn get(&self, kind: &str) -> Option<PassFactory> {
        self.kinds
            .iter()
            .find(|(k, _, _)| *k == kind)
            .map(|(_, f, _)| *f)
    }

    pub fn contract(&self, kind: &str) -> Option<Contract> {
        self.kinds
            .iter()
            .find(|(k, _, _)| *k == kind)
            .map(|(_, _, c)| *c)
    }

    /// Every implemented kind.
    pub fn kinds(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.kinds.iter().map(|(k, _, _)| *k)
    }

    /// Why the implementation of `pass`'s kind cannot run it, if it cannot: more color
    /// attachments than it writes, or a slot it does not read.
    fn unsupported(&self, pass: &PlannedPass) -> Option<String> {
        let contract = self.contract(pass.kind)?;
        let colors = pass
            .accesses
            .iter()
            .filter(|a| matches!(a.access, kiln_graph::desc::Access::Color(_)))
            .count();
        if colors > contract.max_colors {
            return Some(format!(
                "it writes {colors} color attachment(s), and `{}` here writes at most {}",
                pass.kind, contract.max_colors
            ));
        }
        let unread: Vec<&str> = pass
            .slots
            .iter()
            .map(|(s, _)| s.as_str())
            .filter(|s| !contract.slots.contains(s))
            .collect();
        if !unread.is_empty() {
            return Some(format!(
                "it binds slot(s) {}, which `{}` here does not read yet",
                unread
                    .iter()
                    .map(|s| format!("`{s}`"))
                    .collect::<Vec<_>>()
                    .join(", "),
                pass.kind
            ));
        }
        None
    }

    /// Every kept pass of the plan that cannot run, whatever the reason: its kind has no
    /// implementation, the implementation does not support what the pass asks for, or it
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
                if let Some(why) = self.unsupported(p) {
                    return Some((p.name.to_string(), why));
                }
                if matches!(p.kind, "compute" | "fullscreen") && shaders.of(p).is_none() {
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
