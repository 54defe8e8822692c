//! The plan as a Graphviz graph: passes as boxes, resources as ellipses, culled passes
//! dashed. `dot -Tsvg` draws it.

use crate::plan::Plan;
use std::fmt::Write;

/// A DOT string; control characters in names are escaped as in the text plan.
fn quote(s: &str) -> String {
    let s = super::escape_name(s);
    format!("\"{}\"", s.replace('\\', "\\\\").replace('"', "\\\""))
}

pub fn plan_to_dot(p: &Plan) -> String {
    let mut s = String::new();
    writeln!(s, "digraph {} {{", quote(&p.graph)).ok();
    writeln!(s, "  rankdir=LR;").ok();
    writeln!(s, "  node [fontname=\"Helvetica\", fontsize=10];").ok();
    for (i, pass) in p.passes.iter().enumerate() {
        let label = format!("{i}: {}\\n{}", pass.name, pass.kind);
        writeln!(
            s,
            "  {} [shape=box, style=filled, fillcolor=\"#dde8f8\", label={}];",
            quote(&format!("pass:{}", pass.name)),
            quote(&label).replace("\\\\n", "\\n")
        )
        .ok();
    }
    for c in &p.culled {
        writeln!(
            s,
            "  {} [shape=box, style=dashed, color=gray, fontcolor=gray, label={}];",
            quote(&format!("pass:{}", c.pass)),
            quote(&format!("{} (culled)", c.pass))
        )
        .ok();
    }
    for r in &p.resources {
        let color = match r.origin {
            crate::desc::Origin::Transient => "#f4f4f4",
            crate::desc::Origin::Imported => "#e3f4e0",
            crate::desc::Origin::History => "#f8ecd8",
        };
        writeln!(
            s,
            "  {} [shape=ellipse, style=filled, fillcolor={}, label={}];",
            quote(&format!("res:{}", r.name)),
            quote(color),
            quote(&r.name)
        )
        .ok();
    }
    for pass in &p.passes {
        let pn = quote(&format!("pass:{}", pass.name));
        for a in &pass.accesses {
            let rn = quote(&format!("res:{}", a.resource));
            let label = quote(&super::text::access_text(a.access));
            if a.access.writes() {
                writeln!(s, "  {pn} -> {rn} [label={label}];").ok();
            } else {
                writeln!(s, "  {rn} -> {pn} [label={label}];").ok();
            }
        }
    }
    writeln!(s, "}}").ok();
    s
}
