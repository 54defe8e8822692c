//! `dispatch:` of compute passes: resolved into the plan, and every bad use an error at
//! the value it is about (line and column derived from the text).

use kiln_graph::plan::PlannedDispatch;
use kiln_graph::report::{DiagnosticFormat, render_diagnostics};
use kiln_graph::{CompileOptions, Diagnostics, Sources, compile, parse_graph_text};

fn graph(dispatch: &str, kind: &str) -> String {
    format!(
        r#"Graph(name: "d", output: "ldr", resources: {{
    "grid": Texture(format: R32Float, size: Fixed(100, 30)),
    "words": Buffer(size: Bytes(4096)),
    "ldr": Texture(format: Rgba8Unorm, size: Output),
}}, passes: [
    Pass(name: "fill", kind: "{kind}", shader: "fill.wgsl", writes: {{"grid": StorageWrite, "words": StorageWrite}},
        dispatch: {dispatch}),
    Pass(name: "show", kind: "compute", shader: "show.wgsl", reads: {{"grid": StorageRead, "words": StorageRead}}, writes: {{"ldr": StorageWrite}}),
])"#
    )
}

/// A diagnostic's code, line, column and message.
type Found = (String, usize, usize, String);

fn run(text: &str) -> (Option<kiln_graph::Plan>, Vec<Found>) {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let plan = parse_graph_text("d.graph.ron", text, &mut sources, &mut diags)
        .and_then(|desc| compile(&desc, &CompileOptions::default(), &mut diags));
    let json = render_diagnostics(&diags.items, &sources, DiagnosticFormat::Json);
    let found = serde_json::from_str::<Vec<serde_json::Value>>(&json)
        .expect("json diagnostics parse")
        .into_iter()
        .map(|v| {
            (
                v["code"].as_str().unwrap_or("").to_string(),
                v["line"].as_u64().unwrap_or(0) as usize,
                v["column"].as_u64().unwrap_or(0) as usize,
                v["message"].as_str().unwrap_or("").to_string(),
            )
        })
        .collect();
    (plan, found)
}

/// Line and column (1-based) of the first `needle` in `text`.
fn at(text: &str, needle: &str) -> (usize, usize) {
    let i = text
        .find(needle)
        .unwrap_or_else(|| panic!("`{needle}` not in the graph"));
    let line = text[..i].matches('\n').count() + 1;
    let col = i - text[..i].rfind('\n').map_or(0, |n| n + 1) + 1;
    (line, col)
}

#[test]
fn each_form_is_resolved_into_the_plan() {
    for (dispatch, want) in [
        (
            r#"PerTexel("grid")"#,
            PlannedDispatch::Invocations([100, 30, 1]),
        ),
        (
            r#"PerTexel("words")"#,
            PlannedDispatch::Invocations([1024, 1, 1]),
        ),
        (
            r#"PerTile("grid", 16)"#,
            PlannedDispatch::Workgroups([7, 2, 1]),
        ),
        ("Fixed(3)", PlannedDispatch::Workgroups([3, 1, 1])),
        ("Fixed(3, 2, 4)", PlannedDispatch::Workgroups([3, 2, 4])),
    ] {
        let (plan, found) = run(&graph(dispatch, "compute"));
        let plan = plan.unwrap_or_else(|| panic!("{dispatch}: {found:?}"));
        let fill = plan.passes.iter().find(|p| &*p.name == "fill").unwrap();
        assert_eq!(fill.dispatch, Some(want), "{dispatch}");
        let show = plan.passes.iter().find(|p| &*p.name == "show").unwrap();
        assert_eq!(show.dispatch, None);
        // The JSON plan names it only where a pass has one.
        let json = serde_json::to_value(&plan).unwrap();
        let passes = json["passes"].as_array().unwrap();
        let with: Vec<&str> = passes
            .iter()
            .filter(|p| p.get("dispatch").is_some())
            .map(|p| p["name"].as_str().unwrap())
            .collect();
        assert_eq!(with, ["fill"]);
    }
}

#[test]
fn bad_dispatches_are_errors_where_they_are_written() {
    for (dispatch, kind, code, needle) in [
        (
            r#"PerTexel("ldr")"#,
            "compute",
            "dispatch-resource",
            r#""ldr")"#,
        ),
        (
            r#"PerTexel("nothing")"#,
            "compute",
            "dispatch-resource",
            r#""nothing""#,
        ),
        (
            r#"PerTile("grid", 0)"#,
            "compute",
            "dispatch-range",
            "PerTile(",
        ),
        ("Fixed(0)", "compute", "dispatch-range", "Fixed(0)"),
        (
            "Fixed(1, 70000)",
            "compute",
            "dispatch-range",
            "Fixed(1, 70000)",
        ),
        ("Fixed(1, 2, 3, 4)", "compute", "type", "Fixed(1, 2, 3, 4)"),
        ("Tiles(4)", "compute", "unknown-variant", "Tiles"),
        ("Fixed(1)", "fullscreen", "dispatch-kind", "Fixed(1)"),
    ] {
        let text = graph(dispatch, kind);
        let (plan, found) = run(&text);
        assert!(plan.is_none(), "{dispatch} on {kind} compiled");
        let (line, col) = at(&text, needle);
        assert!(
            found
                .iter()
                .any(|(c, l, k, _)| c == code && (*l, *k) == (line, col)),
            "{dispatch} on {kind}: want {code} at {line}:{col}, got {found:?}"
        );
    }
}
