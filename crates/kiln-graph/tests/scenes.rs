//! `validate_for_all_scenes` runs the stages before culling once and skips scenes that
//! cull the same passes. It must report exactly what compiling the graph for every one of
//! the 256 scenes reports.

use kiln_graph::synthetic::{Defect, Mix, Rng, SynthOptions, synth_graph};
use kiln_graph::{
    CompileOptions, Diagnostics, LimitsProfile, SceneFeature, SceneFeatures, Sources, compile,
    parse_graph_text, validate_for_all_scenes,
};
use proptest::prelude::*;

/// The reference: a full compile with every feature, then one per combination of
/// features, each distinct error reported once with the first scene that shows it.
fn compile_every_scene(desc: &kiln_graph::desc::GraphDesc, diags: &mut Diagnostics) {
    let all = CompileOptions::default();
    if compile(desc, &all, diags).is_none() {
        return;
    }
    let mut seen = Vec::new();
    for mask in 0u32..(1 << SceneFeature::ALL.len()) {
        let features: SceneFeatures = SceneFeature::ALL
            .into_iter()
            .enumerate()
            .filter(|(i, _)| mask & (1 << i) != 0)
            .map(|(_, f)| f)
            .collect();
        let mut scene = Diagnostics::default();
        compile(
            desc,
            &CompileOptions {
                features,
                ..all.clone()
            },
            &mut scene,
        );
        for mut d in scene.items.into_iter().filter(|d| d.is_error()) {
            if seen.contains(&(d.code, d.message.clone())) {
                continue;
            }
            seen.push((d.code, d.message.clone()));
            d.message = format!("{} (for a scene with features: {features})", d.message);
            diags.push(d);
        }
    }
}

/// A generated graph whose output writer, and some others, only run for some scenes.
fn conditional_graph(seed: u64, passes: usize) -> String {
    let mut rng = Rng::new(seed);
    let text = synth_graph(&SynthOptions {
        passes,
        seed,
        defect: Defect::None,
        conditional_percent: 40,
        mix: Mix::NONE,
    })
    .text();
    let features = ["Sun", "Fog", "Clouds", "LocalLights"];
    let when = match rng.below(4) {
        0 => String::new(),
        1 => format!("when: Has({}), ", features[rng.below(4)]),
        2 => format!("when: Not(Has({})), ", features[rng.below(4)]),
        _ => format!(
            "when: Any([Has({}), Has({})]), ",
            features[rng.below(4)],
            features[rng.below(4)]
        ),
    };
    text.replacen(
        "Pass(name: \"present\", ",
        &format!("Pass(name: \"present\", {when}"),
        1,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 40, ..ProptestConfig::default() })]

    #[test]
    fn checking_each_distinct_scene_once_reports_what_every_scene_reports(seed in any::<u64>(), passes in 2usize..60) {
        let text = conditional_graph(seed, passes);
        let mut sources = Sources::new();
        let mut parse = Diagnostics::default();
        let desc = parse_graph_text("s.graph.ron", &text, &mut sources, &mut parse).expect("parses");
        let mut fast = Diagnostics::default();
        validate_for_all_scenes(&desc, LimitsProfile::Default, &mut fast);
        let mut reference = Diagnostics::default();
        compile_every_scene(&desc, &mut reference);
        prop_assert_eq!(fast.items, reference.items);
    }
}

#[test]
fn an_output_culled_in_some_scenes_is_still_found() {
    let text = conditional_graph(7, 10).replacen(
        "Pass(name: \"present\", ",
        "Pass(name: \"present\", when: Not(Has(Fog)), ",
        1,
    );
    let text = text.replace("when: Not(Has(Fog)), when:", "when:");
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = parse_graph_text("s.graph.ron", &text, &mut sources, &mut diags).expect("parses");
    validate_for_all_scenes(&desc, LimitsProfile::Default, &mut diags);
    assert!(
        diags
            .items
            .iter()
            .any(|d| d.code == "no-output" && d.message.contains("for a scene with features")),
        "{:#?}",
        diags.items
    );
}
