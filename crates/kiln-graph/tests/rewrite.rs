//! The span-preserving rewriter on the shipped graphs and scenes: every value can be set to
//! its own text without a byte changing, an edit changes only the lines of what it touches,
//! hostile input is refused without a panic, and random edit sequences on random graphs,
//! written in varied styles, read back as the same edits made on a model of the graph.

use kiln_graph::desc::{GraphDesc, ParamLiteral};
use kiln_graph::source::FileId;
use kiln_graph::syntax::{self, RewriteError, Step, Value, ValueKind, insert, remove, set};
use kiln_graph::{Diagnostics, Sources, parse_graph_text};
use proptest::prelude::*;
use std::ops::Range;
use std::path::{Path, PathBuf};

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Every `*.graph.ron` in `graphs/` and `*.scene.ron` in `assets/scenes/`, with its text.
fn shipped_files() -> Vec<(PathBuf, String)> {
    let mut out = Vec::new();
    for (dir, suffix) in [("graphs", ".graph.ron"), ("assets/scenes", ".scene.ron")] {
        let mut found = 0;
        for entry in std::fs::read_dir(repo().join(dir)).unwrap() {
            let path = entry.unwrap().path();
            if path.to_string_lossy().ends_with(suffix) {
                let text = std::fs::read_to_string(&path).unwrap();
                out.push((path, text));
                found += 1;
            }
        }
        assert!(found >= 3, "only {found} files in {dir}");
    }
    out.sort();
    out
}

fn forward_plus() -> String {
    std::fs::read_to_string(repo().join("graphs/forward_plus.graph.ron")).unwrap()
}

fn tree(text: &str) -> Value {
    syntax::parse(text, FileId(0)).unwrap()
}

fn desc(text: &str) -> GraphDesc {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = parse_graph_text("graphs/edited.graph.ron", text, &mut sources, &mut diags);
    desc.unwrap_or_else(|| panic!("edited graph does not load: {diags:?}\n{text}"))
}

fn field(name: &str) -> Step {
    Step::Field(name.into())
}

fn key(k: &str) -> Step {
    Step::Key(k.into())
}

/// Every value that holds no other (numbers, strings, names), with its path and span.
fn leaves(root: &Value) -> Vec<(Vec<Step>, Range<usize>)> {
    let mut out = Vec::new();
    let mut stack = vec![(Vec::new(), root)];
    while let Some((path, v)) = stack.pop() {
        let mut children: Vec<(Step, &Value)> = Vec::new();
        match &v.kind {
            ValueKind::List(items) | ValueKind::Tuple { items, .. } => {
                children.extend(items.iter().enumerate().map(|(i, x)| (Step::Index(i), x)))
            }
            ValueKind::Struct { fields, .. } => children.extend(
                fields
                    .iter()
                    .map(|f| (Step::Field(f.name.value.clone()), &f.value)),
            ),
            ValueKind::Map(entries) => {
                for (k, x) in entries {
                    let ValueKind::Str(k) = &k.kind else {
                        panic!("shipped maps have string keys")
                    };
                    children.push((Step::Key(k.clone()), x));
                }
            }
            _ => out.push((path.clone(), v.span.start as usize..v.span.end as usize)),
        }
        for (step, child) in children {
            let mut p = path.clone();
            p.push(step);
            stack.push((p, child));
        }
    }
    out
}

/// The index of the pass named `name` in the file's `passes` list.
fn pass_index(text: &str, name: &str) -> usize {
    let doc = tree(text);
    let ValueKind::Struct { fields, .. } = &doc.kind else {
        panic!("not a graph")
    };
    let passes = fields.iter().find(|f| f.name.value == "passes").unwrap();
    let ValueKind::List(items) = &passes.value.kind else {
        panic!("passes is not a list")
    };
    items
        .iter()
        .position(|p| {
            let ValueKind::Struct { fields, .. } = &p.kind else {
                return false;
            };
            fields
                .iter()
                .any(|f| f.name.value == "name" && f.value.kind == ValueKind::Str(name.into()))
        })
        .unwrap_or_else(|| panic!("no pass {name}"))
}

/// The lines (0-based, end exclusive) that the pass at `index` is written on.
fn pass_lines(text: &str, index: usize) -> Range<usize> {
    let doc = tree(text);
    let ValueKind::Struct { fields, .. } = &doc.kind else {
        panic!("not a graph")
    };
    let passes = fields.iter().find(|f| f.name.value == "passes").unwrap();
    let ValueKind::List(items) = &passes.value.kind else {
        panic!("passes is not a list")
    };
    let span = items[index].span;
    line_of(text, span.start as usize)..line_of(text, span.end as usize) + 1
}

fn line_of(text: &str, byte: usize) -> usize {
    text.as_bytes()[..byte]
        .iter()
        .filter(|&&c| c == b'\n')
        .count()
}

