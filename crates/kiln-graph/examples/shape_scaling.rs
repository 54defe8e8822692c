//! Compile time of each `kiln_graph::shapes` shape, and of synthetic frames with each
//! `kiln_graph::synthetic::Mix` (`synthetic_NAME`, seed 42), at three sizes, stage by stage,
//! with the fitted exponent of each stage between consecutive sizes, and validate against
//! one compile: `cargo run --release -p kiln-graph --example shape_scaling [-- RUNS [NAME]]`.
//!
//! Times are medians of RUNS compiles (default 5; three times as many up to 10,000 passes),
//! after one to warm up, so one slow run on a shared machine does not move them. Writers ×
//! readers grows in edges as the square of its passes, so it is measured at 600, 2,000 and
//! 6,000 passes and its exponent is in passes plus edges; the others at 1,000, 10,000 and
//! 100,000 passes.

use kiln_graph::compile::{StageTimes, compile_timed};
use kiln_graph::shapes::{Shape, shape_graph};
use kiln_graph::synthetic::{Defect, Mix, SynthOptions, synth_graph};
use kiln_graph::{CompileOptions, Diagnostics, LimitsProfile, Sources};
use std::time::Instant;

fn median(mut samples: Vec<f64>) -> f64 {
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

/// Median seconds of the whole compile and of each stage.
type Medians = (f64, Vec<(&'static str, f64)>);

/// [`Medians`], the plan's edge count and its heap / lower bound.
fn measure(desc: &kiln_graph::desc::GraphDesc, runs: usize) -> (Medians, usize, f64) {
    let options = CompileOptions::default();
    let mut totals = Vec::new();
    let mut stages: Vec<(&'static str, Vec<f64>)> = Vec::new();
    let mut edges = 0;
    let mut heap_ratio = 1.0;
    compile_timed(
        desc,
        &options,
        &mut Diagnostics::default(),
        &mut StageTimes::default(),
    );
    for _ in 0..runs {
        let mut times = StageTimes::default();
        let start = Instant::now();
        let plan = compile_timed(desc, &options, &mut Diagnostics::default(), &mut times)
            .expect("compiles");
        totals.push(start.elapsed().as_secs_f64());
        edges = plan.stats.dependency_edges;
        heap_ratio = plan.memory.heap_bytes as f64 / plan.memory.lower_bound_bytes.max(1) as f64;
        drop(std::hint::black_box(plan));
        for (i, (name, t)) in times.0.iter().enumerate() {
            if stages.len() <= i {
                stages.push((name, Vec::new()));
            }
            stages[i].1.push(t.as_secs_f64());
        }
    }
    let stages = stages.into_iter().map(|(n, s)| (n, median(s))).collect();
    ((median(totals), stages), edges, heap_ratio)
}

fn validate_median(desc: &kiln_graph::desc::GraphDesc, runs: usize) -> f64 {
    median(
        (0..runs)
            .map(|_| {
                let start = Instant::now();
                kiln_graph::validate_for_all_scenes(
                    desc,
                    LimitsProfile::Default,
                    &mut Diagnostics::default(),
                );
                start.elapsed().as_secs_f64()
            })
            .collect(),
    )
}

fn main() {
    let mut args = std::env::args().skip(1);
    let runs: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(5);
    let only = args.next();
    // (name, sizes, the graph text at a size, whether edges grow faster than passes)
    type Gen = Box<dyn Fn(usize) -> String>;
    let mut cases: Vec<(String, [usize; 3], Gen, bool)> = Vec::new();
    for shape in Shape::ALL {
        let quadratic = shape == Shape::WritersReaders;
        let sizes = if quadratic {
            [600, 2_000, 6_000]
        } else {
            [1_000, 10_000, 100_000]
        };
        cases.push((
            shape.name().to_string(),
            sizes,
            Box::new(move |n| shape_graph(shape, n)),
            quadratic,
        ));
    }
    for name in std::iter::once("none").chain(Mix::NAMES) {
        let mix = Mix::only(name).expect("a known mix");
        cases.push((
            format!("synthetic_{name}"),
            [1_000, 10_000, 100_000],
            Box::new(move |passes| {
                synth_graph(&SynthOptions {
                    passes,
                    seed: 42,
                    defect: Defect::None,
                    conditional_percent: 0,
                    mix,
                })
                .text()
            }),
            false,
        ));
    }
    for (name, sizes, generate, quadratic) in cases {
        if only.as_deref().is_some_and(|o| o != name) {
            continue;
        }
        let mut points = Vec::new();
        for n in sizes {
            let text = generate(n);
            let mut sources = Sources::new();
            let mut diags = Diagnostics::default();
            let desc = kiln_graph::parse_graph_text("s.graph.ron", &text, &mut sources, &mut diags)
                .expect("parses");
            // Small graphs compile in milliseconds, where a shared machine's noise is
            // largest: three times the runs.
            let runs = if n <= 10_000 { 3 * runs } else { runs };
            let ((total, stages), edges, heap_ratio) = measure(&desc, runs);
            let validate = validate_median(&desc, runs);
            let work = if quadratic {
                (n + edges) as f64
            } else {
                n as f64
            };
            points.push((n, work, total, stages, validate, heap_ratio));
        }
        println!("{name}:");
        for (k, (n, _, total, stages, validate, heap_ratio)) in points.iter().enumerate() {
            let exponent = |now: f64, then: f64| {
                if k == 0 {
                    String::from("    ")
                } else {
                    let (prev_work, work) = (points[k - 1].1, points[k].1);
                    format!("{:>4.2}", (now / then).ln() / (work / prev_work).ln())
                }
            };
            println!(
                "  {n:>7} passes: compile {:>9.2} ms (exponent {}), validate {:.2}x one compile, heap / lower bound {heap_ratio:.4}",
                total * 1e3,
                exponent(*total, points[k.saturating_sub(1)].2),
                validate / total,
            );
            for (i, (stage, t)) in stages.iter().enumerate() {
                let then = points[k.saturating_sub(1)].3[i].1;
                println!(
                    "      {stage:>12} {:>9.3} ms  exponent {}",
                    t * 1e3,
                    exponent(*t, then)
                );
            }
        }
    }
}
