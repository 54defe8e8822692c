//! Orders between passes survive culling, and `--schedule min-memory` never raises the
//! peak it is meant to lower. Both were found by an independent checker of the JSON plan.

use kiln_graph::plan::Plan;
use kiln_graph::synthetic::Rng;
use kiln_graph::{
    CompileOptions, Diagnostics, LimitsProfile, SceneFeature, SceneFeatures, ScheduleStrategy,
    Sources, compile_text, parse_graph_text, validate_for_all_scenes,
};
use proptest::prelude::*;

fn plan_of(text: &str, options: &CompileOptions) -> Plan {
    let (plan, diags, _) = compile_text("t.graph.ron", text, options);
    assert!(!diags.has_errors(), "{:#?}", diags.items);
    plan.expect("compiles")
}

fn with_features(features: SceneFeatures) -> CompileOptions {
    CompileOptions {
        features,
        ..CompileOptions::default()
    }
}

fn order(plan: &Plan) -> Vec<&str> {
    plan.passes.iter().map(|p| &*p.name).collect()
}

/// `minimal.graph.ron` with a `decals` pass that updates `hdr` after `transparent`,
/// declared before `sky`: `decals` is ordered after `sky` only through `transparent`.
const MINIMAL_WITH_DECALS: &str = r#"Graph(
    name: "minimal_decals",
    output: "ldr",
    resources: {
        "depth": Texture(format: Depth32Float, size: Output),
        "hdr": Texture(format: Rgba16Float, size: Output),
        "shadow_map": Texture(format: Depth32Float, size: Fixed(2048, 2048), layers: 4),
        "ldr": Texture(format: Rgba8UnormSrgb, size: Output),
    },
    passes: [
        Pass(name: "prepass", kind: "depth_prepass", writes: {"depth": Depth(Clear(0.0))}),
        Pass(name: "shadows", kind: "shadow_cascades", when: Has(SunShadows),
             writes: {"shadow_map": Depth(Clear(1.0))}),
        Pass(name: "forward", kind: "forward_pbr",
             reads: {"depth": DepthReadOnly, "shadow_map": Optional(Sampled(Depth))},
             slots: {"shadows": "shadow_map"},
             writes: {"hdr": Color(Clear((0.0, 0.0, 0.0, 1.0)))}),
        Pass(name: "decals", kind: "fullscreen", shader: "decals.wgsl", after: ["transparent"],
             writes: {"hdr": Color(Load)}),
        Pass(name: "sky", kind: "sky", reads: {"depth": DepthReadOnly}, writes: {"hdr": Color(Load)}),
        Pass(name: "transparent", kind: "forward_pbr", when: Has(Transparency), after: ["sky"],
             reads: {"depth": DepthReadOnly, "shadow_map": Optional(Sampled(Depth))},
             slots: {"shadows": "shadow_map"},
             writes: {"hdr": Color(Load)}, params: {"transparent": true}),
        Pass(name: "tonemap", kind: "fullscreen", shader: "tonemap.wgsl", entry: "fs_main",
             reads: {"hdr": Sampled}, writes: {"ldr": Color(DontCare)}),
    ],
)"#;

#[test]
fn an_order_through_a_culled_pass_survives_culling() {
    let all = plan_of(MINIMAL_WITH_DECALS, &with_features(SceneFeatures::all()));
    assert_eq!(
        order(&all),
        [
            "prepass",
            "shadows",
            "forward",
            "sky",
            "transparent",
            "decals",
            "tonemap"
        ]
    );
    // Without transparency `transparent` is culled; `decals` still runs after `sky`.
    let none = plan_of(MINIMAL_WITH_DECALS, &with_features(SceneFeatures::none()));
    assert_eq!(
        order(&none),
        ["prepass", "forward", "sky", "decals", "tonemap"]
    );
    let min = plan_of(
        MINIMAL_WITH_DECALS,
        &CompileOptions {
            schedule: ScheduleStrategy::MinMemory,
            ..with_features(SceneFeatures::none())
        },
    );
    let at = |name: &str| order(&min).iter().position(|p| *p == name).unwrap();
    assert!(at("sky") < at("decals"), "{:?}", order(&min));
}