/// Whether every line of `old` outside `touched` (line numbers in `old`) is in `new`
/// unchanged, in the same order, with the touched lines replaced by whatever the edit
/// wrote. The comparison the minimal-diff tests use.
fn outside_unchanged(old: &str, new: &str, touched: Range<usize>) -> Result<(), String> {
    let old_lines: Vec<&str> = old.split('\n').collect();
    let new_lines: Vec<&str> = new.split('\n').collect();
    let after = old_lines.len() - touched.end;
    if new_lines.len() < touched.start + after {
        return Err(format!(
            "{} lines left of {}",
            new_lines.len(),
            old_lines.len()
        ));
    }
    for (i, line) in old_lines[..touched.start].iter().enumerate() {
        if new_lines[i] != *line {
            return Err(format!(
                "line {} changed: {:?} -> {:?}",
                i + 1,
                line,
                new_lines[i]
            ));
        }
    }
    let new_after = &new_lines[new_lines.len() - after..];
    for (i, line) in old_lines[touched.end..].iter().enumerate() {
        if new_after[i] != *line {
            return Err(format!(
                "line {} changed: {:?} -> {:?}",
                touched.end + i + 1,
                line,
                new_after[i]
            ));
        }
    }
    Ok(())
}

/// The numbers of the lines that differ between two texts of the same line count; every
/// line when the counts differ.
fn differing_lines(old: &str, new: &str) -> Vec<usize> {
    let old_lines: Vec<&str> = old.lines().collect();
    let new_lines: Vec<&str> = new.lines().collect();
    if old_lines.len() != new_lines.len() {
        return (0..old_lines.len().max(new_lines.len())).collect();
    }
    (0..old_lines.len())
        .filter(|&i| old_lines[i] != new_lines[i])
        .collect()
}

fn param<'d>(desc: &'d GraphDesc, pass: &str, name: &str) -> Option<&'d ParamLiteral> {
    let pass = desc.passes.iter().find(|p| &*p.name.value == pass)?;
    pass.params
        .iter()
        .find(|p| p.name.value == name)
        .map(|p| &p.value.value)
}

fn pass_names(desc: &GraphDesc) -> Vec<String> {
    desc.passes
        .iter()
        .map(|p| p.name.value.to_string())
        .collect()
}

#[test]
fn every_shipped_graph_and_scene_parses() {
    for (path, text) in shipped_files() {
        if let Err(d) = syntax::parse(&text, FileId(0)) {
            panic!("{}: {d:?}", path.display());
        }
    }
}

#[test]
fn setting_every_leaf_to_its_own_text_changes_no_byte() {
    let files = shipped_files();
    let jobs: Vec<(&Path, &str, Vec<Step>, Range<usize>)> = files
        .iter()
        .flat_map(|(path, text)| {
            leaves(&tree(text))
                .into_iter()
                .map(move |(steps, span)| (path.as_path(), text.as_str(), steps, span))
        })
        .collect();
    assert!(
        jobs.len() > 4000,
        "only {} leaves in the shipped files",
        jobs.len()
    );
    // Each check parses its file twice; the checks are spread over the cores.
    let threads = std::thread::available_parallelism().map_or(2, |n| n.get());
    let chunk = jobs.len().div_ceil(threads);
    std::thread::scope(|scope| {
        for part in jobs.chunks(chunk) {
            scope.spawn(move || {
                for (path, text, steps, span) in part {
                    let out = set(text, steps, &text[span.clone()])
                        .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
                    assert!(
                        out == *text,
                        "{}: setting {steps:?} to its own text changed the file",
                        path.display()
                    );
                }
            });
        }
    });
}

/// The byte comparison above catches a writer that re-serializes: one that writes the
/// value back but re-indents one untouched line, or one that prints the whole tree anew.
#[test]
fn byte_identity_catches_a_reserializing_writer() {
    let text = forward_plus();
    let path = [
        field("passes"),
        Step::Index(pass_index(&text, "tonemap")),
        field("params"),
        key("exposure_ev"),
    ];
    let honest = set(&text, &path, "0.0").unwrap();
    assert_eq!(honest, text);
    let reformatted = honest.replacen(
        "        Pass(\n            name: \"sky\"",
        "        Pass(\n          name: \"sky\"",
        1,
    );
    assert_ne!(
        reformatted, honest,
        "the reformatting writer changed something"
    );
    assert!(
        reformatted != text,
        "a re-indented untouched line is caught"
    );
    let reprinted = ron::ser::to_string_pretty(
        &ron::from_str::<ron::Value>(&text).unwrap(),
        ron::ser::PrettyConfig::default(),
    )
    .unwrap();
    assert!(reprinted != text, "a re-serialized file is caught");
    // The line comparison of the minimal-diff tests catches the one re-indented line.
    let line = line_of(&text, text.find("\"exposure_ev\"").unwrap());
    assert!(outside_unchanged(&text, &honest, line..line + 1).is_ok());
    assert!(outside_unchanged(&text, &reformatted, line..line + 1).is_err());
    // And so does the one-line count of `editing_one_parameter_changes_one_line`.
    let edited = set(&text, &path, "1.5").unwrap();
    assert_eq!(differing_lines(&text, &edited), [line]);
    let edited_and_reformatted = edited.replacen("name: \"sky\"", "name:  \"sky\"", 1);
    assert_eq!(differing_lines(&text, &edited_and_reformatted).len(), 2);
    assert!(differing_lines(&text, &reprinted).len() > 100);
}

