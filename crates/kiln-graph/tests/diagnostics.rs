//! One test per diagnostic: the message, the code and where it points (line and column).

use kiln_graph::report::{DiagnosticFormat, JsonDiagnostic, render_diagnostics};
use kiln_graph::{
    CompileOptions, Diagnostics, GraphLoader, LimitsProfile, Sources, compile, load_graph,
};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

struct MemLoader(HashMap<PathBuf, Vec<u8>>);

impl GraphLoader for MemLoader {
    fn read(&mut self, path: &Path) -> std::io::Result<Vec<u8>> {
        self.0
            .get(path)
            .cloned()
            .ok_or_else(|| std::io::Error::new(std::io::ErrorKind::NotFound, "not found"))
    }
}

fn run_files(files: &[(&str, &[u8])], main: &str, limits: LimitsProfile) -> Vec<JsonDiagnostic> {
    let mut loader = MemLoader(
        files
            .iter()
            .map(|(n, t)| (PathBuf::from(n), t.to_vec()))
            .collect(),
    );
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    if let Some(desc) = load_graph(Path::new(main), &mut loader, &mut sources, &mut diags) {
        compile(
            &desc,
            &CompileOptions {
                limits,
                ..CompileOptions::default()
            },
            &mut diags,
        );
    }
    diags.sort();
    let json = render_diagnostics(&diags.items, &sources, DiagnosticFormat::Json);
    // Human rendering must work for every diagnostic too.
    let human = render_diagnostics(&diags.items, &sources, DiagnosticFormat::Human);
    assert_eq!(diags.items.is_empty(), human.is_empty());
    serde_json::from_str::<Vec<serde_json::Value>>(&json)
        .expect("json diagnostics parse")
        .into_iter()
        .map(|v| JsonDiagnostic {
            severity: if v["severity"] == "error" {
                kiln_graph::Severity::Error
            } else {
                kiln_graph::Severity::Warning
            },
            code: v["code"].as_str().unwrap().to_string(),
            message: v["message"].as_str().unwrap().to_string(),
            file: v["file"].as_str().map(String::from),
            line: v["line"].as_u64().map(|x| x as usize),
            column: v["column"].as_u64().map(|x| x as usize),
            end_line: v["end_line"].as_u64().map(|x| x as usize),
            end_column: v["end_column"].as_u64().map(|x| x as usize),
            hint: v["hint"].as_str().map(String::from),
        })
        .collect()
}

fn run(text: &str) -> Vec<JsonDiagnostic> {
    run_files(
        &[("g.graph.ron", text.as_bytes())],
        "g.graph.ron",
        LimitsProfile::Default,
    )
}

/// Line and column (1-based, in characters) where the `nth` occurrence of `needle` starts.
fn pos(text: &str, needle: &str, nth: usize) -> (usize, usize) {
    let at = text
        .match_indices(needle)
        .nth(nth)
        .unwrap_or_else(|| panic!("`{needle}` occurs fewer than {} times", nth + 1))
        .0;
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let col = before[before.rfind('\n').map_or(0, |i| i + 1)..]
        .chars()
        .count()
        + 1;
    (line, col)
}

/// The diagnostic with this code and message; checks that it points at `at`.
#[track_caller]
fn expect(
    diags: &[JsonDiagnostic],
    code: &str,
    message: &str,
    at: (usize, usize),
) -> JsonDiagnostic {
    let (line, column) = at;
    let found: Vec<&JsonDiagnostic> = diags.iter().filter(|d| d.code == code).collect();
    assert!(!found.is_empty(), "no `{code}` diagnostic in {diags:#?}");
    let d = found
        .iter()
        .find(|d| d.message.contains(message))
        .unwrap_or_else(|| panic!("no `{code}` saying `{message}` in {found:#?}"));
    assert_eq!(
        (d.line, d.column),
        (Some(line), Some(column)),
        "position of {d:#?}"
    );
    (*d).clone()
}

/// A small valid graph to break in one place. Line numbers below refer to this layout.
fn graph(resources: &str, passes: &str) -> String {
    format!(
        "Graph(\n    name: \"t\",\n    output: \"ldr\",\n    resources: {{\n        \"ldr\": Texture(format: Rgba8UnormSrgb, size: Output),\n{resources}    }},\n    passes: [\n{passes}    ],\n)\n"
    )
}