#[test]
fn validate_accepts_the_decals_graph_for_every_scene() {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = parse_graph_text("t.graph.ron", MINIMAL_WITH_DECALS, &mut sources, &mut diags)
        .expect("parses");
    validate_for_all_scenes(&desc, LimitsProfile::Default, &mut diags);
    assert!(diags.items.is_empty(), "{:#?}", diags.items);
}

/// A graph where one resource, `acc`, is cleared by `w0` and then updated by some of the
/// passes `w1`..: each pass runs `after` the one before it, and passes that do not update
/// `acc` write a scratch texture nobody reads, so they are always culled. Some passes have
/// a `when:`. Declared in a shuffled order. Returns the text and which passes update `acc`.
fn writer_chain(seed: u64, passes: usize) -> (String, Vec<bool>) {
    let mut rng = Rng::new(seed);
    let features = ["LocalLights", "Sun", "Clouds", "Fog", "Transparency"];
    let mut resources = String::from(r#""acc": Texture(format: Rgba16Float),"#);
    let mut decls = vec![
        r#"Pass(name: "w0", kind: "fullscreen", shader: "x.wgsl", writes: {"acc": Color(Clear((0.0, 0.0, 0.0, 0.0)))}),"#.to_string(),
    ];
    let mut updates = vec![true];
    for i in 1..passes {
        let mut after = vec![format!("\"w{}\"", i - 1)];
        if rng.chance(30) {
            after.push(format!("\"w{}\"", rng.below(i)));
        }
        let when = if rng.chance(40) {
            format!("when: Has({}), ", features[rng.below(features.len())])
        } else {
            String::new()
        };
        let update = rng.chance(50);
        let writes = if update {
            r#""acc": Color(Load)"#.to_string()
        } else {
            resources.push_str(&format!(r#""s{i}": Texture(format: Rgba8Unorm),"#));
            format!(r#""s{i}": Color(DontCare)"#)
        };
        decls.push(format!(
            r#"Pass(name: "w{i}", kind: "fullscreen", shader: "x.wgsl", {when}after: [{}], writes: {{{writes}}}),"#,
            after.join(", ")
        ));
        updates.push(update);
    }
    decls.push(r#"Pass(name: "present", kind: "fullscreen", shader: "x.wgsl", reads: {"acc": Sampled}, writes: {"out": Color(DontCare)}),"#.to_string());
    for i in (1..decls.len()).rev() {
        decls.swap(i, rng.below(i + 1));
    }
    let text = format!(
        r#"Graph(name: "chain", output: "out", resources: {{{resources} "out": Texture(format: Rgba8Unorm)}}, passes: [{}])"#,
        decls.concat()
    );
    (text, updates)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Culling never reverses the order of two writers of one resource: in every scene,
    /// and with either schedule, the kept writers of `acc` run in chain order.
    #[test]
    fn culling_never_reverses_two_writers(seed in any::<u64>(), passes in 2usize..40, mask in 0u32..128, min_memory in any::<bool>()) {
        let (text, updates) = writer_chain(seed, passes);
        let features: SceneFeatures = SceneFeature::ALL
            .into_iter()
            .enumerate()
            .filter(|(i, _)| mask & (1 << i) != 0)
            .map(|(_, f)| f)
            .collect();
        let options = CompileOptions {
            schedule: if min_memory { ScheduleStrategy::MinMemory } else { ScheduleStrategy::Declaration },
            ..with_features(features)
        };
        let plan = plan_of(&text, &options);
        let writers: Vec<usize> = plan
            .passes
            .iter()
            .filter_map(|p| p.name.strip_prefix('w'))
            .map(|i| i.parse::<usize>().unwrap())
            .filter(|&i| updates[i])
            .collect();
        prop_assert!(writers.windows(2).all(|w| w[0] < w[1]), "writers of acc ran as {writers:?}");
    }
}

/// A generated graph (`synthetic`, seed 1612, 6 passes) where the scene culls `p1` and so
/// drops `p4`'s optional read of `r1_0`, which nothing else writes. Counting that dropped
/// read as a use made min-memory look better than the declaration order when it was not.
const DROPPED_READ_GRAPH: &str = r#"Graph(
    name: "synthetic",
    output: "out",
    resources: {
        "r0_0": Buffer(size: Bytes(3600384)),
        "r0_1": Texture(format: Rgba32Float, size: Scaled(0.25)),
        "r1_0": Buffer(size: Bytes(3445760)),
        "r2_0": Texture(format: Rg16Float, size: Output),
        "r3_0": Texture(format: Rgba16Float, size: Output),
        "r4_0": Texture(format: Rg16Float, size: Fixed(1024, 1024)),
        "r4_1": Texture(format: R16Float, size: Fixed(1024, 1024)),
        "out": Texture(format: Rgba8Unorm, size: Output),
    },
    passes: [
        Pass(name: "p0", kind: "compute", shader: "s.wgsl", writes: {"r0_0": StorageWrite, "r0_1": StorageWrite}),
        Pass(name: "p1", kind: "compute", shader: "s.wgsl", when: Has(Clouds), reads: {"r0_0": StorageRead}, writes: {"r1_0": StorageWrite}),
        Pass(name: "p2", kind: "fullscreen", shader: "s.wgsl", reads: {"r1_0": StorageRead}, writes: {"r2_0": Color(DontCare)}),
        Pass(name: "p3", kind: "fullscreen", shader: "s.wgsl", reads: {"r0_0": StorageRead}, writes: {"r3_0": Color(DontCare)}),
        Pass(name: "p4", kind: "fullscreen", shader: "s.wgsl", reads: {"r0_1": Optional(Sampled(UnfilterableFloat)), "r1_0": Optional(StorageRead)}, writes: {"r4_0": Color(DontCare), "r4_1": Color(DontCare)}),
        Pass(name: "present", kind: "fullscreen", shader: "s.wgsl", reads: {"r3_0": Optional(Sampled), "r4_0": Optional(Sampled), "r4_1": Optional(Sampled)}, writes: {"out": Color(DontCare)}),
    ],
)"#;

fn scheduled(text: &str, features: SceneFeatures, schedule: ScheduleStrategy) -> Plan {
    plan_of(
        text,
        &CompileOptions {
            schedule,
            ..with_features(features)
        },
    )
}

#[test]
fn min_memory_never_raises_the_peak_over_dropped_reads() {
    let features = SceneFeatures::parse_list("sun,fog,environment_map").unwrap();
    let declared = scheduled(DROPPED_READ_GRAPH, features, ScheduleStrategy::Declaration);
    let min = scheduled(DROPPED_READ_GRAPH, features, ScheduleStrategy::MinMemory);
    assert!(
        min.memory.lower_bound_bytes <= declared.memory.lower_bound_bytes,
        "min-memory {} > declaration {}",
        min.memory.lower_bound_bytes,
        declared.memory.lower_bound_bytes
    );
}

#[test]
fn min_memory_reports_its_choice_and_both_peaks() {
    let features = SceneFeatures::parse_list("sun,fog,environment_map").unwrap();
    let declared = scheduled(DROPPED_READ_GRAPH, features, ScheduleStrategy::Declaration);
    let min = scheduled(DROPPED_READ_GRAPH, features, ScheduleStrategy::MinMemory);
    assert_eq!(declared.schedule_choice, None);
    let c = min.schedule_choice.expect("min-memory reports its choice");
    // Both peaks are measured like the plan's own lower bound.
    assert_eq!(c.declaration_peak_bytes, declared.memory.lower_bound_bytes);
    assert_eq!(c.chosen, ScheduleStrategy::Declaration, "{c:?}");
    assert!(c.min_memory_peak_bytes > c.declaration_peak_bytes, "{c:?}");
    assert_eq!(min.memory.lower_bound_bytes, c.declaration_peak_bytes);
    assert_eq!(order(&min), order(&declared));
    let json = min.to_json();
    assert!(json.contains("\"chosen\": \"declaration\""), "{json}");
}
