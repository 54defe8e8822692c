//! Dependencies between passes, derived from what each pass does to each resource.
//!
//! The rules, per resource, independent of declaration order:
//! - writers that overwrite (Clear, DontCare, StorageWrite, CopyDst, Resolve) come before
//!   writers that update in place (Load, StorageReadWrite);
//! - plain readers come after every writer: they see the frame's final contents;
//! - for a history resource, readers see the previous frame, so they come before the
//!   writers; the writers are kept alive by the readers all the same;
//! - `after: [...]` adds an order without a data dependency.
//!
//! Every writer of a resource must then be ordered against every other one, or the graph
//! is ambiguous and rejected.

use super::resolve::{PassIndex, ResolvedGraph, ResourceId};
use crate::desc::Origin;
use crate::diagnostic::{Diagnostic, Diagnostics};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Edge {
    pub from: PassIndex,
    pub to: PassIndex,
    pub resource: Option<ResourceId>,
    /// `from` must run before `to`.
    pub orders: bool,
    /// `to` being kept keeps `from` (its producer) alive.
    pub keeps_alive: bool,
}

/// Who touches one resource, by pass, split the way the rules above need.
#[derive(Clone, Copy)]
pub struct ResourceUsers<'a> {
    pub overwriters: &'a [PassIndex],
    pub updaters: &'a [PassIndex],
    /// Readers with a required read.
    pub readers: &'a [PassIndex],
    pub optional_readers: &'a [PassIndex],
}

impl<'a> ResourceUsers<'a> {
    pub fn writers(&self) -> impl Iterator<Item = PassIndex> + Clone + 'a {
        self.overwriters.iter().chain(self.updaters).copied()
    }
}

/// The users of every resource in one flat array, grouped by resource and then by role.
pub struct Users {
    passes: Vec<PassIndex>,
    /// Per resource, where each role's group starts (and where the next resource starts).
    starts: Vec<u32>,
}

const ROLES: usize = 4;

impl Users {
    fn new(g: &ResolvedGraph) -> Users {
        let role = |a: &super::resolve::PassAccess| match (
            a.access.writes(),
            a.access.reads_contents(),
            a.optional,
        ) {
            (true, false, _) => 0,
            (true, true, _) => 1,
            (false, _, false) => 2,
            (false, _, true) => 3,
        };
        let key = |a: &super::resolve::PassAccess| a.resource.index() * ROLES + role(a);
        let mut starts = vec![0u32; g.resource_count() * ROLES + 1];
        for a in g.passes.iter().flat_map(|p| &p.accesses) {
            starts[key(a) + 1] += 1;
        }
        for i in 0..starts.len() - 1 {
            starts[i + 1] += starts[i];
        }
        let mut fill = starts.clone();
        let mut passes = vec![PassIndex(0); *starts.last().expect("one entry at least") as usize];
        for (i, p) in g.passes.iter().enumerate() {
            for a in &p.accesses {
                let k = key(a);
                passes[fill[k] as usize] = PassIndex(i as u32);
                fill[k] += 1;
            }
        }
        Users { passes, starts }
    }

    pub fn of(&self, r: ResourceId) -> ResourceUsers<'_> {
        let group = |role: usize| {
            let k = r.index() * ROLES + role;
            &self.passes[self.starts[k] as usize..self.starts[k + 1] as usize]
        };
        ResourceUsers {
            overwriters: group(0),
            updaters: group(1),
            readers: group(2),
            optional_readers: group(3),
        }
    }

    pub fn len(&self) -> usize {
        (self.starts.len() - 1) / ROLES
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    pub fn iter(&self) -> impl Iterator<Item = (usize, ResourceUsers<'_>)> {
        (0..self.len()).map(|r| (r, self.of(ResourceId(r as u32))))
    }
}

pub struct DepGraph {
    pub edges: Vec<Edge>,
    /// Outgoing edge indices per pass.
    pub out: Adjacency,
    /// Incoming edge indices per pass.
    pub inc: Adjacency,
    pub users: Users,
    /// A topological order of all passes (declaration order breaks ties); `None` on a cycle.
    pub topo: Option<Vec<PassIndex>>,
}

