//! Print a graph for profiling the compiler on large inputs: a random valid graph,
//! `cargo run --example synth_graph -- PASSES [SEED [CONDITIONAL% [MIX]]]` where MIX is
//! one of `kiln_graph::synthetic::Mix::NAMES` (`all`: SameAs chains, mip chains, MSAA,
//! History and long-lived reads together), or one of the `kiln_graph::shapes`,
//! `cargo run --example synth_graph -- SHAPE PASSES` (e.g. `chain 100000`).

use kiln_graph::shapes::{Shape, shape_graph};
use kiln_graph::synthetic::Mix;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if let Some(shape) = Shape::ALL
        .into_iter()
        .find(|s| args.first().is_some_and(|a| a == s.name()))
    {
        let passes = args.get(1).and_then(|a| a.parse().ok()).unwrap_or(10_000);
        print!("{}", shape_graph(shape, passes));
        return;
    }
    let arg = |i: usize, default: u64| args.get(i).and_then(|a| a.parse().ok()).unwrap_or(default);
    let mix = args.get(3).map_or(Mix::NONE, |m| {
        Mix::only(m).unwrap_or_else(|| panic!("MIX is one of {:?}", Mix::NAMES))
    });
    let g = kiln_graph::synthetic::synth_graph(&kiln_graph::synthetic::SynthOptions {
        passes: arg(0, 100) as usize,
        seed: arg(1, 42),
        defect: kiln_graph::synthetic::Defect::None,
        conditional_percent: arg(2, 0),
        mix,
    });
    print!("{}", g.text());
}
