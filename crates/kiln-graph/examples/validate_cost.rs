//! How `validate_for_all_scenes` compares with one compile, and with compiling for every
//! one of the 256 scenes (what it did before): `validate_cost FILE [RUNS]`. Compile and
//! validate are medians of RUNS runs (default 5), after one run of each to warm up.

use kiln_graph::{
    CompileOptions, Diagnostics, LimitsProfile, SceneFeature, SceneFeatures, Sources, compile,
};
use std::time::Instant;

fn main() {
    let path = std::env::args().nth(1).expect("a graph file");
    let text = std::fs::read_to_string(&path).expect("readable");
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc =
        kiln_graph::parse_graph_text(&path, &text, &mut sources, &mut diags).expect("parses");
    let runs: usize = std::env::args()
        .nth(2)
        .and_then(|a| a.parse().ok())
        .unwrap_or(5);
    let options = CompileOptions::default();
    let median = |f: &mut dyn FnMut()| {
        f();
        let mut samples: Vec<f64> = (0..runs)
            .map(|_| {
                let start = Instant::now();
                f();
                start.elapsed().as_secs_f64()
            })
            .collect();
        samples.sort_by(f64::total_cmp);
        samples[samples.len() / 2]
    };
    let one = median(&mut || {
        compile(&desc, &options, &mut Diagnostics::default()).expect("compiles");
    });
    let validate = median(&mut || {
        let mut diags = Diagnostics::default();
        kiln_graph::validate_for_all_scenes(&desc, LimitsProfile::Default, &mut diags);
    });
    let start = Instant::now();
    compile(&desc, &options, &mut Diagnostics::default());
    for mask in 0u32..1 << SceneFeature::ALL.len() {
        let features: SceneFeatures = SceneFeature::ALL
            .into_iter()
            .enumerate()
            .filter(|(i, _)| mask & (1 << i) != 0)
            .map(|(_, f)| f)
            .collect();
        let scene = CompileOptions {
            features,
            ..options.clone()
        };
        compile(&desc, &scene, &mut Diagnostics::default());
    }
    let every = start.elapsed().as_secs_f64();
    println!(
        "{} passes: compile {:.1} ms, validate {:.1} ms ({:.2}x), every scene compiled {:.1} ms ({:.1}x)",
        desc.passes.len(),
        one * 1e3,
        validate * 1e3,
        validate / one,
        every * 1e3,
        every / one
    );
}
