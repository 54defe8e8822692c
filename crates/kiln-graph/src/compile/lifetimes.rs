//! Stage 6, lifetimes: the first and last schedule step at which each resource is used.

use super::resolve::{PassIndex, ResolvedGraph, ResourceId};
use crate::desc::Origin;
pub use crate::plan::outcome::Lifetime;

/// `None` for resources no kept pass uses; `dropped` (sorted) reads are no use. Imported and history resources live for the
/// whole frame: their contents exist before the first pass and after the last.
// A stage: out of line, so that a profile (callgrind) gives its cost apart.
#[inline(never)]
pub fn lifetimes(
    g: &ResolvedGraph,
    order: &[PassIndex],
    dropped: &[(PassIndex, ResourceId)],
) -> Vec<Option<Lifetime>> {
    let mut out: Vec<Option<Lifetime>> = vec![None; g.resource_count()];
    for (step, p) in order.iter().enumerate() {
        let step = step as u32;
        for a in &g.passes[p.index()].accesses {
            if super::cull::is_dropped(dropped, *p, a.resource) {
                continue;
            }
            let l = out[a.resource.index()].get_or_insert(Lifetime {
                first: step,
                last: step,
            });
            l.last = step;
        }
    }
    let last = order.len().saturating_sub(1) as u32;
    for (r, l) in out.iter_mut().enumerate() {
        if let Some(l) = l
            && g.origins[r] != Origin::Transient
        {
            *l = Lifetime { first: 0, last };
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::{fixture, resolve::resolve};
    use crate::diagnostic::Diagnostics;

    #[test]
    fn first_and_last_use_in_schedule_order() {
        let d = fixture::chain(&[
            ("a", &[], &["x"]),
            ("b", &["x"], &["y"]),
            ("c", &["x", "y"], &["out"]),
        ]);
        let mut diags = Diagnostics::default();
        let g = resolve(&d, &mut diags);
        let order = [PassIndex(0), PassIndex(1), PassIndex(2)];
        let l = lifetimes(&g, &order, &[]);
        let by_name = |n: &str| {
            l[d.resources
                .iter()
                .position(|r| &*r.name.value == n)
                .unwrap()]
            .unwrap()
        };
        assert_eq!(by_name("x"), Lifetime { first: 0, last: 2 });
        assert_eq!(by_name("y"), Lifetime { first: 1, last: 2 });
        // The imported output lives for the whole frame.
        assert_eq!(by_name("out"), Lifetime { first: 0, last: 2 });
    }
}
