//! Aliasing quality: how close heap placement comes to the lower bound (the peak of live
//! bytes), on the shipped graphs and on 1,000 random ones. These are exact byte counts, not
//! timings, so they are tests.

use kiln_graph::synthetic::{Defect, Mix, SynthOptions, synth_graph};
use kiln_graph::{CompileOptions, Diagnostics, FsLoader, Sources, compile, load_graph};
use std::path::Path;

fn shipped(name: &str) -> kiln_graph::Plan {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../graphs")
        .join(name);
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = load_graph(&path, &mut FsLoader, &mut sources, &mut diags)
        .unwrap_or_else(|| panic!("{name}: {:?}", diags.items));
    compile(&desc, &CompileOptions::default(), &mut diags)
        .unwrap_or_else(|| panic!("{name}: {:?}", diags.items))
}

const SHIPPED: &[&str] = &[
    "minimal.graph.ron",
    "forward_plus.graph.ron",
    "forward_plus_no_ao.graph.ron",
    "forward_plus_cheap_clouds.graph.ron",
    "deferred.graph.ron",
];

#[test]
fn shipped_graphs_place_within_two_percent_of_the_lower_bound() {
    for name in SHIPPED {
        let m = shipped(name).memory;
        let ratio = m.heap_bytes as f64 / m.lower_bound_bytes as f64;
        assert!(
            ratio <= 1.02,
            "{name}: heap/lower bound = {ratio:.4} ({m:?})"
        );
    }
}

#[test]
fn forward_plus_heap_saves_against_naive() {
    let m = shipped("forward_plus.graph.ron").memory;
    let saving = 1.0 - m.heap_bytes as f64 / m.naive_bytes as f64;
    // The measured saving is 38.0% at 1080p: the sun's shadow cascades (64 MiB, 32-bit;
    // 43.9% when they were 16-bit) are alive together with depth, HDR color and the light
    // grid while the frame is shaded, and the lower bound itself saves no more than that.
    let lower_bound_saving = 1.0 - m.lower_bound_bytes as f64 / m.naive_bytes as f64;
    assert!(
        (saving - lower_bound_saving).abs() < 1e-9,
        "heap placement reaches the lower bound"
    );
    assert!(saving >= 0.37, "saving {saving:.3} ({m:?})");
}

#[test]
fn random_graphs_place_within_ten_percent_of_the_lower_bound_on_average() {
    let mut sum = 0.0;
    let mut worst: f64 = 1.0;
    let count = 1000;
    for seed in 0..count {
        let g = synth_graph(&SynthOptions {
            passes: 10 + (seed as usize * 7) % 190,
            seed,
            defect: Defect::None,
            conditional_percent: 0,
            mix: Mix::NONE,
        });
        let (plan, diags, _) =
            kiln_graph::compile_text("s.graph.ron", &g.text(), &CompileOptions::default());
        let m = plan
            .unwrap_or_else(|| panic!("seed {seed}: {:?}", diags.items.first()))
            .memory;
        let ratio = m.heap_bytes as f64 / m.lower_bound_bytes.max(1) as f64;
        sum += ratio;
        worst = worst.max(ratio);
    }
    let mean = sum / count as f64;
    println!("heap/lower bound over {count} random graphs: mean {mean:.4}, worst {worst:.4}");
    assert!(mean <= 1.10, "mean ratio {mean:.4}");
}
