//! Stage 5, schedule: a deterministic topological order of the kept passes.
//!
//! Both strategies walk the dependency graph of *every* pass, culled ones included, and
//! leave the culled ones out of the result. An order that runs through a culled pass
//! (`decals` has `after: ["transparent"]`, `transparent` has `after: ["sky"]`) so survives
//! the culling of `transparent`: `decals` still runs after `sky`.

use super::cull::CullResult;
use super::deps::DepGraph;
use super::resolve::{PassIndex, ResolvedGraph};
pub use crate::plan::outcome::{ScheduleChoice, ScheduleStrategy};

pub struct Schedule {
    pub order: Vec<PassIndex>,
    /// `None` for the declaration strategy, which has nothing to choose.
    pub choice: Option<ScheduleChoice>,
}

/// `bytes[r]` is the aligned size of transient resource `r`, or 0 for resources that never
/// share memory. `plan_peak` measures an order the way the plan will: the most transient
/// bytes alive at once under that order's lifetimes.
// A stage: out of line, so that a profile (callgrind) gives its cost apart.
#[inline(never)]
pub fn schedule(
    g: &ResolvedGraph,
    dg: &DepGraph,
    culled: &CullResult,
    strategy: ScheduleStrategy,
    bytes: &[u64],
    plan_peak: &dyn Fn(&[PassIndex]) -> u64,
) -> Schedule {
    let declared = declaration_order(dg, &culled.alive);
    if strategy == ScheduleStrategy::Declaration {
        return Schedule {
            order: declared,
            choice: None,
        };
    }
    let greedy = min_memory(g, dg, culled, bytes);
    let declaration_peak_bytes = plan_peak(&declared);
    let min_memory_peak_bytes = plan_peak(&greedy);
    // Ties keep the order the author wrote.
    let (order, chosen) = if min_memory_peak_bytes < declaration_peak_bytes {
        (greedy, ScheduleStrategy::MinMemory)
    } else {
        (declared, ScheduleStrategy::Declaration)
    };
    Schedule {
        order,
        choice: Some(ScheduleChoice {
            chosen,
            declaration_peak_bytes,
            min_memory_peak_bytes,
        }),
    }
}

/// The order over all passes, found while checking for cycles (smallest declaration index
/// first among ready passes), with the culled passes left out.
fn declaration_order(dg: &DepGraph, alive: &[bool]) -> Vec<PassIndex> {
    dg.topo
        .as_ref()
        .expect("cycles were rejected before scheduling")
        .iter()
        .copied()
        .filter(|p| alive[p.index()])
        .collect()
}