#[test]
fn editing_one_parameter_changes_one_line() {
    let text = forward_plus();
    let cases = [
        ("tonemap", "exposure_ev", "1.5", ParamLiteral::Float(1.5)),
        ("shadows", "split_lambda", "0.6", ParamLiteral::Float(0.6)),
        ("gtao", "steps", "8", ParamLiteral::Int(8)),
        (
            "transparent",
            "transparent",
            "false",
            ParamLiteral::Bool(false),
        ),
    ];
    for (pass, name, value, expected) in cases {
        let path = [
            field("passes"),
            Step::Index(pass_index(&text, pass)),
            field("params"),
            key(name),
        ];
        let out = set(&text, &path, value).unwrap();
        let differing = differing_lines(&text, &out);
        assert_eq!(
            differing.len(),
            1,
            "{pass}.{name}: lines {differing:?} differ"
        );
        let line = text.lines().nth(differing[0]).unwrap();
        assert!(line.contains(&format!("\"{name}\"")), "{line}");
        let edited = desc(&out);
        assert_eq!(param(&edited, pass, name), Some(&expected));
        let before = desc(&text);
        for p in &before.passes {
            for q in &p.params {
                if (&*p.name.value, q.name.value.as_str()) != (pass, name) {
                    assert_eq!(
                        param(&edited, &p.name.value, &q.name.value),
                        Some(&q.value.value)
                    );
                }
            }
        }
    }
}

#[test]
fn a_param_goes_into_a_pass_without_params() {
    let text = forward_plus();
    let index = pass_index(&text, "sky");
    let touched = pass_lines(&text, index);
    let out = set(
        &text,
        &[
            field("passes"),
            Step::Index(index),
            field("params"),
            key("sun_disc"),
        ],
        "1.0",
    )
    .unwrap_err();
    assert!(
        matches!(out, RewriteError::NotFound { .. }),
        "no params map to add a key to"
    );
    let out = set(
        &text,
        &[field("passes"), Step::Index(index), field("params")],
        "{\"sun_disc\": 1.0}",
    )
    .unwrap();
    assert_eq!(
        param(&desc(&out), "sky", "sun_disc"),
        Some(&ParamLiteral::Float(1.0))
    );
    outside_unchanged(&text, &out, touched.clone()).unwrap();
    assert!(
        out.contains("            writes: {\"hdr\": Color(Load)},\n            params: {\"sun_disc\": 1.0},\n        ),"),
        "a line of its own before the closing paren, indented like its siblings"
    );
    // And into the single-line bloom passes, on their last line.
    let index = pass_index(&text, "bloom_down_2");
    let out = set(
        &text,
        &[field("passes"), Step::Index(index), field("params")],
        "{\"karis\": false}",
    )
    .unwrap();
    assert_eq!(
        param(&desc(&out), "bloom_down_2", "karis"),
        Some(&ParamLiteral::Bool(false))
    );
    outside_unchanged(&text, &out, pass_lines(&text, index)).unwrap();
    assert!(out.contains("writes: {\"bloom_2\": Color(DontCare)}, params: {\"karis\": false}),\n"));
}

#[test]
fn removing_a_pass_removes_its_lines_and_comments() {
    let text = forward_plus();
    let before = pass_names(&desc(&text));
    for name in ["sky", "fog_inject", "bloom_up_3", "tonemap", "prepass"] {
        let index = pass_index(&text, name);
        let touched = pass_lines(&text, index);
        let out = remove(&text, &[field("passes"), Step::Index(index)]).unwrap();
        let mut expected = before.clone();
        expected.remove(index);
        assert_eq!(pass_names(&desc(&out)), expected);
        outside_unchanged(&text, &out, touched.clone()).unwrap();
        assert_eq!(
            out.lines().count(),
            text.lines().count() - touched.len(),
            "{name}: exactly its lines go"
        );
    }
}

#[test]
fn inserting_a_pass_adds_its_lines_only() {
    let text = forward_plus();
    let before = pass_names(&desc(&text));
    let pass = "Pass(\n    name: \"vignette\",\n    kind: \"fullscreen\",\n    shader: \"vignette.wgsl\",\n    reads: {\"hdr_final\": Sampled},\n    writes: {\"ldr\": Color(DontCare)},\n    params: {\"strength\": 0.3},\n)";
    for at in [0, pass_index(&text, "sky"), before.len()] {
        let out = insert(&text, &[field("passes")], at, pass).unwrap();
        let edited = desc(&out);
        let mut expected = before.clone();
        expected.insert(at, "vignette".into());
        assert_eq!(pass_names(&edited), expected);
        assert_eq!(
            param(&edited, "vignette", "strength"),
            Some(&ParamLiteral::Float(0.3))
        );
        // No line of the file changes; the pass's eight lines come in between.
        let line = if at < before.len() {
            pass_lines(&text, at).start
        } else {
            pass_lines(&text, at - 1).end
        };
        outside_unchanged(&text, &out, line..line).unwrap();
        assert_eq!(out.lines().count(), text.lines().count() + 8);
        assert!(out.contains("        Pass(\n            name: \"vignette\",\n"));
        assert!(out.contains("            params: {\"strength\": 0.3},\n        ),\n"));
    }
}