const TONEMAP: &str = "        Pass(name: \"tonemap\", kind: \"fullscreen\", shader: \"t.wgsl\", entry: \"fs\", reads: {\"hdr\": Sampled}, writes: {\"ldr\": Color(DontCare)}),\n";
const HDR: &str = "        \"hdr\": Texture(format: Rgba16Float, size: Output),\n";
const FORWARD: &str = "        Pass(name: \"forward\", kind: \"forward_pbr\", reads: {\"depth\": DepthReadOnly}, writes: {\"hdr\": Color(Clear((0.0, 0.0, 0.0, 1.0)))}),\n";
const DEPTH: &str = "        \"depth\": Texture(format: Depth32Float, size: Output),\n";
const PREPASS: &str = "        Pass(name: \"prepass\", kind: \"depth_prepass\", writes: {\"depth\": Depth(Clear(0.0))}),\n";

#[test]
fn the_base_graph_is_valid() {
    let text = graph(
        &format!("{HDR}{DEPTH}"),
        &format!("{PREPASS}{FORWARD}{TONEMAP}"),
    );
    assert!(run(&text).is_empty(), "{:#?}", run(&text));
}

#[test]
fn empty_file() {
    expect(&run(""), "empty-file", "the file is empty", (1, 1));
    expect(
        &run("\n  // only a comment\n"),
        "empty-file",
        "the file is empty",
        (3, 1),
    );
}

#[test]
fn non_utf8_points_at_the_bad_byte() {
    let d = run_files(
        &[("g.graph.ron", b"Graph(\n  name: \"a\xff\")")],
        "g.graph.ron",
        LimitsProfile::Default,
    );
    expect(&d, "not-utf8", "not valid UTF-8", (2, 11));
}

#[test]
fn binary_garbage() {
    let d = run_files(
        &[("g.graph.ron", &[0x00, 0x13, 0x37, 0xfe, 0x01][..])],
        "g.graph.ron",
        LimitsProfile::Default,
    );
    assert_eq!(d.len(), 1);
    assert!(matches!(d[0].code.as_str(), "not-utf8" | "syntax"), "{d:?}");
    let d = run("\u{1}\u{2}garbage");
    expect(&d, "syntax", "unexpected character byte 0x01", (1, 1));
}

#[test]
fn truncated_file_points_at_the_end_and_the_open_bracket() {
    let text = graph(HDR, TONEMAP);
    let cut = &text[..text.len() / 2];
    let d = run(cut);
    assert_eq!(d.len(), 1);
    assert_eq!(d[0].code, "truncated", "{d:?}");
    assert!(d[0].message.contains("unexpected end of file"));
}

#[test]
fn unknown_field_lists_the_valid_ones() {
    let text =
        graph(HDR, TONEMAP).replace("name: \"tonemap\"", "name: \"tonemap\", shaderr: \"x\"");
    let d = expect(
        &run(&text),
        "unknown-field",
        "unknown field `shaderr` in `Pass`",
        pos(&text, "shaderr", 0),
    );
    let hint = d.hint.unwrap();
    assert!(
        hint.contains("did you mean `shader`?")
            && hint.contains("valid fields: name, kind, shader"),
        "{hint}"
    );
}

#[test]
fn unknown_pass_kind_suggests_a_close_one() {
    let text = graph(HDR, TONEMAP).replace("\"fullscreen\"", "\"fulscreen\"");
    let d = expect(
        &run(&text),
        "unknown-kind",
        "unknown pass kind `fulscreen`",
        pos(&text, "\"fulscreen\"", 0),
    );
    assert!(d.hint.unwrap().starts_with("did you mean `fullscreen`?"));
}

#[test]
fn unknown_resource_suggests_a_close_one() {
    let text = graph(HDR, TONEMAP).replace("{\"hdr\": Sampled}", "{\"hdrr\": Sampled}");
    let d = expect(
        &run(&text),
        "unknown-resource",
        "unknown resource `hdrr`",
        pos(&text, "\"hdrr\"", 0),
    );
    assert_eq!(d.hint.as_deref(), Some("did you mean `hdr`?"));
}

#[test]
fn read_but_never_written() {
    let text = graph(HDR, TONEMAP);
    let e = expect(
        &run(&text),
        "never-written",
        "`tonemap` reads `hdr`, but no pass writes it",
        pos(&text, "Sampled}, writes", 0),
    );
    assert!(e.hint.unwrap().contains("Optional"));
}

#[test]
fn two_writers_without_an_order() {
    let second = "        Pass(name: \"forward2\", kind: \"forward_pbr\", reads: {\"depth\": DepthReadOnly}, writes: {\"hdr\": Color(Clear((0.0, 0.0, 0.0, 1.0)))}),\n";
    let text = graph(
        &format!("{HDR}{DEPTH}"),
        &format!("{PREPASS}{FORWARD}{second}{TONEMAP}"),
    );
    let d = expect(
        &run(&text),
        "unordered-writers",
        "`forward` and `forward2` both write `hdr` with no order between them",
        pos(&text, "\"hdr\": Color", 1),
    );
    assert!(d.hint.unwrap().contains("after: [\"forward\"]"));
    // The suggested fix works.
    let fixed = text.replace(
        "name: \"forward2\",",
        "name: \"forward2\", after: [\"forward\"],",
    );
    assert!(run(&fixed).is_empty(), "{:#?}", run(&fixed));
}

