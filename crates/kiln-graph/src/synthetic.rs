//! Random valid graphs, as RON text, for property tests, aliasing-quality checks and
//! compile-time benchmarks. Deterministic for a seed. [`Mix`] adds the declarations that
//! make a frame harder to compile than a plain pipeline: `SameAs` chains, mip chains,
//! multisampled targets with their resolves, `History` resources and reads from far back
//! that keep many resources alive at once.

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
    pub mix: Mix,
}

/// How often each harder declaration appears, in percent. All zero gives the plain
/// pipelines the generator has always made, seed for seed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Mix {
    /// Passes whose outputs are sized `SameAs` a recent texture (half or full size), which
    /// may itself be `SameAs` another: chains as long as the frame.
    pub same_as: u64,
    /// Compute outputs with a full mip chain (`mips: Full`).
    pub mips: u64,
    /// Fullscreen passes that draw into a 4× multisampled target and resolve it into the
    /// texture later passes read.
    pub msaa: u64,
    /// Outputs kept across frames (`origin: History`), read by an earlier pass, which sees
    /// the previous frame's contents.
    pub history: u64,
    /// Reads of any earlier resource, not only a recent one: lifetimes that span the frame,
    /// so that thousands of resources are alive at once.
    pub live: u64,
}

impl Mix {
    pub const NONE: Mix = Mix {
        same_as: 0,
        mips: 0,
        msaa: 0,
        history: 0,
        live: 0,
    };
    /// Every harder declaration, often enough that each stage meets thousands of them in a
    /// 10,000-pass graph.
    pub const ALL: Mix = Mix {
        same_as: 40,
        mips: 15,
        msaa: 15,
        history: 5,
        live: 10,
    };

    /// One kind of declaration alone, at the rate [`Mix::ALL`] uses.
    pub fn only(name: &str) -> Option<Mix> {
        let all = Mix::ALL;
        let none = Mix::NONE;
        Some(match name {
            "same_as" => Mix {
                same_as: all.same_as,
                ..none
            },
            "mips" => Mix {
                mips: all.mips,
                ..none
            },
            "msaa" => Mix {
                msaa: all.msaa,
                ..none
            },
            "history" => Mix {
                history: all.history,
                ..none
            },
            "live" => Mix {
                live: all.live,
                ..none
            },
            "all" => all,
            "none" => none,
            _ => return None,
        })
    }