#[test]
fn scene_edits_keep_the_rest_of_the_scene() {
    let text = std::fs::read_to_string(repo().join("assets/scenes/courtyard.scene.ron")).unwrap();
    let entities = |t: &str| -> Vec<Value> {
        let ValueKind::Struct { fields, .. } = tree(t).kind else {
            panic!()
        };
        let f = fields
            .into_iter()
            .find(|f| f.name.value == "entities")
            .unwrap();
        let ValueKind::List(items) = f.value.kind else {
            panic!()
        };
        items
    };
    let n = entities(&text).len();
    // `crate_small` has `mesh: Cube()`: give the cube a size.
    let path = [
        field("entities"),
        Step::Index(4),
        field("mesh"),
        field("size"),
    ];
    let out = set(&text, &path, "(0.5, 0.5, 0.5)").unwrap();
    assert!(out.contains("mesh: Cube(size: (0.5, 0.5, 0.5)),"));
    // The pillar and its comment line go; the rest stays.
    let pillar = 7;
    let span = entities(&text)[pillar].span;
    let out = remove(&text, &[field("entities"), Step::Index(pillar)]).unwrap();
    assert_eq!(entities(&out).len(), n - 1);
    assert!(
        !out.contains("A pillar carrying a sphere"),
        "the comment above it goes with it"
    );
    let first = line_of(&text, span.start as usize) - 1;
    outside_unchanged(&text, &out, first..line_of(&text, span.end as usize) + 1).unwrap();
}

#[test]
fn hostile_paths_and_values_are_refused() {
    let text = forward_plus();
    let passes = [field("passes")];
    let n = pass_names(&desc(&text)).len();
    let refused = [
        set(&text, &[field("nothing"), field("x")], "1").map(|_| ()),
        set(
            &text,
            &[field("passes"), Step::Index(n), field("name")],
            "\"x\"",
        )
        .map(|_| ()),
        set(&text, &[field("passes"), Step::Index(usize::MAX)], "1").map(|_| ()),
        set(&text, &[field("passes"), key("x")], "1").map(|_| ()),
        set(&text, &[field("name"), field("x")], "1").map(|_| ()),
        set(&text, &[field("name")], "\"a\" \"b\"").map(|_| ()),
        set(&text, &[field("name")], "Pass(").map(|_| ()),
        set(&text, &[field("name")], "\u{0}").map(|_| ()),
        set(&text, &[field("name")], &"[".repeat(10_000)).map(|_| ()),
        insert(&text, &passes, n + 1, "1").map(|_| ()),
        insert(&text, &[field("resources")], 0, "1").map(|_| ()),
        remove(&text, &[field("passes"), Step::Index(n)]).map(|_| ()),
        remove(&text, &[]).map(|_| ()),
        set("", &[], "1").map(|_| ()),
        set("(a: 1", &[field("a")], "2").map(|_| ()),
    ];
    for (i, r) in refused.iter().enumerate() {
        assert!(r.is_err(), "case {i} was accepted");
    }
    // A value that parses alone but nests too deep where it lands.
    let deep = format!("{}1{}", "[".repeat(60), "]".repeat(60));
    let doc = format!("{}0{}", "[".repeat(10), "]".repeat(10));
    let path = vec![Step::Index(0); 9];
    assert!(matches!(
        set(&doc, &path, &deep),
        Err(RewriteError::WouldNotReadBack(_))
    ));
    assert!(set(&doc, &path, "[1]").is_ok());
    // At the parser's nesting limit an edit still works; past it the text is refused
    // before anything recurses over it.
    let limit = syntax::MAX_DEPTH;
    let at_limit = format!("{}0{}", "[".repeat(limit), "]".repeat(limit));
    let out = set(&at_limit, &vec![Step::Index(0); limit], "1").unwrap();
    assert_eq!(out, at_limit.replace('0', "1"));
    let too_deep = "[".repeat(100_000);
    assert!(matches!(
        set(&too_deep, &[Step::Index(0)], "1"),
        Err(RewriteError::Unreadable { .. })
    ));
}

#[test]
fn unicode_and_crlf_text_is_edited_in_place() {
    let text = "// Ünïcödé 😀\r\nScene(\r\n    names: {\"größe\": \"日本\", \"b\": 1},\r\n    list: [\r\n        \"é\",\r\n    ],\r\n)\r\n";
    let out = set(text, &[field("names"), key("größe")], "\"ß😀\"").unwrap();
    assert_eq!(out, text.replace("\"日本\"", "\"ß😀\""));
    let out = insert(text, &[field("list")], 1, "\"ü\"").unwrap();
    assert_eq!(
        out,
        text.replace("        \"é\",\r\n", "        \"é\",\r\n        \"ü\",\r\n")
    );
    let out = set(text, &[field("extra")], "(\n    a: 1,\n)").unwrap();
    assert!(
        out.ends_with("    ],\r\n    extra: (\r\n        a: 1,\r\n    ),\r\n)\r\n"),
        "{out:?}"
    );
    let out = remove(text, &[field("list")]).unwrap();
    assert_eq!(
        out,
        "// Ünïcödé 😀\r\nScene(\r\n    names: {\"größe\": \"日本\", \"b\": 1},\r\n)\r\n"
    );
}

