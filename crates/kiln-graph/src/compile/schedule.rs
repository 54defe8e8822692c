//! Stage 5, schedule: a deterministic topological order of the kept passes.

use super::deps::{DepGraph, topo_order};
use super::resolve::{PassIndex, ResolvedGraph};
use serde::Serialize;

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ScheduleStrategy {
    /// Declaration order wherever dependencies allow: the order the author wrote.
    #[default]
    Declaration,
    /// Among ready passes, run the one that raises live memory least (frees most). The
    /// greedy choice is myopic, so the declaration order is kept when its peak is lower.
    MinMemory,
}

/// `bytes[r]` is the aligned size of transient resource `r`, or 0 for resources that never
/// share memory.
pub fn schedule(
    g: &ResolvedGraph,
    dg: &DepGraph,
    alive: &[bool],
    strategy: ScheduleStrategy,
    bytes: &[u64],
) -> Vec<PassIndex> {
    let n = g.pass_count();
    match strategy {
        // With nothing culled the order over all passes, found while checking for cycles, is
        // the answer already.
        ScheduleStrategy::Declaration if alive.iter().all(|a| *a) => dg
            .topo
            .clone()
            .expect("cycles were rejected before scheduling"),
        ScheduleStrategy::Declaration => {
            topo_order(dg, n, &|i| alive[i]).expect("cycles were rejected before scheduling")
        }
        ScheduleStrategy::MinMemory => {
            let declared =
                topo_order(dg, n, &|i| alive[i]).expect("cycles were rejected before scheduling");
            let greedy = min_memory(g, dg, alive, bytes);
            if peak_bytes(g, &greedy, bytes) < peak_bytes(g, &declared, bytes) {
                greedy
            } else {
                declared
            }
        }
    }
}

/// The most transient bytes alive at once in an order.
pub fn peak_bytes(g: &ResolvedGraph, order: &[PassIndex], bytes: &[u64]) -> u64 {
    let mut first = vec![u32::MAX; g.resource_count()];
    let mut last = vec![0u32; g.resource_count()];
    for (step, p) in order.iter().enumerate() {
        for a in &g.passes[p.index()].accesses {
            let r = a.resource.index();
            first[r] = first[r].min(step as u32);
            last[r] = step as u32;
        }
    }
    let mut delta = vec![0i128; order.len() + 1];
    for r in 0..g.resource_count() {
        if first[r] != u32::MAX {
            delta[first[r] as usize] += i128::from(bytes[r]);
            delta[last[r] as usize + 1] -= i128::from(bytes[r]);
        }
    }
    let (mut live, mut peak) = (0i128, 0i128);
    for d in delta {
        live += d;
        peak = peak.max(live);
    }
    peak as u64
}

fn min_memory(g: &ResolvedGraph, dg: &DepGraph, alive: &[bool], bytes: &[u64]) -> Vec<PassIndex> {
    let n = g.pass_count();
    let mut indegree = vec![0u32; n];
    for e in dg
        .edges
        .iter()
        .filter(|e| e.orders && alive[e.from.index()] && alive[e.to.index()])
    {
        indegree[e.to.index()] += 1;
    }
    // Uses left per resource, to know when a pass frees one.
    let mut uses_left = vec![0u32; g.resource_count()];
    for (_, p) in g.passes.iter().enumerate().filter(|(i, _)| alive[*i]) {
        for a in &p.accesses {
            uses_left[a.resource.index()] += 1;
        }
    }
    let mut started = vec![false; g.resource_count()];
    let cost = |p: usize, uses_left: &[u32], started: &[bool]| -> i128 {
        let mut delta = 0i128;
        for a in &g.passes[p].accesses {
            let r = a.resource.index();
            if !started[r] {
                delta += i128::from(bytes[r]);
            }
            if uses_left[r] == 1 {
                delta -= i128::from(bytes[r]);
            }
        }
        delta
    };
    let mut ready: Vec<usize> = (0..n).filter(|&i| alive[i] && indegree[i] == 0).collect();
    let mut order = Vec::new();
    while !ready.is_empty() {
        let (k, _) = ready
            .iter()
            .enumerate()
            .min_by_key(|(_, p)| (cost(**p, &uses_left, &started), **p))
            .expect("ready is not empty");
        let p = ready.swap_remove(k);
        order.push(PassIndex(p as u32));
        for a in &g.passes[p].accesses {
            started[a.resource.index()] = true;
            uses_left[a.resource.index()] -= 1;
        }
        for &ei in &dg.out[p] {
            let e = dg.edges[ei as usize];
            if e.orders && alive[e.to.index()] {
                indegree[e.to.index()] -= 1;
                if indegree[e.to.index()] == 0 {
                    ready.push(e.to.index());
                }
            }
        }
    }
    order
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::{deps, fixture, resolve::resolve};
    use crate::diagnostic::Diagnostics;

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
        let alive = vec![true; g.pass_count()];
        let bytes = vec![100; g.resource_count()];
        let declared = schedule(&g, &dg, &alive, ScheduleStrategy::Declaration, &bytes);
        assert_eq!(
            declared.iter().map(|p| p.0).collect::<Vec<_>>(),
            [0, 1, 2, 3, 4]
        );
        let min = schedule(&g, &dg, &alive, ScheduleStrategy::MinMemory, &bytes);
        assert!(peak_bytes(&g, &min, &bytes) <= peak_bytes(&g, &declared, &bytes));
        assert_eq!(min.len(), 5);
    }
}
