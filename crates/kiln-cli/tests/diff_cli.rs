//! `kiln diff`: equal plans, the shipped AO variant, moves, culling, the JSON fields and
//! hostile input.

mod support;

use serde_json::Value;
use std::collections::BTreeSet;
use support::{code, kiln, scratch, stderr, stdout};

const FP: &str = "graphs/forward_plus.graph.ron";
const NO_AO: &str = "graphs/forward_plus_no_ao.graph.ron";

fn json(o: &std::process::Output) -> Value {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}\n{}", stdout(o), stderr(o)))
}

fn names(v: &Value) -> Vec<String> {
    v.as_array()
        .expect("a list")
        .iter()
        .map(|x| x["name"].as_str().expect("a name").to_string())
        .collect()
}

fn plan(graph: &str) -> Value {
    let o = kiln(&["compile", graph, "--format", "json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    json(&o)
}

#[test]
fn a_graph_against_itself_is_equal() {
    let o = kiln(&["diff", FP, FP]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let text = stdout(&o);
    assert_eq!(text.lines().count(), 3, "{text}");
    assert!(text.ends_with("plans are equal\n"), "{text}");
    let o = kiln(&["diff", FP, FP, "--format", "json"]);
    assert_eq!(code(&o), 0);
    let d = json(&o);
    assert_eq!(d["equal"], true);
    for section in ["passes", "resources", "transitions", "edges"] {
        for (key, list) in d[section].as_object().expect("a section") {
            assert_eq!(list.as_array().map(Vec::len), Some(0), "{section}.{key}");
        }
    }
    assert_eq!(d["other"], serde_json::json!([]));
    for (figure, c) in d["memory"].as_object().expect("memory") {
        assert_eq!(c["delta"], 0, "{figure}");
        assert_eq!(c["a"], c["b"], "{figure}");
    }
}

#[test]
fn the_no_ao_variant_differs_by_its_ao_passes_and_their_resources() {
    let o = kiln(&["diff", FP, NO_AO, "--format", "json"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let d = json(&o);
    assert_eq!(d["equal"], false);
    let ao_passes = ["gtao_depth", "gtao", "gtao_denoise", "gtao_upsample"];
    assert_eq!(names(&d["passes"]["removed"]), ao_passes);
    assert!(
        d["passes"]["removed"]
            .as_array()
            .unwrap()
            .iter()
            .all(|p| p["kept"] == true)
    );
    for empty in ["added", "culling", "reordered"] {
        assert_eq!(names(&d["passes"][empty]), Vec::<String>::new(), "{empty}");
    }
    // The prepass no longer writes normals, and the forward pass's optional AO read lost
    // its producer: it is bound to its default.
    let changed: Vec<(String, Value)> = d["passes"]["changed"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| (c["name"].as_str().unwrap().to_string(), c["fields"].clone()))
        .collect();
    assert_eq!(
        changed,
        [
            ("prepass".to_string(), serde_json::json!(["accesses"])),
            (
                "forward".to_string(),
                serde_json::json!(["slots", "defaulted", "accesses"])
            ),
        ]
    );

    // The resources only the AO passes used: what A's plan uses and B's does not.
    let (a, b) = (plan(FP), plan(NO_AO));
    let used = |p: &Value| -> BTreeSet<String> { names(&p["resources"]).into_iter().collect() };
    let only_a: BTreeSet<String> = used(&a).difference(&used(&b)).cloned().collect();
    let ao_resources = [
        "normals",
        "depth_half",
        "depth_half_1",
        "depth_half_2",
        "depth_half_3",
        "ao_half",
        "ao_denoised",
        "ao",
    ];
    assert_eq!(only_a, ao_resources.iter().map(|s| s.to_string()).collect());
    assert_eq!(names(&d["resources"]["removed"]), ao_resources);
    assert_eq!(names(&d["resources"]["added"]), Vec::<String>::new());
    assert_eq!(names(&d["resources"]["changed"]), Vec::<String>::new());
    // Still declared, now unused.
    assert_eq!(
        d["resources"]["unused_added"],
        serde_json::json!(ao_resources)
    );

    // Every transition removed is before an AO pass or on an AO resource; the one added
    // is the depth's change to `Sampled`, which the first AO pass used to make.
    for t in d["transitions"]["removed"].as_array().unwrap() {
        let (pass, resource) = (t["pass"].as_str().unwrap(), t["resource"].as_str().unwrap());
        assert!(
            ao_passes.contains(&pass) || ao_resources.contains(&resource),
            "{t}"
        );
    }
    let added = d["transitions"]["added"].as_array().unwrap();
    assert_eq!(added.len(), 1, "{added:?}");
    assert_eq!(added[0]["pass"], "light_cull");
    assert_eq!(added[0]["resource"], "depth");
    assert_eq!(added[0]["after"], "Sampled");

    // The memory figures are the two plans' own, and the naive total falls by exactly the
    // removed resources' heap bytes.
    for figure in [
        "naive_bytes",
        "lower_bound_bytes",
        "heap_bytes",
        "physical_bytes",
    ] {
        let c = &d["memory"][figure];
        assert_eq!(c["a"], a["memory"][figure], "{figure}");
        assert_eq!(c["b"], b["memory"][figure], "{figure}");
        let delta = c["b"].as_i64().unwrap() - c["a"].as_i64().unwrap();
        assert_eq!(c["delta"].as_i64(), Some(delta), "{figure}");
    }
    let removed_heap: i64 = a["resources"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| ao_resources.contains(&r["name"].as_str().unwrap()))
        .map(|r| r["heap_bytes"].as_i64().unwrap())
        .sum();
    assert_eq!(
        d["memory"]["naive_bytes"]["delta"].as_i64(),
        Some(-removed_heap)
    );

    // The text form says the same.
    let o = kiln(&["diff", FP, NO_AO]);
    assert_eq!(code(&o), 1);
    let text = stdout(&o);
    assert!(
        text.contains("passes removed (4):\n  - gtao_depth\n"),
        "{text}"
    );
    assert!(text.contains("resources removed (8):"), "{text}");
    assert!(text.ends_with("plans differ\n"), "{text}");
}

/// Four independent producers and a consumer; `order` is their declaration order, which
/// the schedule follows.
fn fan(name: &str, order: &[&str], when: &str) -> std::path::PathBuf {
    let passes: String = order
        .iter()
        .map(|p| {
            let when = if *p == "p1" { when } else { "" };
            format!(
                r#"Pass(name: "{p}", kind: "compute", shader: "c.wgsl", {when} writes: {{"t_{p}": StorageWrite}}),"#
            )
        })
        .collect();
    let text = format!(
        r#"Graph(name: "fan", output: "out",
    resources: {{
        "t_p1": Texture(format: R32Float), "t_p2": Texture(format: R32Float),
        "t_p3": Texture(format: R32Float), "t_p4": Texture(format: R32Float),
        "out": Texture(format: Rgba8Unorm),
    }},
    passes: [{passes}
        Pass(name: "last", kind: "compute", shader: "c.wgsl",
             reads: {{"t_p1": Optional(Sampled(UnfilterableFloat)), "t_p2": Sampled(UnfilterableFloat),
                      "t_p3": Sampled(UnfilterableFloat), "t_p4": Sampled(UnfilterableFloat)}},
             writes: {{"out": StorageWrite}}),
    ])"#
    );
    scratch(name, text.as_bytes())
}

#[test]
fn one_pass_moved_is_reported_as_one_move() {
    let a = fan("fan_a.graph.ron", &["p1", "p2", "p3", "p4"], "");
    let b = fan("fan_b.graph.ron", &["p2", "p3", "p4", "p1"], "");
    let o = kiln(&[
        "diff",
        a.to_str().unwrap(),
        b.to_str().unwrap(),
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let d = json(&o);
    let moved = d["passes"]["reordered"].as_array().unwrap();
    assert_eq!(moved.len(), 1, "{moved:?}");
    assert_eq!(moved[0]["name"], "p1");
    assert_eq!(
        (moved[0]["step_a"].as_u64(), moved[0]["step_b"].as_u64()),
        (Some(0), Some(3))
    );
    assert_eq!(moved[0]["after_in_b"], "p4");
    assert_eq!(names(&d["passes"]["removed"]), Vec::<String>::new());
    assert_eq!(names(&d["passes"]["added"]), Vec::<String>::new());
    let o = kiln(&["diff", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert!(
        stdout(&o).contains("passes moved (1):\n  ~ p1: step 0 -> 3, now after `p4`\n"),
        "{}",
        stdout(&o)
    );
}

#[test]
fn a_pass_culled_in_one_plan_only_is_a_culling_change() {
    let a = fan(
        "cull_a.graph.ron",
        &["p1", "p2", "p3", "p4"],
        "when: Has(Fog),",
    );
    let b = fan("cull_b.graph.ron", &["p1", "p2", "p3", "p4"], "");
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let o = kiln(&["diff", a, b, "--features", "none", "--format", "json"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let d = json(&o);
    let culling = d["passes"]["culling"].as_array().unwrap();
    assert_eq!(culling.len(), 1, "{culling:?}");
    assert_eq!(culling[0]["name"], "p1");
    assert_eq!(culling[0]["kept_in"], "b");
    assert_eq!(culling[0]["code"], "condition");
    assert_eq!(names(&d["resources"]["added"]), ["t_p1"]);
    // With fog, the condition holds and both plans are the same.
    let o = kiln(&["diff", a, b, "--features", "fog"]);
    assert_eq!(code(&o), 0, "{}{}", stdout(&o), stderr(&o));
}

#[test]
fn the_json_diff_has_the_documented_fields() {
    let o = kiln(&["diff", FP, NO_AO, "--format", "json", "--size", "640x360"]);
    let d = json(&o);
    let keys = |v: &Value| -> Vec<String> {
        let mut k: Vec<String> = v.as_object().expect("an object").keys().cloned().collect();
        k.sort();
        k
    };
    assert_eq!(
        keys(&d),
        [
            "a",
            "b",
            "edges",
            "equal",
            "memory",
            "other",
            "passes",
            "resources",
            "transitions"
        ]
    );
    assert_eq!(keys(&d["a"]), ["features", "graph", "height", "width"]);
    assert_eq!(
        (d["a"]["width"].as_u64(), d["b"]["height"].as_u64()),
        (Some(640), Some(360))
    );
    assert_eq!(
        keys(&d["passes"]),
        ["added", "changed", "culling", "removed", "reordered"]
    );
    assert_eq!(
        keys(&d["resources"]),
        [
            "added",
            "changed",
            "removed",
            "unused_added",
            "unused_removed"
        ]
    );
    assert_eq!(keys(&d["transitions"]), ["added", "removed"]);
    assert_eq!(keys(&d["edges"]), ["added", "removed"]);
    assert_eq!(
        keys(&d["memory"]),
        [
            "buffer_arena_bytes",
            "heap_bytes",
            "lower_bound_bytes",
            "naive_bytes",
            "persistent_bytes",
            "physical_bytes",
            "tiled_lower_bound_bytes",
            "transient_attachment_bytes"
        ]
    );
    for (_, c) in d["memory"].as_object().unwrap() {
        assert_eq!(keys(c), ["a", "b", "delta"]);
    }
    assert_eq!(keys(&d["passes"]["removed"][0]), ["kept", "name"]);
    assert_eq!(
        keys(&d["resources"]["removed"][0]),
        ["bytes", "heap_bytes", "name", "origin"]
    );
    assert_eq!(
        keys(&d["transitions"]["removed"][0]),
        ["access", "after", "before", "hazard", "pass", "resource"]
    );
    assert_eq!(
        keys(&d["edges"]["removed"][0]),
        ["cause", "from", "keeps_alive", "orders", "resource", "to"]
    );
}

#[test]
fn a_graph_with_errors_is_not_compared() {
    let bad = scratch(
        "diff_bad.graph.ron",
        br#"Graph(name: "bad", output: "ldr", resources: {}, passes: [])"#,
    );
    let o = kiln(&["diff", FP, bad.to_str().unwrap(), "--format", "json"]);
    assert_eq!(code(&o), 1);
    assert!(o.stdout.is_empty(), "{}", stdout(&o));
    assert!(stderr(&o).contains("error["), "{}", stderr(&o));
    // Not RON at all, and a hostile name: an error, no panic, the name escaped.
    let garbage = scratch("diff_garbage.graph.ron", b"Graph(name: \"\x1b[2J\", ((((");
    let o = kiln(&["diff", garbage.to_str().unwrap(), FP]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(!stderr(&o).contains('\x1b'), "{}", stderr(&o));
    // A missing file and a bad option are usage or I/O errors.
    assert_eq!(code(&kiln(&["diff", FP, "graphs/nope.graph.ron"])), 2);
    assert_eq!(code(&kiln(&["diff", FP, NO_AO, "--size", "0x10"])), 2);
    assert_eq!(code(&kiln(&["diff", FP])), 2);
}

#[test]
fn names_are_escaped_in_the_text_diff() {
    let graph = |file: &str, pass: &str| {
        let text = format!(
            r#"Graph(name: "g", output: "out", resources: {{"out": Texture(format: Rgba8Unorm)}},
    passes: [Pass(name: "{pass}", kind: "compute", shader: "c.wgsl", writes: {{"out": StorageWrite}})])"#
        );
        scratch(file, text.as_bytes())
    };
    let a = graph("escape_a.graph.ron", "\\u{1b}[2Jwipe\\nforged line");
    let b = graph("escape_b.graph.ron", "plain");
    let o = kiln(&["diff", a.to_str().unwrap(), b.to_str().unwrap()]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let text = stdout(&o);
    assert!(!text.contains('\x1b'), "{text}");
    assert!(
        text.contains("- \\u{1b}[2Jwipe\\u{a}forged line\n"),
        "{text}"
    );
    assert!(!text.lines().any(|l| l.starts_with("forged")), "{text}");
}
