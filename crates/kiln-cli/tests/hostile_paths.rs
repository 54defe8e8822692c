//! Graph files from strangers, through the `kiln` binary: `validate` and `compile` refuse
//! the same paths, at the graph's own line and column, and show nothing of a refused file.

mod support;

use std::path::PathBuf;
use support::{code, kiln, stderr, stdout};

/// A fresh folder for one test, under the system's temporary folder.
fn folder(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("kiln-hostile-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::canonicalize(dir).unwrap()
}

const BASE: &str = r#"Graph(name: "base", output: "out", resources: {"out": Texture(format: Rgba8Unorm)},
    passes: [Pass(name: "p", kind: "fullscreen", shader: "tonemap.wgsl", entry: "fs_main", writes: {"out": Color(DontCare)})])"#;

fn variant(extends: &str) -> String {
    format!("Graph(\n  extends: \"{extends}\",\n  name: \"v\",\n)\n")
}

fn with_shader(shader: &str) -> String {
    format!(
        "Graph(name: \"g\", output: \"out\", resources: {{\"out\": Texture(format: Rgba8Unorm)}},\n  passes: [\n    Pass(name: \"p\", kind: \"fullscreen\", shader: \"{shader}\", writes: {{\"out\": Color(DontCare)}}),\n  ])\n"
    )
}

fn first_line_of_passwd() -> Option<String> {
    std::fs::read_to_string("/etc/passwd")
        .ok()
        .and_then(|t| t.lines().next().map(String::from))
}

#[test]
fn extends_to_etc_passwd_is_an_error_at_the_extends_in_validate_and_compile() {
    let dir = folder("passwd");
    let graph = dir.join("v.graph.ron");
    std::fs::write(&graph, variant("../../../../../../../../etc/passwd")).unwrap();
    let path = graph.to_str().unwrap();
    for args in [
        vec!["validate", path],
        vec!["validate", path, "--format", "github"],
        vec!["compile", path],
        vec!["compile", path, "--format", "json", "--diagnostics", "json"],
    ] {
        let out = kiln(&args);
        let all = stdout(&out) + &stderr(&out);
        assert_eq!(code(&out), 1, "{args:?}: {all}");
        assert!(all.contains("path-outside-root"), "{args:?}: {all}");
        // Line 2, column 12: the string after `extends:`.
        assert!(
            all.contains("v.graph.ron:2:12")
                || all.contains("line=2,col=12")
                || all.contains("\"line\": 2"),
            "{args:?}: {all}"
        );
        // The variant's own `name` is there and its `output` comes from the base: no
        // knock-on errors about either.
        assert!(!all.contains("missing-field"), "{args:?}: {all}");
        if let Some(first) = first_line_of_passwd() {
            assert!(!all.contains(&first), "{args:?} shows /etc/passwd: {all}");
        }
    }
}

#[cfg(unix)]
#[test]
fn extends_to_dev_zero_is_refused_at_once() {
    let dir = folder("zero");
    let graph = dir.join("v.graph.ron");
    std::fs::write(&graph, variant("/dev/zero")).unwrap();
    let out = kiln(&["validate", graph.to_str().unwrap()]);
    assert_eq!(code(&out), 1);
    assert!(
        stderr(&out).contains("path-outside-root"),
        "{}",
        stderr(&out)
    );
    // With the whole file system as the root, it is still no regular file.
    let out = kiln(&["validate", graph.to_str().unwrap(), "--root", "/"]);
    assert_eq!(code(&out), 1);
    assert!(stderr(&out).contains("not-a-file"), "{}", stderr(&out));
    assert!(stderr(&out).contains("a device"), "{}", stderr(&out));
}

#[test]
fn compile_checks_shader_paths_like_validate() {
    let dir = folder("shader-path");
    let graph = dir.join("g.graph.ron");
    std::fs::write(&graph, with_shader("../../etc/passwd")).unwrap();
    for command in ["validate", "compile"] {
        let out = kiln(&[command, graph.to_str().unwrap()]);
        assert_eq!(code(&out), 1, "{command}: {}", stderr(&out));
        assert!(
            stderr(&out).contains("shader-path"),
            "{command}: {}",
            stderr(&out)
        );
        assert!(
            stderr(&out).contains("g.graph.ron:3:49"),
            "{command}: {}",
            stderr(&out)
        );
        // No plan naming the path.
        assert!(
            !stdout(&out).contains("passwd"),
            "{command}: {}",
            stdout(&out)
        );
    }
}