// A stage: out of line, so that a profile (callgrind) gives its cost apart.
#[inline(never)]
pub fn build(g: &ResolvedGraph, diags: &mut Diagnostics) -> DepGraph {
    let n = g.pass_count();
    let users = Users::new(g);
    let mut edges = Vec::new();
    for (r, u) in users.iter() {
        let rid = Some(ResourceId(r as u32));
        let data = |from, to| Edge {
            from,
            to,
            resource: rid,
            orders: true,
            keeps_alive: true,
        };
        for &w in u.overwriters {
            for &m in u.updaters {
                edges.push(data(w, m));
            }
        }
        let readers = u.readers.iter().chain(u.optional_readers);
        if g.origins[r] == Origin::History {
            for &rd in readers {
                for w in u.writers() {
                    edges.push(Edge {
                        from: rd,
                        to: w,
                        resource: rid,
                        orders: true,
                        keeps_alive: false,
                    });
                    edges.push(Edge {
                        from: w,
                        to: rd,
                        resource: rid,
                        orders: false,
                        keeps_alive: true,
                    });
                }
            }
        } else {
            for &rd in readers {
                for w in u.writers() {
                    edges.push(data(w, rd));
                }
            }
        }
    }
    for (i, p) in g.passes.iter().enumerate() {
        for &a in &p.after {
            edges.push(Edge {
                from: a,
                to: PassIndex(i as u32),
                resource: None,
                orders: true,
                keeps_alive: false,
            });
        }
    }
    edges.retain(|e| e.from != e.to);
    let out = Adjacency::new(n, edges.iter().map(|e| e.from.index()));
    let inc = Adjacency::new(n, edges.iter().map(|e| e.to.index()));
    let mut dg = DepGraph {
        edges,
        out,
        inc,
        users,
        topo: None,
    };
    check_reads_have_writers(g, &dg, diags);
    dg.topo = topo_order(&dg, n, &|_| true);
    match &dg.topo {
        None => report_cycle(g, &dg, diags),
        Some(order) => check_writer_order(g, &dg, order, diags),
    }
    dg
}

/// Edge indices grouped by pass, in one flat array (a pass's list is a slice of it).
pub struct Adjacency {
    start: Vec<u32>,
    edges: Vec<u32>,
}

impl Adjacency {
    /// `key_of_edge` gives, for each edge in order, the pass it is listed under.
    fn new(n: usize, key_of_edge: impl Iterator<Item = usize> + Clone) -> Self {
        let mut start = vec![0u32; n + 1];
        for k in key_of_edge.clone() {
            start[k + 1] += 1;
        }
        for i in 0..n {
            start[i + 1] += start[i];
        }
        let mut fill = start.clone();
        let mut edges = vec![0u32; start[n] as usize];
        for (e, k) in key_of_edge.enumerate() {
            edges[fill[k] as usize] = e as u32;
            fill[k] += 1;
        }
        Adjacency { start, edges }
    }
}

impl std::ops::Index<usize> for Adjacency {
    type Output = [u32];

    fn index(&self, pass: usize) -> &[u32] {
        &self.edges[self.start[pass] as usize..self.start[pass + 1] as usize]
    }
}

/// Kahn's algorithm over ordering edges among the passes `alive` admits, smallest
/// declaration index first. `None` if those passes contain a cycle.
pub fn topo_order(
    dg: &DepGraph,
    n: usize,
    alive: &dyn Fn(usize) -> bool,
) -> Option<Vec<PassIndex>> {
    let mut indegree = vec![0u32; n];
    for e in dg
        .edges
        .iter()
        .filter(|e| e.orders && alive(e.from.index()) && alive(e.to.index()))
    {
        indegree[e.to.index()] += 1;
    }
    let mut ready: BinaryHeap<Reverse<u32>> = (0..n)
        .filter(|&i| alive(i) && indegree[i] == 0)
        .map(|i| Reverse(i as u32))
        .collect();
    let mut order = Vec::with_capacity(n);
    while let Some(Reverse(p)) = ready.pop() {
        order.push(PassIndex(p));
        for &ei in &dg.out[p as usize] {
            let e = dg.edges[ei as usize];
            if e.orders && alive(e.to.index()) {
                indegree[e.to.index()] -= 1;
                if indegree[e.to.index()] == 0 {
                    ready.push(Reverse(e.to.0));
                }
            }
        }
    }
    let expected = (0..n).filter(|&i| alive(i)).count();
    (order.len() == expected).then_some(order)
}

