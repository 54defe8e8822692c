//! The cost of one span-preserving edit against parsing alone.
//!
//! `cargo bench -p kiln-graph --bench rewrite` times, on the 62 KB `many_lights` scene and
//! on `forward_plus`, a parse of the file, a `set` of one value and an `insert` of a pass or
//! entity. An edit parses the file twice (before and after) and compares the trees, so it
//! costs a little over two parses.

use criterion::Criterion;
use kiln_graph::source::FileId;
use kiln_graph::syntax::{Step, insert, parse, set};
use std::hint::black_box;
use std::path::Path;

fn read(relative: &str) -> String {
    std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../..")
            .join(relative),
    )
    .unwrap()
}

fn main() {
    let mut c = Criterion::default().configure_from_args();
    let cases = [
        (
            "many_lights",
            read("assets/scenes/many_lights.scene.ron"),
            vec![
                Step::Field("entities".into()),
                Step::Index(3),
                Step::Field("name".into()),
            ],
            "\"renamed\"",
            "entities",
            "Entity(\n    name: \"new\",\n    translation: (0.0, 1.0, 0.0),\n)",
        ),
        (
            "forward_plus",
            read("graphs/forward_plus.graph.ron"),
            vec![
                Step::Field("passes".into()),
                Step::Index(1),
                Step::Field("params".into()),
                Step::Key("split_lambda".into()),
            ],
            "0.6",
            "passes",
            "Pass(\n    name: \"new\",\n    kind: \"fullscreen\",\n)",
        ),
    ];
    let mut group = c.benchmark_group("rewrite");
    for (name, text, path, value, list, element) in &cases {
        group.bench_function(format!("{name}/parse"), |b| {
            b.iter(|| parse(black_box(text), FileId(0)).unwrap())
        });
        group.bench_function(format!("{name}/set"), |b| {
            b.iter(|| set(black_box(text), path, value).unwrap())
        });
        let list_path = [Step::Field((*list).into())];
        group.bench_function(format!("{name}/insert"), |b| {
            b.iter(|| insert(black_box(text), &list_path, 1, element).unwrap())
        });
    }
    group.finish();
    c.final_summary();
}
