//! Memory budgets: `kiln compile --budget` at one or more sizes, on the heap or on
//! physical reuse, and a graph's own `budgets:` under `kiln validate` and `kiln compile`,
//! malformed ones included.

mod support;

use serde_json::Value;
use std::collections::BTreeSet;
use support::{code, kiln, scratch, stderr, stdout};

const FP: &str = "graphs/forward_plus.graph.ron";

fn plan_at(graph: &str, size: &str) -> Value {
    let o = kiln(&["compile", graph, "--size", size, "--format", "json"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    serde_json::from_slice(&o.stdout).expect("a JSON plan")
}

fn diagnostics(o: &std::process::Output) -> Vec<Value> {
    serde_json::from_slice::<Value>(&o.stderr)
        .or_else(|_| serde_json::from_slice::<Value>(&o.stdout))
        .unwrap_or_else(|e| panic!("{e}: {}{}", stdout(o), stderr(o)))
        .as_array()
        .expect("a list")
        .clone()
}

/// The transients alive at the plan's peak, found here from the plan's own lifetimes and
/// offsets. `heap`: among the steps where an alive transient's offset plus heap bytes is
/// the heap's size, the one with the most bytes alive; otherwise the step with the most
/// bytes alive. The first of equals.
fn alive_at_peak(plan: &Value, heap: bool) -> (usize, BTreeSet<String>) {
    let transients: Vec<&Value> = plan["resources"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|r| r["origin"] == "Transient")
        .collect();
    let top = plan["memory"]["heap_bytes"].as_u64().unwrap();
    let steps = plan["passes"].as_array().unwrap().len();
    let mut best: Option<(usize, u64)> = None;
    for step in 0..steps {
        let alive: Vec<&&Value> = transients
            .iter()
            .filter(|r| {
                let (first, last) = (
                    r["lifetime"]["first"].as_u64().unwrap() as usize,
                    r["lifetime"]["last"].as_u64().unwrap() as usize,
                );
                first <= step && step <= last
            })
            .collect();
        let reaches_top = alive
            .iter()
            .any(|r| r["heap_offset"].as_u64().unwrap() + r["heap_bytes"].as_u64().unwrap() == top);
        if heap && !reaches_top {
            continue;
        }
        let live: u64 = alive
            .iter()
            .map(|r| r["heap_bytes"].as_u64().unwrap())
            .sum();
        if best.is_none_or(|(_, b)| live > b) {
            best = Some((step, live));
        }
    }
    let step = best.expect("a peak").0;
    let names = transients
        .iter()
        .filter(|r| {
            r["lifetime"]["first"].as_u64().unwrap() as usize <= step
                && step <= r["lifetime"]["last"].as_u64().unwrap() as usize
        })
        .map(|r| r["name"].as_str().unwrap().to_string())
        .collect();
    (step, names)
}

/// The names a message lists after "alive at the peak".
fn named_at_peak(message: &str) -> BTreeSet<String> {
    let list = message
        .split("alive at the peak")
        .nth(1)
        .unwrap_or_else(|| panic!("no peak in: {message}"));
    let list = list.split_once("): ").expect("a list of resources").1;
    // `validate` says after the list which scene it was.
    let list = list.split(" (the worst case").next().unwrap();
    list.split(", ")
        .map(|item| item.split('`').nth(1).expect("a quoted name").to_string())
        .collect()
}

fn compile_4k(extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "compile",
        FP,
        "--size",
        "3840x2160",
        "--diagnostics",
        "json",
    ];
    args.extend_from_slice(extra);
    kiln(&args)
}

#[test]
fn a_budget_below_the_heap_fails_and_names_the_peak() {
    let plan = plan_at(FP, "3840x2160");
    let heap = plan["memory"]["heap_bytes"].as_u64().unwrap();
    // Exactly the heap fits; one byte less does not.
    let o = compile_4k(&["--budget", &format!("{heap}B")]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    assert_eq!(
        o.stdout,
        kiln(&["compile", FP, "--size", "3840x2160"]).stdout
    );
    let o = compile_4k(&["--budget", &format!("{}B", heap - 1)]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(o.stdout.is_empty(), "no plan is printed over budget");
    let d = diagnostics(&o);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0]["code"], "over-budget");
    // At the graph: its `name:` on line 5.
    assert_eq!(d[0]["file"], FP);
    assert_eq!(d[0]["line"], 5);
    let message = d[0]["message"].as_str().unwrap();
    assert!(message.contains("`heap_bytes`"), "{message}");
    let (step, expected) = alive_at_peak(&plan, true);
    assert_eq!(named_at_peak(message), expected, "{message}");
    let pass = plan["passes"][step]["name"].as_str().unwrap();
    assert!(message.contains(&format!("pass `{pass}`")), "{message}");
    // A round budget in MiB below the heap fails too; one above it passes.
    let mib = heap >> 20;
    assert_eq!(code(&compile_4k(&["--budget", &format!("{mib}MiB")])), 1);
    assert_eq!(
        code(&compile_4k(&["--budget", &format!("{}MiB", mib + 1)])),
        0
    );
}

#[test]
fn the_physical_figure_is_selectable() {
    let plan = plan_at(FP, "3840x2160");
    let heap = plan["memory"]["heap_bytes"].as_u64().unwrap();
    let physical = plan["memory"]["physical_bytes"].as_u64().unwrap();
    assert!(
        physical > heap,
        "physical reuse needs more than the heap here"
    );
    // The heap fits this budget; physical reuse does not.
    let at_heap = format!("{heap}B");
    assert_eq!(code(&compile_4k(&["--budget", &at_heap])), 0);
    let o = compile_4k(&["--budget", &at_heap, "--budget-measure", "physical"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let d = diagnostics(&o);
    let message = d[0]["message"].as_str().unwrap();
    assert!(message.contains("`physical_bytes`"), "{message}");
    assert_eq!(named_at_peak(message), alive_at_peak(&plan, false).1);
    let at_physical = format!("{physical}B");
    let o = compile_4k(&["--budget", &at_physical, "--budget-measure", "physical"]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
}

#[test]
fn every_size_is_held_to_the_budget() {
    let small = plan_at(FP, "1920x1080")["memory"]["heap_bytes"]
        .as_u64()
        .unwrap();
    let large = plan_at(FP, "3840x2160")["memory"]["heap_bytes"]
        .as_u64()
        .unwrap();
    let between = format!("{}B", (small + large) / 2);
    let o = kiln(&[
        "compile",
        FP,
        "--size",
        "1920x1080",
        "--size",
        "3840x2160",
        "--budget",
        &between,
        "--diagnostics",
        "json",
    ]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let d = diagnostics(&o);
    assert_eq!(d.len(), 1, "{d:?}");
    assert!(
        d[0]["message"]
            .as_str()
            .unwrap()
            .starts_with("at 3840x2160,"),
        "{d:?}"
    );
    let o = kiln(&["compile", FP, "--size", "1920x1080", "--budget", &between]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // A warning every size gives is said once; an error only one size brings out names it.
    let g = scratch(
        "sizes.graph.ron",
        br#"Graph(name: "g", output: "out",
    resources: {"out": Texture(format: Rgba8Unorm), "spare": Texture(format: R8Unorm)},
    passes: [Pass(name: "p", kind: "compute", shader: "c.wgsl", writes: {"out": StorageWrite})])"#,
    );
    let g = g.to_str().unwrap();
    let o = kiln(&[
        "compile",
        g,
        "--size",
        "64x64",
        "--size",
        "128x128",
        "--diagnostics",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let codes: Vec<Value> = diagnostics(&o).iter().map(|d| d["code"].clone()).collect();
    assert_eq!(codes, ["unused-resource"]);
    let o = kiln(&[
        "compile",
        g,
        "--size",
        "64x64",
        "--size",
        "20000x10",
        "--diagnostics",
        "json",
    ]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let e = errors(&o);
    assert!(!e.is_empty());
    assert!(
        e.iter()
            .all(|d| d["message"].as_str().unwrap().ends_with("(at 20000x10)")),
        "{e:?}"
    );
    // Bad budgets on the command line are usage errors.
    for bad in ["12XB", "0MiB", "-5MiB", "9999999999999GiB", "256MB", "256"] {
        let o = kiln(&["compile", FP, &format!("--budget={bad}")]);
        assert_eq!(code(&o), 2, "{bad}: {}", stderr(&o));
    }
}

/// `graphs/minimal.graph.ron` with `budgets` inserted after its `output:`, written to the
/// scratch folder. Returns the path and the text.
fn minimal_with(name: &str, budgets: &str) -> (std::path::PathBuf, String) {
    let base = std::fs::read_to_string(support::root().join("graphs/minimal.graph.ron")).unwrap();
    let text = base.replacen(
        "output: \"ldr\",",
        &format!("output: \"ldr\",\n    budgets: {budgets},"),
        1,
    );
    assert_ne!(text, base);
    (scratch(name, text.as_bytes()), text)
}

/// 1-based line and column of the first `needle` in `text`.
fn position(text: &str, needle: &str) -> (u64, u64) {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle} in {text}"));
    let line = text[..at].matches('\n').count() + 1;
    let column = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
    (line as u64, column as u64)
}

fn errors(o: &std::process::Output) -> Vec<Value> {
    diagnostics(o)
        .into_iter()
        .filter(|d| d["severity"] == "error")
        .collect()
}

#[test]
fn a_graph_over_its_own_budget_fails_validate_at_the_entry() {
    let (path, text) = minimal_with("budget_tight.graph.ron", r#"{"3840x2160": "1MiB"}"#);
    let p = path.to_str().unwrap();
    let o = kiln(&["validate", "--format", "json", p]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let e = errors(&o);
    assert_eq!(e.len(), 1, "{e:?}");
    assert_eq!(e[0]["code"], "over-budget");
    assert_eq!(e[0]["file"], p);
    let (line, column) = position(&text, r#""3840x2160": "1MiB""#);
    assert_eq!(
        (e[0]["line"].as_u64(), e[0]["column"].as_u64()),
        (Some(line), Some(column))
    );
    assert_eq!(
        e[0]["end_column"].as_u64(),
        Some(column + r#""3840x2160": "1MiB""#.len() as u64)
    );
    let message = e[0]["message"].as_str().unwrap();
    assert!(message.starts_with("at 3840x2160,"), "{message}");
    assert!(message.contains("the worst case"), "{message}");
    // Its resources alive at the peak, for the worst scene (all features: minimal has no
    // conditions), from the plan of the same graph without budgets.
    let plan = plan_at("graphs/minimal.graph.ron", "3840x2160");
    assert_eq!(named_at_peak(message), alive_at_peak(&plan, true).1);

    // `kiln compile` at that size reads it too; at another size it has no budget.
    let o = kiln(&["compile", p, "--size", "3840x2160", "--diagnostics", "json"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert_eq!(errors(&o)[0]["line"].as_u64(), Some(line));
    assert_eq!(code(&kiln(&["compile", p, "--size", "1920x1080"])), 0);

    // A budget it fits.
    let (roomy, _) = minimal_with(
        "budget_roomy.graph.ron",
        r#"{"3840x2160": Heap("1GiB"), "1280x720": Physical("128MiB")}"#,
    );
    let o = kiln(&["validate", roomy.to_str().unwrap()]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // The physical one is held to physical bytes.
    let physical = plan_at(p, "1280x720")["memory"]["physical_bytes"]
        .as_u64()
        .unwrap();
    let (tight, _) = minimal_with(
        "budget_physical.graph.ron",
        &format!(r#"{{"1280x720": Physical("{}B")}}"#, physical - 1),
    );
    let o = kiln(&["validate", "--format", "json", tight.to_str().unwrap()]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(
        errors(&o)[0]["message"]
            .as_str()
            .unwrap()
            .contains("`physical_bytes`")
    );
}

#[test]
fn malformed_budgets_are_errors_at_their_text() {
    let nine = format!(
        "{{{}}}",
        (1..=9)
            .map(|w| format!(r#""{w}x1": "1GiB""#))
            .collect::<Vec<_>>()
            .join(", ")
    );
    for (budgets, at, says) in [
        (r#"{"3840x2160": "12XB"}"#, r#""12XB""#, "unknown unit `XB`"),
        (r#"{"3840x2160": "0MiB"}"#, r#""0MiB""#, "zero"),
        (r#"{"3840x2160": "-5MiB"}"#, r#""-5MiB""#, "negative"),
        (
            r#"{"3840x2160": "9999999999999GiB"}"#,
            r#""9999999999999GiB""#,
            "more than 1 TiB",
        ),
        (r#"{"3840x2160": "512MB"}"#, r#""512MB""#, "ambiguous"),
        (r#"{"0x10": "1GiB"}"#, r#""0x10""#, "width 0"),
        (r#"{"axb": "1GiB"}"#, r#""axb""#, "bad width `a`"),
        (r#"{"3840x2160": 512}"#, "512", "expected a budget"),
        (
            r#"{"3840x2160": Physical(5)}"#,
            "5)",
            "expected a byte string",
        ),
        (
            r#"{"3840x2160": Both("1GiB")}"#,
            "Both",
            "expected a budget",
        ),
        (
            r#"{"3840x2160": "1GiB", "3840X2160": "2GiB"}"#,
            r#""3840X2160""#,
            "two budgets",
        ),
        (r#"["3840x2160"]"#, r#"["3840x2160"]"#, "expected a map"),
        (&nine, &nine, "at most 8"),
    ] {
        let (path, text) = minimal_with("budget_bad.graph.ron", budgets);
        let p = path.to_str().unwrap();
        let (line, column) = position(&text, at);
        for command in [
            vec!["validate", "--format", "json", p],
            vec!["compile", p, "--diagnostics", "json"],
        ] {
            let o = kiln(&command);
            assert_eq!(code(&o), 1, "{budgets}: {}", stderr(&o));
            let e = errors(&o);
            assert_eq!(e.len(), 1, "{budgets}: {e:?}");
            let message = e[0]["message"].as_str().unwrap();
            assert!(message.contains(says), "{budgets}: {message}");
            assert_eq!(
                (e[0]["line"].as_u64(), e[0]["column"].as_u64()),
                (Some(line), Some(column)),
                "{budgets}: {message}"
            );
        }
    }
}

#[test]
fn a_variant_replaces_its_bases_budget_for_a_size_and_keeps_the_others() {
    let dir = std::env::temp_dir().join(format!("kiln-budget-extends-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(support::root().join("graphs/minimal.graph.ron")).unwrap();
    let base = base.replacen(
        "output: \"ldr\",",
        "output: \"ldr\",\n    budgets: {\"1280x720\": \"1KiB\", \"640x360\": \"1KiB\"},",
        1,
    );
    let base_path = dir.join("base.graph.ron");
    std::fs::write(&base_path, &base).unwrap();
    let variant = |name: &str, budgets: &str| {
        let text = format!(r#"Graph(extends: "base.graph.ron", budgets: {budgets})"#);
        let path = dir.join(name);
        std::fs::write(&path, &text).unwrap();
        (path.to_str().unwrap().to_string(), text)
    };
    let validate = |path: &str| kiln(&["validate", "--format", "json", path]);
    // The base alone is over both budgets.
    let o = validate(base_path.to_str().unwrap());
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert_eq!(errors(&o).len(), 2);
    // A variant's entries replace the base's for their sizes.
    let (fits, _) = variant(
        "fits.graph.ron",
        r#"{"1280x720": "1GiB", "640x360": "1GiB"}"#,
    );
    let o = validate(&fits);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // The base's entry for a size the variant leaves alone still holds, at its own text in
    // the base file.
    let (partial, _) = variant("partial.graph.ron", r#"{"1280x720": "1GiB"}"#);
    let o = validate(&partial);
    let e = errors(&o);
    assert_eq!(e.len(), 1, "{e:?}");
    assert_eq!(e[0]["file"], base_path.to_str().unwrap());
    assert_eq!(
        e[0]["line"].as_u64(),
        Some(position(&base, r#""640x360""#).0)
    );
    assert!(e[0]["message"].as_str().unwrap().starts_with("at 640x360,"));
    // A variant's budget for a size of its own is checked at its text.
    let (own, text) = variant(
        "own.graph.ron",
        r#"{"1280x720": "1GiB", "640x360": "1GiB", "320x180": "1KiB"}"#,
    );
    let o = validate(&own);
    let e = errors(&o);
    assert_eq!(e.len(), 1, "{e:?}");
    assert_eq!(e[0]["file"], own.as_str());
    assert_eq!(
        e[0]["column"].as_u64(),
        Some(position(&text, r#""320x180""#).1)
    );
    // More than 8 with the base's: an error at the variant's budgets.
    let many: Vec<String> = (1..=7).map(|w| format!(r#""{w}x1": "1GiB""#)).collect();
    let (over, text) = variant("many.graph.ron", &format!("{{{}}}", many.join(", ")));
    let o = validate(&over);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let e = errors(&o);
    assert_eq!(e.len(), 1, "{e:?}");
    assert_eq!(e[0]["code"], "bad-budget");
    assert!(
        e[0]["message"]
            .as_str()
            .unwrap()
            .contains("the graph has 9"),
        "{e:?}"
    );
    assert_eq!(e[0]["file"], over.as_str());
    assert_eq!(e[0]["column"].as_u64(), Some(position(&text, r#""1x1""#).1));
}