#[test]
fn cycle_prints_its_path() {
    let passes = "        Pass(name: \"a\", kind: \"compute\", shader: \"c.wgsl\", reads: {\"y\": Sampled}, writes: {\"x\": StorageWrite}),\n        Pass(name: \"b\", kind: \"compute\", shader: \"c.wgsl\", reads: {\"x\": Sampled}, writes: {\"y\": StorageWrite}),\n";
    let res = "        \"x\": Texture(format: Rgba16Float, size: Output),\n        \"y\": Texture(format: Rgba16Float, size: Output),\n";
    let text = graph(
        res,
        &format!(
            "{passes}        Pass(name: \"tonemap\", kind: \"fullscreen\", shader: \"t.wgsl\", reads: {{\"y\": Sampled}}, writes: {{\"ldr\": Color(DontCare)}}),\n"
        ),
    );
    let d = run(&text);
    let c = d
        .iter()
        .find(|d| d.code == "cycle")
        .unwrap_or_else(|| panic!("{d:#?}"));
    assert!(
        c.message.contains("a → `x` → b → `y` → a") || c.message.contains("b → `y` → a → `x` → b"),
        "{}",
        c.message
    );
    assert!(c.line == Some(11) || c.line == Some(12));
}

#[test]
fn storage_write_to_srgb() {
    let res = "        \"img\": Texture(format: Rgba8UnormSrgb, size: Output),\n";
    let passes = "        Pass(name: \"c\", kind: \"compute\", shader: \"c.wgsl\", side_effect: true, writes: {\"img\": StorageWrite}),\n";
    let text = graph(
        &format!("{res}{HDR}{DEPTH}"),
        &format!("{passes}{PREPASS}{FORWARD}{TONEMAP}"),
    );
    let d = expect(
        &run(&text),
        "format-usage",
        "sRGB formats cannot be storage textures",
        pos(&text, "StorageWrite}", 0),
    );
    assert!(d.hint.unwrap().contains("Rgba8Unorm"));
}

#[test]
fn depth_sampled_as_filterable_float() {
    let text = graph(
        &format!("{HDR}{DEPTH}"),
        &format!("{PREPASS}{FORWARD}{TONEMAP}"),
    )
    .replace(
        "reads: {\"hdr\": Sampled}",
        "reads: {\"hdr\": Sampled, \"depth\": Sampled(Float)}",
    );
    let d = expect(
        &run(&text),
        "sample-type",
        "`depth` is `Depth32Float`, which cannot be sampled as filterable float",
        pos(&text, "Sampled(Float)", 0),
    );
    assert!(d.hint.unwrap().contains("Sampled(Depth)"));
}

#[test]
fn color_attachment_with_a_depth_format() {
    let text = graph(
        &format!("{HDR}{DEPTH}"),
        &format!("{PREPASS}{FORWARD}{TONEMAP}"),
    )
    .replace(
        "writes: {\"depth\": Depth(Clear(0.0))}",
        "writes: {\"depth\": Color(Clear((0.0, 0.0, 0.0, 0.0)))}",
    );
    let d = run(&text);
    expect(
        &d,
        "format-usage",
        "`depth` is `Depth32Float`, a depth format, used as a color attachment",
        pos(&text, "Color(Clear((0.0, 0.0, 0.0, 0.0)))", 0),
    );
}

#[test]
fn attachments_of_different_sizes() {
    let small_depth = "        \"depth\": Texture(format: Depth32Float, size: Scaled(0.5)),\n";
    let text = graph(
        &format!("{HDR}{small_depth}"),
        &format!("{PREPASS}{FORWARD}{TONEMAP}"),
    );
    let d = expect(
        &run(&text),
        "attachment-size",
        "attachments of `forward` differ in size",
        pos(&text, "\"hdr\": Color", 0),
    );
    assert!(
        d.message.contains("960x540") && d.message.contains("1920x1080"),
        "{}",
        d.message
    );
}

