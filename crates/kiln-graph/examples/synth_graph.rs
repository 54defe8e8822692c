//! Print a random valid graph: `cargo run --example synth_graph -- PASSES [SEED [CONDITIONAL%]]`.
//! Used to profile the compiler on large inputs.

fn main() {
    let mut args = std::env::args().skip(1);
    let passes = args.next().and_then(|a| a.parse().ok()).unwrap_or(100);
    let seed = args.next().and_then(|a| a.parse().ok()).unwrap_or(42);
    let conditional_percent = args.next().and_then(|a| a.parse().ok()).unwrap_or(0);
    let g = kiln_graph::synthetic::synth_graph(&kiln_graph::synthetic::SynthOptions {
        passes,
        seed,
        defect: kiln_graph::synthetic::Defect::None,
        conditional_percent,
    });
    print!("{}", g.text());
}
