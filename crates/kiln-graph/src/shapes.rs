//! Graph shapes that each push one stage of the compiler to scale, as RON text, for the
//! benchmarks and the scaling figures in the README. Where `synthetic` makes graphs that
//! look like frames, these are the extremes: a long chain, a wide fan, millions of edges,
//! thousands of dropped optional reads, thousands of resources alive at once, and a
//! `SameAs` chain as long as the file.

use std::fmt::Write;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Shape {
    /// Each pass reads the texture the pass before wrote.
    Chain,
    /// One pass writes a texture that every other pass reads.
    Fan,
    /// Half the passes update one texture (each `after` the last), half read it: a
    /// quarter of the passes squared in dependency edges.
    WritersReaders,
    /// Half the passes are culled producers, half read their results as `Optional`: every
    /// read is dropped.
    OptionalFanIn,
    /// Half the passes each write a buffer, then half read them: every buffer is alive at
    /// once.
    LiveBuffers,
    /// One texture per pass, each `SameAs` the one declared after it.
    SameAsChain,
}

impl Shape {
    pub const ALL: [Shape; 6] = [
        Shape::Chain,
        Shape::Fan,
        Shape::WritersReaders,
        Shape::OptionalFanIn,
        Shape::LiveBuffers,
        Shape::SameAsChain,
    ];

    pub fn name(self) -> &'static str {
        match self {
            Shape::Chain => "chain",
            Shape::Fan => "fan",
            Shape::WritersReaders => "writers_readers",
            Shape::OptionalFanIn => "optional_fan_in",
            Shape::LiveBuffers => "live_buffers",
            Shape::SameAsChain => "same_as_chain",
        }
    }
}

/// A valid graph of about `passes` passes (at least 2) of the given shape.
pub fn shape_graph(shape: Shape, passes: usize) -> String {
    let n = passes.max(2);
    let half = (n / 2).max(1);
    let mut resources = String::from(r#""ldr": Texture(format: Rgba8Unorm, size: Output),"#);
    let mut body = String::new();
    let compute = |body: &mut String, name: &str, extra: &str| {
        writeln!(
            body,
            r#"Pass(name: "{name}", kind: "compute", shader: "c.wgsl", {extra}),"#
        )
        .ok();
    };
    let mut present_reads = String::new();
    match shape {
        Shape::Chain => {
            for i in 0..n - 1 {
                write!(
                    resources,
                    r#""t{i}": Texture(format: R32Float, size: Fixed(64, 64)),"#
                )
                .ok();
                let reads = if i == 0 {
                    String::new()
                } else {
                    format!(r#"reads: {{"t{}": Sampled(UnfilterableFloat)}}, "#, i - 1)
                };
                compute(
                    &mut body,
                    &format!("p{i}"),
                    &format!(r#"{reads}writes: {{"t{i}": StorageWrite}}"#),
                );
            }
            present_reads = format!(r#""t{}": Sampled(UnfilterableFloat)"#, n - 2);
        }
        Shape::Fan => {
            resources.push_str(r#""src": Texture(format: R32Float, size: Fixed(64, 64)),"#);
            compute(&mut body, "source", r#"writes: {"src": StorageWrite}"#);
            for i in 0..n - 2 {
                compute(
                    &mut body,
                    &format!("r{i}"),
                    r#"side_effect: true, reads: {"src": Sampled(UnfilterableFloat)}"#,
                );
            }
        }
        Shape::WritersReaders => {
            resources.push_str(r#""acc": Texture(format: R32Float, size: Fixed(64, 64)),"#);
            compute(&mut body, "w0", r#"writes: {"acc": StorageWrite}"#);
            for i in 1..half {
                compute(
                    &mut body,
                    &format!("w{i}"),
                    &format!(
                        r#"after: ["w{}"], writes: {{"acc": StorageReadWrite}}"#,
                        i - 1
                    ),
                );
            }
            for i in 0..n.saturating_sub(half + 1) {
                compute(
                    &mut body,
                    &format!("r{i}"),
                    r#"side_effect: true, reads: {"acc": StorageRead}"#,
                );
            }
        }
        Shape::OptionalFanIn => {
            for i in 0..half {
                write!(resources, r#""b{i}": Buffer(size: Bytes(256)),"#).ok();
                compute(
                    &mut body,
                    &format!("p{i}"),
                    &format!(r#"when: Not(Has(Fog)), writes: {{"b{i}": StorageWrite}}"#),
                );
            }
            for i in 0..n.saturating_sub(half + 1) {
                compute(
                    &mut body,
                    &format!("q{i}"),
                    &format!(
                        r#"side_effect: true, reads: {{"b{}": Optional(StorageRead)}}"#,
                        i % half
                    ),
                );
            }
        }
        Shape::LiveBuffers => {
            for i in 0..half {
                write!(
                    resources,
                    r#""b{i}": Buffer(size: Bytes({})),"#,
                    256 * (1 + i % 7)
                )
                .ok();
                compute(
                    &mut body,
                    &format!("w{i}"),
                    &format!(r#"writes: {{"b{i}": StorageWrite}}"#),
                );
            }
            for i in 0..n.saturating_sub(half + 1) {
                compute(
                    &mut body,
                    &format!("r{i}"),
                    &format!(
                        r#"side_effect: true, reads: {{"b{}": StorageRead}}"#,
                        i % half
                    ),
                );
            }
        }
        Shape::SameAsChain => {
            // Declared last to first, so that sizing the first resource walks the chain.
            for i in (1..n).rev() {
                write!(
                    resources,
                    r#""s{i}": Texture(format: Rgba8Unorm, size: SameAs("s{}")),"#,
                    i - 1
                )
                .ok();
            }
            resources.push_str(r#""s0": Texture(format: Rgba8Unorm, size: Output),"#);
            write!(body, r#"Pass(name: "fill", kind: "fullscreen", shader: "f.wgsl", writes: {{"s{}": Color(DontCare)}}),"#, n - 1).ok();
            present_reads = format!(r#""s{}": Sampled"#, n - 1);
        }
    }
    writeln!(
        body,
        r#"Pass(name: "present", kind: "fullscreen", shader: "p.wgsl", reads: {{{present_reads}}}, writes: {{"ldr": Color(DontCare)}}),"#
    )
    .ok();
    format!(
        "Graph(name: \"{}\", output: \"ldr\", resources: {{{resources}}},\npasses: [\n{body}])\n",
        shape.name()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shape_compiles() {
        for shape in Shape::ALL {
            let (plan, diags, _) = crate::compile_text(
                "s.graph.ron",
                &shape_graph(shape, 200),
                &crate::CompileOptions::default(),
            );
            assert!(!diags.has_errors(), "{shape:?}: {:?}", diags.items.first());
            assert!(plan.unwrap().passes.len() >= 2, "{shape:?}");
        }
    }
}