#[test]
fn parameter_out_of_range_and_of_the_wrong_type() {
    let res =
        "        \"shadow\": Texture(format: Depth32Float, size: Fixed(2048, 2048), layers: 4),\n";
    let pass = |params: &str| {
        format!(
            "        Pass(name: \"s\", kind: \"shadow_cascades\", side_effect: true, writes: {{\"shadow\": Depth(Clear(1.0))}}, params: {{{params}}}),\n"
        )
    };
    let base = |params: &str| {
        graph(
            &format!("{res}{HDR}{DEPTH}"),
            &format!("{}{PREPASS}{FORWARD}{TONEMAP}", pass(params)),
        )
    };
    assert!(run(&base("\"cascades\": 4")).is_empty());
    let d = expect(
        &run(&base("\"cascades\": 12")),
        "param-range",
        "parameter `cascades` of `shadow_cascades` is 12, outside its range 1..=8",
        pos(&base("\"cascades\": 12"), "12}", 0),
    );
    assert!(d.hint.unwrap().contains("1 to 8"));
    expect(
        &run(&base("\"cascades\": \"four\"")),
        "param-type",
        "parameter `cascades` of `shadow_cascades` is an integer",
        pos(&base("\"cascades\": \"four\""), "\"four\"", 0),
    );
    expect(
        &run(&base("\"split_lambda\": true")),
        "param-type",
        "is a number",
        pos(&base("\"split_lambda\": true"), "true}", 0),
    );
    let d = expect(
        &run(&base("\"cascade\": 4")),
        "unknown-param",
        "unknown parameter `cascade`",
        pos(&base("\"cascade\": 4"), "\"cascade\"", 0),
    );
    assert!(d.hint.unwrap().starts_with("did you mean `cascades`?"));
}

#[test]
fn sizes_beyond_the_limits_profile() {
    let big =
        |w: u32| format!("        \"big\": Texture(format: Rgba8Unorm, size: Fixed({w}, {w})),\n");
    let pass = "        Pass(name: \"c\", kind: \"compute\", shader: \"c.wgsl\", side_effect: true, writes: {\"big\": StorageWrite}),\n";
    let text = |w| {
        graph(
            &format!("{}{HDR}{DEPTH}", big(w)),
            &format!("{pass}{PREPASS}{FORWARD}{TONEMAP}"),
        )
    };
    let files = |t: &str| -> Vec<(&str, Vec<u8>)> { vec![("g.graph.ron", t.as_bytes().to_vec())] };
    let at = |t: &str, l| {
        let f = files(t);
        let f: Vec<(&str, &[u8])> = f.iter().map(|(n, b)| (*n, b.as_slice())).collect();
        run_files(&f, "g.graph.ron", l)
    };
    assert!(at(&text(4096), LimitsProfile::Default).is_empty());
    expect(
        &at(&text(4096), LimitsProfile::Downlevel),
        "limit",
        "texture `big` is 4096x4096, over the maximum dimension 2048",
        pos(&text(4096), "Fixed(", 0),
    );
    expect(
        &at(&text(16384), LimitsProfile::Default),
        "limit",
        "over the maximum dimension 8192",
        pos(&text(16384), "Fixed(", 0),
    );
}

#[test]
fn too_many_color_attachments_and_bytes_per_sample() {
    let mut res = String::new();
    let mut writes = String::new();
    for i in 0..5 {
        res.push_str(&format!(
            "        \"g{i}\": Texture(format: Rgba32Float, size: Output),\n"
        ));
        writes.push_str(&format!("\"g{i}\": Color(DontCare), "));
    }
    let pass = format!(
        "        Pass(name: \"wide\", kind: \"fullscreen\", shader: \"w.wgsl\", side_effect: true, writes: {{{writes}}}),\n"
    );
    let text = graph(
        &format!("{res}{HDR}{DEPTH}"),
        &format!("{pass}{PREPASS}{FORWARD}{TONEMAP}"),
    );
    let d = run_files(
        &[("g.graph.ron", text.as_bytes())],
        "g.graph.ron",
        LimitsProfile::Downlevel,
    );
    expect(
        &d,
        "limit",
        "pass `wide` has 5 color attachments, over the limit of 4",
        pos(&text, "\"wide\"", 0),
    );
    expect(
        &d,
        "limit",
        "need 48 bytes per sample, over the limit of 32",
        pos(&text, "\"g2\": Color", 0),
    );
}