    pub const NAMES: [&str; 6] = ["same_as", "mips", "msaa", "history", "live", "all"];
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
/// Formats that can be 4× multisampled and resolved on every adapter.
const MSAA_FORMATS: &[&str] = &[
    "Rgba16Float",
    "Rgba8Unorm",
    "R8Unorm",
    "Rg16Float",
    "R16Float",
];
const FEATURES: &[&str] = &["LocalLights", "SunShadows", "Clouds", "Fog", "Transparency"];

struct Res {
    name: String,
    decl: String,
    is_buffer: bool,
    sampled_as: &'static str,
    /// Whether later passes may read it. Not a multisampled target (only its resolve is
    /// read), nor a `History` texture: only passes before its writer read that (they see
    /// the previous frame); a later reader would have to run before the writer it depends
    /// on.
    readable: bool,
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
    let mix = o.mix;
    // Every texture so far, for `SameAs` to name.
    let mut textures: Vec<usize> = Vec::new();
    for p in 0..n - 1 {
        let compute = rng.chance(40);
        let mut rd: Vec<usize> = Vec::new();
        if !resources.is_empty() {
            for _ in 0..1 + rng.below(2) {
                // Frames are pipelines: mostly the last few results, sometimes one from a
                // few dozen passes back, and now and then one of the first few resources,
                // which play the part of frame-wide inputs such as depth or the G-buffer.
                let mut r = match rng.below(100) {
                    0..85 => resources.len() - 1 - rng.below(6.min(resources.len())),
                    85..98 => resources.len() - 1 - rng.below(64.min(resources.len())),
                    _ => rng.below(8.min(resources.len())),
                };
                if mix.live > 0 && rng.chance(mix.live) {
                    r = rng.below(resources.len());
                }
                if resources[r].readable && !rd.contains(&r) {
                    rd.push(r);
                }
            }
        }
        let msaa = !compute && mix.msaa > 0 && rng.chance(mix.msaa);
        let outputs = if compute {
            1 + rng.below(2)
        } else {
            1 + usize::from(rng.chance(30))
        };
        let mut size = SIZES[rng.below(SIZES.len())].to_string();
        if mix.same_as > 0 && !textures.is_empty() && rng.chance(mix.same_as) {
            let t = textures[textures.len() - 1 - rng.below(8.min(textures.len()))];
            let scale = if rng.chance(50) { ", 0.5" } else { "" };
            size = format!("SameAs(\"{}\"{scale})", resources[t].name);
        }
        // (resource, the access that writes it)
        let mut wr: Vec<(usize, &'static str)> = Vec::new();
        if msaa {
            // One multisampled target, resolved into the texture later passes read.
            let fmt = MSAA_FORMATS[rng.below(MSAA_FORMATS.len())];
            for (k, (extra, access, readable)) in [
                (", samples: 4", "Color(Clear((0.0, 0.0, 0.0, 1.0)))", false),
                ("", "Resolve", true),
            ]
            .into_iter()
            .enumerate()
            {
                textures.push(resources.len());
                wr.push((resources.len(), access));
                resources.push(Res {
                    name: format!("r{p}_{k}"),
                    decl: format!("Texture(format: {fmt}, size: {size}{extra})"),
                    is_buffer: false,
                    sampled_as: "Sampled",
                    readable,
                });
            }
        }
        for k in 0..if msaa { 0 } else { outputs } {
            let name = format!("r{p}_{k}");
            let mut readable = true;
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
                let mut decl = format!("Texture(format: {fmt}, size: {size}");
                if compute && mix.mips > 0 && rng.chance(mix.mips) {
                    decl.push_str(", mips: Full");
                }
                if mix.history > 0 && p > 0 && rng.chance(mix.history) {
                    // Read by one of the few passes before its writer.
                    decl.push_str(", origin: History");
                    readable = false;
                    let reader = p - 1 - rng.below(8.min(p));
                    passes[reader] = passes[reader].replacen(
                        "reads: {",
                        &format!("reads: {{\"{name}\": {sampled}, "),
                        1,
                    );
                    reads.push((reader, resources.len()));
                }
                decl.push(')');
                textures.push(resources.len());
                (decl, false, sampled)
            };
            let access = if compute || is_buffer {
                "StorageWrite"
            } else {
                "Color(DontCare)"
            };
            wr.push((resources.len(), access));
            resources.push(Res {
                name,
                decl,
                is_buffer,
                sampled_as,
                readable,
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
        for &(w, access) in &wr {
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
    for r in resources[tail..].iter().filter(|r| r.readable) {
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
            if let Some(&(reader, r)) = reads
                .iter()
                .find(|(_, r)| !resources[*r].is_buffer && resources[*r].readable)
            {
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
                readable: true,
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

#[cfg(test)]
mod tests {
    use super::*;

    fn compiled(passes: usize, seed: u64, mix: Mix) -> (String, crate::Plan) {
        let text = synth_graph(&SynthOptions {
            passes,
            seed,
            defect: Defect::None,
            conditional_percent: 20,
            mix,
        })
        .text();
        let (plan, diags, _) =
            crate::compile_text("s.graph.ron", &text, &crate::CompileOptions::default());
        assert!(
            !diags.has_errors(),
            "{mix:?} seed {seed}: {:?}",
            diags.items.iter().find(|d| d.is_error())
        );
        (text, plan.expect("compiles"))
    }

    #[test]
    fn every_mix_makes_valid_graphs_with_what_it_names() {
        for name in Mix::NAMES {
            let mix = Mix::only(name).expect("a known name");
            for seed in 0..20 {
                let (text, plan) = compiled(300, seed, mix);
                let has = |s: &str| text.contains(s);
                assert_eq!(has("SameAs("), mix.same_as > 0, "{name}");
                assert_eq!(has("mips: Full"), mix.mips > 0, "{name}");
                assert_eq!(has("samples: 4") && has("Resolve"), mix.msaa > 0, "{name}");
                assert_eq!(has("origin: History"), mix.history > 0, "{name}");
                assert!(plan.passes.len() > 1);
            }
        }
    }

    #[test]
    fn no_mix_leaves_the_plain_graphs_unchanged() {
        // Mix::NONE draws nothing extra from the generator, so the seeds that the tests and
        // benchmarks use give the graphs they gave before mixes existed (the hash was taken
        // from that generator, which had no `Mix`: 15567720485243240743 before `finish`
        // gained its final mix).
        let text = synth_graph(&SynthOptions {
            passes: 3000,
            seed: 7,
            defect: Defect::None,
            conditional_percent: 20,
            mix: Mix::NONE,
        })
        .text();
        let mut h = crate::hash::FxHasher::default();
        std::hash::Hasher::write(&mut h, text.as_bytes());
        assert_eq!(std::hash::Hasher::finish(&h), 15_091_531_788_339_290_558);
    }

    #[test]
    fn long_lived_reads_keep_more_resources_alive() {
        let peak = |mix| {
            let (_, plan) = compiled(2000, 3, mix);
            plan.memory.lower_bound_bytes
        };
        assert!(peak(Mix::only("live").unwrap()) > 2 * peak(Mix::NONE));
    }
}