/// A parameter value of the model.
#[derive(Clone, Copy, Debug)]
enum Lit {
    Float(f64),
    Int(i64),
    Bool(bool),
}

impl Lit {
    fn text(self) -> String {
        match self {
            Lit::Float(x) => syntax::float_literal(x).unwrap(),
            Lit::Int(i) => i.to_string(),
            Lit::Bool(b) => b.to_string(),
        }
    }

    fn param(self) -> ParamLiteral {
        match self {
            Lit::Float(x) => ParamLiteral::Float(x),
            Lit::Int(i) => ParamLiteral::Int(i),
            Lit::Bool(b) => ParamLiteral::Bool(b),
        }
    }
}

#[derive(Clone, Debug)]
struct PassModel {
    name: String,
    params: Vec<(String, Lit)>,
    /// Whether the pass has a `params:` field (it may be `{}`).
    has_params: bool,
}

/// Layout choices, drawn one after another from a fixed random list.
struct Style<'a> {
    bits: &'a [bool],
    next: usize,
}

impl Style<'_> {
    fn pick(&mut self) -> bool {
        let b = self.bits[self.next % self.bits.len()];
        self.next += 1;
        b
    }
}

const PARAM_NAMES: [&str; 6] = ["exposure", "radius", "steps", "karis", "bias", "strength"];

fn float_text(x: f64, style: &mut Style) -> String {
    // Exponent notation reads back as the same float.
    if style.pick() {
        format!("{x:e}")
    } else {
        syntax::float_literal(x).unwrap()
    }
}

fn print_pass(pass: &PassModel, indent: &str, style: &mut Style) -> String {
    let multi_line = style.pick();
    let mut params: Vec<String> = pass
        .params
        .iter()
        .map(|(name, lit)| {
            let value = match lit {
                Lit::Float(x) => float_text(*x, style),
                other => other.text(),
            };
            format!("\"{name}\": {value}")
        })
        .collect();
    let inner = format!("{indent}    ");
    let params_text = if style.pick() && !params.is_empty() {
        let entry_indent = format!("{inner}    ");
        let trailing = style.pick();
        let last = params.len() - 1;
        for (i, p) in params.iter_mut().enumerate() {
            let comma = if i < last || trailing { "," } else { "" };
            let comment = if style.pick() { " // why" } else { "" };
            *p = format!("{entry_indent}{p}{comma}{comment}");
        }
        format!("{{\n{}\n{inner}}}", params.join("\n"))
    } else {
        format!("{{{}}}", params.join(", "))
    };
    let mut fields = vec![
        format!("name: \"{}\"", pass.name),
        "kind: \"fullscreen\"".to_string(),
        "writes: {\"r0\": Color(DontCare)}".to_string(),
    ];
    if pass.has_params {
        fields.push(format!("params: {params_text}"));
    }
    if multi_line {
        let comma = if style.pick() { "," } else { "" };
        format!(
            "Pass(\n{inner}{}{comma}\n{indent})",
            fields.join(&format!(",\n{inner}"))
        )
    } else {
        format!("Pass({})", fields.join(", "))
    }
}

fn print_graph(passes: &[PassModel], style: &mut Style) -> String {
    let mut out = String::from(
        "// A generated graph.\nGraph(\n    name: \"g\",\n    output: \"r0\",\n    resources: {\n        \"r0\": Texture(format: Rgba8Unorm, size: Output),\n    },\n",
    );
    if style.pick() {
        out.push_str("    passes: [\n");
        for pass in passes {
            if style.pick() {
                out.push_str(&format!("        // The {} pass.\n", pass.name));
            }
            out.push_str(&format!(
                "        {},\n",
                print_pass(pass, "        ", style)
            ));
            if style.pick() {
                out.push('\n');
            }
        }
        out.push_str("    ],\n");
    } else {
        let inline: Vec<String> = passes
            .iter()
            .map(|p| print_pass(p, "    ", style))
            .collect();
        out.push_str(&format!("    passes: [{}],\n", inline.join(", ")));
    }
    out.push_str(")\n");
    out
}

#[derive(Clone, Debug)]
enum Edit {
    SetParam { pass: usize, param: usize, to: Lit },
    InsertParam { pass: usize, name: usize, to: Lit },
    RemovePass { pass: usize },
    InsertPass { at: usize, params: Vec<Lit> },
}

fn lit() -> impl Strategy<Value = Lit> {
    prop_oneof![
        (proptest::num::f64::NORMAL | proptest::num::f64::SUBNORMAL | proptest::num::f64::ZERO)
            .prop_map(Lit::Float),
        (-1000.0..1000.0f64).prop_map(Lit::Float),
        any::<i64>().prop_map(Lit::Int),
        any::<bool>().prop_map(Lit::Bool),
    ]
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), any::<usize>(), lit()).prop_map(|(pass, param, to)| Edit::SetParam {
            pass,
            param,
            to
        }),
        (any::<usize>(), any::<usize>(), lit()).prop_map(|(pass, name, to)| Edit::InsertParam {
            pass,
            name,
            to
        }),
        any::<usize>().prop_map(|pass| Edit::RemovePass { pass }),
        (any::<usize>(), proptest::collection::vec(lit(), 0..3))
            .prop_map(|(at, params)| Edit::InsertPass { at, params }),
    ]
}

