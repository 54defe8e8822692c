//! Hostile shader paths on a real shader folder: each is an error at the graph's `shader:`
//! (or at the `#import`), and nothing outside the folder is read or shown.

mod common;

use common::{Checked, graph};
use kiln_graph::{Diagnostics, Sources, parse_graph_text};
use kiln_shader::{FsShaderFiles, ShaderLibrary, check_graph, check_shader_paths};
use std::path::PathBuf;

/// A fresh shader folder under the system's temporary folder, removed when dropped.
struct Folder(PathBuf);

impl Folder {
    fn new(name: &str) -> Folder {
        let dir = std::env::temp_dir().join(format!("kiln-shaders-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        Folder(std::fs::canonicalize(&dir).unwrap())
    }
}

impl Drop for Folder {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

const SHADER: &str = "@fragment fn main() -> @location(0) vec4<f32> { return vec4<f32>(1.0); }\n";

fn pass(shader: &str) -> String {
    graph(
        "",
        &format!(
            r#"Pass(name: "p", kind: "fullscreen", shader: "{shader}", entry: "main", writes: {{"ldr": Color(DontCare)}})"#
        ),
    )
}

/// Check against the shader folder, fully (`validate`) or paths only (`compile`).
fn check_in(folder: &Folder, graph: &str, max_bytes: u64, paths_only: bool) -> Checked {
    let files = FsShaderFiles::new(&folder.0).with_max_bytes(max_bytes);
    let mut library = ShaderLibrary::with_files(files);
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = parse_graph_text("test.graph.ron", graph, &mut sources, &mut diags).unwrap();
    let interfaces = if paths_only {
        check_shader_paths(&desc, &mut library, &mut sources, &mut diags);
        Vec::new()
    } else {
        check_graph(&desc, &mut library, &mut sources, &mut diags)
    };
    Checked {
        diags,
        sources,
        interfaces,
    }
}

/// Both checks give the same single error, at the same place; returns its text.
fn refused(folder: &Folder, graph: &str, max_bytes: u64, code: &str) -> String {
    let full = check_in(folder, graph, max_bytes, false);
    let paths = check_in(folder, graph, max_bytes, true);
    for c in [&full, &paths] {
        let d = c.one(code);
        assert!(d.is_error());
        assert_eq!(c.diags.items.len(), 1, "{}", c.render());
    }
    let d = full.one(code);
    assert_eq!(
        full.at(d.span.unwrap()),
        paths.at(paths.one(code).span.unwrap())
    );
    format!("{} {}", full.text(d.span.unwrap()), full.render())
}

#[test]
fn a_shader_path_naming_a_directory_is_an_error_at_the_shader_field() {
    let folder = Folder::new("dir");
    std::fs::create_dir_all(folder.0.join("post")).unwrap();
    let text = refused(&folder, &pass("post"), 1 << 20, "not-a-file");
    assert!(text.starts_with("\"post\""), "{text}");
    assert!(text.contains("a directory"), "{text}");
}

#[cfg(unix)]
#[test]
fn a_symlink_out_of_the_shader_folder_is_refused_unread() {
    let folder = Folder::new("symlink");
    let outside = Folder::new("symlink-outside");
    std::fs::write(outside.0.join("secret.wgsl"), "SECRET-CONTENTS").unwrap();
    std::os::unix::fs::symlink(outside.0.join("secret.wgsl"), folder.0.join("p.wgsl")).unwrap();
    let text = refused(&folder, &pass("p.wgsl"), 1 << 20, "path-outside-root");
    assert!(!text.contains("SECRET-CONTENTS"), "{text}");
}

#[cfg(unix)]
#[test]
fn a_fifo_as_a_shader_is_refused_without_waiting() {
    let folder = Folder::new("fifo");
    let made = std::process::Command::new("mkfifo")
        .arg(folder.0.join("p.wgsl"))
        .status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    let text = refused(&folder, &pass("p.wgsl"), 1 << 20, "not-a-file");
    assert!(text.contains("a FIFO"), "{text}");
}

#[test]
fn a_shader_past_the_size_limit_is_refused() {
    let folder = Folder::new("large");
    std::fs::write(folder.0.join("p.wgsl"), SHADER).unwrap();
    let text = refused(&folder, &pass("p.wgsl"), 16, "file-too-large");
    assert!(text.contains("16 bytes"), "{text}");
    // Within the limit it checks cleanly.
    let ok = check_in(&folder, &pass("p.wgsl"), 1 << 20, false);
    assert!(ok.diags.items.is_empty(), "{}", ok.render());
}

#[test]
fn a_path_leaving_the_folder_is_refused_by_both_checks() {
    let folder = Folder::new("escape");
    refused(&folder, &pass("../../etc/passwd"), 1 << 20, "shader-path");
}

#[cfg(unix)]
#[test]
fn an_import_through_a_symlink_out_of_the_folder_is_refused_at_the_import() {
    let folder = Folder::new("import");
    let outside = Folder::new("import-outside");
    std::fs::write(outside.0.join("evil.wgsl"), "SECRET-CONTENTS").unwrap();
    std::os::unix::fs::symlink(&outside.0, folder.0.join("lib")).unwrap();
    let shader = "#import lib::evil::thing\n@fragment fn main() -> @location(0) vec4<f32> { return thing(); }\n";
    std::fs::write(folder.0.join("p.wgsl"), shader).unwrap();
    // The full check and the paths-only check of `kiln compile` agree.
    for paths_only in [false, true] {
        let c = check_in(&folder, &pass("p.wgsl"), 1 << 20, paths_only);
        let d = c.one("path-outside-root");
        let (file, line, column) = c.at(d.span.unwrap());
        assert!(file.ends_with("p.wgsl"), "{file}");
        assert_eq!((line, column), (1, 9), "paths only: {paths_only}");
        assert!(!c.render().contains("SECRET-CONTENTS"));
    }
}