/// Greedy: among ready kept passes, the one that raises live transient bytes least. A
/// culled pass takes no step and holds no memory; it is released as soon as it is ready so
/// that the orders running through it still bind. Optional reads dropped by culling are no
/// uses: the plan does not count them either.
fn min_memory(
    g: &ResolvedGraph,
    dg: &DepGraph,
    culled: &CullResult,
    bytes: &[u64],
) -> Vec<PassIndex> {
    let n = g.pass_count();
    let alive = &culled.alive;
    let dropped = &culled.dropped;
    let uses = |p: usize| {
        g.passes[p]
            .accesses
            .iter()
            .map(|a| a.resource)
            .filter(move |r| !super::cull::is_dropped(dropped, PassIndex(p as u32), *r))
    };
    let mut indegree = vec![0u32; n];
    for e in dg.edges.iter().filter(|e| e.orders) {
        indegree[e.to.index()] += 1;
    }
    // Uses left per resource, to know when a pass frees one.
    let mut uses_left = vec![0u32; g.resource_count()];
    for p in (0..n).filter(|&p| alive[p]) {
        for r in uses(p) {
            uses_left[r.index()] += 1;
        }
    }
    let mut started = vec![false; g.resource_count()];
    let cost = |p: usize, uses_left: &[u32], started: &[bool]| -> i128 {
        let mut delta = 0i128;
        for r in uses(p) {
            let r = r.index();
            if !started[r] {
                delta += i128::from(bytes[r]);
            }
            if uses_left[r] == 1 {
                delta -= i128::from(bytes[r]);
            }
        }
        delta
    };
    let (mut ready, mut ready_culled): (Vec<usize>, Vec<usize>) = (0..n)
        .filter(|&i| indegree[i] == 0)
        .partition(|&i| alive[i]);
    let mut order = Vec::new();
    loop {
        let p = if let Some(c) = ready_culled.pop() {
            c
        } else if ready.is_empty() {
            break;
        } else {
            let (k, _) = ready
                .iter()
                .enumerate()
                .min_by_key(|(_, p)| (cost(**p, &uses_left, &started), **p))
                .expect("ready is not empty");
            let p = ready.swap_remove(k);
            order.push(PassIndex(p as u32));
            for r in uses(p) {
                started[r.index()] = true;
                uses_left[r.index()] -= 1;
            }
            p
        };
        for &ei in &dg.out[p] {
            let e = dg.edges[ei as usize];
            if e.orders {
                let to = e.to.index();
                indegree[to] -= 1;
                if indegree[to] == 0 {
                    if alive[to] {
                        ready.push(to);
                    } else {
                        ready_culled.push(to);
                    }
                }
            }
        }
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::{cull, deps, fixture, resolve::resolve};
    use crate::diagnostic::Diagnostics;
    use crate::features::SceneFeatures;

    /// The most bytes alive at once when each resource lives from its first to its last use.
    fn peak(g: &ResolvedGraph, order: &[PassIndex], bytes: &[u64]) -> u64 {
        let l = crate::compile::lifetimes::lifetimes(g, order, &[]);
        let items: Vec<_> = (0..g.resource_count())
            .filter_map(|r| {
                l[r].map(|life| crate::compile::heap::HeapItem {
                    bytes: bytes[r],
                    life,
                })
            })
            .collect();
        crate::compile::heap::lower_bound(&items)
    }

    #[test]
    fn declaration_order_breaks_ties_and_min_memory_never_raises_the_peak() {
        // Two independent chains; declared interleaved so the declaration order keeps both
        // intermediates alive, while running each chain to completion frees one first.
        let d = fixture::chain(&[
            ("a1", &[], &["a"]),
            ("b1", &[], &["b"]),
            ("a2", &["a"], &["a_done"]),
            ("b2", &["b"], &["b_done"]),
            ("join", &["a_done", "b_done"], &["out"]),
        ]);
        let mut diags = Diagnostics::default();
        let g = resolve(&d, &mut diags);
        let dg = deps::build(&g, &mut diags);
        let culled = cull::cull(&g, &dg, dg.topo.as_ref().unwrap(), SceneFeatures::all());
        let bytes = vec![100; g.resource_count()];
        let measure = |o: &[PassIndex]| peak(&g, o, &bytes);
        let declared = schedule(
            &g,
            &dg,
            &culled,
            ScheduleStrategy::Declaration,
            &bytes,
            &measure,
        );
        assert_eq!(
            declared.order.iter().map(|p| p.0).collect::<Vec<_>>(),
            [0, 1, 2, 3, 4]
        );
        assert_eq!(declared.choice, None);
        let min = schedule(
            &g,
            &dg,
            &culled,
            ScheduleStrategy::MinMemory,
            &bytes,
            &measure,
        );
        let choice = min.choice.expect("min-memory reports its choice");
        assert_eq!(choice.declaration_peak_bytes, measure(&declared.order));
        let lower = if choice.min_memory_peak_bytes < choice.declaration_peak_bytes {
            ScheduleStrategy::MinMemory
        } else {
            ScheduleStrategy::Declaration
        };
        assert_eq!(choice.chosen, lower);
        assert_eq!(
            measure(&min.order),
            choice
                .declaration_peak_bytes
                .min(choice.min_memory_peak_bytes)
        );
        assert_eq!(min.order.len(), 5);
    }
}
