//! A plan diff as readable text, what `kiln diff` prints: one section per kind of change,
//! each line marked `-` (only in A), `+` (only in B) or `~` (in both, different), and the
//! memory figures with their deltas. Equal plans print only the header and `plans are
//! equal`. Names are printed through `escape_name`, as in the text plan.

use super::text::access_text;
use crate::budget_text::grouped;
use crate::plan::diff::{Change, PlanDiff, Side, Which};
use crate::report::escape_name as shown;
use std::fmt::Write;

pub fn diff_to_text(d: &PlanDiff) -> String {
    let mut s = String::new();
    for (label, side) in [("A", &d.a), ("B", &d.b)] {
        writeln!(s, "{label}: {}", side_text(side)).ok();
    }
    if d.equal {
        s.push_str("plans are equal\n");
        return s;
    }
    let p = &d.passes;
    section(&mut s, "passes removed", &p.removed, |x| {
        format!("- {}{}", shown(&x.name), culled_mark(x.kept))
    });
    section(&mut s, "passes added", &p.added, |x| {
        format!("+ {}{}", shown(&x.name), culled_mark(x.kept))
    });
    section(&mut s, "culling changed", &p.culling, |x| {
        let (runs, culls) = match x.kept_in {
            Which::A => ("A", "B"),
            Which::B => ("B", "A"),
        };
        format!(
            "~ {}: runs in {runs}, culled in {culls} ({}: {})",
            shown(&x.name),
            x.code,
            shown(&x.reason)
        )
    });
    section(&mut s, "passes moved", &p.reordered, |x| {
        let after = match &x.after_in_b {
            Some(n) => format!("after `{}`", shown(n)),
            None => "first".into(),
        };
        format!(
            "~ {}: step {} -> {}, now {after}",
            shown(&x.name),
            x.step_a,
            x.step_b
        )
    });
    section(&mut s, "passes changed", &p.changed, |x| {
        format!("~ {}: {}", shown(&x.name), x.fields.join(", "))
    });
    let r = &d.resources;
    section(&mut s, "resources removed", &r.removed, |x| {
        format!("- {} ({} bytes)", shown(&x.name), grouped(x.bytes))
    });
    section(&mut s, "resources added", &r.added, |x| {
        format!("+ {} ({} bytes)", shown(&x.name), grouped(x.bytes))
    });
    section(&mut s, "resources changed", &r.changed, |x| {
        let mut line = format!("~ {}: {}", shown(&x.name), x.fields.join(", "));
        if x.bytes.delta != 0 {
            line.push_str(&format!("; bytes {}", change_text(x.bytes)));
        }
        line
    });
    section(&mut s, "resources now unused", &r.unused_added, |n| {
        format!("+ {}", shown(n))
    });
    section(
        &mut s,
        "resources no longer unused",
        &r.unused_removed,
        |n| format!("- {}", shown(n)),
    );
    let transition = |mark: char, t: &crate::plan::diff::PassTransition| {
        let hazard = t.hazard.map(|h| format!(", {h:?}")).unwrap_or_default();
        format!(
            "{mark} before `{}`: {} {:?} -> {:?} ({}{hazard})",
            shown(&t.pass),
            shown(&t.resource),
            t.before,
            t.after,
            access_text(t.access)
        )
    };
    section(&mut s, "transitions removed", &d.transitions.removed, |t| {
        transition('-', t)
    });
    section(&mut s, "transitions added", &d.transitions.added, |t| {
        transition('+', t)
    });
    let edge = |mark: char, e: &crate::plan::diff::NamedEdge| {
        let resource = e
            .resource
            .as_ref()
            .map(|r| format!(", `{}`", shown(r)))
            .unwrap_or_default();
        format!(
            "{mark} {} -> {} ({:?}{resource})",
            shown(&e.from),
            shown(&e.to),
            e.cause
        )
    };
    section(&mut s, "edges removed", &d.edges.removed, |e| edge('-', e));
    section(&mut s, "edges added", &d.edges.added, |e| edge('+', e));
    let figures = d.memory.figures();
    if figures.iter().any(|(_, c)| c.delta != 0) {
        s.push_str("memory (bytes):\n");
        for (name, c) in figures {
            writeln!(s, "  {name:<27} {}", change_text(c)).ok();
        }
    }
    if !d.other.is_empty() {
        writeln!(s, "also different: {}", d.other.join(", ")).ok();
    }
    s.push_str("plans differ\n");
    s
}

fn side_text(side: &Side) -> String {
    let features = if side.features.is_empty() {
        "none".to_string()
    } else {
        side.features.join(", ")
    };
    format!(
        "`{}` at {}x{}, features: {features}",
        shown(&side.graph),
        side.width,
        side.height
    )
}

fn culled_mark(kept: bool) -> &'static str {
    if kept { "" } else { " (culled)" }
}

/// `A -> B (+delta)`, or `A (unchanged)`.
fn change_text(c: Change) -> String {
    if c.delta == 0 {
        return format!("{} (unchanged)", grouped(c.a));
    }
    let sign = if c.delta > 0 { '+' } else { '-' };
    format!(
        "{} -> {} ({sign}{})",
        grouped(c.a),
        grouped(c.b),
        grouped(c.delta.unsigned_abs() as u64)
    )
}

fn section<T>(s: &mut String, title: &str, items: &[T], line: impl Fn(&T) -> String) {
    if items.is_empty() {
        return;
    }
    writeln!(s, "{title} ({}):", items.len()).ok();
    for item in items {
        writeln!(s, "  {}", line(item)).ok();
    }
}
