//! Stage 4, cull: a pass is kept when its `when` holds for the scene, its required inputs
//! still have producers, and its results reach the output or a side-effect pass.

use super::deps::DepGraph;
use super::resolve::{PassIndex, ResolvedGraph, ResourceId};
use crate::desc::Origin;
use crate::features::SceneFeatures;
pub use crate::plan::outcome::CulledPass;

pub struct CullResult {
    pub alive: Vec<bool>,
    pub culled: Vec<CulledPass>,
    /// Optional reads dropped because nothing writes the resource this frame, sorted, so
    /// that [`is_dropped`] is a binary search: a graph may drop tens
    /// of thousands of reads.
    pub dropped: Vec<(PassIndex, ResourceId)>,
}

/// Whether pass `p`'s read of `r` was dropped; `dropped` is sorted.
pub fn is_dropped(dropped: &[(PassIndex, ResourceId)], p: PassIndex, r: ResourceId) -> bool {
    dropped.binary_search(&(p, r)).is_ok()
}

/// Why a pass is removed before the search for what the output needs.
#[derive(Clone, Copy)]
enum Removed {
    Condition,
    /// A required input lost its producers; the first of them, for the reason's prose.
    NoProducer(ResourceId, PassIndex),
}

/// The passes left after each `when:` is applied and removed producers have removed their
/// consumers, with the optional reads that this drops (unsorted) and why each pass went.
/// Everything else culling does keeps or removes passes that write nothing the output
/// needs, so whether the output is still written is known here.
struct Survivors {
    alive: Vec<bool>,
    dropped: Vec<(PassIndex, ResourceId)>,
    removed: Vec<Option<Removed>>,
}

fn survivors(
    g: &ResolvedGraph,
    dg: &DepGraph,
    topo: &[PassIndex],
    features: SceneFeatures,
) -> Survivors {
    let n = g.pass_count();
    let mut alive = vec![true; n];
    let mut removed: Vec<Option<Removed>> = vec![None; n];
    for (i, p) in g.desc.passes.iter().enumerate() {
        if let Some(w) = &p.when
            && !w.value.holds(features)
        {
            alive[i] = false;
            removed[i] = Some(Removed::Condition);
        }
    }
    // In dependency order, so a removed producer removes its consumers in the same sweep.
    let mut dropped = Vec::new();
    for &p in topo {
        if !alive[p.index()] {
            continue;
        }
        for a in &g.passes[p.index()].accesses {
            if !a.access.reads_contents() || g.origins[a.resource.index()] != Origin::Transient {
                continue;
            }
            let u = dg.users.of(a.resource);
            // Updaters read what overwriters wrote; plain readers read any writer's result.
            let mut producers = u.overwriters.iter().chain(if a.access.writes() {
                &[][..]
            } else {
                u.updaters
            });
            if producers.clone().any(|w| alive[w.index()]) {
                continue;
            }
            if a.optional {
                dropped.push((p, a.resource));
            } else if let Some(&w) = producers.next() {
                alive[p.index()] = false;
                removed[p.index()] = Some(Removed::NoProducer(a.resource, w));
                break;
            }
        }
    }
    Survivors {
        alive,
        dropped,
        removed,
    }
}

/// Whether a pass that writes the output survives culling for `features`: what
/// `validate` asks of each scene, without the reasons' prose or the search for what the
/// output needs (an output writer that survives is needed).
pub fn output_survives(
    g: &ResolvedGraph,
    dg: &DepGraph,
    topo: &[PassIndex],
    features: SceneFeatures,
) -> bool {
    let alive = survivors(g, dg, topo, features).alive;
    g.output
        .is_some_and(|out| dg.users.of(out).writers().any(|w| alive[w.index()]))
}

