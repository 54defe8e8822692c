//! `ShaderLibrary::forget`: after one file is edited, the shaders that reach it are
//! composed again and the rest stay as they were.

use kiln_shader::{ShaderLibrary, ShaderStatus};

fn ready(s: ShaderStatus) -> std::sync::Arc<kiln_shader::ComposedShader> {
    match s {
        ShaderStatus::Ready(s) => s,
        _ => panic!("expected a composed shader"),
    }
}

#[test]
fn forgetting_an_import_recomposes_its_importers_only() {
    let dir = std::env::temp_dir().join(format!("kiln-forget-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("common")).unwrap();
    std::fs::write(
        dir.join("common/helpers.wgsl"),
        "fn scale() -> f32 { return 2.0; }\n",
    )
    .unwrap();
    let main = "#import common::helpers::scale\n@compute @workgroup_size(1)\nfn main() { let x = scale(); }\n";
    std::fs::write(dir.join("a.wgsl"), main).unwrap();
    std::fs::write(
        dir.join("c.wgsl"),
        "@compute @workgroup_size(1)\nfn main() { let y = 1.0; }\n",
    )
    .unwrap();
    let mut library = ShaderLibrary::new(&dir);
    let a = ready(library.load("a.wgsl"));
    let c = ready(library.load("c.wgsl"));

    // The import breaks on disk: until it is forgotten, the library keeps what it had.
    std::fs::write(dir.join("common/helpers.wgsl"), "fn scale( -> f32 {\n").unwrap();
    assert!(std::sync::Arc::ptr_eq(&a, &ready(library.load("a.wgsl"))));
    library.forget("common/helpers.wgsl");
    assert!(
        matches!(library.load("a.wgsl"), ShaderStatus::Failed(_)),
        "the importer was composed again from the edited file"
    );
    assert!(
        std::sync::Arc::ptr_eq(&c, &ready(library.load("c.wgsl"))),
        "a shader that does not import it stays composed"
    );

    // Fixed and forgotten again: the importer is composed from the new text.
    std::fs::write(
        dir.join("common/helpers.wgsl"),
        "fn scale() -> f32 { return 3.0; }\n",
    )
    .unwrap();
    library.forget("common/helpers.wgsl");
    let again = ready(library.load("a.wgsl"));
    assert!(!std::sync::Arc::ptr_eq(&a, &again));
}
