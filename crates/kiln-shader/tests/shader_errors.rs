//! Errors in WGSL, from the shader or a file it imports, are reported at their file, line
//! and column, rendered like the graph's own diagnostics.

mod common;

use common::{check, find, graph};

fn fullscreen_pass(shader: &str) -> String {
    graph(
        r#""hdr": Texture(format: Rgba16Float),"#,
        &format!(
            r#"Pass(name: "post", kind: "fullscreen", shader: "{shader}", reads: {{"hdr": Sampled}}, writes: {{"ldr": Color(DontCare)}})"#
        ),
    )
}

#[test]
fn a_type_error_is_reported_at_its_line_and_column() {
    let shader = "@group(0) @binding(0) var hdr: texture_2d<f32>;\n\
                  @fragment\n\
                  fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {\n\
                  \x20   let count: u32 = p.x;\n\
                  \x20   return textureLoad(hdr, vec2<i32>(p.xy), 0);\n\
                  }\n";
    let c = check(&fullscreen_pass("bad.wgsl"), &[("bad.wgsl", shader)]);
    let d = c.one("shader-parse");
    assert!(d.is_error());
    assert!(d.message.contains("u32"), "{}", d.message);
    let (line, col) = find(shader, "count");
    assert_eq!(c.at(d.span.unwrap()), ("bad.wgsl".to_string(), line, col));
    assert!(
        c.render().contains(&format!("bad.wgsl:{line}:{col}")),
        "{}",
        c.render()
    );
}

#[test]
fn a_validation_error_is_reported_at_the_expression() {
    let shader = "@group(0) @binding(0) var hdr: texture_2d<f32>;\n\
                  @fragment\n\
                  fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {\n\
                  \x20   return textureLoad(hdr, vec2<i32>(p.xy), 0).rgb;\n\
                  }\n";
    let c = check(&fullscreen_pass("bad.wgsl"), &[("bad.wgsl", shader)]);
    let d = c.one("shader-invalid");
    assert!(d.message.contains("return"), "{}", d.message);
    let (file, line, _) = c.at(d.span.unwrap());
    assert_eq!(
        (file.as_str(), line),
        ("bad.wgsl", find(shader, "return").0)
    );
}

const BROKEN_INCLUDE: &str = "// Helpers with a mistake.\n\
                              fn scale(x: f32) -> f32 {\n\
                              \x20   let twice: i32 = x * 2.0;\n\
                              \x20   return x;\n\
                              }\n";

const IMPORTER: &str = "#import common::helpers\n\
                        @group(0) @binding(0) var hdr: texture_2d<f32>;\n\
                        @fragment\n\
                        fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {\n\
                        \x20   return textureLoad(hdr, vec2<i32>(p.xy), 0) * helpers::scale(1.0);\n\
                        }\n";

#[test]
fn an_error_in_an_imported_file_points_into_that_file() {
    let c = check(
        &fullscreen_pass("post.wgsl"),
        &[
            ("post.wgsl", IMPORTER),
            ("common/helpers.wgsl", BROKEN_INCLUDE),
        ],
    );
    let d = c.one("shader-parse");
    let (line, col) = find(BROKEN_INCLUDE, "twice");
    assert_eq!(
        c.at(d.span.unwrap()),
        ("common/helpers.wgsl".to_string(), line, col)
    );
    assert!(
        c.render()
            .contains(&format!("common/helpers.wgsl:{line}:{col}")),
        "{}",
        c.render()
    );
}

#[test]
fn a_validation_error_in_an_imported_function_points_into_its_file() {
    let include = "fn scale(x: f32) -> f32 {\n\
                   \x20   return vec2<f32>(x, x);\n\
                   }\n";
    let c = check(
        &fullscreen_pass("post.wgsl"),
        &[("post.wgsl", IMPORTER), ("common/helpers.wgsl", include)],
    );
    let d = c.one("shader-invalid");
    let (file, line, _) = c.at(d.span.unwrap());
    assert_eq!((file.as_str(), line), ("common/helpers.wgsl", 2));
}

#[test]
fn columns_after_an_imported_name_stay_exact() {
    // naga_oil writes `helpers::scale` as a longer decorated name; the error after it on
    // the same line must still point at the text as written.
    let include = "fn scale(x: f32) -> f32 {\n    return x;\n}\n";
    let shader = "#import common::helpers\n\
                  @group(0) @binding(0) var hdr: texture_2d<f32>;\n\
                  @fragment\n\
                  fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {\n\
                  \x20   let s = helpers::scale(1.0) + missing_name;\n\
                  \x20   return textureLoad(hdr, vec2<i32>(p.xy), 0) * s;\n\
                  }\n";
    let c = check(
        &fullscreen_pass("post.wgsl"),
        &[("post.wgsl", shader), ("common/helpers.wgsl", include)],
    );
    let d = c.one("shader-parse");
    assert_eq!(c.text(d.span.unwrap()), "missing_name");
}

