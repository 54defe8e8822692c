//! Random valid graphs, as RON text, for property tests, aliasing-quality checks and
//! compile-time benchmarks. Deterministic for a seed.

use std::fmt::Write;

/// A small, fast, seedable generator (SplitMix64); quality is ample for test graphs.
pub struct Rng(u64);

impl Rng {
    pub fn new(seed: u64) -> Self {
        Rng(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in `0..n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }

    pub fn chance(&mut self, percent: u64) -> bool {
        self.next_u64() % 100 < percent
    }
}

/// A deliberate defect, to check that invalid graphs stay invalid.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Defect {
    None,
    /// A producer also reads what its consumer writes.
    Cycle,
    /// A second pass overwrites a resource with no order against the first writer.
    UnorderedWriters,
    /// A pass reads a resource nothing writes.
    ReadNeverWritten,
}

#[derive(Clone, Copy, Debug)]
pub struct SynthOptions {
    pub passes: usize,
    pub seed: u64,
    pub defect: Defect,
    /// Percentage of passes with a `when:` condition.
    pub conditional_percent: u64,
}

const COLOR_FORMATS: &[&str] = &[
    "Rgba16Float",
    "Rgba8Unorm",
    "R8Unorm",
    "Rg16Float",
    "R32Float",
    "Rgba32Float",
    "R16Float",
];
const STORAGE_FORMATS: &[&str] = &[
    "Rgba16Float",
    "R32Float",
    "Rgba8Unorm",
    "Rgba32Float",
    "R32Uint",
];
const SIZES: &[&str] = &[
    "Output",
    "Scaled(0.5)",
    "Scaled(0.25)",
    "Fixed(256, 256)",
    "Fixed(1024, 1024)",
    "Scaled(0.125)",
];
const FEATURES: &[&str] = &["LocalLights", "SunShadows", "Clouds", "Fog", "Transparency"];

struct Res {
    name: String,
    decl: String,
    is_buffer: bool,
    sampled_as: &'static str,
}

/// A generated graph: its text, and the pass declarations separately so tests can shuffle
/// them.
pub struct SynthGraph {
    pub header: String,
    pub passes: Vec<String>,
}

impl SynthGraph {
    pub fn text(&self) -> String {
        self.text_with_order(&(0..self.passes.len()).collect::<Vec<_>>())
    }

    pub fn text_with_order(&self, order: &[usize]) -> String {
        let mut s = self.header.clone();
        s.push_str("    passes: [\n");
        for &i in order {
            s.push_str(&self.passes[i]);
        }
        s.push_str("    ],\n)\n");
        s
    }
}

pub fn synth_graph(o: &SynthOptions) -> SynthGraph {
    let mut rng = Rng::new(o.seed);
    let mut resources: Vec<Res> = Vec::new();
    let mut passes: Vec<String> = Vec::new();
    // (pass index, resource index) of every write, to plant defects.
    let mut writes: Vec<(usize, usize)> = Vec::new();
    let mut reads: Vec<(usize, usize)> = Vec::new();
    let n = o.passes.max(2);
    for p in 0..n - 1 {
        let compute = rng.chance(40);
        let mut rd: Vec<usize> = Vec::new();
        if !resources.is_empty() {
            for _ in 0..1 + rng.below(2) {
                // Frames are pipelines: mostly the last few results, sometimes one from a
                // few dozen passes back, and now and then one of the first few resources,
                // which play the part of frame-wide inputs such as depth or the G-buffer.
                let r = match rng.below(100) {
                    0..85 => resources.len() - 1 - rng.below(6.min(resources.len())),
                    85..98 => resources.len() - 1 - rng.below(64.min(resources.len())),
                    _ => rng.below(8.min(resources.len())),
                };
                if !rd.contains(&r) {
                    rd.push(r);
                }
            }
        }
        let outputs = if compute {
            1 + rng.below(2)
        } else {
            1 + usize::from(rng.chance(30))
        };
        let size = SIZES[rng.below(SIZES.len())];
        let mut wr = Vec::new();
        for k in 0..outputs {
            let name = format!("r{p}_{k}");
            let (decl, is_buffer, sampled_as) = if compute && rng.chance(25) {
                (
                    format!("Buffer(size: Bytes({}))", 1024 * (1 + rng.below(4096))),
                    true,
                    "StorageRead",
                )
            } else {
                let fmt = if compute {
                    STORAGE_FORMATS[rng.below(STORAGE_FORMATS.len())]
                } else {
                    COLOR_FORMATS[rng.below(COLOR_FORMATS.len())]
                };
                let sampled = match fmt {
                    "R32Float" | "Rgba32Float" => "Sampled(UnfilterableFloat)",
                    "R32Uint" => "Sampled(Uint)",
                    _ => "Sampled",
                };
                (
                    format!("Texture(format: {fmt}, size: {size})"),
                    false,
                    sampled,
                )
            };
            wr.push(resources.len());
            resources.push(Res {
                name,
                decl,
                is_buffer,
                sampled_as,
            });
        }
        let mut s = String::new();
        let kind = if compute { "compute" } else { "fullscreen" };
        write!(s, "        Pass(name: \"p{p}\", kind: \"{kind}\", shader: \"synthetic.wgsl\", entry: \"main\", ").ok();
        if o.conditional_percent > 0 && rng.chance(o.conditional_percent) {
            write!(s, "when: Has({}), ", FEATURES[rng.below(FEATURES.len())]).ok();
        }
        if rng.chance(3) {
            s.push_str("side_effect: true, ");
        }
        s.push_str("reads: {");
        for &r in &rd {
            let optional = o.conditional_percent > 0 && rng.chance(20);
            let access = resources[r].sampled_as;
            if optional {
                write!(s, "\"{}\": Optional({access}), ", resources[r].name).ok()
            } else {
                write!(s, "\"{}\": {access}, ", resources[r].name).ok()
            };
            reads.push((p, r));
        }
        s.push_str("}, writes: {");
        for &w in &wr {
            let access = if compute || resources[w].is_buffer {
                "StorageWrite"
            } else {
                "Color(DontCare)"
            };
            write!(s, "\"{}\": {access}, ", resources[w].name).ok();
            writes.push((p, w));
        }
        s.push_str("}),\n");
        passes.push(s);
    }
    // The last pass reads the newest few results and writes the output.
    let mut s = String::from(
        "        Pass(name: \"present\", kind: \"fullscreen\", shader: \"synthetic.wgsl\", entry: \"main\", reads: {",
    );
    let tail = resources.len().saturating_sub(3);
    for r in &resources[tail..] {
        // With conditional passes the output's inputs may all be culled; optional reads keep
        // the output written.
        if o.conditional_percent > 0 {
            write!(s, "\"{}\": Optional({}), ", r.name, r.sampled_as).ok();
        } else {
            write!(s, "\"{}\": {}, ", r.name, r.sampled_as).ok();
        }
    }
    s.push_str("}, writes: {\"out\": Color(DontCare)}),\n");
    passes.push(s);

    match o.defect {
        Defect::None => {}
        Defect::Cycle => {
            // p reads r (written by q): make q also read something p writes.
            if let Some(&(reader, r)) = reads.iter().find(|(_, r)| !resources[*r].is_buffer) {
                let writer = writes
                    .iter()
                    .find(|(_, w)| *w == r)
                    .map(|(p, _)| *p)
                    .expect("every resource has a writer");
                if let Some(&(_, pr)) = writes.iter().find(|(p, _)| *p == reader) {
                    let access = resources[pr].sampled_as;
                    passes[writer] = passes[writer].replacen(
                        "reads: {",
                        &format!("reads: {{\"{}\": {access}, ", resources[pr].name),
                        1,
                    );
                }
            }
        }
        Defect::UnorderedWriters => {
            let (_, r) = writes[rng.below(writes.len())];
            let access = if resources[r].is_buffer
                || resources[r].decl.contains("R32Uint")
                || passes_is_compute(&passes, &writes, r)
            {
                "StorageWrite"
            } else {
                "Color(DontCare)"
            };
            let kind = if access == "StorageWrite" {
                "compute"
            } else {
                "fullscreen"
            };
            passes.insert(
                passes.len() - 1,
                format!("        Pass(name: \"dup\", kind: \"{kind}\", shader: \"synthetic.wgsl\", entry: \"main\", side_effect: true, writes: {{\"{}\": {access}}}),\n", resources[r].name),
            );
        }
        Defect::ReadNeverWritten => {
            resources.push(Res {
                name: "orphan".into(),
                decl: "Texture(format: Rgba8Unorm, size: Output)".into(),
                is_buffer: false,
                sampled_as: "Sampled",
            });
            let last = passes.len() - 1;
            passes[last] = passes[last].replacen("reads: {", "reads: {\"orphan\": Sampled, ", 1);
        }
    }

    let mut header =
        String::from("Graph(\n    name: \"synthetic\",\n    output: \"out\",\n    resources: {\n");
    for r in &resources {
        writeln!(header, "        \"{}\": {},", r.name, r.decl).ok();
    }
    header.push_str("        \"out\": Texture(format: Rgba8Unorm, size: Output),\n    },\n");
    SynthGraph { header, passes }
}

fn passes_is_compute(passes: &[String], writes: &[(usize, usize)], r: usize) -> bool {
    writes
        .iter()
        .find(|(_, w)| *w == r)
        .is_some_and(|(p, _)| passes[*p].contains("\"compute\""))
}
