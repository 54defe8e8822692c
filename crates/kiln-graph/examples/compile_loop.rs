//! Compile one graph file many times, for profiling: `compile_loop FILE [TIMES]`.

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("a graph file");
    let times: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1000);
    let text = std::fs::read_to_string(&path).expect("readable");
    let mut sources = kiln_graph::Sources::new();
    let mut diags = kiln_graph::Diagnostics::default();
    let desc =
        kiln_graph::parse_graph_text(&path, &text, &mut sources, &mut diags).expect("parses");
    let options = kiln_graph::CompileOptions::default();
    let mut per_stage: Vec<(&'static str, f64)> = Vec::new();
    let start = std::time::Instant::now();
    for _ in 0..times {
        let mut stages = kiln_graph::compile::StageTimes::default();
        let plan = kiln_graph::compile::compile_timed(
            &desc,
            &options,
            &mut kiln_graph::Diagnostics::default(),
            &mut stages,
        );
        let drop_start = std::time::Instant::now();
        drop(std::hint::black_box(plan));
        stages.0.push(("drop plan", drop_start.elapsed()));
        for (i, (name, t)) in stages.0.iter().enumerate() {
            if per_stage.len() <= i {
                per_stage.push((name, 0.0));
            }
            per_stage[i].1 += t.as_secs_f64() * 1e6 / times as f64;
        }
    }
    println!(
        "{:.1} µs per compile",
        start.elapsed().as_secs_f64() * 1e6 / times as f64
    );
    for (name, us) in per_stage {
        println!("  {name:>14} {us:>9.1} µs");
    }
}
