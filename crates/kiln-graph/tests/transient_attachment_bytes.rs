//! The memory a tile-based GPU saves: transient attachments reported apart from the other
//! figures, which count them (other GPUs allocate them like any texture).

use kiln_graph::compile::heap::{HEAP_ALIGNMENT, align_up};
use kiln_graph::{CompileOptions, compile_text};

/// A 4× multisampled target drawn and resolved at step 0, the resolve sampled at step 1.
const MSAA: &str = r#"Graph(name: "msaa", output: "ldr", resources: {
        "color_ms": Texture(format: Rgba16Float, samples: 4),
        "hdr": Texture(format: Rgba16Float),
        "ldr": Texture(format: Rgba8UnormSrgb),
    }, passes: [
        Pass(name: "draw", kind: "fullscreen", shader: "d.wgsl",
             writes: {"color_ms": Color(Clear((0.0, 0.0, 0.0, 1.0))), "hdr": Resolve}),
        Pass(name: "tonemap", kind: "fullscreen", shader: "t.wgsl", reads: {"hdr": Sampled}, writes: {"ldr": Color(DontCare)}),
    ])"#;

fn plan(text: &str) -> kiln_graph::Plan {
    let (plan, diags, _) = compile_text("m.graph.ron", text, &CompileOptions::default());
    assert!(!diags.has_errors(), "{:#?}", diags.items);
    plan.expect("compiles")
}

#[test]
fn a_resolved_msaa_target_is_reported_as_tile_memory() {
    let p = plan(MSAA);
    let m = p.memory;
    let ms_bytes = align_up(1920 * 1080 * 8 * 4, HEAP_ALIGNMENT);
    let hdr_bytes = align_up(1920 * 1080 * 8, HEAP_ALIGNMENT);
    assert!(
        p.resources
            .iter()
            .any(|r| &*r.name == "color_ms" && r.transient_attachment)
    );
    assert_eq!(m.transient_attachment_bytes, ms_bytes);
    // Both are alive at step 0, the peak; without the attachment only the resolve is.
    assert_eq!(m.lower_bound_bytes, ms_bytes + hdr_bytes);
    assert_eq!(m.tiled_lower_bound_bytes, hdr_bytes);
    assert_eq!(m.naive_bytes, ms_bytes + hdr_bytes);
    let text = kiln_graph::report::plan_to_text(&p);
    assert!(
        text.contains(&format!("transient_attachment_bytes {ms_bytes:>12}")),
        "{text}"
    );
    let json: serde_json::Value = serde_json::from_str(&p.to_json()).expect("JSON");
    assert_eq!(json["memory"]["transient_attachment_bytes"], ms_bytes);
    assert_eq!(json["memory"]["tiled_lower_bound_bytes"], hdr_bytes);
}

#[test]
fn a_stored_target_is_not_tile_memory() {
    // The multisampled target loaded by a second pass must be stored: it needs memory on
    // every GPU.
    let loaded = MSAA.replace(
        r#"Pass(name: "tonemap""#,
        r#"Pass(name: "more", kind: "fullscreen", shader: "m.wgsl", writes: {"color_ms": Color(Load), "hdr": Resolve}),
        Pass(name: "tonemap""#,
    );
    let m = plan(&loaded).memory;
    assert_eq!(m.transient_attachment_bytes, 0);
    assert_eq!(m.tiled_lower_bound_bytes, m.lower_bound_bytes);
}
