//! Bindings of generic passes against their graph entries. Every mismatch points at the
//! WGSL declaration and labels the pass's line in the graph.

mod common;

use common::{Checked, check, find, graph};
use kiln_graph::diagnostic::Diagnostic;

/// The graph label of a diagnostic, by the text it covers.
fn graph_label<'a>(c: &'a Checked, d: &'a Diagnostic) -> (usize, &'a str) {
    let (span, _) = d
        .labels
        .iter()
        .find(|(s, _)| c.sources.get(s.file).name == "test.graph.ron")
        .unwrap_or_else(|| panic!("a label in the graph: {}", c.render()));
    (c.at(*span).1, c.text(*span))
}

const DEPTH_TO_FLOAT: &str = "\
@group(0) @binding(0) var depth: texture_2d<f32>;
@group(0) @binding(1) var result: texture_storage_2d<r32float, write>;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let d = textureLoad(depth, vec2<i32>(id.xy), 0).r;
    textureStore(result, vec2<i32>(id.xy), vec4<f32>(d));
}
";

fn compute_graph(reads: &str, writes: &str) -> String {
    graph(
        r#""depth": Texture(format: Depth32Float),
        "result": Texture(format: R32Float),
        "color": Texture(format: Rgba16Float),
        "shadow": Texture(format: Depth16Unorm, size: Fixed(1024, 1024), layers: 4),
        "counts": Buffer(size: Bytes(1024)),
        "totals": Buffer(size: Bytes(1024)),"#,
        &format!(
            "Pass(name: \"work\", kind: \"compute\", shader: \"work.wgsl\", entry: \"main\",\n             reads: {{{reads}}},\n             writes: {{{writes}}})"
        ),
    )
}

