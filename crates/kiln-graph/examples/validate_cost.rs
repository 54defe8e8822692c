//! How `validate_for_all_scenes` compares with one compile, and with compiling for every
//! one of the 128 scenes (what it did before): `validate_cost FILE`.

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
    let options = CompileOptions::default();
    let start = Instant::now();
    compile(&desc, &options, &mut Diagnostics::default()).expect("compiles");
    let one = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let mut diags = Diagnostics::default();
    kiln_graph::validate_for_all_scenes(&desc, LimitsProfile::Default, &mut diags);
    let validate = start.elapsed().as_secs_f64();
    let start = Instant::now();
    compile(&desc, &options, &mut Diagnostics::default());
    for mask in 0u32..128 {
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