fn check_reads_have_writers(g: &ResolvedGraph, dg: &DepGraph, diags: &mut Diagnostics) {
    for (r, u) in dg.users.iter() {
        if g.origins[r] != Origin::Transient || !u.overwriters.is_empty() {
            continue;
        }
        let name = &g.desc.resources[r].name.value;
        let decl = g.desc.resources[r].span;
        let span_of = |p: PassIndex| {
            g.passes[p.index()]
                .accesses
                .iter()
                .find(|a| a.resource.index() == r)
                .map(|a| a.span)
                .unwrap_or(decl)
        };
        if u.updaters.is_empty() {
            for &rd in u.readers {
                diags.push(
                    Diagnostic::error("never-written", span_of(rd), format!("`{}` reads `{name}`, but no pass writes it", g.pass_name(rd)))
                        .with_label(decl, "declared here")
                        .with_hint("add a pass that writes it, make the read `Optional(...)`, or mark it `origin: Imported`"),
                );
            }
        } else {
            for &m in u.updaters {
                diags.push(
                    Diagnostic::error("never-written", span_of(m), format!("`{}` loads `{name}`, but no pass initializes it", g.pass_name(m)))
                        .with_label(decl, "declared here")
                        .with_hint("the first writer of a transient uses `Clear(...)`, `DontCare` or `StorageWrite`"),
                );
            }
        }
    }
}

fn report_cycle(g: &ResolvedGraph, dg: &DepGraph, diags: &mut Diagnostics) {
    // Passes left after peeling off every pass with no predecessors all lie on or after a
    // cycle; walking predecessors from any of them must revisit a pass.
    let n = g.pass_count();
    let mut indegree = vec![0u32; n];
    for e in dg.edges.iter().filter(|e| e.orders) {
        indegree[e.to.index()] += 1;
    }
    let mut stack: Vec<usize> = (0..n).filter(|&i| indegree[i] == 0).collect();
    let mut removed = vec![false; n];
    while let Some(p) = stack.pop() {
        removed[p] = true;
        for &ei in &dg.out[p] {
            let e = dg.edges[ei as usize];
            if e.orders {
                indegree[e.to.index()] -= 1;
                if indegree[e.to.index()] == 0 {
                    stack.push(e.to.index());
                }
            }
        }
    }
    let Some(start) = (0..n).find(|&i| !removed[i]) else {
        return;
    };
    // Walk back along incoming edges from unremoved passes until a pass repeats.
    let mut seen_at = vec![usize::MAX; n];
    let mut path: Vec<(usize, Option<ResourceId>)> = Vec::new();
    let mut cur = start;
    loop {
        if seen_at[cur] != usize::MAX {
            break;
        }
        seen_at[cur] = path.len();
        let e = dg.inc[cur]
            .iter()
            .map(|&ei| dg.edges[ei as usize])
            .find(|e| e.orders && !removed[e.from.index()])
            .expect("a pass left by Kahn's algorithm has an unremoved predecessor");
        path.push((cur, e.resource));
        cur = e.from.index();
    }
    let mut cycle: Vec<(usize, Option<ResourceId>)> = path[seen_at[cur]..].to_vec();
    cycle.reverse();
    // `cycle` now lists passes in execution order, each with the resource leading to the next.
    let mut text = String::new();
    for (i, (p, _)) in cycle.iter().enumerate() {
        let next_res = cycle[(i + 1) % cycle.len()].1;
        text.push_str(g.pass_name(PassIndex(*p as u32)));
        text.push_str(" → ");
        match next_res {
            Some(r) => text.push_str(&format!("`{}` → ", g.resource_name(r))),
            None => text.push_str("(after) → "),
        }
    }
    text.push_str(g.pass_name(PassIndex(cycle[0].0 as u32)));
    let first = &g.desc.passes[cycle[0].0];
    let mut d = Diagnostic::error("cycle", first.name.span, format!("passes form a cycle: {text}"))
        .with_hint("break the cycle: write a new resource instead of feeding a result back, or use a History resource");
    for (p, _) in cycle.iter().skip(1) {
        d = d.with_label(g.desc.passes[*p].name.span, "in the cycle");
    }
    diags.push(d);
}

