//! Bad input never panics: every truncation and thousands of byte-level mutations of the
//! shipped graphs go through parse and compile. And the span-keeping reader agrees with the
//! `ron` crate on what is well-formed RON.

use kiln_graph::synthetic::Rng;
use kiln_graph::{CompileOptions, compile_text};
use std::path::Path;

fn shipped(name: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../graphs")
            .join(name),
    )
    .unwrap()
}

fn compile_never_panics(text: &str) {
    let result = std::panic::catch_unwind(|| {
        let (plan, diags, sources) = compile_text("m.graph.ron", text, &CompileOptions::default());
        // Rendering is part of handling bad input too.
        let rendered = kiln_graph::report::render_diagnostics(
            &diags.items,
            &sources,
            kiln_graph::report::DiagnosticFormat::Human,
        );
        assert_eq!(plan.is_some(), !diags.has_errors());
        assert!(diags.items.is_empty() || !rendered.is_empty());
    });
    assert!(result.is_ok(), "panicked on input:\n{text}");
}

#[test]
fn every_truncation_is_an_error_not_a_panic() {
    let text = shipped("forward_plus.graph.ron");
    let mut cut = 0;
    while cut < text.len() {
        if text.is_char_boundary(cut) {
            let (plan, diags, _) =
                compile_text("t.graph.ron", &text[..cut], &CompileOptions::default());
            assert!(
                plan.is_none() && diags.has_errors(),
                "a truncation at {cut} compiled"
            );
        }
        cut += 7;
    }
}

#[test]
fn mutated_graphs_never_panic() {
    let sources = [
        shipped("forward_plus.graph.ron"),
        shipped("minimal.graph.ron"),
    ];
    let alphabet: &[u8] = b"()[]{}:,\"'0123456789.-+eE_abcxyzXYZ/*#! \n";
    let mut rng = Rng::new(7);
    for round in 0..3000 {
        let mut bytes = sources[round % 2].clone().into_bytes();
        for _ in 0..1 + rng.below(4) {
            let at = rng.below(bytes.len());
            match rng.below(4) {
                0 => bytes[at] = alphabet[rng.below(alphabet.len())],
                1 => {
                    bytes.remove(at);
                }
                2 => bytes.insert(at, alphabet[rng.below(alphabet.len())]),
                _ => {
                    // Duplicate a slice: repeated passes, fields and resources.
                    let end = (at + rng.below(200)).min(bytes.len());
                    let piece = bytes[at..end].to_vec();
                    bytes.splice(at..at, piece);
                }
            }
        }
        compile_never_panics(&String::from_utf8_lossy(&bytes));
    }
}

#[test]
fn numbers_at_the_edges_never_panic() {
    let base = shipped("forward_plus.graph.ron");
    for n in [
        "0",
        "-1",
        "4294967295",
        "4294967296",
        "9223372036854775807",
        "-9223372036854775808",
        "1e308",
        "1e309",
        "-0.0",
        "0x7fffffff",
        "0b1",
        "1_000",
    ] {
        compile_never_panics(&base.replace("Fixed(2048, 2048)", &format!("Fixed({n}, {n})")));
        compile_never_panics(&base.replace("Scaled(0.5)", &format!("Scaled({n})")));
        compile_never_panics(&base.replace("layers: 4", &format!("layers: {n}")));
        compile_never_panics(&base.replace("\"cascades\": 4", &format!("\"cascades\": {n}")));
        compile_never_panics(&base.replace("mips: 4", &format!("mips: {n}")));
        compile_never_panics(&base.replace("bytes_per_tile: 512", &format!("bytes_per_tile: {n}")));
        compile_never_panics(&base.replace("slices: 64", &format!("slices: {n}")));
    }
}

#[test]
fn agrees_with_the_ron_crate_on_well_formed_input() {
    let accepted = [
        shipped("forward_plus.graph.ron"),
        shipped("deferred.graph.ron"),
        "/* a /* nested */ comment */ (a: 1, b: [1, 2,], c: {\"k\": \"v\\n\\u{41}\"},)".to_string(),
        "Foo(r#\"raw \"quoted\" string\"#, -1.5e3, true)".to_string(),
        "#![enable(implicit_some)]\n(x: 0x1f, y: 0b101, z: 1_000)".to_string(),
    ];
    for text in &accepted {
        assert!(
            ron::from_str::<ron::Value>(text).is_ok(),
            "ron rejects {text}"
        );
        assert!(
            kiln_graph::syntax::parse(text, kiln_graph::source::FileId(0)).is_ok(),
            "kiln rejects {text}"
        );
    }
    let rejected = [
        "(a: 1",
        "[1, 2",
        "{\"k\" 1}",
        "(a: 1 b: 2)",
        "\"open",
        "/* open",
        "(a: 1))",
        "[1,,2]",
    ];
    for text in rejected {
        assert!(
            ron::from_str::<ron::Value>(text).is_err(),
            "ron accepts {text}"
        );
        assert!(
            kiln_graph::syntax::parse(text, kiln_graph::source::FileId(0)).is_err(),
            "kiln accepts {text}"
        );
    }
}

/// A chain of `SameAs` sizes as long as the file: sized without recursion, so it cannot
/// overflow the stack (a 100,000-link chain aborted the process), and a cycle in it is
/// still an error at the link that closes it.
#[test]
fn a_long_same_as_chain_neither_overflows_nor_hides_a_cycle() {
    let chain = |links: usize, cyclic: bool| {
        let mut resources: Vec<String> = (1..links)
            .map(|i| {
                format!(
                    "\"r{i}\": Texture(format: Rgba8Unorm, size: SameAs(\"r{}\")),",
                    i - 1
                )
            })
            .collect();
        resources.reverse();
        let first = if cyclic {
            format!("SameAs(\"r{}\")", links - 1)
        } else {
            "Output".to_string()
        };
        format!(
            "Graph(name: \"c\", output: \"ldr\", resources: {{\"ldr\": Texture(format: Rgba8Unorm), {} \"r0\": Texture(format: Rgba8Unorm, size: {first})}}, passes: [Pass(name: \"p\", kind: \"fullscreen\", shader: \"p.wgsl\", writes: {{\"ldr\": Color(DontCare)}})])",
            resources.concat()
        )
    };
    // Test threads have small stacks: 2 MiB.
    let (_, diags, _) = compile_text(
        "c.graph.ron",
        &chain(50_000, false),
        &CompileOptions::default(),
    );
    assert!(!diags.has_errors(), "{:?}", diags.items.first());
    let (_, diags, _) = compile_text(
        "c.graph.ron",
        &chain(50_000, true),
        &CompileOptions::default(),
    );
    let cycles: Vec<_> = diags
        .items
        .iter()
        .filter(|d| d.code == "size-cycle")
        .collect();
    assert_eq!(
        cycles.len(),
        1,
        "{:?}",
        diags.items.iter().map(|d| d.code).collect::<Vec<_>>()
    );
}
