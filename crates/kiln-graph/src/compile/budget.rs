//! Memory budgets: whether a plan's heap (or physical) bytes fit a budget, and, when they do
//! not, an `over-budget` error that names the resources alive at the peak, so the reader
//! knows what to shrink.

use crate::budget_text::{describe_bytes, short_bytes};
use crate::desc::{BudgetMeasure, Origin};
use crate::diagnostic::Diagnostic;
use crate::plan::{Name, Plan};
use crate::source::Span;

/// A budget to hold one plan to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    pub bytes: u64,
    pub measure: BudgetMeasure,
}

/// The schedule step where memory peaks, and the transients alive there.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Peak {
    /// An index into `plan.passes`.
    pub step: u32,
    /// Each transient alive at `step` with its heap bytes (aligned), largest first, then
    /// by name.
    pub resources: Vec<(Name, u64)>,
}

/// The plan's figure that `measure` names.
pub fn measured(plan: &Plan, measure: BudgetMeasure) -> u64 {
    match measure {
        BudgetMeasure::Heap => plan.memory.heap_bytes,
        BudgetMeasure::Physical => plan.memory.physical_bytes,
    }
}

/// Where the figure peaks. For the heap: among the steps at which a transient alive there
/// ends at the top of the heap (its offset plus its heap bytes is `heap_bytes`), the steps
/// that set the heap's size, the one with the most transient bytes alive. For physical
/// reuse, whose textures live the whole frame: the step with the most transient bytes alive
/// (`lower_bound_bytes`). The first of equal steps; `None` when the plan has no transients.
pub fn peak(plan: &Plan, measure: BudgetMeasure) -> Option<Peak> {
    let transients: Vec<_> = plan
        .resources
        .iter()
        .filter(|r| r.origin == Origin::Transient)
        .collect();
    let alive_at = |step: u32| {
        transients
            .iter()
            .filter(move |r| r.lifetime.first <= step && step <= r.lifetime.last)
    };
    let live = |s: u32| alive_at(s).map(|r| r.heap_bytes).sum::<u64>();
    let reaches_top = |s: u32| {
        alive_at(s).any(|r| r.heap_offset.unwrap_or(0) + r.heap_bytes == plan.memory.heap_bytes)
    };
    let step = (0..plan.passes.len() as u32)
        .filter(|&s| measure == BudgetMeasure::Physical || reaches_top(s))
        .filter(|&s| live(s) > 0)
        // `max_by_key` keeps the last of equals: reversed, the first.
        .rev()
        .max_by_key(|&s| live(s))?;
    let mut resources: Vec<(Name, u64)> = alive_at(step)
        .map(|r| (r.name.clone(), r.heap_bytes))
        .collect();
    resources.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    Some(Peak { step, resources })
}

/// An `over-budget` error at `span` when the plan's figure exceeds `budget`; `None` when
/// it fits. `whose` says whose budget it is in the message (`the graph's budget`).
pub fn check(plan: &Plan, budget: Budget, span: Span, whose: &str) -> Option<Diagnostic> {
    let figure = measured(plan, budget.measure);
    if figure <= budget.bytes {
        return None;
    }
    let name = budget.measure.figure();
    let mut message = format!(
        "at {}x{}, `{name}` is {}, {} over {whose} of {}",
        plan.width,
        plan.height,
        describe_bytes(figure),
        short_bytes(figure - budget.bytes),
        describe_bytes(budget.bytes),
    );
    if let Some(p) = peak(plan, budget.measure) {
        let names: Vec<String> = p
            .resources
            .iter()
            .map(|(n, b)| format!("`{n}` ({})", short_bytes(*b)))
            .collect();
        message.push_str(&format!(
            "; alive at the peak (step {} of {}, pass `{}`): {}",
            p.step + 1,
            plan.passes.len(),
            plan.passes[p.step as usize].name,
            names.join(", ")
        ));
    }
    Some(Diagnostic::error("over-budget", span, message).with_hint(
        "shrink or drop a resource alive at the peak, or lower its scale; \
         `kiln compile --schedule min-memory` tries another pass order",
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::{CompileOptions, compile, fixture};
    use crate::diagnostic::Diagnostics;

    /// a -> b -> c -> out, each R32Float at the output size: a, b alive together, then
    /// b, c, then c and the output (imported, not counted).
    fn plan() -> Plan {
        let desc = fixture::chain(&[
            ("pa", &[], &["a"]),
            ("pb", &["a"], &["b"]),
            ("pc", &["b"], &["c"]),
            ("po", &["c"], &["out"]),
        ]);
        let options = CompileOptions {
            width: 256,
            height: 256,
            ..CompileOptions::default()
        };
        compile(&desc, &options, &mut Diagnostics::default()).expect("compiles")
    }

    #[test]
    fn the_peak_is_where_the_heap_reaches_its_top() {
        let plan = plan();
        // 256 KiB each, aligned to 64 KiB already; two alive at once at most.
        assert_eq!(plan.memory.heap_bytes, 2 * 256 * 1024);
        let p = peak(&plan, BudgetMeasure::Heap).expect("transients");
        // Step 1 (pb): a and b are both alive, and one of them ends at the heap's top.
        assert_eq!(p.step, 1);
        let names: Vec<&str> = p.resources.iter().map(|(n, _)| n.as_ref()).collect();
        assert_eq!(names, ["a", "b"]);
    }

    #[test]
    fn a_budget_is_checked_against_the_measure_it_names() {
        let plan = plan();
        let span = Span::new(crate::source::FileId(0), 0, 1);
        let heap = plan.memory.heap_bytes;
        let within = Budget {
            bytes: heap,
            measure: BudgetMeasure::Heap,
        };
        assert_eq!(check(&plan, within, span, "the budget"), None);
        let over = Budget {
            bytes: heap - 1,
            ..within
        };
        let d = check(&plan, over, span, "the budget").expect("over");
        assert_eq!(d.code, "over-budget");
        assert!(
            d.message.contains("`a` (256.0 KiB), `b` (256.0 KiB)"),
            "{}",
            d.message
        );
        let physical = Budget {
            bytes: plan.memory.physical_bytes - 1,
            measure: BudgetMeasure::Physical,
        };
        let d = check(&plan, physical, span, "the budget").expect("over");
        assert!(d.message.contains("`physical_bytes`"), "{}", d.message);
    }
}
