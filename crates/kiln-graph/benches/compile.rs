//! Compile-time and aliasing-quality benchmarks.
//!
//! `cargo bench -p kiln-graph --bench compile` runs criterion over the shipped graphs and
//! synthetic graphs of 10 to 10,000 passes, then prints a report: median µs per graph, the
//! fitted scaling exponent, the cost relative to parsing alone (the in-process baseline),
//! and the aliasing figures. `-- --quick` shortens the criterion part. Groups: `shipped`,
//! `synthetic` (10 to 10,000 passes), `synthetic_mix` (each `synthetic::Mix` at 1,000 and
//! 10,000 passes) and `shapes` (each `kiln_graph::shapes` shape).

use criterion::{BenchmarkId, Criterion};
use kiln_graph::synthetic::{Defect, Mix, SynthOptions, synth_graph};
use kiln_graph::{CompileOptions, Diagnostics, GraphLoader, ScheduleStrategy, Sources, compile};
use std::collections::HashMap;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

const SIZES: [usize; 4] = [10, 100, 1000, 10_000];
const SHIPPED: [&str; 5] = [
    "minimal",
    "forward_plus",
    "forward_plus_no_ao",
    "forward_plus_cheap_clouds",
    "deferred",
];

/// Graph files held in memory, so reading them is not part of what is timed.
struct MemLoader(HashMap<PathBuf, Vec<u8>>);

impl GraphLoader for MemLoader {
    fn read(&mut self, path: &Path) -> std::io::Result<Vec<u8>> {
        self.0
            .get(path)
            .cloned()
            .ok_or_else(|| std::io::Error::from(std::io::ErrorKind::NotFound))
    }
}

fn shipped_loader() -> MemLoader {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../graphs");
    MemLoader(
        SHIPPED
            .iter()
            .map(|n| {
                let file = format!("{n}.graph.ron");
                (
                    PathBuf::from(&file),
                    std::fs::read(dir.join(&file)).expect("shipped graph"),
                )
            })
            .collect(),
    )
}

fn compile_shipped(
    loader: &mut MemLoader,
    name: &str,
    options: &CompileOptions,
) -> kiln_graph::Plan {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = kiln_graph::load_graph(
        Path::new(&format!("{name}.graph.ron")),
        loader,
        &mut sources,
        &mut diags,
    )
    .expect("loads");
    compile(&desc, options, &mut diags).expect("compiles")
}

fn synthetic_text(passes: usize) -> String {
    synth_graph(&SynthOptions {
        passes,
        seed: 42,
        defect: Defect::None,
        conditional_percent: 0,
        mix: Mix::NONE,
    })
    .text()
}

fn compile_text(text: &str) -> kiln_graph::Plan {
    kiln_graph::compile_text("s.graph.ron", text, &CompileOptions::default())
        .0
        .expect("compiles")
}

fn parse_desc(text: &str) -> kiln_graph::desc::GraphDesc {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    kiln_graph::parse_graph_text("s.graph.ron", text, &mut sources, &mut diags).expect("parses")
}

fn compile_desc(desc: &kiln_graph::desc::GraphDesc) -> kiln_graph::Plan {
    compile(
        desc,
        &CompileOptions::default(),
        &mut Diagnostics::default(),
    )
    .expect("compiles")
}

fn parse_only(text: &str) -> bool {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    kiln_graph::parse_graph_text("s.graph.ron", text, &mut sources, &mut diags).is_some()
}

fn criterion_benches(c: &mut Criterion) {
    let mut loader = shipped_loader();
    let options = CompileOptions::default();
    let mut group = c.benchmark_group("shipped");
    for name in SHIPPED {
        group.bench_function(name, |b| {
            b.iter(|| black_box(compile_shipped(&mut loader, name, &options)))
        });
    }
    group.finish();
    let mut group = c.benchmark_group("synthetic");
    group.sample_size(10);
    for n in SIZES {
        let text = synthetic_text(n);
        let desc = parse_desc(&text);
        group.bench_with_input(BenchmarkId::new("parse", n), &text, |b, t| {
            b.iter(|| black_box(parse_only(t)))
        });
        group.bench_with_input(BenchmarkId::new("compile", n), &desc, |b, d| {
            b.iter(|| black_box(compile_desc(d)))
        });
        group.bench_with_input(BenchmarkId::new("parse+compile", n), &text, |b, t| {
            b.iter(|| black_box(compile_text(t)))
        });
    }
    group.finish();
    // Synthetic frames with each harder declaration of `synthetic::Mix` (SameAs chains,
    // mip chains, MSAA with resolves, History, long-lived reads), and all of them together.
    let mut group = c.benchmark_group("synthetic_mix");
    group.sample_size(10);
    for name in Mix::NAMES {
        let mix = Mix::only(name).expect("a known mix");
        for n in [1_000, 10_000] {
            let desc = parse_desc(
                &synth_graph(&SynthOptions {
                    passes: n,
                    seed: 42,
                    defect: Defect::None,
                    conditional_percent: 0,
                    mix,
                })
                .text(),
            );
            group.bench_with_input(
                BenchmarkId::new(format!("{name}/compile"), n),
                &desc,
                |b, d| b.iter(|| black_box(compile_desc(d))),
            );
        }
    }
    group.finish();
    // The extreme shapes of `kiln_graph::shapes`, compile and validate. Writers x readers
    // has a quarter of its passes squared in edges, so it is measured at 2k and 6k passes.
    let mut group = c.benchmark_group("shapes");
    group.sample_size(10);
    for shape in kiln_graph::shapes::Shape::ALL {
        let sizes: &[usize] = if shape == kiln_graph::shapes::Shape::WritersReaders {
            &[2_000, 6_000]
        } else {
            &[20_000, 100_000]
        };
        for &n in sizes {
            let desc = parse_desc(&kiln_graph::shapes::shape_graph(shape, n));
            let id = format!("{}/compile", shape.name());
            group.bench_with_input(BenchmarkId::new(id, n), &desc, |b, d| {
                b.iter(|| black_box(compile_desc(d)))
            });
            let id = format!("{}/validate", shape.name());
            group.bench_with_input(BenchmarkId::new(id, n), &desc, |b, d| {
                b.iter(|| {
                    let mut diags = Diagnostics::default();
                    kiln_graph::validate_for_all_scenes(
                        d,
                        kiln_graph::LimitsProfile::Default,
                        &mut diags,
                    );
                    black_box(diags)
                })
            });
        }
    }
    group.finish();
}