// A stage: out of line, so that a profile (callgrind) gives its cost apart.
#[inline(never)]
pub fn cull(
    g: &ResolvedGraph,
    dg: &DepGraph,
    topo: &[PassIndex],
    features: SceneFeatures,
) -> CullResult {
    let n = g.pass_count();
    let Survivors {
        mut alive,
        mut dropped,
        removed,
    } = survivors(g, dg, topo, features);
    let mut reason: Vec<Option<(&'static str, String)>> = removed
        .iter()
        .enumerate()
        .map(|(i, r)| {
            r.map(|r| match r {
                Removed::Condition => (
                    "condition",
                    g.desc.passes[i]
                        .when
                        .as_ref()
                        .expect("removed by its condition")
                        .value
                        .why_false(features),
                ),
                Removed::NoProducer(resource, producer) => (
                    "no-producer",
                    format!(
                        "input `{}` has no producer (`{}` culled)",
                        g.resource_name(resource),
                        g.pass_name(producer)
                    ),
                ),
            })
        })
        .collect();
    dropped.sort_unstable();
    dropped.dedup();
    // Keep what the output and the side effects need.
    let mut needed = vec![false; n];
    let mut stack: Vec<usize> = Vec::new();
    for (i, p) in g.desc.passes.iter().enumerate() {
        let writes_output = g.passes[i]
            .accesses
            .iter()
            .any(|a| a.access.writes() && Some(a.resource) == g.output);
        if alive[i] && (p.side_effect || writes_output) {
            needed[i] = true;
            stack.push(i);
        }
    }
    while let Some(p) = stack.pop() {
        for &ei in &dg.inc[p] {
            let e = dg.edges[ei as usize];
            let from = e.from.index();
            if e.keeps_alive
                && alive[from]
                && !needed[from]
                && !is_dropped(
                    &dropped,
                    PassIndex(p as u32),
                    e.resource.unwrap_or(ResourceId(u32::MAX)),
                )
            {
                needed[from] = true;
                stack.push(from);
            }
        }
    }
    let mut culled = Vec::new();
    for i in 0..n {
        if alive[i] && !needed[i] {
            alive[i] = false;
            reason[i] = Some((
                "unused",
                "output unused: nothing it writes reaches the output or a side-effect pass".into(),
            ));
        }
        if let Some((code, reason)) = reason[i].take() {
            culled.push(CulledPass {
                pass: g.desc.passes[i].name.value.clone(),
                code,
                reason,
            });
        }
    }
    CullResult {
        alive,
        culled,
        dropped,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::{deps, fixture, resolve::resolve};
    use crate::diagnostic::Diagnostics;

    fn cull_of(text: &str, features: SceneFeatures) -> CullResult {
        let d = fixture::desc(text);
        let mut diags = Diagnostics::default();
        let g = resolve(&d, &mut diags);
        let dg = deps::build(&g, &mut diags);
        assert!(diags.items.is_empty(), "{:?}", diags.items);
        let topo = dg.topo.clone().unwrap();
        cull(&g, &dg, &topo, features)
    }

    const GRAPH: &str = r#"Graph(name: "t", output: "out", resources: {
        "lights": Buffer(size: Bytes(256)), "unused": Texture(format: R32Float), "x": Texture(format: R32Float),
        "out": Texture(format: Rgba8Unorm)}, passes: [
        Pass(name: "cull", kind: "compute", shader: "c.wgsl", when: Has(LocalLights), writes: {"lights": StorageWrite}),
        Pass(name: "needs_lights", kind: "compute", shader: "c.wgsl", reads: {"lights": StorageRead}, writes: {"x": StorageWrite}),
        Pass(name: "dead", kind: "compute", shader: "c.wgsl", writes: {"unused": StorageWrite}),
        Pass(name: "shade", kind: "compute", shader: "c.wgsl", reads: {"lights": Optional(StorageRead)}, writes: {"out": StorageWrite}),
    ])"#;

    #[test]
    fn unreachable_passes_are_culled_with_a_reason() {
        let r = cull_of(GRAPH, SceneFeatures::all());
        assert_eq!(r.alive, [true, false, false, true]);
        assert!(
            r.culled
                .iter()
                .all(|c| c.code == "unused" && c.reason.starts_with("output unused"))
        );
        assert!(r.dropped.is_empty());
    }

    #[test]
    fn a_false_condition_culls_and_defaults_optional_reads() {
        let r = cull_of(GRAPH, SceneFeatures::none());
        assert_eq!(r.alive, [false, false, false, true]);
        assert_eq!(
            (
                &*r.culled[0].pass,
                r.culled[0].code,
                r.culled[0].reason.as_str()
            ),
            ("cull", "condition", "scene has no local lights")
        );
        assert_eq!(r.culled[1].code, "no-producer");
        assert_eq!(
            r.culled[1].reason,
            "input `lights` has no producer (`cull` culled)"
        );
        assert_eq!(r.dropped, [(PassIndex(3), ResourceId(0))]);
    }
}
