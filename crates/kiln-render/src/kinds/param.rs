//! Parameters of built-in passes, read from the plan with the kind's schema
//! (`kiln_graph::kinds`) as the one place defaults are written. The compiler fills every
//! default into the plan, so the schema's default is reached only by a plan made by hand.
//!
//! Each read is noted while `noting_reads` runs, so a test can hold what every kind reads
//! against what its schema declares.

use kiln_graph::compile::validate::ParamValue;
use kiln_graph::kinds::ParamDefault;
use kiln_graph::plan::PlannedPass;
use std::cell::RefCell;

thread_local! {
    static READS: RefCell<Option<Vec<(String, String)>>> = const { RefCell::new(None) };
}

fn note(pass: &PlannedPass, name: &str) {
    READS.with(|r| {
        if let Some(list) = r.borrow_mut().as_mut() {
            let entry = (pass.kind.to_string(), name.to_string());
            if !list.contains(&entry) {
                list.push(entry);
            }
        }
    });
}

fn default(pass: &PlannedPass, name: &str) -> Option<ParamDefault> {
    kiln_graph::kinds::kind(pass.kind)?
        .params?
        .iter()
        .find(|p| p.name == name)
        .map(|p| p.default)
}

/// A numeric parameter; 0 for a name the kind's schema does not have (the contract test
/// finds those).
pub fn number(pass: &PlannedPass, name: &str) -> f32 {
    note(pass, name);
    pass.number(name)
        .or(match default(pass, name) {
            Some(ParamDefault::Number(x)) => Some(x as f32),
            _ => None,
        })
        .unwrap_or(0.0)
}

pub fn flag(pass: &PlannedPass, name: &str) -> bool {
    note(pass, name);
    match pass.param(name) {
        Some(ParamValue::Bool(b)) => *b,
        _ => matches!(default(pass, name), Some(ParamDefault::Bool(true))),
    }
}

/// An `Enum` parameter's choice; empty for a name the kind's schema does not have.
pub fn choice<'p>(pass: &'p PlannedPass, name: &str) -> &'p str {
    note(pass, name);
    match pass.param(name) {
        Some(ParamValue::Enum(n)) => n,
        _ => match default(pass, name) {
            Some(ParamDefault::Name(n)) => n,
            _ => "",
        },
    }
}

/// Run `f`, and return the `(kind, parameter)` pairs read on this thread meanwhile.
pub fn noting_reads<R>(f: impl FnOnce() -> R) -> (R, Vec<(String, String)>) {
    READS.with(|r| *r.borrow_mut() = Some(Vec::new()));
    let out = f();
    let reads = READS.with(|r| r.borrow_mut().take().unwrap_or_default());
    (out, reads)
}