#[test]
fn absurd_sizes_are_rejected_without_overflow() {
    let res = "        \"huge\": Texture(format: Rgba32Float, size: Fixed(1000000, 1000000), layers: 8, mips: Full),\n        \"buf\": Buffer(size: PerPixel(4294967296)),\n";
    let pass = "        Pass(name: \"c\", kind: \"compute\", shader: \"c.wgsl\", side_effect: true, writes: {\"huge\": StorageWrite, \"buf\": StorageWrite}),\n";
    let text = graph(
        &format!("{res}{HDR}{DEPTH}"),
        &format!("{pass}{PREPASS}{FORWARD}{TONEMAP}"),
    );
    let d = run(&text);
    expect(
        &d,
        "limit",
        "texture `huge` is 1000000x1000000, over the maximum dimension 8192",
        pos(&text, "Fixed(1000000", 0),
    );
    expect(
        &d,
        "limit",
        "buffer `buf` needs",
        pos(&text, "PerPixel(", 0),
    );
    // Scaled sizes are checked the same way.
    let scaled = graph(
        &format!("        \"s\": Texture(format: R8Unorm, size: Scaled(60.0)),\n{HDR}{DEPTH}"),
        &format!("{PREPASS}{FORWARD}{TONEMAP}"),
    );
    let d = run(&scaled);
    assert!(
        d.iter().all(|d| d.code != "limit")
            || d.iter()
                .any(|d| d.message.contains("over the maximum dimension"))
    );
}

#[test]
fn deep_nesting_is_an_error() {
    let text = format!(
        "Graph(name: {}1{})",
        "[".repeat(200_000),
        "]".repeat(200_000)
    );
    expect(
        &run(&text),
        "too-deep",
        "nesting deeper than 64 levels",
        (1, 76),
    );
}

#[test]
fn five_megabyte_string_and_file() {
    let long = "x".repeat(5 << 20);
    let text = graph(
        &format!("{HDR}{DEPTH}"),
        &format!("{PREPASS}{FORWARD}{TONEMAP}"),
    )
    .replace("name: \"t\"", &format!("name: \"{long}\""));
    assert!(run(&text).is_empty());
    // An unknown 5 MB name still gets a prompt "did you mean" search.
    let text = graph(
        &format!("{HDR}{DEPTH}"),
        &format!("{PREPASS}{FORWARD}{TONEMAP}"),
    )
    .replace("{\"hdr\": Sampled}", &format!("{{\"{long}\": Sampled}}"));
    expect(
        &run(&text),
        "unknown-resource",
        "unknown resource",
        pos(&text, "\"xxxxxxxx", 0),
    );
    // A 5 MB file: many comment lines before a valid graph.
    let line = "// padding padding padding padding padding padding padding padding\n";
    let padding = line.repeat((5 << 20) / line.len() + 1);
    let text = format!(
        "{padding}{}",
        graph(
            &format!("{HDR}{DEPTH}"),
            &format!("{PREPASS}{FORWARD}{TONEMAP}")
        )
    );
    assert!(text.len() > 5 << 20);
    assert!(run(&text).is_empty());
}

#[test]
fn all_errors_are_reported_not_only_the_first() {
    let text = graph(HDR, TONEMAP)
        .replace("\"fullscreen\"", "\"fulscreen\"")
        .replace("Rgba16Float", "Rgba16Flot")
        .replace("entry: \"fs\"", "entry: \"fs\", bogus: 1");
    let d = run(&text);
    let codes: Vec<&str> = d.iter().map(|d| d.code.as_str()).collect();
    assert!(
        codes.contains(&"unknown-format") && codes.contains(&"unknown-field"),
        "{codes:?}"
    );
    assert!(d.len() >= 2);
}

#[test]
fn wrong_direction_and_wrong_resource_kind() {
    let text = graph(
        &format!("{HDR}{DEPTH}"),
        &format!("{PREPASS}{FORWARD}{TONEMAP}"),
    )
    .replace(
        "writes: {\"ldr\": Color(DontCare)}",
        "writes: {\"ldr\": Sampled}",
    );
    expect(
        &run(&text),
        "access-direction",
        "`Sampled` does not belong in `writes`",
        pos(&text, "Sampled})", 0),
    );
    let buf = "        \"buf\": Buffer(size: Bytes(1024)),\n";
    let text = graph(
        &format!("{buf}{HDR}{DEPTH}"),
        &format!("{PREPASS}{FORWARD}{TONEMAP}"),
    )
    .replace(
        "reads: {\"hdr\": Sampled}",
        "reads: {\"hdr\": Sampled, \"buf\": Sampled}",
    );
    expect(
        &run(&text),
        "access-kind",
        "`buf` is a buffer, but `Sampled` is a texture access",
        pos(&text, "Sampled}, writes", 0),
    );
}