#[test]
fn a_missing_import_points_at_the_import_line() {
    let c = check(&fullscreen_pass("post.wgsl"), &[("post.wgsl", IMPORTER)]);
    let d = c.one("missing-import");
    assert!(d.message.contains("common/helpers.wgsl"), "{}", d.message);
    assert_eq!(c.at(d.span.unwrap()), ("post.wgsl".to_string(), 1, 9));
    assert_eq!(c.text(d.span.unwrap()), "common::helpers");
}

#[test]
fn a_define_import_path_must_match_the_file() {
    let include = format!("#define_import_path other::name\n{BROKEN_INCLUDE}");
    let c = check(
        &fullscreen_pass("post.wgsl"),
        &[("post.wgsl", IMPORTER), ("common/helpers.wgsl", &include)],
    );
    let d = c.one("import-path");
    assert_eq!(c.at(d.span.unwrap()).0, "common/helpers.wgsl");
}

#[test]
fn a_shader_used_by_two_passes_reports_its_error_once() {
    let shader = "fn broken( {}\n";
    let g = graph(
        r#""a": Texture(format: Rgba16Float), "b": Texture(format: Rgba16Float),"#,
        r#"Pass(name: "one", kind: "fullscreen", shader: "bad.wgsl", writes: {"a": Color(DontCare)}),
           Pass(name: "two", kind: "fullscreen", shader: "bad.wgsl", writes: {"b": Color(DontCare)})"#,
    );
    let c = check(&g, &[("bad.wgsl", shader)]);
    c.one("shader-parse");
}

#[test]
fn a_missing_shader_is_a_warning_at_the_pass() {
    let c = check(&fullscreen_pass("later.wgsl"), &[]);
    let d = c.one("missing-shader");
    assert!(!d.is_error());
    assert_eq!(c.text(d.span.unwrap()), "\"later.wgsl\"");
    assert!(c.interfaces.is_empty());
}

#[test]
fn a_shader_path_outside_the_library_is_an_error() {
    let c = check(&fullscreen_pass("../escape.wgsl"), &[]);
    assert!(c.one("shader-path").is_error());
}

/// Damaged shader text never panics: every prefix of a real shader and of its import.
#[test]
fn truncated_shaders_never_panic() {
    let tonemap = include_str!("../../../shaders/tonemap.wgsl");
    let curves = include_str!("../../../shaders/common/tonemapping.wgsl");
    let color = include_str!("../../../shaders/common/color.wgsl");
    let samplers = include_str!("../../../shaders/common/samplers.wgsl");
    let step = 7;
    for end in (0..tonemap.len()).step_by(step) {
        let cut = &tonemap[..end];
        let mut files = kiln_shader::MemoryShaderFiles::new()
            .with("t.wgsl", cut)
            .with("common/tonemapping.wgsl", curves)
            .with("common/color.wgsl", color)
            .with("common/samplers.wgsl", samplers);
        files.insert("junk.wgsl", &cut.replace(';', "\u{0}@#"));
        let mut library = kiln_shader::ShaderLibrary::with_files(files);
        library.load("t.wgsl");
        library.load("junk.wgsl");
    }
    for end in (0..curves.len()).step_by(step * 3) {
        let files = kiln_shader::MemoryShaderFiles::new()
            .with("t.wgsl", tonemap)
            .with("common/tonemapping.wgsl", &curves[..end])
            .with("common/color.wgsl", color)
            .with("common/samplers.wgsl", samplers);
        kiln_shader::ShaderLibrary::with_files(files).load("t.wgsl");
    }
}

#[test]
fn an_import_cycle_is_an_error() {
    let a = "#import common::b\nfn fa() -> f32 { return b::fb(); }\n";
    let b = "#import common::a\nfn fb() -> f32 { return a::fa(); }\n";
    let shader = "#import common::a\n\
                  @group(0) @binding(0) var hdr: texture_2d<f32>;\n\
                  @fragment\n\
                  fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {\n\
                  \x20   return textureLoad(hdr, vec2<i32>(p.xy), 0) * a::fa();\n\
                  }\n";
    let c = check(
        &fullscreen_pass("post.wgsl"),
        &[
            ("post.wgsl", shader),
            ("common/a.wgsl", a),
            ("common/b.wgsl", b),
        ],
    );
    let d = c.one("import-cycle");
    assert!(
        d.message.contains("common::a → common::b → common::a"),
        "{}",
        d.message
    );
    assert_eq!(c.at(d.span.unwrap()).0, "common/b.wgsl");
}

#[test]
fn windows_line_endings_keep_positions() {
    let shader = "@group(0) @binding(0) var hdr: texture_2d<f32>;\r\n\
                  @fragment\r\n\
                  fn fs_main(@builtin(position) p: vec4<f32>) -> @location(0) vec4<f32> {\r\n\
                  \x20   let count: u32 = p.x;\r\n\
                  \x20   return textureLoad(hdr, vec2<i32>(p.xy), 0);\r\n\
                  }\r\n";
    let c = check(&fullscreen_pass("bad.wgsl"), &[("bad.wgsl", shader)]);
    let d = c.one("shader-parse");
    assert_eq!(c.at(d.span.unwrap()), ("bad.wgsl".to_string(), 4, 9));
    assert_eq!(c.text(d.span.unwrap()), "count");
}
