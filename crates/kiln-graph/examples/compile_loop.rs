//! Compile one graph file many times, for profiling: `compile_loop FILE [TIMES]`.

fn main() {
    let mut args = std::env::args().skip(1);
    let path = args.next().expect("a graph file");
    let times: usize = args.next().and_then(|a| a.parse().ok()).unwrap_or(1000);
    let text = std::fs::read_to_string(&path).expect("readable");
    let mut sources = kiln_graph::Sources::new();
    let mut diags = kiln_graph::Diagnostics::default();
    let desc = kiln_graph::parse_graph_text(&path, &text, &mut sources, &mut diags).expect("parses");
    let options = kiln_graph::CompileOptions::default();
    let start = std::time::Instant::now();
    for _ in 0..times {
        std::hint::black_box(kiln_graph::compile(&desc, &options, &mut kiln_graph::Diagnostics::default()));
    }
    println!("{:.1} µs per compile", start.elapsed().as_secs_f64() * 1e6 / times as f64);
}
