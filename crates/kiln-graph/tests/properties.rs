//! Property tests over random graphs of up to about 200 passes.

use kiln_graph::compile::usage::Hazard;
use kiln_graph::plan::Plan;
use kiln_graph::synthetic::{Defect, Mix, Rng, SynthOptions, synth_graph};
use kiln_graph::{CompileOptions, SceneFeatures, compile_text};
use proptest::prelude::*;
use std::collections::{HashMap, HashSet};

fn plan_of(text: &str, features: SceneFeatures) -> Plan {
    let options = CompileOptions {
        features,
        ..CompileOptions::default()
    };
    let (plan, diags, _) = compile_text("synthetic.graph.ron", text, &options);
    assert!(
        !diags.has_errors(),
        "generated graph is invalid: {:?}",
        diags.items.first()
    );
    plan.expect("valid graphs compile")
}

/// Accesses by pass name, read back from the plan (kept passes only).
/// A pass name with its accesses: (resource, writes, reads contents).
type PassAccesses = (String, Vec<(String, bool, bool)>);

fn accesses(plan: &Plan) -> Vec<PassAccesses> {
    plan.passes
        .iter()
        .map(|p| {
            (
                p.name.to_string(),
                p.accesses
                    .iter()
                    .map(|a| {
                        (
                            a.resource.to_string(),
                            a.access.writes(),
                            a.access.reads_contents(),
                        )
                    })
                    .collect(),
            )
        })
        .collect()
}

fn features_for(seed: u64) -> SceneFeatures {
    let mut rng = Rng::new(seed ^ 0xfeed);
    kiln_graph::SceneFeature::ALL
        .into_iter()
        .filter(|_| rng.chance(50))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn schedule_is_topological(seed in any::<u64>(), passes in 2usize..200) {
        let g = synth_graph(&SynthOptions { passes, seed, defect: Defect::None, conditional_percent: 20, mix: Mix::NONE });
        let plan = plan_of(&g.text(), features_for(seed));
        let mut written_at: HashMap<String, usize> = HashMap::new();
        for (step, (_, acc)) in accesses(&plan).iter().enumerate() {
            for (r, writes, _) in acc {
                if *writes {
                    written_at.entry(r.clone()).or_insert(step);
                }
            }
        }
        // Every read of a transient comes after its writer (generated graphs have one writer).
        for (step, (name, acc)) in accesses(&plan).iter().enumerate() {
            for (r, writes, _) in acc {
                if !writes && let Some(w) = written_at.get(r) {
                    prop_assert!(*w < step, "{name} reads {r} at {step} before its writer at {w}");
                }
            }
        }
    }

    #[test]
    fn every_hazard_has_a_transition(seed in any::<u64>(), passes in 2usize..200) {
        let g = synth_graph(&SynthOptions { passes, seed, defect: Defect::None, conditional_percent: 20, mix: Mix::NONE });
        let plan = plan_of(&g.text(), features_for(seed));
        let acc = accesses(&plan);
        let mut by_resource: HashMap<&str, Vec<(usize, bool)>> = HashMap::new();
        for (step, (_, list)) in acc.iter().enumerate() {
            for (r, writes, _) in list {
                by_resource.entry(r.as_str()).or_default().push((step, *writes));
            }
        }
        for (r, uses) in &by_resource {
            for (i, &(a, a_writes)) in uses.iter().enumerate() {
                for &(b, b_writes) in &uses[i + 1..] {
                    if a_writes || b_writes {
                        let covered = (a + 1..=b).any(|s| plan.passes[s].transitions.iter().any(|t| &*t.resource == *r && t.hazard.is_some()));
                        prop_assert!(covered, "hazard on {r} between steps {a} and {b} has no transition");
                    }
                }
            }
        }
        // And no transition for a read after a read in the same state.
        for p in &plan.passes {
            for t in &p.transitions {
                prop_assert!(t.hazard.is_some() || t.before != t.after);
                if let Some(h) = t.hazard {
                    prop_assert!(matches!(h, Hazard::Raw | Hazard::War | Hazard::Waw));
                }
            }
        }
    }

    #[test]
    fn live_resources_never_share_memory(seed in any::<u64>(), passes in 2usize..200) {
        let g = synth_graph(&SynthOptions { passes, seed, defect: Defect::None, conditional_percent: 20, mix: Mix::NONE });
        let plan = plan_of(&g.text(), features_for(seed));
        let rs = &plan.resources;
        for (i, a) in rs.iter().enumerate() {
            for b in &rs[i + 1..] {
                let overlap = a.lifetime.first <= b.lifetime.last && b.lifetime.first <= a.lifetime.last;
                if !overlap {
                    continue;
                }
                if let (Some(x), Some(y)) = (a.physical_slot, b.physical_slot) {
                    prop_assert_ne!(x, y, "{} and {} are alive together in one texture", a.name, b.name);
                }
                if let (Some(x), Some(y)) = (a.heap_offset, b.heap_offset) {
                    prop_assert!(x + a.heap_bytes <= y || y + b.heap_bytes <= x, "{} and {} overlap in the heap", a.name, b.name);
                }
                if let (Some(x), Some(y)) = (a.arena_offset, b.arena_offset) {
                    prop_assert!(x + a.bytes <= y || y + b.bytes <= x, "{} and {} overlap in the arena", a.name, b.name);
                }
            }
        }
        let m = plan.memory;
        prop_assert!(m.lower_bound_bytes <= m.heap_bytes && m.heap_bytes <= m.naive_bytes, "{m:?}");
        prop_assert!(m.physical_bytes <= m.naive_bytes + 65536, "{m:?}");
    }

    #[test]
    fn culling_matches_brute_force_reachability(seed in any::<u64>(), passes in 2usize..120) {
        let g = synth_graph(&SynthOptions { passes, seed, defect: Defect::None, conditional_percent: 30, mix: Mix::NONE });
        let features = features_for(seed);
        let text = g.text();
        let plan = plan_of(&text, features);
        let kept: HashSet<String> = plan.passes.iter().map(|p| p.name.to_string()).collect();
        prop_assert_eq!(kept, brute_force_kept(&text, features));
    }

    #[test]
    fn min_memory_never_raises_the_plan_peak(seed in any::<u64>(), passes in 2usize..120) {
        let g = synth_graph(&SynthOptions { passes, seed, defect: Defect::None, conditional_percent: 30, mix: Mix::NONE });
        let text = g.text();
        let features = features_for(seed);
        let declared = plan_of(&text, features);
        let options = CompileOptions { features, schedule: kiln_graph::ScheduleStrategy::MinMemory, ..CompileOptions::default() };
        let (min, _, _) = compile_text("synthetic.graph.ron", &text, &options);
        let min = min.expect("valid graphs compile");
        let choice = min.schedule_choice.expect("min-memory reports its choice");
        prop_assert_eq!(choice.declaration_peak_bytes, declared.memory.lower_bound_bytes);
        prop_assert_eq!(min.memory.lower_bound_bytes, choice.declaration_peak_bytes.min(choice.min_memory_peak_bytes));
        prop_assert!(min.memory.lower_bound_bytes <= declared.memory.lower_bound_bytes);
    }

    #[test]
    fn same_input_gives_identical_json(seed in any::<u64>(), passes in 2usize..200) {
        let g = synth_graph(&SynthOptions { passes, seed, defect: Defect::None, conditional_percent: 20, mix: Mix::NONE });
        let text = g.text();
        let a = plan_of(&text, features_for(seed)).to_json();
        let b = plan_of(&text, features_for(seed)).to_json();
        prop_assert_eq!(a, b);
    }

    #[test]
    fn shuffling_declarations_keeps_validity(seed in any::<u64>(), passes in 2usize..120, defect in 0usize..4) {
        let defect = [Defect::None, Defect::Cycle, Defect::UnorderedWriters, Defect::ReadNeverWritten][defect];
        let g = synth_graph(&SynthOptions { passes, seed, defect, conditional_percent: 20, mix: Mix::NONE });
        let valid = |text: &str| !compile_text("s.graph.ron", text, &CompileOptions::default()).1.has_errors();
        let reference = valid(&g.text());
        let mut order: Vec<usize> = (0..g.passes.len()).collect();
        let mut rng = Rng::new(seed);
        for i in (1..order.len()).rev() {
            order.swap(i, rng.below(i + 1));
        }
        prop_assert_eq!(valid(&g.text_with_order(&order)), reference);
        match defect {
            Defect::None => prop_assert!(reference, "defect-free graphs are valid"),
            Defect::UnorderedWriters | Defect::ReadNeverWritten => prop_assert!(!reference, "{defect:?} is rejected"),
            Defect::Cycle => {}
        }
    }
}

