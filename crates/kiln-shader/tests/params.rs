//! The `params` uniform against a pass's parameters: names, types, the layout naga
//! computes, and the bytes the executor uploads.

mod common;

use common::{check, find, graph};
use kiln_shader::{ParamMemberType, ParamSource, ParamValue};

fn shader(params_struct: &str, body: &str) -> String {
    format!(
        "{params_struct}\n\
         @group(0) @binding(0) var color: texture_2d<f32>;\n\
         @group(1) @binding(0) var<uniform> params: Params;\n\
         @fragment\n\
         fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {{\n\
         \x20   return textureLoad(color, vec2<i32>(p.xy), 0) * {body};\n\
         }}\n"
    )
}

fn pass_with(params: &str) -> String {
    graph(
        r#""color": Texture(format: Rgba16Float),"#,
        &format!(
            r#"Pass(name: "post", kind: "fullscreen", shader: "post.wgsl", reads: {{"color": Sampled}}, writes: {{"ldr": Color(DontCare)}}, params: {{{params}}})"#
        ),
    )
}

const MIXED: &str = "struct Params {\n\
                     \x20   gain: f32,\n\
                     \x20   tint: vec3<f32>,\n\
                     \x20   steps: u32,\n\
                     \x20   offset: vec2<f32>,\n\
                     }";

#[test]
fn the_layout_follows_wgsl_uniform_rules() {
    let text = shader(
        MIXED,
        "params.gain * params.tint.x * f32(params.steps) * params.offset.x",
    );
    let c = check(
        &pass_with(r#""gain": 2.0, "tint": (1.0, 0.5, 0.25), "steps": 3, "offset": (0.5, 0.5)"#),
        &[("post.wgsl", &text)],
    );
    assert!(c.diags.items.is_empty(), "{}", c.render());
    let layout = c.interface("post").params.clone().unwrap();
    let rows: Vec<(&str, u32, u32, ParamMemberType)> = layout
        .members
        .iter()
        .map(|m| (m.name.as_str(), m.offset, m.size, m.ty))
        .collect();
    // vec3 aligns to 16 bytes; the u32 packs into its tail; the struct rounds up to 16.
    assert_eq!(
        rows,
        [
            ("gain", 0, 4, ParamMemberType::F32),
            ("tint", 16, 12, ParamMemberType::Vec3F32),
            ("steps", 28, 4, ParamMemberType::U32),
            ("offset", 32, 8, ParamMemberType::Vec2F32),
        ]
    );
    assert_eq!(layout.size, 48);
    let bytes = layout.pack(&|_| true);
    assert_eq!(bytes.len(), 48);
    assert_eq!(&bytes[0..4], &2.0f32.to_le_bytes());
    assert_eq!(&bytes[20..24], &0.5f32.to_le_bytes());
    assert_eq!(&bytes[28..32], &3u32.to_le_bytes());
    assert_eq!(&bytes[4..16], &[0; 12]);
}

#[test]
fn a_type_mismatch_names_the_member_and_the_graph_value() {
    let text = shader(MIXED, "params.gain");
    let g = pass_with(r#""gain": 2, "tint": (1.0, 0.5, 0.25)"#);
    let c = check(&g, &[("post.wgsl", &text)]);
    let d = c.one("param-type");
    assert!(d.is_error());
    assert_eq!(c.at(d.span.unwrap()), ("post.wgsl".into(), 2, 5));
    assert_eq!(c.text(d.span.unwrap()), "gain");
    let (span, _) = &d.labels[0];
    assert_eq!(c.text(*span), "2");
    assert_eq!(c.at(*span).1, find(&g, r#""gain": 2"#).0);
    assert!(d.hint.as_deref().unwrap().contains("`1.0`"), "{d:?}");
}

#[test]
fn an_unknown_parameter_suggests_a_member() {
    let text = shader(MIXED, "params.gain");
    let c = check(&pass_with(r#""gian": 2.0"#), &[("post.wgsl", &text)]);
    let d = c.one("unknown-param");
    assert_eq!(c.text(d.span.unwrap()), "\"gian\"");
    assert_eq!(d.hint.as_deref(), Some("did you mean `gain`?"));
    let (struct_span, text) = &d.labels[0];
    assert_eq!(c.text(*struct_span), "Params");
    assert!(text.contains("`gain`, `tint`, `steps`, `offset`"), "{text}");
}

#[test]
fn members_the_pass_does_not_set_are_zero() {
    let text = shader(MIXED, "params.gain");
    let c = check(&pass_with(r#""gain": 1.5"#), &[("post.wgsl", &text)]);
    assert!(c.diags.items.is_empty(), "{}", c.render());
    let layout = c.interface("post").params.clone().unwrap();
    assert_eq!(layout.member("steps").unwrap().source, ParamSource::Zero);
    assert_eq!(
        layout.member("gain").unwrap().source,
        ParamSource::Graph(ParamValue::F32(1.5))
    );
}

#[test]
fn reserved_words_take_a_trailing_underscore() {
    let text = shader("struct Params { operator_: u32 }", "f32(params.operator_)");
    let c = check(&pass_with(r#""operator": U32(2)"#), &[("post.wgsl", &text)]);
    assert!(c.diags.items.is_empty(), "{}", c.render());
    let layout = c.interface("post").params.clone().unwrap();
    assert_eq!(
        layout.member("operator_").unwrap().source,
        ParamSource::Graph(ParamValue::U32(2))
    );

    let text = shader("struct Params { op: u32 }", "f32(params.op)");
    let c = check(&pass_with(r#""operator": U32(2)"#), &[("post.wgsl", &text)]);
    let d = c.one("unknown-param");
    assert!(d.hint.as_deref().unwrap().contains("`operator_`"), "{d:?}");
}

#[test]
fn booleans_are_u32_members_and_integers_are_not_i32() {
    let text = shader(
        "struct Params { enabled: u32, bias: i32 }",
        "f32(params.enabled) * f32(params.bias)",
    );
    let c = check(
        &pass_with(r#""enabled": true, "bias": I32(-2)"#),
        &[("post.wgsl", &text)],
    );
    assert!(c.diags.items.is_empty(), "{}", c.render());
    let bytes = c.interface("post").params.clone().unwrap().pack(&|_| true);
    assert_eq!(&bytes[0..4], &1u32.to_le_bytes());
    assert_eq!(&bytes[4..8], &(-2i32).to_le_bytes());

    let c = check(
        &pass_with(r#""enabled": true, "bias": 2"#),
        &[("post.wgsl", &text)],
    );
    let d = c.one("param-type");
    assert!(d.hint.as_deref().unwrap().contains("I32(n)"), "{d:?}");
}

#[test]
fn parameters_without_a_params_uniform_are_errors() {
    let text = "@group(0) @binding(0) var color: texture_2d<f32>;\n\
                @fragment\n\
                fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {\n\
                \x20   return textureLoad(color, vec2<i32>(p.xy), 0);\n\
                }\n";
    let c = check(&pass_with(r#""gain": 2.0"#), &[("post.wgsl", text)]);
    c.one("unknown-param");
}

#[test]
fn unsupported_member_types_are_errors() {
    let text = shader("struct Params { m: mat4x4<f32> }", "params.m[0][0]");
    let c = check(&pass_with(""), &[("post.wgsl", &text)]);
    let d = c.one("param-type");
    assert!(d.message.contains("mat4x4<f32>"), "{}", d.message);
    assert_eq!(c.text(d.span.unwrap()), "m");
}