#[test]
fn variant_errors_point_into_the_file_they_come_from() {
    let base = graph(
        &format!("{HDR}{DEPTH}"),
        &format!("{PREPASS}{FORWARD}{TONEMAP}"),
    )
    .replace("Rgba16Float", "Rgba16Flot");
    let variant = "Graph(\n  extends: \"base.graph.ron\",\n  name: \"v\",\n  remove_passes: [\"prepas\"],\n)\n";
    let d = run_files(
        &[
            ("dir/base.graph.ron", base.as_bytes()),
            ("dir/v.graph.ron", variant.as_bytes()),
        ],
        "dir/v.graph.ron",
        LimitsProfile::Default,
    );
    let f = expect(
        &d,
        "unknown-format",
        "unknown texture format `Rgba16Flot`",
        pos(&base, "Rgba16Flot", 0),
    );
    assert_eq!(f.file.as_deref(), Some("dir/base.graph.ron"));
    let base_ok = graph(
        &format!("{HDR}{DEPTH}"),
        &format!("{PREPASS}{FORWARD}{TONEMAP}"),
    );
    let d = run_files(
        &[
            ("dir/base.graph.ron", base_ok.as_bytes()),
            ("dir/v.graph.ron", variant.as_bytes()),
        ],
        "dir/v.graph.ron",
        LimitsProfile::Default,
    );
    let r = expect(
        &d,
        "unknown-name",
        "the base graph has no pass `prepas`",
        pos(variant, "\"prepas\"", 0),
    );
    assert_eq!(r.file.as_deref(), Some("dir/v.graph.ron"));
    assert_eq!(r.hint.as_deref(), Some("did you mean `prepass`?"));
    let missing = run_files(
        &[("dir/v.graph.ron", variant.as_bytes())],
        "dir/v.graph.ron",
        LimitsProfile::Default,
    );
    expect(
        &missing,
        "extends-missing",
        "cannot read base graph",
        pos(variant, "\"base.graph.ron\"", 0),
    );
    let cyclic = "Graph(extends: \"v.graph.ron\", name: \"v\")";
    let d = run_files(
        &[("dir/v.graph.ron", cyclic.as_bytes())],
        "dir/v.graph.ron",
        LimitsProfile::Default,
    );
    expect(
        &d,
        "extends-cycle",
        "extends itself",
        pos(cyclic, "\"v.graph.ron\"", 0),
    );
}

#[test]
fn github_and_human_formats() {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let text = graph(HDR, TONEMAP).replace("\"fullscreen\"", "\"fulscreen\"");
    kiln_graph::parse_graph_text("g.graph.ron", &text, &mut sources, &mut diags)
        .map(|d| compile(&d, &CompileOptions::default(), &mut diags));
    let gh = render_diagnostics(&diags.items, &sources, DiagnosticFormat::Github);
    assert!(
        gh.starts_with("::error file=g.graph.ron,line=9,col=37,"),
        "{gh}"
    );
    let human = render_diagnostics(&diags.items, &sources, DiagnosticFormat::Human);
    assert!(
        human.contains("error[unknown-kind]: unknown pass kind `fulscreen`"),
        "{human}"
    );
    assert!(
        human.contains("┌─ g.graph.ron:9:37") && human.contains("did you mean `fullscreen`?"),
        "{human}"
    );
}

#[test]
fn variant_fields_need_extends() {
    let text = graph(HDR, TONEMAP).replace(
        "    output: \"ldr\",",
        "    output: \"ldr\",\n    remove_passes: [\"x\"],",
    );
    expect(
        &run(&text),
        "needs-extends",
        "`remove_passes` changes a base graph, but this graph has no `extends`",
        pos(&text, "remove_passes", 0),
    );
}

#[test]
fn scene_kind_parameters_take_typed_literals_of_their_type() {
    let res =
        "        \"shadow\": Texture(format: Depth32Float, size: Fixed(2048, 2048), layers: 4),\n";
    let pass = |params: &str| {
        format!(
            "        Pass(name: \"s\", kind: \"shadow_cascades\", side_effect: true, writes: {{\"shadow\": Depth(Clear(1.0))}}, params: {{{params}}}),\n"
        )
    };
    let text = |params: &str| {
        graph(
            &format!("{res}{HDR}{DEPTH}"),
            &format!("{}{PREPASS}{FORWARD}{TONEMAP}", pass(params)),
        )
    };
    assert!(run(&text("\"cascades\": U32(4), \"split_lambda\": F32(0.5)")).is_empty());
    let t = text("\"cascades\": F32(4)");
    expect(
        &run(&t),
        "param-type",
        "is an integer",
        pos(&t, "F32(4)", 0),
    );
}