#[test]
fn a_clean_pass_has_its_interface() {
    let shader = DEPTH_TO_FLOAT
        .replace("var depth: texture_2d<f32>", "var depth: texture_depth_2d")
        .replace("0).r;", "0);");
    let c = check(
        &compute_graph(r#""depth": Sampled(Depth)"#, r#""result": StorageWrite"#),
        &[("work.wgsl", &shader)],
    );
    assert!(c.diags.items.is_empty(), "{}", c.render());
    let work = c.interface("work");
    assert_eq!(work.workgroup_size, Some([8, 8, 1]));
    let bound: Vec<_> = work
        .resources
        .iter()
        .map(|r| (r.binding, r.name.as_str(), r.resource.as_deref()))
        .collect();
    assert_eq!(
        bound,
        [(0, "depth", Some("depth")), (1, "result", Some("result"))]
    );
}

#[test]
fn a_binding_mismatch_names_the_wgsl_line_and_the_graph_line() {
    let g = compute_graph(r#""depth": Sampled(Depth)"#, r#""result": StorageWrite"#);
    let c = check(&g, &[("work.wgsl", DEPTH_TO_FLOAT)]);
    let d = c.one("sample-type");
    assert!(d.is_error());
    let (file, line, col) = c.at(d.span.unwrap());
    assert_eq!(file, "work.wgsl");
    assert_eq!((line, col), find(DEPTH_TO_FLOAT, "depth:"));
    assert_eq!(c.text(d.span.unwrap()), "depth");
    let (graph_line, text) = graph_label(&c, d);
    assert_eq!(graph_line, find(&g, r#""depth": Sampled(Depth)"#).0);
    assert_eq!(text, "\"depth\"");
    assert!(
        d.hint.as_deref().unwrap().contains("texture_depth_2d"),
        "{d:?}"
    );
}

#[test]
fn a_depth_texture_read_as_float_is_a_sample_type_error() {
    let shader = "\
@group(0) @binding(0) var color: texture_depth_2d;
@group(0) @binding(1) var result: texture_storage_2d<r32float, write>;
@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    textureStore(result, vec2<i32>(id.xy), vec4<f32>(textureLoad(color, vec2<i32>(id.xy), 0)));
}
";
    let c = check(
        &compute_graph(r#""color": Sampled(Float)"#, r#""result": StorageWrite"#),
        &[("work.wgsl", shader)],
    );
    let d = c.one("sample-type");
    assert!(d.message.contains("float"), "{}", d.message);
}

#[test]
fn a_wrong_storage_format_is_an_error() {
    let shader = DEPTH_TO_FLOAT
        .replace("texture_2d<f32>", "texture_depth_2d")
        .replace("0).r;", "0);")
        .replace("r32float", "rgba16float");
    let g = compute_graph(r#""depth": Sampled(Depth)"#, r#""result": StorageWrite"#);
    let c = check(&g, &[("work.wgsl", &shader)]);
    let d = c.one("storage-format");
    assert_eq!(c.text(d.span.unwrap()), "result");
    assert!(d.message.contains("R32Float"), "{}", d.message);
    assert_eq!(
        d.hint.as_deref(),
        Some("declare it `texture_storage_2d<r32float, write>`")
    );
    // Both the access and the resource's format are labelled in the graph.
    let labelled: Vec<&str> = d.labels.iter().map(|(s, _)| c.text(*s)).collect();
    assert!(labelled.contains(&"R32Float"), "{labelled:?}");
}

#[test]
fn writing_a_read_only_buffer_is_an_error() {
    let shader = "\
@group(0) @binding(0) var<storage, read_write> counts: array<u32>;
@group(0) @binding(1) var<storage, read_write> totals: array<u32>;
@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    counts[id.x] = 1u;
    totals[id.x] = counts[id.x];
}
";
    let g = compute_graph(r#""counts": StorageRead"#, r#""totals": StorageWrite"#);
    let c = check(&g, &[("work.wgsl", shader)]);
    let d = c.one("write-to-read-only");
    assert!(d.is_error());
    assert_eq!(c.at(d.span.unwrap()).1, 1);
    assert_eq!(graph_label(&c, d).1, "\"counts\"");
    assert!(!c.codes().contains(&"write-never-made"), "{}", c.render());
}

#[test]
fn a_declared_write_the_shader_never_makes_is_a_warning() {
    let shader = "\
@group(0) @binding(0) var<storage, read> counts: array<u32>;
@group(0) @binding(1) var<storage, read_write> totals: array<u32>;
@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let unused = totals[id.x] + counts[id.x];
}
";
    let g = compute_graph(r#""counts": StorageRead"#, r#""totals": StorageWrite"#);
    let c = check(&g, &[("work.wgsl", shader)]);
    let d = c.one("write-never-made");
    assert!(!d.is_error());
    assert_eq!(c.text(d.span.unwrap()), "totals");
    assert_eq!(graph_label(&c, d).1, "\"totals\"");
    assert!(!c.diags.has_errors(), "{}", c.render());
}

#[test]
fn a_write_the_entry_point_has_no_binding_for_is_a_warning() {
    let shader = "\
@group(0) @binding(0) var<storage, read> counts: array<u32>;
@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let unused = counts[id.x];
}
";
    let g = compute_graph(r#""counts": StorageRead"#, r#""totals": StorageWrite"#);
    let c = check(&g, &[("work.wgsl", shader)]);
    let d = c.one("write-never-made");
    assert_eq!(c.text(d.span.unwrap()), "\"totals\"");
}

#[test]
fn a_missing_entry_point_suggests_a_close_name() {
    let g = compute_graph(r#""depth": Sampled(Depth)"#, r#""result": StorageWrite"#)
        .replace(r#"entry: "main""#, r#"entry: "mian""#);
    let c = check(&g, &[("work.wgsl", DEPTH_TO_FLOAT)]);
    let d = c.one("missing-entry");
    assert_eq!(c.text(d.span.unwrap()), "\"mian\"");
    assert_eq!(d.hint.as_deref(), Some("did you mean `main`?"));
    assert!(c.interfaces.is_empty());
}

#[test]
fn an_entry_point_of_the_wrong_stage_is_an_error() {
    let g = compute_graph(r#""depth": Sampled(Depth)"#, r#""result": StorageWrite"#)
        .replace(r#"kind: "compute""#, r#"kind: "fullscreen""#);
    let c = check(&g, &[("work.wgsl", DEPTH_TO_FLOAT)]);
    let d = c.one("entry-stage");
    assert_eq!(c.text(d.span.unwrap()), "main");
    assert!(d.message.contains("@fragment"), "{}", d.message);
}

/// A workgroup size set by `override` constants is unknown until pipeline creation.
/// (naga_oil cannot compose such entry points at all, so this is checked on naga's own
/// module; through the library it is an error either way.)
#[test]
fn a_workgroup_size_left_to_overrides_is_not_known() {
    let shader = DEPTH_TO_FLOAT.replace(
        "@compute @workgroup_size(8, 8)",
        "override size: u32 = 8;\n@compute @workgroup_size(size, size)",
    );
    let module = naga::front::wgsl::parse_str(&shader).unwrap();
    let info = kiln_shader::library::webgpu_validator()
        .validate(&module)
        .unwrap();
    let mut layouter = naga::proc::Layouter::default();
    layouter.update(module.to_ctx()).unwrap();
    struct Nowhere;
    impl kiln_shader::reflect::Locate for Nowhere {
        fn global(&self, _: &kiln_shader::decoration::ItemName) -> Option<kiln_shader::ShaderSpan> {
            None
        }
        fn function(&self, _: &str) -> Option<kiln_shader::ShaderSpan> {
            None
        }
    }
    let reflection =
        kiln_shader::reflect::reflect_module("work.wgsl", &module, &info, &layouter, &Nowhere);
    assert_eq!(reflection.entry_points[0].workgroup_size, None);

    let c = check(
        &compute_graph(r#""depth": Sampled(Depth)"#, r#""result": StorageWrite"#),
        &[("work.wgsl", &shader)],
    );
    assert!(c.diags.has_errors(), "{}", c.render());
    assert!(c.interfaces.is_empty());
}

#[test]
fn bindings_named_like_another_resource_of_the_pass_are_swapped() {
    // `counts` is the pass's binding 0 and `totals` its binding 1; the shader has them the
    // other way round.
    let shader = "\
@group(0) @binding(0) var<storage, read> totals: array<u32>;
@group(0) @binding(1) var<storage, read_write> counts: array<u32>;
@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    counts[id.x] = totals[id.x];
}
";
    let g = compute_graph(r#""counts": StorageRead"#, r#""totals": StorageWrite"#);
    let c = check(&g, &[("work.wgsl", shader)]);
    let orders: Vec<_> = c
        .diags
        .items
        .iter()
        .filter(|d| d.code == "binding-order")
        .collect();
    assert_eq!(orders.len(), 2, "{}", c.render());
    assert_eq!(c.text(orders[0].span.unwrap()), "totals");
}

#[test]
fn a_binding_the_pass_does_not_provide_is_an_error() {
    let shader = "\
@group(0) @binding(0) var<storage, read> counts: array<u32>;
@group(0) @binding(1) var<storage, read_write> totals: array<u32>;
@group(0) @binding(2) var<storage, read_write> extra: array<u32>;
@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    totals[id.x] = counts[id.x];
    extra[id.x] = 0u;
}
";
    let g = compute_graph(r#""counts": StorageRead"#, r#""totals": StorageWrite"#);
    let c = check(&g, &[("work.wgsl", shader)]);
    let d = c.one("unbound-binding");
    assert_eq!(c.text(d.span.unwrap()), "extra");
    assert!(
        d.message
            .contains("0 `counts` (StorageRead), 1 `totals` (StorageWrite)"),
        "{}",
        d.message
    );
    // Named like a resource of the graph the pass does not access: the hint says so.
    let c = check(&g, &[("work.wgsl", &shader.replace("extra", "colour"))]);
    let d = c.one("unbound-binding");
    assert!(
        d.hint
            .as_deref()
            .unwrap()
            .starts_with("did you mean `color`? (a resource of the graph)"),
        "{d:?}"
    );
}

#[test]
fn unknown_globals_get_did_you_mean() {
    let shader = "\
struct Params { gain: f32 }
@group(0) @binding(0) var color: texture_2d<f32>;
@group(1) @binding(0) var<uniform> parms: Params;
@group(2) @binding(0) var linear_clmap: sampler;
@group(3) @binding(0) var<storage, read> stray: array<u32>;
@fragment
fn fs_main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    return textureSample(color, linear_clmap, uv) * parms.gain * f32(stray[0]);
}
";
    let g = graph(
        r#""color": Texture(format: Rgba16Float),"#,
        r#"Pass(name: "post", kind: "fullscreen", shader: "post.wgsl", reads: {"color": Sampled}, writes: {"ldr": Color(DontCare)})"#,
    );
    let c = check(&g, &[("post.wgsl", shader)]);
    let sampler = c.one("unknown-sampler");
    assert!(
        sampler
            .hint
            .as_deref()
            .unwrap()
            .starts_with("did you mean `linear_clamp`?")
    );
    assert_eq!(c.text(sampler.span.unwrap()), "linear_clmap");
    let groups: Vec<_> = c
        .diags
        .items
        .iter()
        .filter(|d| d.code == "binding-group")
        .collect();
    assert_eq!(groups.len(), 2, "{}", c.render());
    assert!(
        groups
            .iter()
            .any(|d| d.hint.as_deref() == Some("did you mean `params`?"))
    );
}

#[test]
fn an_unfilterable_texture_with_a_filtering_sampler_is_an_error() {
    let shader = "\
#import common::samplers
@group(0) @binding(0) var result: texture_2d<f32>;
@fragment
fn fs_main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    return textureSample(result, samplers::linear_clamp, uv);
}
";
    let g = graph(
        r#""result": Texture(format: R32Float),"#,
        r#"Pass(name: "post", kind: "fullscreen", shader: "post.wgsl", reads: {"result": Sampled}, writes: {"ldr": Color(DontCare)})"#,
    );
    let samplers = include_str!("../../../shaders/common/samplers.wgsl");
    let c = check(
        &g,
        &[("post.wgsl", shader), ("common/samplers.wgsl", samplers)],
    );
    let d = c.one("filtering-sampler");
    // The sampler is labelled where it is declared: in the imported file.
    assert!(d.labels.iter().any(
        |(s, _)| c.sources.get(s.file).name == "common/samplers.wgsl"
            && c.text(*s) == "linear_clamp"
    ));
    let nearest = shader.replace("linear_clamp", "point_clamp");
    let c = check(
        &g,
        &[("post.wgsl", &nearest), ("common/samplers.wgsl", samplers)],
    );
    assert!(c.diags.items.is_empty(), "{}", c.render());
}

#[test]
fn an_array_texture_needs_an_array_binding() {
    let shader = "\
@group(0) @binding(0) var shadow: texture_depth_2d;
@group(0) @binding(1) var result: texture_storage_2d<r32float, write>;
@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    textureStore(result, vec2<i32>(id.xy), vec4<f32>(textureLoad(shadow, vec2<i32>(id.xy), 0)));
}
";
    let c = check(
        &compute_graph(r#""shadow": Sampled(Depth)"#, r#""result": StorageWrite"#),
        &[("work.wgsl", shader)],
    );
    let d = c.one("texture-dimension");
    assert_eq!(
        d.hint.as_deref(),
        Some("declare it `texture_depth_2d_array`")
    );
}

#[test]
fn fragment_outputs_match_the_color_attachments() {
    let shader = "\
@group(0) @binding(0) var color: texture_2d<f32>;
@fragment
fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(color, vec2<i32>(p.xy), 0);
}
";
    let g = graph(
        r#""color": Texture(format: Rgba16Float), "ids": Texture(format: R32Uint),"#,
        r#"Pass(name: "post", kind: "fullscreen", shader: "post.wgsl", reads: {"color": Sampled}, writes: {"ids": Color(DontCare)})"#,
    );
    let c = check(&g, &[("post.wgsl", shader)]);
    let d = c.one("color-output");
    assert_eq!(c.text(d.span.unwrap()), "fs_main");
    assert_eq!(graph_label(&c, d).1, "\"ids\"");
    assert_eq!(d.hint.as_deref(), Some("return `@location(0) u32`"));
}

#[test]
fn fragment_inputs_are_what_the_fullscreen_vertex_stage_provides() {
    let shader = "\
@group(0) @binding(0) var color: texture_2d<f32>;
@fragment
fn fs_main(@location(1) normal: vec3<f32>, @builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {
    return textureLoad(color, vec2<i32>(p.xy), 0) * normal.x;
}
";
    let g = graph(
        r#""color": Texture(format: Rgba16Float),"#,
        r#"Pass(name: "post", kind: "fullscreen", shader: "post.wgsl", reads: {"color": Sampled}, writes: {"ldr": Color(DontCare)})"#,
    );
    let c = check(&g, &[("post.wgsl", shader)]);
    c.one("fragment-input");
}

#[test]
fn reflection_lists_bindings_and_what_each_entry_point_uses() {
    let mut library = kiln_shader::ShaderLibrary::with_files(
        kiln_shader::MemoryShaderFiles::new().with("work.wgsl", DEPTH_TO_FLOAT),
    );
    let kiln_shader::ShaderStatus::Ready(shader) = library.load("work.wgsl") else {
        panic!("composes");
    };
    let json = serde_json::to_value(&shader.reflection).unwrap();
    assert_eq!(json["bindings"][0]["name"], "depth");
    assert_eq!(
        json["bindings"][0]["kind"]["sampled_texture"]["sample_type"],
        "float"
    );
    assert_eq!(
        json["bindings"][1]["kind"]["storage_texture"]["format"],
        "R32Float"
    );
    assert_eq!(
        json["bindings"][1]["kind"]["storage_texture"]["access"],
        "write"
    );
    let main = &json["entry_points"][0];
    assert_eq!(main["stage"], "compute");
    assert_eq!(main["workgroup_size"], serde_json::json!([8, 8, 1]));
    assert_eq!(main["uses"][0]["read"], true);
    assert_eq!(main["uses"][1]["write"], true);
    assert_eq!(main["uses"][1]["read"], false);
    let back: kiln_shader::ShaderReflection = serde_json::from_value(json.clone()).unwrap();
    assert_eq!(serde_json::to_value(&back).unwrap(), json);
}
