//! Graphs that wgpu would refuse at realization are refused at compile time, with an error
//! at the declaration or access that breaks the rule. The rules come from wgpu-types'
//! format features; these inputs are the ones that used to compile with exit 0.

use kiln_graph::{CompileOptions, Diagnostic, Sources, compile_text};

fn errors(text: &str) -> (Vec<Diagnostic>, Sources) {
    let (_, diags, sources) = compile_text("w.graph.ron", text, &CompileOptions::default());
    (
        diags.items.into_iter().filter(|d| d.is_error()).collect(),
        sources,
    )
}

/// The one error, its code and the text its span covers.
#[track_caller]
fn only_error(text: &str) -> (&'static str, String, String) {
    let (e, sources) = errors(text);
    assert_eq!(e.len(), 1, "{e:#?}");
    let span = e[0].span.expect("a place in the graph");
    (
        e[0].code,
        sources.slice(span).to_string(),
        e[0].message.clone(),
    )
}

fn graph(resources: &str, passes: &str) -> String {
    format!(
        r#"Graph(name: "w", output: "ldr", resources: {{"ldr": Texture(format: Rgba8UnormSrgb), {resources}}},
    passes: [{passes}
        Pass(name: "present", kind: "fullscreen", shader: "p.wgsl", writes: {{"ldr": Color(DontCare)}}),
    ])"#
    )
}

#[test]
fn a_3d_depth_texture_is_refused_at_its_slices() {
    let text = graph(
        r#""vol": Texture(format: Depth32Float, size: Fixed(64, 64), slices: 8, origin: Imported),"#,
        r#"Pass(name: "fill", kind: "compute", shader: "c.wgsl", side_effect: true, reads: {"vol": Sampled(Depth)}),"#,
    );
    let (code, at, message) = only_error(&text);
    assert_eq!((code, at.as_str()), ("texture-dimension", "8"), "{message}");
    assert!(message.contains("depth textures are 2D only"), "{message}");
}

#[test]
fn rgba32float_with_four_samples_is_refused_at_its_samples() {
    let text = graph(
        r#""ms": Texture(format: Rgba32Float, samples: 4), "one": Texture(format: Rgba32Float),"#,
        r#"Pass(name: "draw", kind: "fullscreen", shader: "d.wgsl", side_effect: true, writes: {"ms": Color(DontCare)}),"#,
    );
    let (code, at, message) = only_error(&text);
    assert_eq!((code, at.as_str()), ("samples", "4"), "{message}");
    assert!(
        message.contains("cannot have 4 samples (it supports 1)"),
        "{message}"
    );
}

#[test]
fn an_integer_format_cannot_be_resolved() {
    let text = graph(
        r#""ids_ms": Texture(format: R8Uint, samples: 4), "ids": Texture(format: R8Uint),"#,
        r#"Pass(name: "draw", kind: "fullscreen", shader: "d.wgsl", side_effect: true, writes: {"ids_ms": Color(DontCare), "ids": Resolve}),"#,
    );
    let (code, at, message) = only_error(&text);
    assert_eq!((code, at.as_str()), ("resolve", "Resolve"), "{message}");
    assert!(
        message.contains("`ids` is `R8Uint`, which cannot be a resolve target"),
        "{message}"
    );
}

#[test]
fn a_multisampled_texture_nothing_renders_to_is_refused() {
    let text = graph(
        r#""ms": Texture(format: Rgba16Float, samples: 4),"#,
        r#"Pass(name: "copy", kind: "copy", side_effect: true, reads: {"ldr": CopySrc}, writes: {"ms": CopyDst}),"#,
    );
    let (e, _) = errors(&text);
    assert!(
        e.iter()
            .any(|d| d.code == "samples" && d.message.contains("never rendered to")),
        "{e:#?}"
    );
}

#[test]
fn a_format_that_needs_a_device_feature_is_refused_at_its_format() {
    for format in ["Rgba16Unorm", "R16Snorm", "R64Uint", "Depth32FloatStencil8"] {
        let text = graph(
            &format!(r#""t": Texture(format: {format}, origin: Imported),"#),
            r#"Pass(name: "use", kind: "compute", shader: "c.wgsl", side_effect: true, reads: {"t": Sampled(UnfilterableFloat)}),"#,
        );
        let (e, sources) = errors(&text);
        let f: Vec<_> = e.iter().filter(|d| d.code == "format-feature").collect();
        assert_eq!(f.len(), 1, "{format}: {e:#?}");
        assert_eq!(sources.slice(f[0].span.unwrap()), format);
    }
}

#[test]
fn what_wgpu_accepts_still_compiles() {
    // 4× MSAA Rgba16Float resolved into Rgba16Float, a 2D depth array, a 3D color volume.
    let text = graph(
        r#""ms": Texture(format: Rgba16Float, samples: 4), "hdr": Texture(format: Rgba16Float),
           "cascades": Texture(format: Depth32Float, size: Fixed(512, 512), layers: 4),
           "vol": Texture(format: Rgba16Float, size: Fixed(32, 32), slices: 32),"#,
        r#"Pass(name: "draw", kind: "fullscreen", shader: "d.wgsl", side_effect: true, writes: {"ms": Color(DontCare), "hdr": Resolve}),
        Pass(name: "shadows", kind: "shadow_cascades", side_effect: true, writes: {"cascades": Depth(Clear(1.0))}),
        Pass(name: "fog", kind: "compute", shader: "f.wgsl", side_effect: true, writes: {"vol": StorageWrite}),"#,
    );
    let (e, _) = errors(&text);
    assert!(e.is_empty(), "{e:#?}");
}