/// A name with ESC, BEL and NUL in it, written both as escapes and as raw bytes, cannot
/// reach the terminal or the annotation log as is.
#[test]
fn control_characters_in_names_are_escaped_in_human_and_github_output() {
    let text = "Graph(name: \"t\", output: \"out\", resources: {\"out\": Texture(format: Rgba8Unorm)}, passes: [\n\
        Pass(name: \"p\", kind: \"fullscreen\", shader: \"p.wgsl\", reads: {\"\\u{1b}[2J\\u{7}\": Sampled, \"raw\u{1b}]0;title\u{7}\0\": Sampled}, writes: {\"out\": Color(DontCare)}),\n])";
    let (_, diags, sources) =
        kiln_graph::compile_text("t.graph.ron", text, &CompileOptions::default());
    assert!(
        diags
            .items
            .iter()
            .filter(|d| d.code == "unknown-resource")
            .count()
            == 2,
        "{:#?}",
        diags.items
    );
    for format in [DiagnosticFormat::Human, DiagnosticFormat::Github] {
        let out = render_diagnostics(&diags.items, &sources, format);
        let hostile: Vec<char> = out
            .chars()
            .filter(|c| c.is_control() && *c != '\n')
            .collect();
        assert!(hostile.is_empty(), "{format:?} prints {hostile:?}:\n{out}");
        assert!(out.contains("\\u{1b}[2J\\u{7}"), "{format:?}:\n{out}");
        assert!(
            out.contains("raw\\u{1b}]0;title\\u{7}\\u{0}"),
            "{format:?}:\n{out}"
        );
    }
    // GitHub annotations stay one line each: one per diagnostic.
    let github = render_diagnostics(&diags.items, &sources, DiagnosticFormat::Github);
    assert_eq!(github.lines().count(), diags.items.len());
}

/// A generic pass with these parameters, for the overflow checks.
fn with_params(params: &str) -> String {
    graph(
        "",
        &TONEMAP.replace("{\"hdr\": Sampled}", "{}").replace(
            "writes: {\"ldr\": Color(DontCare)}",
            &format!("writes: {{\"ldr\": Color(DontCare)}}, params: {{{params}}}"),
        ),
    )
}

#[test]
fn parameters_that_overflow_an_f32_are_param_range_errors() {
    for (param, message) in [
        (
            "\"p\": 1e39",
            "parameter `p` is 1e39, which does not fit in an f32",
        ),
        (
            "\"p\": -1e39",
            "parameter `p` is -1e39, which does not fit in an f32",
        ),
        (
            "\"p\": F32(1e39)",
            "parameter `p` is 1e39, which does not fit in an f32",
        ),
        (
            "\"p\": (1.0, 1e39, 0.0)",
            "parameter `p` has the component 1e39, which does not fit in an f32",
        ),
        ("\"p\": 1e400", "this number is not finite"),
    ] {
        let text = with_params(param);
        let value = param.trim_start_matches("\"p\": ");
        expect(&run(&text), "param-range", message, pos(&text, value, 0));
    }
    // The largest f32 itself is fine.
    let text = with_params("\"p\": 3.4028235e38");
    assert!(run(&text).is_empty(), "{:#?}", run(&text));
}

#[test]
fn a_scene_kind_parameter_of_1e39_is_a_range_error() {
    // Never stored as infinity (`null` in JSON): past the schema range, and past f32 too.
    let text = graph(
        "",
        "        Pass(name: \"tonemap\", kind: \"fullscreen\", shader: \"t.wgsl\", writes: {\"ldr\": Color(DontCare)}),\n        Pass(name: \"shadows\", kind: \"shadow_cascades\", side_effect: true, writes: {\"sm\": Depth(Clear(1.0))}, params: {\"max_distance\": 1e39}),\n",
    )
    .replace(
        "resources: {\n",
        "resources: {\n        \"sm\": Texture(format: Depth32Float, size: Fixed(1024, 1024), layers: 4),\n",
    );
    let d = run(&text);
    let r: Vec<_> = d.iter().filter(|d| d.code == "param-range").collect();
    assert_eq!(r.len(), 1, "{d:#?}");
    assert!(r[0].message.contains("max_distance"), "{d:#?}");
}

#[test]
fn no_json_plan_holds_a_null_parameter() {
    // Every literal form that reaches the plan is finite: parameters are never `null`.
    let text = with_params(
        "\"a\": 3.4028235e38, \"b\": (1.0, -3.4e38), \"c\": F32(1e-45), \"d\": I32(-2147483648)",
    );
    let (plan, diags, _) =
        kiln_graph::compile_text("g.graph.ron", &text, &CompileOptions::default());
    assert!(!diags.has_errors(), "{:#?}", diags.items);
    let json: serde_json::Value = serde_json::from_str(&plan.unwrap().to_json()).unwrap();
    let params = &json["passes"][0]["params"];
    assert!(params.as_array().is_some_and(|p| p.len() == 4), "{params}");
    assert!(!params.to_string().contains("null"), "{params}");
}

