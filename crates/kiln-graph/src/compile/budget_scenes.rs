//! `kiln validate`'s check of a graph's own `budgets:`. Each budget is checked at the size
//! its key names, for every scene the graph could meet: the stages before culling run once
//! per size, then the plan is made for one scene of each way the `when:` conditions can
//! come out ([`super::scenes::scene_classes`]), with the declaration schedule. The worst of
//! those plans decides, and a violation is an `over-budget` error at the budget's entry.

use super::budget::{Budget, check, measured};
use super::scenes::scene_classes;
use super::{CompileOptions, LimitsProfile, StageTimes, back, cull_for_scene, front};
use crate::desc::GraphDesc;
use crate::diagnostic::Diagnostics;
use crate::plan::Plan;
use std::collections::HashSet;

/// Checks `desc.budgets`; a graph whose `diags` already hold errors is not checked, as it
/// has no plan to measure.
pub fn check_graph_budgets(desc: &GraphDesc, limits: LimitsProfile, diags: &mut Diagnostics) {
    if desc.budgets.is_empty() || diags.has_errors() {
        return;
    }
    let scenes = scene_classes(desc);
    // An error that a size brings out (a texture past the device's limits) is reported
    // once, for the first budget that shows it.
    let mut seen: HashSet<(&'static str, String)> = diags
        .items
        .iter()
        .map(|d| (d.code, d.message.clone()))
        .collect();
    for entry in &desc.budgets {
        let (width, height) = entry.size.value;
        let options = CompileOptions {
            width,
            height,
            limits: limits.clone(),
            ..CompileOptions::default()
        };
        let times = &mut StageTimes::default();
        let mut size_diags = Diagnostics::default();
        let front = front(desc, &options, &mut size_diags, times);
        let mut worst: Option<Plan> = None;
        if let Some(front) = &front {
            for &features in &scenes {
                let options = CompileOptions {
                    features,
                    ..options.clone()
                };
                // A scene that loses the output is `validate`'s own error, whatever the size.
                let mut scene_diags = Diagnostics::default();
                let Some(culled) = cull_for_scene(front, features, &mut scene_diags, times) else {
                    continue;
                };
                let Some(plan) = back(
                    front,
                    front.params.clone(),
                    &options,
                    &culled,
                    &mut scene_diags,
                    times,
                ) else {
                    continue;
                };
                let figure = measured(&plan, entry.measure);
                if worst
                    .as_ref()
                    .is_none_or(|w| figure > measured(w, entry.measure))
                {
                    worst = Some(plan);
                }
            }
        }
        for mut d in size_diags.items.into_iter().filter(|d| d.is_error()) {
            if seen.insert((d.code, d.message.clone())) {
                d.message = format!("{} (at {width}x{height}, the size of a budget)", d.message);
                diags.push(d.with_label(entry.span, "checked at this budget's size"));
            }
        }
        let Some(plan) = worst else { continue };
        let budget = Budget {
            bytes: entry.bytes.value,
            measure: entry.measure,
        };
        if let Some(mut d) = check(&plan, budget, entry.span, "the graph's budget") {
            d.message = format!(
                "{} (the worst case, a scene with features: {})",
                d.message,
                plan.features.join(", ")
            );
            diags.push(d);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::fixture;

    /// `a` always, `fogged` only with fog: the worst scene is the one with fog.
    const GRAPH: &str = r#"Graph(name: "t", output: "out",
        budgets: {BUDGETS},
        resources: {
            "a": Texture(format: Rgba32Float, size: Output),
            "fogged": Texture(format: Rgba32Float, size: Output),
            "out": Texture(format: Rgba8Unorm, size: Output),
        },
        passes: [
            Pass(name: "pa", kind: "compute", shader: "c.wgsl", writes: {"a": StorageWrite}),
            Pass(name: "pf", kind: "compute", shader: "c.wgsl", when: Has(Fog),
                 reads: {"a": Sampled(UnfilterableFloat)}, writes: {"fogged": StorageWrite}),
            Pass(name: "po", kind: "compute", shader: "c.wgsl",
                 reads: {"a": Sampled(UnfilterableFloat), "fogged": Optional(Sampled(UnfilterableFloat))},
                 writes: {"out": StorageWrite}),
        ])"#;

    fn diagnostics(budgets: &str) -> Diagnostics {
        let desc = fixture::desc(&GRAPH.replace("BUDGETS", budgets));
        let mut diags = Diagnostics::default();
        check_graph_budgets(&desc, LimitsProfile::Default, &mut diags);
        diags
    }

    #[test]
    fn the_worst_scene_decides() {
        // At 256x256 each Rgba32Float texture is 1 MiB; with fog, `a` and `fogged` are
        // alive together: 2 MiB of heap. Without fog, 1 MiB.
        assert!(diagnostics(r#""256x256": "2MiB""#).items.is_empty());
        let d = diagnostics(r#""256x256": "1536KiB""#);
        assert_eq!(d.items.len(), 1, "{:?}", d.items);
        let m = &d.items[0].message;
        assert_eq!(d.items[0].code, "over-budget");
        let features = m.split("features: ").nth(1).expect("names the scene");
        assert!(features.contains("fog"), "{m}");
        assert!(m.contains("`a` (1.0 MiB), `fogged` (1.0 MiB)"), "{m}");
    }

    #[test]
    fn each_budget_is_checked_at_its_own_size() {
        let d = diagnostics(r#""128x128": "1MiB", "512x512": "1MiB""#);
        assert_eq!(d.items.len(), 1, "{:?}", d.items);
        assert!(
            d.items[0].message.starts_with("at 512x512"),
            "{:?}",
            d.items
        );
    }

    #[test]
    fn a_size_past_the_limits_is_reported_at_its_budget() {
        let d = diagnostics(r#""65536x65536": "1GiB""#);
        assert!(d.has_errors());
        assert!(
            d.items
                .iter()
                .all(|x| x.message.contains("at 65536x65536, the size of a budget")),
            "{:?}",
            d.items
        );
    }
}
