//! Hostile `extends` paths, on a real file system: each is an error at the `extends` that
//! names it, nothing outside the root is read, and nothing read is shown.

use kiln_graph::report::{DiagnosticFormat, render_diagnostics};
use kiln_graph::{Diagnostic, Diagnostics, FsLoader, LoadOptions, Sources, load_graph_with};
use std::path::{Path, PathBuf};

/// A fresh folder under the system's temporary folder, removed when dropped.
struct TempDir(PathBuf);

impl TempDir {
    fn new(name: &str) -> TempDir {
        let dir =
            std::env::temp_dir().join(format!("kiln-contained-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        TempDir(std::fs::canonicalize(&dir).unwrap())
    }

    fn write(&self, name: &str, text: &str) -> PathBuf {
        let path = self.0.join(name);
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        std::fs::write(&path, text).unwrap();
        path
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

const BASE: &str = r#"Graph(name: "base", output: "out", resources: {"out": Texture(format: Rgba8Unorm)},
    passes: [Pass(name: "p", kind: "fullscreen", shader: "p.wgsl", writes: {"out": Color(DontCare)})])"#;

fn variant(extends: &str) -> String {
    format!("Graph(\n  extends: \"{extends}\",\n  name: \"v\",\n)\n")
}

struct Loaded {
    diags: Diagnostics,
    sources: Sources,
    loaded: bool,
}

impl Loaded {
    fn only(&self) -> &Diagnostic {
        assert_eq!(self.diags.items.len(), 1, "{:#?}", self.diags.items);
        &self.diags.items[0]
    }

    /// Every format the CLI prints, concatenated.
    fn rendered(&self) -> String {
        [
            DiagnosticFormat::Human,
            DiagnosticFormat::Github,
            DiagnosticFormat::Json,
        ]
        .into_iter()
        .map(|f| render_diagnostics(&self.diags.items, &self.sources, f))
        .collect()
    }

    /// The one error's code, and the text its span covers.
    fn error_at(&self) -> (&'static str, String) {
        let d = self.only();
        assert!(d.is_error());
        let span = d.span.expect("the error has a place in the graph");
        (d.code, self.sources.slice(span).to_string())
    }
}

fn load(path: &Path, options: &LoadOptions) -> Loaded {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let loaded = load_graph_with(path, &mut FsLoader, options, &mut sources, &mut diags).is_some();
    Loaded {
        diags,
        sources,
        loaded,
    }
}

fn rooted(dir: &TempDir) -> LoadOptions {
    LoadOptions {
        root: Some(dir.0.clone()),
        ..LoadOptions::default()
    }
}

#[test]
fn extends_out_of_the_root_is_refused_at_the_extends_and_shows_nothing_of_the_file() {
    let dir = TempDir::new("passwd");
    let escape = "../../../../../../../../etc/passwd";
    let v = dir.write("v.graph.ron", &variant(escape));
    let r = load(&v, &rooted(&dir));
    assert!(!r.loaded);
    assert_eq!(r.error_at(), ("path-outside-root", format!("\"{escape}\"")));
    let out = r.rendered();
    if let Ok(passwd) = std::fs::read_to_string("/etc/passwd")
        && let Some(first) = passwd.lines().next()
    {
        assert!(!out.contains(first), "{out}");
    }
    // Only the variant itself was loaded: no other file's text is held for display.
    assert_eq!(r.sources.files().count(), 1);
}

#[test]
fn an_absolute_extends_outside_the_root_is_refused() {
    let dir = TempDir::new("absolute");
    let v = dir.write("v.graph.ron", &variant("/dev/zero"));
    assert_eq!(
        load(&v, &rooted(&dir)).error_at(),
        ("path-outside-root", "\"/dev/zero\"".into())
    );
}

#[cfg(unix)]
#[test]
fn a_device_is_refused_without_reading_it_even_inside_the_root() {
    let dir = TempDir::new("device");
    let v = dir.write("v.graph.ron", &variant("/dev/zero"));
    let r = load(
        &v,
        &LoadOptions {
            root: Some("/".into()),
            ..LoadOptions::default()
        },
    );
    assert_eq!(r.error_at(), ("not-a-file", "\"/dev/zero\"".into()));
    assert!(
        r.only().message.contains("a device"),
        "{}",
        r.only().message
    );
}

#[test]
fn a_directory_is_refused() {
    let dir = TempDir::new("directory");
    std::fs::create_dir_all(dir.0.join("bases")).unwrap();
    let v = dir.write("v.graph.ron", &variant("bases"));
    let r = load(&v, &rooted(&dir));
    assert_eq!(r.error_at(), ("not-a-file", "\"bases\"".into()));
    assert!(r.only().message.contains("a directory"));
}

#[cfg(unix)]
#[test]
fn a_fifo_is_refused_without_waiting_for_a_writer() {
    let dir = TempDir::new("fifo");
    let fifo = dir.0.join("base.graph.ron");
    let made = std::process::Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    let v = dir.write("v.graph.ron", &variant("base.graph.ron"));
    let r = load(&v, &rooted(&dir));
    assert_eq!(r.error_at(), ("not-a-file", "\"base.graph.ron\"".into()));
    assert!(r.only().message.contains("a FIFO"));
    // Named directly, it is refused too, as an unreadable input.
    let r = load(&fifo, &rooted(&dir));
    assert_eq!(r.only().code, "io");
    assert!(r.only().span.is_none());
}

#[cfg(unix)]
#[test]
fn a_symlink_out_of_the_root_is_resolved_before_the_check() {
    let dir = TempDir::new("symlink");
    let outside = TempDir::new("symlink-target");
    let target = outside.write("secret.graph.ron", "SECRET-CONTENTS");
    std::os::unix::fs::symlink(&target, dir.0.join("base.graph.ron")).unwrap();
    let v = dir.write("v.graph.ron", &variant("base.graph.ron"));
    let r = load(&v, &rooted(&dir));
    assert_eq!(
        r.error_at(),
        ("path-outside-root", "\"base.graph.ron\"".into())
    );
    assert!(!r.rendered().contains("SECRET-CONTENTS"));
}

#[cfg(unix)]
#[test]
fn a_symlink_that_stays_inside_the_root_is_followed() {
    let dir = TempDir::new("symlink-inside");
    dir.write("real/base.graph.ron", BASE);
    std::os::unix::fs::symlink(
        dir.0.join("real/base.graph.ron"),
        dir.0.join("base.graph.ron"),
    )
    .unwrap();
    let v = dir.write("v.graph.ron", &variant("base.graph.ron"));
    let r = load(&v, &rooted(&dir));
    assert!(r.loaded, "{:#?}", r.diags.items);
    assert!(r.diags.items.is_empty());
}

#[test]
fn a_base_past_the_size_limit_is_refused() {
    let dir = TempDir::new("large");
    dir.write(
        "base.graph.ron",
        &format!("{BASE}\n{}", "// padding\n".repeat(200)),
    );
    let v = dir.write("v.graph.ron", &variant("base.graph.ron"));
    let small = LoadOptions {
        max_graph_bytes: 1024,
        ..rooted(&dir)
    };
    let r = load(&v, &small);
    assert_eq!(
        r.error_at(),
        ("file-too-large", "\"base.graph.ron\"".into())
    );
    assert!(r.only().message.contains("1024 bytes"));
    // Under the default limit of 16 MiB the same base loads.
    assert!(load(&v, &rooted(&dir)).loaded);
}

#[test]
fn the_default_limit_refuses_a_17_mib_base_without_reading_it() {
    let dir = TempDir::new("sparse");
    let base = std::fs::File::create(dir.0.join("base.graph.ron")).unwrap();
    // Sparse: 17 MiB long, no bytes written.
    base.set_len(17 * 1024 * 1024).unwrap();
    let v = dir.write("v.graph.ron", &variant("base.graph.ron"));
    assert_eq!(
        load(&v, &rooted(&dir)).error_at(),
        ("file-too-large", "\"base.graph.ron\"".into())
    );
    // And named directly.
    let r = load(&dir.0.join("base.graph.ron"), &rooted(&dir));
    assert_eq!(r.only().code, "io");
    assert!(r.only().message.contains("larger than the limit"));
}

#[test]
fn the_default_root_is_the_project_above_the_graph() {
    let dir = TempDir::new("project");
    std::fs::create_dir_all(dir.0.join("shaders")).unwrap();
    dir.write("bases/base.graph.ron", BASE);
    // Inside the project (the folder with `shaders/`), though outside the graph's folder.
    let v = dir.write("graphs/v.graph.ron", &variant("../bases/base.graph.ron"));
    let r = load(&v, &LoadOptions::default());
    assert!(r.loaded, "{:#?}", r.diags.items);
    // One folder further up is outside it.
    let outside = TempDir::new("project-outside");
    let name = outside
        .0
        .file_name()
        .unwrap()
        .to_string_lossy()
        .into_owned();
    outside.write("base.graph.ron", BASE);
    let escape = format!("../../{name}/base.graph.ron");
    let v = dir.write("graphs/escape.graph.ron", &variant(&escape));
    assert_eq!(
        load(&v, &LoadOptions::default()).error_at(),
        ("path-outside-root", format!("\"{escape}\""))
    );
}