/// An independent culling oracle, straight from the graph text's semantics: a pass whose
/// condition fails is removed; a pass whose required input lost every producer is removed;
/// a remaining pass is kept if following "writes a resource that a remaining pass reads"
/// reaches the output writer or a side-effect pass.
fn brute_force_kept(text: &str, features: SceneFeatures) -> HashSet<String> {
    let mut sources = kiln_graph::Sources::new();
    let mut diags = kiln_graph::Diagnostics::default();
    let desc = kiln_graph::parse_graph_text("s.graph.ron", text, &mut sources, &mut diags)
        .expect("parses");
    let passes = &desc.passes;
    let writers = |r: &str| -> Vec<usize> {
        (0..passes.len())
            .filter(|&i| passes[i].writes.iter().any(|w| w.resource.value == r))
            .collect()
    };
    let mut alive: Vec<bool> = passes
        .iter()
        .map(|p| p.when.as_ref().is_none_or(|w| w.value.holds(features)))
        .collect();
    loop {
        let mut changed = false;
        for i in 0..passes.len() {
            if alive[i]
                && passes[i].reads.iter().any(|r| {
                    !r.optional
                        && !writers(&r.resource.value).is_empty()
                        && writers(&r.resource.value).iter().all(|&w| !alive[w])
                })
            {
                alive[i] = false;
                changed = true;
            }
        }
        if !changed {
            break;
        }
    }
    let reaches_root = |start: usize| -> bool {
        let mut seen = vec![false; passes.len()];
        let mut stack = vec![start];
        while let Some(p) = stack.pop() {
            if seen[p] {
                continue;
            }
            seen[p] = true;
            if passes[p].side_effect
                || passes[p]
                    .writes
                    .iter()
                    .any(|w| w.resource.value == desc.output.value)
            {
                return true;
            }
            for w in &passes[p].writes {
                for (q, pass) in passes.iter().enumerate() {
                    if alive[q]
                        && pass
                            .reads
                            .iter()
                            .any(|r| r.resource.value == w.resource.value)
                    {
                        stack.push(q);
                    }
                }
            }
        }
        false
    };
    (0..passes.len())
        .filter(|&i| alive[i] && reaches_root(i))
        .map(|i| passes[i].name.value.to_string())
        .collect()
}