#[test]
fn a_shader_path_naming_a_directory_is_an_error_with_a_place() {
    let dir = folder("shader-dir");
    std::fs::create_dir_all(dir.join("shaders/post")).unwrap();
    let graph = dir.join("g.graph.ron");
    std::fs::write(&graph, with_shader("post")).unwrap();
    for command in ["validate", "compile"] {
        let out = kiln(&[command, graph.to_str().unwrap()]);
        assert_eq!(code(&out), 1, "{command}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(err.contains("not-a-file"), "{command}: {err}");
        assert!(err.contains("g.graph.ron:3:49"), "{command}: {err}");
    }
}

#[test]
fn root_widens_where_extends_may_go() {
    let dir = folder("root");
    std::fs::create_dir_all(dir.join("a")).unwrap();
    std::fs::create_dir_all(dir.join("b")).unwrap();
    std::fs::write(dir.join("b/base.graph.ron"), BASE).unwrap();
    let graph = dir.join("a/v.graph.ron");
    std::fs::write(&graph, variant("../b/base.graph.ron")).unwrap();
    let path = graph.to_str().unwrap();
    // The default root is the graph's own folder here (no project above it).
    let out = kiln(&["compile", path]);
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    assert!(stderr(&out).contains("path-outside-root"));
    let out = kiln(&["compile", path, "--root", dir.to_str().unwrap()]);
    assert_eq!(code(&out), 0, "{}", stderr(&out));
    assert!(stdout(&out).contains("plan `v`"), "{}", stdout(&out));
}

#[test]
fn max_graph_bytes_limits_every_graph_read() {
    let dir = folder("limit");
    std::fs::write(dir.join("base.graph.ron"), BASE).unwrap();
    let graph = dir.join("v.graph.ron");
    std::fs::write(&graph, variant("base.graph.ron")).unwrap();
    let path = graph.to_str().unwrap();
    let out = kiln(&["validate", path, "--max-graph-bytes", "100"]);
    assert_eq!(code(&out), 1, "{}", stderr(&out));
    assert!(stderr(&out).contains("file-too-large"), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("v.graph.ron:2:12"),
        "{}",
        stderr(&out)
    );
    // The named graph itself over the limit cannot be read at all: exit 2.
    let out = kiln(&["validate", path, "--max-graph-bytes", "10"]);
    assert_eq!(code(&out), 2, "{}", stderr(&out));
    assert!(
        stderr(&out).contains("larger than the limit"),
        "{}",
        stderr(&out)
    );
}

#[cfg(unix)]
#[test]
fn a_fifo_named_on_the_command_line_is_refused_without_waiting() {
    let dir = folder("fifo");
    let fifo = dir.join("x.graph.ron");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    let out = kiln(&["validate", fifo.to_str().unwrap()]);
    assert_eq!(code(&out), 2, "{}", stderr(&out));
    assert!(stderr(&out).contains("a FIFO"), "{}", stderr(&out));
}

#[test]
fn escape_sequences_in_names_do_not_reach_the_terminal() {
    let dir = folder("escapes");
    let graph = dir.join("g.graph.ron");
    std::fs::write(
        &graph,
        "Graph(name: \"g\", output: \"out\", resources: {\"out\": Texture(format: Rgba8Unorm)},\n  passes: [Pass(name: \"p\", kind: \"fullscreen\", shader: \"tonemap.wgsl\", reads: {\"\u{1b}[2J\u{1b}]0;pwned\u{7}\": Sampled}, writes: {\"out\": Color(DontCare)})])\n",
    )
    .unwrap();
    for format in ["human", "github"] {
        let out = kiln(&["validate", graph.to_str().unwrap(), "--format", format]);
        assert_eq!(code(&out), 1);
        let all = stdout(&out) + &stderr(&out);
        assert!(
            !all.contains('\u{1b}') && !all.contains('\u{7}'),
            "{format}: {all:?}"
        );
        assert!(all.contains("\\u{1b}[2J"), "{format}: {all}");
    }
}
