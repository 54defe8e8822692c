//! What differs between two plans pass by pass: passes only one runs, and parameters that
//! differ. `kiln compare` prints it beside the times, so a change of one parameter shows as
//! exactly that pass's change.

use kiln_graph::Plan;
use kiln_graph::plan::PlannedPass;
use serde::Serialize;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum PassChange {
    /// Runs in the second plan only.
    Added { pass: String },
    /// Runs in the first plan only.
    Removed { pass: String },
    /// Runs in both, with these parameters different: (name, first, second), a parameter
    /// one plan lacks shown as `-`.
    Params {
        pass: String,
        params: Vec<(String, String, String)>,
    },
}

impl PassChange {
    pub fn pass(&self) -> &str {
        match self {
            PassChange::Added { pass }
            | PassChange::Removed { pass }
            | PassChange::Params { pass, .. } => pass,
        }
    }

    pub fn describe(&self) -> String {
        match self {
            PassChange::Added { pass } => format!("+ {pass}"),
            PassChange::Removed { pass } => format!("- {pass}"),
            PassChange::Params { pass, params } => {
                let list: Vec<String> = params
                    .iter()
                    .map(|(n, a, b)| format!("{n} {a} -> {b}"))
                    .collect();
                format!("~ {pass}: {}", list.join(", "))
            }
        }
    }
}

pub fn pass_changes(first: &Plan, second: &Plan) -> Vec<PassChange> {
    let mut changes = Vec::new();
    for a in &first.passes {
        let Some(b) = second.passes.iter().find(|b| b.name == a.name) else {
            changes.push(PassChange::Removed {
                pass: a.name.to_string(),
            });
            continue;
        };
        let value = |params: &[(String, kiln_graph::plan::ParamValue)], name: &str| {
            params
                .iter()
                .find(|(n, _)| n == name)
                .map_or("-".to_string(), |(_, v)| param_text(v))
        };
        let mut names: Vec<&str> = a
            .params
            .iter()
            .chain(&b.params)
            .map(|(n, _)| n.as_str())
            .collect();
        names.sort_unstable();
        names.dedup();
        let params: Vec<(String, String, String)> = names
            .into_iter()
            .map(|n| (n.to_string(), value(&a.params, n), value(&b.params, n)))
            .filter(|(_, x, y)| x != y)
            .collect();
        if !params.is_empty() {
            changes.push(PassChange::Params {
                pass: a.name.to_string(),
                params,
            });
        }
    }
    for b in &second.passes {
        if !first.passes.iter().any(|a| a.name == b.name) {
            changes.push(PassChange::Added {
                pass: b.name.to_string(),
            });
        }
    }
    changes
}

/// A parameter's value as a graph file writes it.
pub fn param_text(value: &kiln_graph::plan::ParamValue) -> String {
    use kiln_graph::plan::ParamValue;
    match value {
        ParamValue::Bool(b) => b.to_string(),
        ParamValue::U32(v) => v.to_string(),
        ParamValue::I32(v) => v.to_string(),
        ParamValue::F32(v) => format!("{v:?}"),
        ParamValue::Vec(v) => {
            let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
            format!("({})", items.join(", "))
        }
        ParamValue::Enum(e) => e.clone(),
    }
}

/// Whether two plans run a pass alike: the same kind, shader, parameters, slots and
/// accesses (resource, access and whether it is optional). Transitions, loads and stores
/// are left out: they follow from the passes around it.
pub fn runs_alike(a: &PlannedPass, b: &PlannedPass) -> bool {
    let accesses = |p: &PlannedPass| -> Vec<(String, String, bool)> {
        p.accesses
            .iter()
            .map(|x| {
                (
                    x.resource.to_string(),
                    format!("{:?}", x.access),
                    x.optional,
                )
            })
            .collect()
    };
    a.kind == b.kind
        && a.shader == b.shader
        && a.entry == b.entry
        && a.params == b.params
        && a.slots == b.slots
        && accesses(a) == accesses(b)
}

/// The passes that `plans` do not all run alike: those some run and others do not, and
/// those some run differently. What a sweep over graph files costs.
pub fn differing_passes(plans: &[&Plan]) -> Vec<String> {
    let mut names: Vec<&str> = plans
        .iter()
        .flat_map(|p| p.passes.iter().map(|pass| &*pass.name))
        .collect();
    names.sort_unstable();
    names.dedup();
    names
        .into_iter()
        .filter(|name| {
            let runs: Vec<Option<&PlannedPass>> = plans
                .iter()
                .map(|p| p.passes.iter().find(|pass| &*pass.name == *name))
                .collect();
            match runs.first() {
                Some(Some(first)) => !runs.iter().all(|r| r.is_some_and(|r| runs_alike(first, r))),
                _ => true,
            }
        })
        .map(String::from)
        .collect()
}