fn graph_model() -> impl Strategy<Value = Vec<PassModel>> {
    proptest::collection::vec(
        (proptest::collection::vec(lit(), 0..4), any::<bool>()),
        0..5,
    )
    .prop_map(|passes| {
        passes
            .into_iter()
            .enumerate()
            .map(|(i, (lits, has_params))| PassModel {
                name: format!("p{i}"),
                has_params: has_params || !lits.is_empty(),
                params: lits
                    .into_iter()
                    .enumerate()
                    .map(|(j, l)| (PARAM_NAMES[j].to_string(), l))
                    .collect(),
            })
            .collect()
    })
}

/// The spans of the passes, and of the `passes` list's brackets.
fn pass_spans(text: &str) -> (Range<usize>, Vec<Range<usize>>) {
    let doc = tree(text);
    let ValueKind::Struct { fields, .. } = &doc.kind else {
        panic!("not a graph")
    };
    let list = &fields
        .iter()
        .find(|f| f.name.value == "passes")
        .unwrap()
        .value;
    let ValueKind::List(items) = &list.kind else {
        panic!("passes is not a list")
    };
    let spans = items
        .iter()
        .map(|p| p.span.start as usize..p.span.end as usize)
        .collect();
    (list.span.start as usize..list.span.end as usize, spans)
}

/// The lines from the end of pass `before` (or the list's `[`) to the start of pass `after`
/// (or the list's `]`): what inserting or removing between them may touch.
fn lines_between(text: &str, before: Option<usize>, after: Option<usize>) -> Range<usize> {
    let (list, passes) = pass_spans(text);
    let from = before.map_or(list.start, |i| passes[i].end);
    let to = after.map_or(list.end - 1, |i| passes[i].start);
    line_of(text, from)..line_of(text, to) + 1
}

/// Make `edit` on the text and on the model; check the text outside what it touches.
fn apply(text: &str, model: &mut Vec<PassModel>, edit: &Edit, style: &mut Style) -> Option<String> {
    let passes = [field("passes")];
    let pass_path = |i: usize| vec![field("passes"), Step::Index(i)];
    match *edit {
        Edit::SetParam { pass, param, to } => {
            let pass = pass % model.len().max(1);
            let p = model.get_mut(pass)?;
            if p.params.is_empty() {
                return None;
            }
            let param = param % p.params.len();
            p.params[param].1 = to;
            let mut path = pass_path(pass);
            path.extend([field("params"), key(&p.params[param].0)]);
            let old = leaves(&tree(text))
                .into_iter()
                .find(|(steps, _)| *steps == path)
                .unwrap()
                .1;
            let out = set(text, &path, &to.text()).unwrap();
            assert_eq!(
                out,
                format!("{}{}{}", &text[..old.start], to.text(), &text[old.end..])
            );
            Some(out)
        }
        Edit::InsertParam { pass, name, to } => {
            let pass = pass % model.len().max(1);
            let p = model.get_mut(pass)?;
            let name = PARAM_NAMES
                .iter()
                .cycle()
                .skip(name % PARAM_NAMES.len())
                .take(PARAM_NAMES.len())
                .find(|n| p.params.iter().all(|(m, _)| m != *n))?
                .to_string();
            let mut path = pass_path(pass);
            let out = if p.has_params {
                path.extend([field("params"), key(&name)]);
                set(text, &path, &to.text()).unwrap()
            } else {
                path.push(field("params"));
                set(text, &path, &format!("{{\"{name}\": {}}}", to.text())).unwrap()
            };
            p.params.push((name, to));
            p.has_params = true;
            let span = &pass_spans(text).1[pass];
            let touched = line_of(text, span.start)..line_of(text, span.end) + 1;
            outside_unchanged(text, &out, touched).unwrap();
            Some(out)
        }
        Edit::RemovePass { pass } => {
            if model.is_empty() {
                return None;
            }
            let pass = pass % model.len();
            model.remove(pass);
            let out = remove(text, &pass_path(pass)).unwrap();
            let next = (pass + 1 < model.len() + 1).then_some(pass + 1);
            let touched = lines_between(text, pass.checked_sub(1), next);
            outside_unchanged(text, &out, touched).unwrap();
            Some(out)
        }
        Edit::InsertPass { at, ref params } => {
            let at = at % (model.len() + 1);
            let new = PassModel {
                name: format!("n{}", style.next),
                has_params: !params.is_empty(),
                params: params
                    .iter()
                    .enumerate()
                    .map(|(j, l)| (PARAM_NAMES[j].to_string(), *l))
                    .collect(),
            };
            let out = insert(text, &passes, at, &print_pass(&new, "", style)).unwrap();
            model.insert(at, new);
            let after = (at < model.len() - 1).then_some(at);
            let touched = lines_between(text, at.checked_sub(1), after);
            outside_unchanged(text, &out, touched).unwrap();
            Some(out)
        }
    }
}