/// Median wall time of `f` in microseconds over enough runs to fill about `budget_ms`.
fn median_us(budget_ms: f64, mut f: impl FnMut()) -> f64 {
    let start = Instant::now();
    f();
    let once = start.elapsed().as_secs_f64() * 1e6;
    let runs = ((budget_ms * 1000.0 / once.max(1.0)) as usize).clamp(5, 2000);
    let mut samples: Vec<f64> = (0..runs)
        .map(|_| {
            let t = Instant::now();
            f();
            t.elapsed().as_secs_f64() * 1e6
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn report() {
    println!("\n== compile time (medians) ==");
    let mut loader = shipped_loader();
    let options = CompileOptions::default();
    for name in SHIPPED {
        let us = median_us(300.0, || {
            black_box(compile_shipped(&mut loader, name, &options));
        });
        println!("  {name:<28} {us:>9.1} µs");
    }
    let mut points = Vec::new();
    let mut total_points = Vec::new();
    println!(
        "  synthetic graphs, about 3 resources per pass; compile = GraphDesc to Plan, parse = RON text to GraphDesc"
    );
    println!(
        "  {:<10} {:>12} {:>12} {:>16} {:>14} {:>16}",
        "passes", "compile µs", "parse µs", "parse+compile µs", "compile µs/pass", "compile/parse"
    );
    for n in SIZES {
        let text = synthetic_text(n);
        let desc = parse_desc(&text);
        let parse = median_us(400.0, || {
            black_box(parse_only(&text));
        });
        let only = median_us(1000.0, || {
            black_box(compile_desc(&desc));
        });
        let total = median_us(1000.0, || {
            black_box(compile_text(&text));
        });
        println!(
            "  {n:<10} {only:>12.1} {parse:>12.1} {total:>16.1} {:>14.2} {:>16.2}",
            only / n as f64,
            only / parse
        );
        points.push(((n as f64).ln(), only.ln()));
        total_points.push(((n as f64).ln(), total.ln()));
    }
    let slope = |pts: &[(f64, f64)]| {
        let k = pts.len() as f64;
        let (sx, sy) = pts.iter().fold((0.0, 0.0), |(a, b), (x, y)| (a + x, b + y));
        let (mx, my) = (sx / k, sy / k);
        let num: f64 = pts.iter().map(|(x, y)| (x - mx) * (y - my)).sum();
        let den: f64 = pts.iter().map(|(x, _)| (x - mx).powi(2)).sum();
        num / den
    };
    println!(
        "  fitted exponent of compile time, 10..10,000 passes: {:.3} (100..10,000: {:.3})",
        slope(&points),
        slope(&points[1..])
    );
    println!(
        "  fitted exponent of parse+compile time, 10..10,000 passes: {:.3} (100..10,000: {:.3})",
        slope(&total_points),
        slope(&total_points[1..])
    );

    println!("\n== aliasing quality ==");
    for name in SHIPPED {
        let m = compile_shipped(&mut loader, name, &options).memory;
        let min = compile_shipped(
            &mut loader,
            name,
            &CompileOptions {
                schedule: ScheduleStrategy::MinMemory,
                ..options.clone()
            },
        )
        .memory;
        println!(
            "  {name:<28} heap/lower {:.4}  heap saves {:>5.1}% vs naive  physical saves {:>5.1}%  min-memory schedule lower bound {:+.1}%",
            m.heap_bytes as f64 / m.lower_bound_bytes as f64,
            100.0 * (1.0 - m.heap_bytes as f64 / m.naive_bytes as f64),
            100.0 * (1.0 - m.physical_bytes as f64 / m.naive_bytes as f64),
            100.0 * (min.lower_bound_bytes as f64 / m.lower_bound_bytes as f64 - 1.0),
        );
    }
    let (mut ratio_sum, mut worst, mut min_sched_gain) = (0.0, 1.0f64, 0.0);
    let count = 1000;
    for seed in 0..count {
        let text = synth_graph(&SynthOptions {
            passes: 10 + (seed as usize * 7) % 190,
            seed,
            defect: Defect::None,
            conditional_percent: 0,
            mix: Mix::NONE,
        })
        .text();
        let m = compile_text(&text).memory;
        let r = m.heap_bytes as f64 / m.lower_bound_bytes as f64;
        ratio_sum += r;
        worst = worst.max(r);
        let opts = CompileOptions {
            schedule: ScheduleStrategy::MinMemory,
            ..CompileOptions::default()
        };
        let min = kiln_graph::compile_text("s.graph.ron", &text, &opts)
            .0
            .expect("compiles")
            .memory;
        min_sched_gain += 1.0 - min.lower_bound_bytes as f64 / m.lower_bound_bytes as f64;
    }
    println!(
        "  {count} random graphs (10-200 passes): mean heap/lower {:.4}, worst {worst:.4}; min-memory schedule lowers the lower bound by {:.1}% on average",
        ratio_sum / count as f64,
        100.0 * min_sched_gain / count as f64
    );
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    criterion_benches(&mut c);
    c.final_summary();
    report();
}