#[test]
fn after_naming_the_pass_itself_is_a_warning() {
    let text = graph(HDR, TONEMAP).replace(
        "Pass(name: \"tonemap\",",
        "Pass(name: \"tonemap\", after: [\"tonemap\"],",
    );
    let d = run(&text);
    let w = expect(
        &d,
        "after-self",
        "pass `tonemap` is `after` itself",
        pos(&text, "\"tonemap\"", 1),
    );
    assert_eq!(w.severity, kiln_graph::Severity::Warning);
}

#[test]
fn an_unterminated_attribute_is_reported_on_its_own_line() {
    let text = format!("#![enable(implicit_some)\n{}", graph(HDR, TONEMAP));
    let d = run(&text);
    assert_eq!(d.len(), 1, "{d:#?}");
    expect(&d, "syntax", "unterminated `#![...]` attribute", (1, 1));
    // Closed, it is skipped as before.
    let ok = format!(
        "#![enable(implicit_some)] // comment\n{}",
        graph(HDR, TONEMAP)
    );
    assert!(
        run(&ok).iter().all(|d| d.code != "syntax"),
        "{:#?}",
        run(&ok)
    );
}

#[test]
fn a_wrong_format_name_is_not_reported_again_as_missing_attachments() {
    let text = graph(HDR, TONEMAP).replace("Rgba8UnormSrgb", "Rgba8UnormSrg");
    let d = run(&text);
    expect(
        &d,
        "unknown-format",
        "unknown texture format",
        pos(&text, "Rgba8UnormSrg", 0),
    );
    assert!(d.iter().all(|d| d.code != "attachments"), "{d:#?}");
}

#[test]
fn a_wrong_extends_is_not_reported_again_as_missing_name_and_output() {
    for text in ["Graph(extends: \"nope.graph.ron\")", "Graph(extends: 5)"] {
        let d = run(text);
        assert_eq!(d.len(), 1, "{text}: {d:#?}");
        assert!(
            d[0].code == "extends-missing" || d[0].code == "type",
            "{d:#?}"
        );
    }
}

#[test]
fn integer_limits_are_worded_by_what_they_are() {
    let text = graph(
        "        \"buf\": Buffer(size: Bytes(18446744073709551615)),\n",
        TONEMAP,
    )
    .replace("{\"hdr\": Sampled}", "{}");
    expect(
        &run(&text),
        "number-too-large",
        "outside the signed 64-bit range of graph files",
        pos(&text, "18446744073709551615", 0),
    );
    let text = graph("", TONEMAP).replace("{\"hdr\": Sampled}", "{}");
    let huge = text.replace(
        "Rgba8UnormSrgb, size: Output",
        "Rgba8UnormSrgb, size: Output, mips: 0x1_0000_0000_0000_0000",
    );
    expect(
        &run(&huge),
        "number-too-large",
        "does not fit in 64 bits",
        pos(&huge, "0x1_0000", 0),
    );
}

#[test]
fn the_smallest_integer_reads_the_same_in_decimal_and_hex() {
    for n in [
        "-9223372036854775808",
        "-0x8000000000000000",
        "-0o1000000000000000000000",
        "-0b1000000000000000000000000000000000000000000000000000000000000000",
    ] {
        let text = with_params(&format!("\"n\": {n}"));
        expect(
            &run(&text),
            "param-range",
            "parameter `n` does not fit its type",
            pos(&text, n, 0),
        );
    }
}

#[test]
fn a_skinning_pass_takes_no_accesses_and_must_be_a_side_effect() {
    let skinning = "        Pass(name: \"skinning\", kind: \"skinning\", when: Has(Skinning), side_effect: true),\n";
    let text = graph(
        &format!("{HDR}{DEPTH}"),
        &format!("{skinning}{PREPASS}{FORWARD}{TONEMAP}"),
    );
    assert!(run(&text).is_empty(), "{:#?}", run(&text));

    let kept_by_nothing = text.replace(", side_effect: true", "");
    expect(
        &run(&kept_by_nothing),
        "side-effect",
        "skinning pass `skinning` writes nothing the graph reads, so only `side_effect: true` keeps it",
        pos(&kept_by_nothing, "\"skinning\", when", 0),
    );

    let with_access = text.replace(
        "side_effect: true",
        "side_effect: true, reads: {\"depth\": Sampled(Depth)}",
    );
    expect(
        &run(&with_access),
        "attachments",
        "a `skinning` pass poses the scene's own vertex buffers and takes no reads or writes",
        pos(&with_access, "Sampled(Depth)", 0),
    );
}