fn check_against_model(text: &str, model: &[PassModel]) {
    let desc = desc(text);
    let names: Vec<&str> = model.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(pass_names(&desc), names, "{text}");
    for (pass, expected) in desc.passes.iter().zip(model) {
        let params: Vec<(&str, &ParamLiteral)> = pass
            .params
            .iter()
            .map(|p| (p.name.value.as_str(), &p.value.value))
            .collect();
        let wanted: Vec<(&str, ParamLiteral)> = expected
            .params
            .iter()
            .map(|(n, l)| (n.as_str(), l.param()))
            .collect();
        let wanted: Vec<(&str, &ParamLiteral)> = wanted.iter().map(|(n, l)| (*n, l)).collect();
        assert_eq!(params, wanted, "{}:\n{text}", expected.name);
    }
}

proptest! {
    #[test]
    fn random_edits_of_random_graphs_read_back_as_the_model(
        mut model in graph_model(),
        bits in proptest::collection::vec(any::<bool>(), 1..40),
        edits in proptest::collection::vec(edit(), 1..8),
    ) {
        let mut style = Style { bits: &bits, next: 0 };
        let mut text = print_graph(&model, &mut style);
        check_against_model(&text, &model);
        for edit in &edits {
            if let Some(out) = apply(&text, &mut model, edit, &mut style) {
                check_against_model(&out, &model);
                text = out;
            }
        }
    }

    /// Any finite float's literal reads back as the same bits, and stays a float.
    #[test]
    fn float_literals_read_back_exactly(x in any::<f64>()) {
        match syntax::float_literal(x) {
            Some(text) => {
                let back = syntax::parse(&text, FileId(0)).unwrap();
                let ValueKind::Float(y) = back.kind else {
                    panic!("{text} does not read as a float")
                };
                prop_assert_eq!(y.to_bits(), x.to_bits());
            }
            None => prop_assert!(!x.is_finite()),
        }
    }

    /// Any string's literal reads back as the same string.
    #[test]
    fn string_literals_read_back_exactly(s in any::<String>()) {
        let back = syntax::parse(&syntax::string_literal(&s), FileId(0)).unwrap();
        prop_assert_eq!(back.kind, ValueKind::Str(s));
    }

    /// Whatever the text, path and value, an edit returns text that parses, or an error.
    #[test]
    fn any_input_gives_parsing_text_or_an_error(
        text in "[\\[\\](){}:,\" a-z0-9.\\-/*\n\r\t#!é]{0,60}",
        value in "[\\[\\](){}:,\" a-z0-9.\\-/*\n]{0,12}",
        steps in proptest::collection::vec((0..3u8, 0..4usize, "[a-c]"), 0..4),
        index in 0..4usize,
    ) {
        let path: Vec<Step> = steps
            .into_iter()
            .map(|(kind, i, name)| match kind {
                0 => Step::Index(i),
                1 => Step::Field(name),
                _ => Step::Key(name),
            })
            .collect();
        for out in [
            set(&text, &path, &value),
            insert(&text, &path, index, &value),
            remove(&text, &path),
        ]
        .into_iter()
        .flatten()
        {
            prop_assert!(syntax::parse(&out, FileId(0)).is_ok());
        }
    }
}