fn check_writer_order(
    g: &ResolvedGraph,
    dg: &DepGraph,
    order: &[PassIndex],
    diags: &mut Diagnostics,
) {
    let mut position = vec![0u32; g.pass_count()];
    for (i, p) in order.iter().enumerate() {
        position[p.index()] = i as u32;
    }
    let mut stamp = vec![0u32; g.pass_count()];
    let mut generation = 0u32;
    for (r, u) in dg.users.iter() {
        let mut writers: Vec<PassIndex> = u.writers().collect();
        if writers.len() < 2 {
            continue;
        }
        writers.sort_by_key(|p| position[p.index()]);
        for pair in writers.windows(2) {
            generation += 1;
            if !reaches(dg, pair[0], pair[1], &position, &mut stamp, generation) {
                let span_of = |p: PassIndex| {
                    g.passes[p.index()]
                        .accesses
                        .iter()
                        .find(|a| a.resource.index() == r)
                        .map(|a| a.name_span)
                        .unwrap_or(g.desc.passes[p.index()].span)
                };
                let name = g.resource_name(ResourceId(r as u32));
                let (a, b) = (g.pass_name(pair[0]), g.pass_name(pair[1]));
                diags.push(
                    Diagnostic::error("unordered-writers", span_of(pair[1]), format!("`{a}` and `{b}` both write `{name}` with no order between them"))
                        .with_label(span_of(pair[0]), format!("`{a}` writes it here"))
                        .with_hint(format!("add `after: [\"{a}\"]` to `{b}`, so it runs second, or write a separate resource")),
                );
            }
        }
    }
}

/// Whether `to` is reachable from `from` along ordering edges. Only passes scheduled no
/// later than `to` can lie on such a path, which keeps the search local.
fn reaches(
    dg: &DepGraph,
    from: PassIndex,
    to: PassIndex,
    position: &[u32],
    stamp: &mut [u32],
    generation: u32,
) -> bool {
    let limit = position[to.index()];
    let mut stack = vec![from];
    stamp[from.index()] = generation;
    while let Some(p) = stack.pop() {
        if p == to {
            return true;
        }
        for &ei in &dg.out[p.index()] {
            let e = dg.edges[ei as usize];
            if e.orders && position[e.to.index()] <= limit && stamp[e.to.index()] != generation {
                stamp[e.to.index()] = generation;
                stack.push(e.to);
            }
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::{fixture, resolve::resolve};

    fn build_of(d: &crate::desc::GraphDesc) -> (DepGraph, Diagnostics) {
        let mut diags = Diagnostics::default();
        let g = resolve(d, &mut diags);
        let dg = build(&g, &mut diags);
        (dg, diags)
    }

    #[test]
    fn readers_depend_on_writers_whatever_the_declaration_order() {
        let d = fixture::chain(&[("late", &["x"], &["out"]), ("early", &[], &["x"])]);
        let (dg, diags) = build_of(&d);
        assert!(diags.items.is_empty(), "{:?}", diags.items);
        assert_eq!(dg.topo.unwrap(), [PassIndex(1), PassIndex(0)]);
        assert!(
            dg.edges
                .iter()
                .any(|e| e.from == PassIndex(1) && e.to == PassIndex(0) && e.keeps_alive)
        );
    }

    #[test]
    fn cycles_and_unordered_writers_are_errors() {
        let (_, diags) = build_of(&fixture::chain(&[
            ("a", &["y"], &["x"]),
            ("b", &["x"], &["y", "out"]),
        ]));
        assert_eq!(diags.items[0].code, "cycle");
        let (_, diags) = build_of(&fixture::chain(&[
            ("a", &[], &["x"]),
            ("b", &[], &["x"]),
            ("c", &["x"], &["out"]),
        ]));
        assert_eq!(diags.items[0].code, "unordered-writers");
    }

    #[test]
    fn history_readers_run_before_writers() {
        let d = fixture::desc(
            r#"Graph(name: "t", output: "out", resources: {
                "h": Texture(format: Rgba16Float, origin: History), "out": Texture(format: Rgba8Unorm)}, passes: [
                Pass(name: "write", kind: "compute", shader: "c.wgsl", writes: {"h": StorageWrite}),
                Pass(name: "read", kind: "compute", shader: "c.wgsl", reads: {"h": Sampled}, writes: {"out": StorageWrite}),
            ])"#,
        );
        let (dg, diags) = build_of(&d);
        assert!(diags.items.is_empty(), "{:?}", diags.items);
        assert_eq!(dg.topo.unwrap(), [PassIndex(1), PassIndex(0)]);
    }
}
