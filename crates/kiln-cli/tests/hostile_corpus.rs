//! The hostile inputs of issue 13, through `kiln validate` and `kiln compile`: each gets an
//! error at the exact place in the file that causes it (or a clean pass), never a panic, a
//! hang, a raw control character or a byte of a file outside the project.

mod support;

use std::path::{Path, PathBuf};
use support::{code, kiln};

/// What a case expects: an error (or warning) with this code, starting where `needle`
/// first occurs in `file` (see [`line_col`]); or no error at all.
enum Expect {
    At {
        code: &'static str,
        file: &'static str,
        needle: &'static str,
    },
    Clean,
}

struct Case {
    name: &'static str,
    /// Files of the project, relative to its root; `g.graph.ron` is the graph checked.
    files: Vec<(&'static str, String)>,
    /// Made before running: symlinks (link, target) and FIFOs.
    links: Vec<(&'static str, PathBuf)>,
    fifos: Vec<&'static str>,
    /// Sparse files (path, length).
    sparse: Vec<(&'static str, u64)>,
    expect: Expect,
}

impl Case {
    fn new(name: &'static str, graph: String, expect: Expect) -> Case {
        Case {
            name,
            files: vec![("g.graph.ron", graph)],
            links: Vec::new(),
            fifos: Vec::new(),
            sparse: Vec::new(),
            expect,
        }
    }

    fn with_file(mut self, path: &'static str, text: &str) -> Case {
        self.files.push((path, text.to_string()));
        self
    }
}

fn at(code: &'static str, needle: &'static str) -> Expect {
    Expect::At {
        code,
        file: "g.graph.ron",
        needle,
    }
}

const OUT: &str = r#""ldr": Texture(format: Rgba8Unorm, size: Fixed(64, 64)),"#;
const PRESENT: &str = r#"Pass(name: "present", kind: "fullscreen", shader: "p.wgsl", writes: {"ldr": Color(DontCare)}),"#;

/// A graph with the output, `resources` and `passes` (then `present`).
fn graph(resources: &str, passes: &str) -> String {
    format!(
        "Graph(\n  name: \"g\",\n  output: \"ldr\",\n  resources: {{{OUT} {resources}}},\n  passes: [\n    {passes}\n    {PRESENT}\n  ],\n)\n"
    )
}

fn variant(extends: &str) -> String {
    format!("Graph(\n  extends: \"{extends}\",\n  name: \"v\",\n)\n")
}

fn shader_pass(shader: &str) -> String {
    graph(
        "",
        &format!(
            r#"Pass(name: "s", kind: "compute", shader: "{shader}", side_effect: true, writes: {{}}),"#
        ),
    )
}

fn with_params(params: &str) -> String {
    graph(
        "",
        &format!(
            r#"Pass(name: "s", kind: "fullscreen", shader: "p.wgsl", side_effect: true, writes: {{"x": Color(DontCare)}}, params: {{{params}}}),"#
        ),
    )
    .replace(OUT, &format!(r#"{OUT} "x": Texture(format: Rgba8Unorm),"#))
}

fn cases(outside: &Path) -> Vec<Case> {
    let secret = outside.join("secret.txt");
    let mut c = vec![
        Case::new("extends escapes to /etc/passwd", variant("../../../../../../../../etc/passwd"), at("path-outside-root", "\"../../")),
        Case::new("extends names /etc/passwd", variant("/etc/passwd"), at("path-outside-root", "\"/etc/passwd\"")),
        Case::new("extends names /dev/zero", variant("/dev/zero"), at("path-outside-root", "\"/dev/zero\"")),
        Case::new("extends names a directory", variant("bases"), at("not-a-file", "\"bases\"")).with_file("bases/keep", ""),
        Case::new("extends names a missing file", variant("nope.graph.ron"), at("extends-missing", "\"nope.graph.ron\"")),
        Case::new("extends names itself", variant("g.graph.ron"), at("extends-cycle", "\"g.graph.ron\"")),
        Case::new("extends with a wrong type", "Graph(extends: 5)\n".into(), at("type", "5")),
        Case::new("shader escapes the folder", shader_pass("../../etc/passwd"), at("shader-path", "\"../../etc/passwd\"")),
        Case::new("shader is absolute", shader_pass("/etc/passwd"), at("shader-path", "\"/etc/passwd\"")),
        Case::new("shader names a directory", shader_pass("post"), at("not-a-file", "\"post\"")).with_file("shaders/post/keep", ""),
        Case::new("parameter 1e39", with_params(r#""p": 1e39"#), at("param-range", "1e39")),
        Case::new("parameter F32(1e39)", with_params(r#""p": F32(1e39)"#), at("param-range", "F32(1e39)")),
        Case::new("vector component 1e39", with_params(r#""p": (1.0, 1e39, 0.0)"#), at("param-range", "(1.0, 1e39")),
        Case::new("parameter 1e400", with_params(r#""p": 1e400"#), at("param-range", "1e400")),
        Case::new("the smallest i64 in hex", with_params(r#""p": -0x8000000000000000"#), at("param-range", "-0x8000")),
        Case::new("Bytes(u64::MAX)", graph(r#""b": Buffer(size: Bytes(18446744073709551615)),"#, ""), at("number-too-large", "18446744073709551615")),
        Case::new("an integer past 64 bits", graph(r#""b": Buffer(size: Bytes(0x1_0000_0000_0000_0000)),"#, ""), at("number-too-large", "0x1_")),
        Case::new("after names the pass itself", graph("", r#"Pass(name: "s", kind: "fullscreen", shader: "p.wgsl", after: ["s"], side_effect: true, writes: {"x": Color(DontCare)}),"#).replace(OUT, &format!(r#"{OUT} "x": Texture(format: Rgba8Unorm),"#)), at("after-self", "\"s\"]")),
        Case::new("an unterminated attribute", format!("#![enable(implicit_some)\n{}", graph("", "")), at("syntax", "#![")),
        Case::new("a wrong format name", graph(r#""x": Texture(format: Rgba8Unorn),"#, r#"Pass(name: "s", kind: "fullscreen", shader: "p.wgsl", side_effect: true, writes: {"x": Color(DontCare)}),"#), at("unknown-format", "Rgba8Unorn")),
        Case::new("a 3D depth texture", graph(r#""v": Texture(format: Depth32Float, size: Fixed(8, 8), slices: 4, origin: Imported),"#, r#"Pass(name: "s", kind: "compute", shader: "c.wgsl", side_effect: true, reads: {"v": Sampled(Depth)}),"#), at("texture-dimension", "slices: |4")),
        Case::new("Rgba32Float with 4 samples", graph(r#""m": Texture(format: Rgba32Float, samples: 4),"#, r#"Pass(name: "s", kind: "fullscreen", shader: "p.wgsl", side_effect: true, writes: {"m": Color(DontCare)}),"#), at("samples", "samples: |4")),
        Case::new("an R8Uint resolve", graph(r#""m": Texture(format: R8Uint, samples: 4), "r": Texture(format: R8Uint),"#, r#"Pass(name: "s", kind: "fullscreen", shader: "p.wgsl", side_effect: true, writes: {"m": Color(DontCare), "r": Resolve}),"#), at("resolve", "Resolve")),
        Case::new("a format that needs a device feature", graph(r#""u": Texture(format: Rgba16Unorm, origin: Imported),"#, r#"Pass(name: "s", kind: "compute", shader: "c.wgsl", side_effect: true, reads: {"u": Sampled(UnfilterableFloat)}),"#), at("format-feature", "Rgba16Unorm")),
        Case::new("escape sequences in a name", graph("", "Pass(name: \"s\", kind: \"fullscreen\", shader: \"p.wgsl\", side_effect: true, reads: {\"\u{1b}[2J\u{1b}]0;x\u{7}\": Sampled}, writes: {}),"), at("unknown-resource", "\"\u{1b}[2J")),
        Case::new("brackets nested past the limit", format!("Graph(name: \"g\", output: \"ldr\", passes: [{}])", "[".repeat(200)), at("too-deep", Box::leak(format!("passes: {}|[", "[".repeat(63)).into_boxed_str()))),
        Case::new("a NUL byte in the text", graph("", "").replace("passes", "pas\0ses"), at("syntax", "\0")),
        Case::new("the decals ordering graph", graph(r#""hdr": Texture(format: Rgba16Float),"#, r#"Pass(name: "clear", kind: "fullscreen", shader: "p.wgsl", writes: {"hdr": Color(Clear((0.0, 0.0, 0.0, 1.0)))}),
    Pass(name: "decals", kind: "fullscreen", shader: "p.wgsl", after: ["transparent"], writes: {"hdr": Color(Load)}),
    Pass(name: "sky", kind: "fullscreen", shader: "p.wgsl", writes: {"hdr": Color(Load)}),
    Pass(name: "transparent", kind: "fullscreen", shader: "p.wgsl", when: Has(Transparency), after: ["sky"], writes: {"hdr": Color(Load)}),"#).replace(PRESENT, r#"Pass(name: "present", kind: "fullscreen", shader: "p.wgsl", reads: {"hdr": Sampled}, writes: {"ldr": Color(DontCare)}),"#), Expect::Clean),
    ];
    let mut link = Case::new(
        "extends through a symlink out of the project",
        variant("base.graph.ron"),
        at("path-outside-root", "\"base.graph.ron\""),
    );
    link.links.push(("base.graph.ron", secret.clone()));
    c.push(link);
    let mut link = Case::new(
        "shader through a symlink out of the folder",
        shader_pass("s.wgsl"),
        at("path-outside-root", "\"s.wgsl\""),
    );
    link.links.push(("shaders/s.wgsl", secret.clone()));
    c.push(link);
    let mut fifo = Case::new(
        "extends names a FIFO",
        variant("base.graph.ron"),
        at("not-a-file", "\"base.graph.ron\""),
    );
    fifo.fifos.push("base.graph.ron");
    c.push(fifo);
    let mut fifo = Case::new(
        "shader names a FIFO",
        shader_pass("s.wgsl"),
        at("not-a-file", "\"s.wgsl\""),
    );
    fifo.fifos.push("shaders/s.wgsl");
    c.push(fifo);
    let mut big = Case::new(
        "extends names a 17 MiB file",
        variant("base.graph.ron"),
        at("file-too-large", "\"base.graph.ron\""),
    );
    big.sparse.push(("base.graph.ron", 17 << 20));
    c.push(big);
    let mut big = Case::new(
        "shader is a 5 MiB file",
        shader_pass("s.wgsl"),
        at("file-too-large", "\"s.wgsl\""),
    );
    big.sparse.push(("shaders/s.wgsl", 5 << 20));
    c.push(big);
    let mut import = Case::new(
        "an import through a symlink out of the folder",
        shader_pass("s.wgsl"),
        Expect::At {
            code: "path-outside-root",
            file: "shaders/s.wgsl",
            needle: "#import |lib",
        },
    )
    .with_file(
        "shaders/s.wgsl",
        "#import lib::evil::thing\n@compute @workgroup_size(1) fn main() { thing(); }\n",
    );
    import.links.push(("shaders/lib", outside.to_path_buf()));
    c.push(import);
    c
}

/// 1-based line and column of the first `needle` in `text`; with a `|` in it, of the
/// text after the `|` (`"samples: |4"` is the 4).
fn line_col(text: &str, needle: &str) -> (u64, u64) {
    let (before_mark, _) = needle.split_once('|').unwrap_or(("", needle));
    let whole = needle.replacen('|', "", 1);
    let at = text
        .find(&whole)
        .unwrap_or_else(|| panic!("`{needle:?}` in {text}"))
        + before_mark.len();
    let before = &text[..at];
    let line = before.matches('\n').count() as u64 + 1;
    let col = before[before.rfind('\n').map_or(0, |i| i + 1)..]
        .chars()
        .count() as u64
        + 1;
    (line, col)
}

fn make(dir: &Path, case: &Case) -> bool {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir.join("shaders")).unwrap();
    for (path, text) in &case.files {
        let p = dir.join(path);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, text).unwrap();
    }
    for (path, len) in &case.sparse {
        std::fs::File::create(dir.join(path))
            .unwrap()
            .set_len(*len)
            .unwrap();
    }
    #[cfg(unix)]
    for (link, target) in &case.links {
        std::os::unix::fs::symlink(target, dir.join(link)).unwrap();
    }
    for fifo in &case.fifos {
        let made = std::process::Command::new("mkfifo")
            .arg(dir.join(fifo))
            .status();
        if !made.is_ok_and(|s| s.success()) {
            return false;
        }
    }
    cfg!(unix) || case.links.is_empty()
}

#[test]
fn every_hostile_input_gets_a_spanned_error_or_a_clean_pass() {
    let base = std::env::temp_dir().join(format!("kiln-corpus-{}", std::process::id()));
    let outside = base.join("outside");
    std::fs::create_dir_all(&outside).unwrap();
    std::fs::write(outside.join("secret.txt"), "SECRET-BYTES\n").unwrap();
    std::fs::write(outside.join("evil.wgsl"), "SECRET-BYTES\n").unwrap();
    let outside = std::fs::canonicalize(&outside).unwrap();
    let passwd = std::fs::read_to_string("/etc/passwd")
        .ok()
        .and_then(|t| t.lines().next().map(String::from));
    let cases = cases(&outside);
    assert!(cases.len() >= 30, "{} cases", cases.len());
    let mut checked = 0;
    for (i, case) in cases.iter().enumerate() {
        let dir = base.join(format!("case{i}"));
        if !make(&dir, case) {
            eprintln!("skipped on this system: {}", case.name);
            continue;
        }
        let graph = dir.join("g.graph.ron");
        let graph = graph.to_str().unwrap();
        for args in [
            vec!["validate", "--format", "json", graph],
            vec![
                "compile",
                "--diagnostics",
                "json",
                "--format",
                "json",
                graph,
            ],
        ] {
            let o = kiln(&args);
            let what = format!("{} ({})", case.name, args[0]);
            let out = String::from_utf8_lossy(&o.stdout).into_owned();
            let err = String::from_utf8_lossy(&o.stderr).into_owned();
            assert!(
                matches!(code(&o), 0 | 1),
                "{what}: exit {}: {err}",
                code(&o)
            );
            assert!(
                !out.contains("SECRET-BYTES") && !err.contains("SECRET-BYTES"),
                "{what}: {out}{err}"
            );
            if let Some(first) = &passwd {
                assert!(
                    !out.contains(first.as_str()) && !err.contains(first.as_str()),
                    "{what}: {out}{err}"
                );
            }
            // validate prints the JSON diagnostics on stdout, compile on stderr.
            let json = if args[0] == "validate" { &out } else { &err };
            let diags: Vec<serde_json::Value> = serde_json::from_str(json.trim())
                .unwrap_or_else(|e| panic!("{what}: not JSON ({e}): {json}"));
            for d in diags.iter().filter(|d| d["severity"] == "error") {
                assert!(
                    d["line"].is_u64() && d["column"].is_u64(),
                    "{what}: unspanned {d}"
                );
            }
            let errors = diags.iter().filter(|d| d["severity"] == "error").count();
            match &case.expect {
                Expect::Clean => {
                    assert_eq!(code(&o), 0, "{what}: {json}");
                    assert_eq!(errors, 0, "{what}: {json}");
                }
                Expect::At {
                    code: want,
                    file,
                    needle,
                } => {
                    let text = std::fs::read_to_string(dir.join(file)).unwrap();
                    let (line, column) = line_col(&text, needle);
                    let found = diags.iter().any(|d| {
                        d["code"] == *want
                            && d["file"].as_str().is_some_and(|f| f.ends_with(file))
                            && d["line"] == line
                            && d["column"] == column
                    });
                    assert!(
                        found,
                        "{what}: no `{want}` at {file}:{line}:{column} in {json}"
                    );
                }
            }
        }
        checked += 1;
    }
    let _ = std::fs::remove_dir_all(&base);
    assert!(checked >= 30, "only {checked} cases ran");
}
