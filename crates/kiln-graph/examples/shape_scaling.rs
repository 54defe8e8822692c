//! Compile and validate time of each `kiln_graph::shapes` shape at two sizes, and the
//! fitted exponent between them: `cargo run --release -p kiln-graph --example
//! shape_scaling`. Writers × readers grows in edges as the square of its passes, so it is
//! measured at 2,000 and 6,000 passes (1 and 9 million edges), the others at 20,000 and
//! 100,000.

use kiln_graph::shapes::{Shape, shape_graph};
use kiln_graph::{CompileOptions, Diagnostics, LimitsProfile, Sources, compile};
use std::time::Instant;

fn best_of(runs: usize, mut f: impl FnMut()) -> f64 {
    (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64()
        })
        .fold(f64::INFINITY, f64::min)
}

fn main() {
    for shape in Shape::ALL {
        let sizes = if shape == Shape::WritersReaders {
            [2_000, 6_000]
        } else {
            [20_000, 100_000]
        };
        let mut compile_s = [0.0; 2];
        let mut validate_s = [0.0; 2];
        let mut edges = [0; 2];
        for (k, n) in sizes.into_iter().enumerate() {
            let text = shape_graph(shape, n);
            let mut sources = Sources::new();
            let mut diags = Diagnostics::default();
            let desc = kiln_graph::parse_graph_text("s.graph.ron", &text, &mut sources, &mut diags)
                .expect("parses");
            let options = CompileOptions::default();
            let runs = 3;
            compile_s[k] = best_of(runs, || {
                let plan = compile(&desc, &options, &mut Diagnostics::default()).expect("compiles");
                edges[k] = plan.stats.dependency_edges;
            });
            validate_s[k] = best_of(runs, || {
                kiln_graph::validate_for_all_scenes(
                    &desc,
                    LimitsProfile::Default,
                    &mut Diagnostics::default(),
                )
            });
        }
        // The exponent in the number of passes, and in passes plus edges where edges dominate.
        let growth = |t: [f64; 2], x: [f64; 2]| (t[1] / t[0]).ln() / (x[1] / x[0]).ln();
        let passes = [sizes[0] as f64, sizes[1] as f64];
        let work = [passes[0] + edges[0] as f64, passes[1] + edges[1] as f64];
        println!(
            "{:>16}: {:>7} passes {:>8.1} ms, {:>7} passes {:>8.1} ms compile (exponent {:.2} in passes, {:.2} in passes + edges); validate {:.2}x and {:.2}x one compile",
            shape.name(),
            sizes[0],
            compile_s[0] * 1e3,
            sizes[1],
            compile_s[1] * 1e3,
            growth(compile_s, passes),
            growth(compile_s, work),
            validate_s[0] / compile_s[0],
            validate_s[1] / compile_s[1],
        );
    }
}