/// A RON value to print with random trivia between its tokens.
#[derive(Clone, Debug)]
enum Ron {
    Int(i64),
    Str(String),
    Ident(&'static str),
    List(Vec<Ron>),
    Map(Vec<Ron>),
    /// At least one field: a struct without fields reads as an empty tuple.
    Struct(Option<&'static str>, Vec<Ron>),
    Tuple(Option<&'static str>, Vec<Ron>),
}

fn ron() -> impl Strategy<Value = Ron> {
    let leaf = prop_oneof![
        any::<i64>().prop_map(Ron::Int),
        "[a-zé ]{0,4}".prop_map(Ron::Str),
        prop_oneof![Just("A"), Just("Output")].prop_map(Ron::Ident),
    ];
    let name = prop_oneof![Just(None), Just(Some("Pass")), Just(Some("B"))];
    leaf.prop_recursive(4, 40, 4, move |inner| {
        prop_oneof![
            proptest::collection::vec(inner.clone(), 0..4).prop_map(Ron::List),
            proptest::collection::vec(inner.clone(), 0..4).prop_map(Ron::Map),
            (name.clone(), proptest::collection::vec(inner.clone(), 1..4))
                .prop_map(|(n, f)| Ron::Struct(n, f)),
            (name.clone(), proptest::collection::vec(inner, 0..3))
                .prop_map(|(n, i)| Ron::Tuple(n, i)),
        ]
    })
}

/// Trivia to put between tokens: nothing, blanks, line breaks, comments.
const TRIVIA: [&str; 9] = [
    "",
    " ",
    "\n    ",
    "\n",
    " /* c */ ",
    " // c\n    ",
    "\r\n  ",
    "\n\n        ",
    "\t",
];

struct Printer<'a> {
    picks: &'a [usize],
    next: usize,
    out: String,
}

impl Printer<'_> {
    fn pick(&mut self) -> usize {
        let p = self.picks[self.next % self.picks.len()];
        self.next += 1;
        p
    }

    fn trivia(&mut self) {
        let t = TRIVIA[self.pick() % TRIVIA.len()];
        self.out.push_str(t);
    }

    fn items(&mut self, open: char, close: char, items: &[Ron], label: impl Fn(usize) -> String) {
        self.out.push(open);
        for (i, item) in items.iter().enumerate() {
            self.trivia();
            self.out.push_str(&label(i));
            self.print(item);
            self.trivia();
            if i + 1 < items.len() || self.pick().is_multiple_of(2) {
                self.out.push(',');
            }
        }
        self.trivia();
        self.out.push(close);
    }

    fn print(&mut self, v: &Ron) {
        match v {
            Ron::Int(i) => self.out.push_str(&i.to_string()),
            Ron::Str(s) => self.out.push_str(&syntax::string_literal(s)),
            Ron::Ident(n) => self.out.push_str(n),
            Ron::List(items) => self.items('[', ']', items, |_| String::new()),
            Ron::Map(items) => self.items('{', '}', items, |i| format!("\"k{i}\": ")),
            Ron::Struct(name, fields) => {
                self.out.push_str(name.unwrap_or(""));
                self.items('(', ')', fields, |i| format!("f{i}: "));
            }
            Ron::Tuple(name, items) => {
                self.out.push_str(name.unwrap_or(""));
                self.items('(', ')', items, |_| String::new());
            }
        }
    }
}

/// Every value of the tree with its path, the root first.
fn all_paths(root: &Value) -> Vec<(Vec<Step>, Value)> {
    let mut out = vec![(Vec::new(), root.clone())];
    let mut i = 0;
    while i < out.len() {
        let (path, v) = out[i].clone();
        let children: Vec<(Step, &Value)> = match &v.kind {
            ValueKind::List(items) | ValueKind::Tuple { items, .. } => items
                .iter()
                .enumerate()
                .map(|(i, x)| (Step::Index(i), x))
                .collect(),
            ValueKind::Struct { fields, .. } => fields
                .iter()
                .map(|f| (Step::Field(f.name.value.clone()), &f.value))
                .collect(),
            ValueKind::Map(entries) => entries
                .iter()
                .filter_map(|(k, x)| match &k.kind {
                    ValueKind::Str(k) => Some((Step::Key(k.clone()), x)),
                    _ => None,
                })
                .collect(),
            _ => Vec::new(),
        };
        for (step, child) in children {
            let mut p = path.clone();
            p.push(step);
            out.push((p, child.clone()));
        }
        i += 1;
    }
    out
}

fn entry_count(v: &Value) -> usize {
    match &v.kind {
        ValueKind::List(items) | ValueKind::Tuple { items, .. } => items.len(),
        ValueKind::Struct { fields, .. } => fields.len(),
        ValueKind::Map(entries) => entries.len(),
        _ => 0,
    }
}

const NEW_VALUES: [&str; 8] = [
    "1",
    "-2.5e3",
    "\"s\\n\"",
    "[1,\n    2,\n]",
    "A(\n    x: 1,\n    y: [\n        \"a\",\n    ],\n)",
    "{}",
    "r#\"raw\nline\"#",
    "B(1, (2, 3))",
];

proptest! {
    /// On valid text with any trivia between its tokens, every edit at a path that exists
    /// succeeds, and the result holds the edit: the new value where it was put, one entry
    /// less where one was removed.
    #[test]
    fn edits_succeed_whatever_the_trivia(
        doc in ron(),
        picks in proptest::collection::vec(0..100usize, 1..30),
        node in any::<usize>(),
        value in 0..NEW_VALUES.len(),
        index in any::<usize>(),
    ) {
        let mut printer = Printer { picks: &picks, next: 0, out: String::new() };
        printer.print(&doc);
        let text = printer.out;
        let root = tree(&text);
        let paths = all_paths(&root);
        let (path, here) = &paths[node % paths.len()];
        let new_text = NEW_VALUES[value];
        let new_value = tree(new_text);
        let at = |out: &str, p: &[Step]| syntax::path::walk(&tree(out), p).unwrap().clone();

        let out = set(&text, path, new_text).unwrap();
        prop_assert!(at(&out, path).same_content(&new_value));
        let (start, end) = (here.span.start as usize, here.span.end as usize);
        prop_assert!(out.starts_with(&text[..start]) && out.ends_with(&text[end..]));

        if let Some((_, parent)) = path.split_last() {
            let out = remove(&text, path).unwrap();
            let before = entry_count(syntax::path::walk(&root, parent).unwrap());
            prop_assert_eq!(entry_count(&at(&out, parent)), before - 1);
        }
        match &here.kind {
            ValueKind::List(items) => {
                let i = index % (items.len() + 1);
                let out = insert(&text, path, i, new_text).unwrap();
                let mut p = path.clone();
                p.push(Step::Index(i));
                prop_assert!(at(&out, &p).same_content(&new_value));
                prop_assert_eq!(entry_count(&at(&out, path)), items.len() + 1);
            }
            ValueKind::Struct { .. } | ValueKind::Map(_) | ValueKind::Tuple { .. } => {
                let step = match &here.kind {
                    ValueKind::Map(_) => key("new"),
                    ValueKind::Tuple { items, .. } if !items.is_empty() => return Ok(()),
                    _ => field("new"),
                };
                let mut p = path.clone();
                p.push(step);
                let out = set(&text, &p, new_text).unwrap();
                prop_assert!(at(&out, &p).same_content(&new_value));
            }
            _ => {}
        }
    }
}
