//! What the JSON plan tells an outside checker, so that it need not re-implement the
//! compiler: declaration indices, dependency edges with their causes, cull reason codes,
//! the access behind each transition, and the alignments and texel sizes behind the bytes.

use kiln_graph::plan::{EdgeCause, Plan};
use kiln_graph::{CompileOptions, SceneFeatures, compile_text};

const GRAPH: &str = r#"Graph(name: "c", output: "ldr", resources: {
        "hdr": Texture(format: Rgba16Float), "taa": Texture(format: Rgba16Float, origin: History),
        "ldr": Texture(format: Rgba8UnormSrgb), "depth": Texture(format: Depth24Plus),
    }, passes: [
        Pass(name: "tonemap", kind: "fullscreen", shader: "t.wgsl", reads: {"hdr": Sampled, "taa": Sampled}, writes: {"ldr": Color(DontCare)}),
        Pass(name: "decals", kind: "fullscreen", shader: "d.wgsl", after: ["glass"], writes: {"hdr": Color(Load)}),
        Pass(name: "sky", kind: "fullscreen", shader: "s.wgsl", writes: {"hdr": Color(Load)}),
        Pass(name: "glass", kind: "fullscreen", shader: "g.wgsl", when: Has(Transparency), after: ["sky"], writes: {"hdr": Color(Load)}),
        Pass(name: "clear", kind: "fullscreen", shader: "c.wgsl", writes: {"hdr": Color(Clear((0.0, 0.0, 0.0, 1.0)))}),
        Pass(name: "keep", kind: "fullscreen", shader: "k.wgsl", reads: {"hdr": Sampled}, writes: {"taa": Color(DontCare)}),
        Pass(name: "unused", kind: "depth_prepass", writes: {"depth": Depth(Clear(0.0))}),
    ])"#;

fn plan(features: SceneFeatures) -> Plan {
    let options = CompileOptions {
        features,
        ..CompileOptions::default()
    };
    let (plan, diags, _) = compile_text("c.graph.ron", GRAPH, &options);
    assert!(!diags.has_errors(), "{:#?}", diags.items);
    plan.unwrap()
}

#[test]
fn passes_carry_their_declaration_index() {
    let p = plan(SceneFeatures::all());
    let declared = [
        "tonemap", "decals", "sky", "glass", "clear", "keep", "unused",
    ];
    let names: Vec<&str> = p.declared_passes.iter().map(|n| &**n).collect();
    assert_eq!(names, declared);
    for pass in &p.passes {
        assert_eq!(declared[pass.declared_index], &*pass.name);
    }
}

#[test]
fn edges_name_their_cause_and_include_culled_passes() {
    let p = plan(SceneFeatures::none());
    let pass = |i: u32| &*p.declared_passes[i as usize];
    let hdr = p
        .declared_resources
        .iter()
        .position(|r| &**r == "hdr")
        .map(|i| i as u32);
    let edge = |from: &str, to: &str| {
        p.edges
            .iter()
            .filter(|e| pass(e.from) == from && pass(e.to) == to)
            .collect::<Vec<_>>()
    };
    // `glass` is culled, yet its `after` edges are there: they still order sky and decals.
    assert!(p.culled.iter().any(|c| &*c.pass == "glass"));
    for (from, to) in [("sky", "glass"), ("glass", "decals")] {
        let e = edge(from, to);
        assert_eq!(e.len(), 1, "{from} -> {to}: {e:?}");
        assert_eq!(e[0].cause, EdgeCause::After);
        assert!(e[0].orders && !e[0].keeps_alive && e[0].resource.is_none());
    }
    let data = edge("clear", "sky");
    assert!(
        data.iter()
            .any(|e| e.cause == EdgeCause::Data && e.resource == hdr)
    );
    // History: the reader runs first, and keeps the writer alive through a second edge.
    let first = edge("tonemap", "keep");
    assert!(
        first
            .iter()
            .any(|e| e.cause == EdgeCause::History && e.orders && !e.keeps_alive)
    );
    let alive = edge("keep", "tonemap");
    assert!(
        alive
            .iter()
            .any(|e| e.cause == EdgeCause::History && !e.orders && e.keeps_alive)
    );
}

#[test]
fn cull_reasons_have_codes() {
    let p = plan(SceneFeatures::none());
    let code = |pass: &str| p.culled.iter().find(|c| &*c.pass == pass).map(|c| c.code);
    assert_eq!(code("glass"), Some("condition"));
    assert_eq!(code("unused"), Some("unused"));
    let json: serde_json::Value = serde_json::from_str(&p.to_json()).unwrap();
    assert!(
        json["culled"]
            .as_array()
            .unwrap()
            .iter()
            .all(|c| c["code"].is_string())
    );
}

#[test]
fn each_transition_names_the_access_that_needs_it() {
    let p = plan(SceneFeatures::all());
    let mut count = 0;
    for pass in &p.passes {
        for t in &pass.transitions {
            let own = pass
                .accesses
                .iter()
                .find(|a| a.resource == t.resource)
                .unwrap();
            assert_eq!(t.access, own.access, "{}: {t:?}", pass.name);
            count += 1;
        }
    }
    assert!(count > 3, "{count} transitions");
}

#[test]
fn the_plan_states_its_alignments_and_depth_texel_sizes() {
    let p = plan(SceneFeatures::all());
    assert_eq!(
        (p.layout.heap_alignment, p.layout.arena_alignment),
        (65536, 256)
    );
    let bytes = |f: &str| p.layout.depth_stencil_texel_bytes[f];
    assert_eq!(
        [
            bytes("Depth24Plus"),
            bytes("Depth24PlusStencil8"),
            bytes("Depth32FloatStencil8"),
            bytes("Stencil8")
        ],
        [4, 4, 8, 1]
    );
    for r in &p.resources {
        if let Some(offset) = r.heap_offset {
            assert_eq!(offset % p.layout.heap_alignment, 0);
        }
    }
}
