//! `kiln compare` on lavapipe: a graph against itself has no error, two graphs that differ in
//! one parameter report exactly that pass's change, the gates exit 1 when tripped, and the
//! report folder holds what it promises.

mod support;

use std::path::PathBuf;
use support::*;

const SCENE: &str = "assets/scenes/courtyard.scene.ron";

/// A graph inside the project (so its `extends` stays in the project root) that is
/// forward_plus with tonemap's exposure raised.
fn brighter_forward_plus() -> PathBuf {
    let dir = root().join(format!("target/cli-tests/compare-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("brighter.graph.ron");
    std::fs::write(
        &path,
        r#"Graph(
    extends: "../../../graphs/forward_plus.graph.ron",
    name: "forward_plus_brighter",
    overrides: {"tonemap": Patch(params: {"exposure_ev": 0.5})},
)"#,
    )
    .unwrap();
    path
}

fn compare_json(args: &[&str]) -> (i32, serde_json::Value, String) {
    let mut all = vec![
        "compare", "--size", "160x90", "--frames", "3", "--format", "json",
    ];
    all.extend_from_slice(args);
    let o = kiln(&all);
    let json = serde_json::from_str(&stdout(&o))
        .unwrap_or_else(|e| panic!("{e}: {}{}", stdout(&o), stderr(&o)));
    (code(&o), json, stderr(&o))
}

#[test]
fn a_graph_against_itself_has_no_error_and_no_change() {
    let (code, json, err) = compare_json(&[
        "graphs/forward_plus.graph.ron",
        "graphs/forward_plus.graph.ron",
        SCENE,
    ]);
    assert_eq!(code, 0, "{err}");
    let second = &json["graphs"][1];
    let e = &second["error"];
    assert_eq!(e["flip"]["mean"], 0.0);
    assert_eq!(e["flip"]["max"], 0.0);
    assert!(e["psnr_db"].is_null(), "equal frames: infinite PSNR");
    assert_eq!(e["rel_mse"], 0.0);
    assert_eq!(e["hdr_resource"], "hdr_final");
    assert_eq!(second["changes"].as_array().unwrap().len(), 0);
    assert!(
        json["graphs"][0]["error"].is_null(),
        "the first is the reference"
    );
}

#[test]
fn one_parameter_changed_is_reported_as_that_passs_change_and_gates_trip() {
    let brighter = brighter_forward_plus();
    let brighter = brighter.to_str().unwrap();
    let (code, json, err) = compare_json(&["graphs/forward_plus.graph.ron", brighter, SCENE]);
    assert_eq!(code, 0, "{err}");
    let changes = json["graphs"][1]["changes"].as_array().unwrap();
    assert_eq!(
        changes,
        &vec![
            serde_json::json!({"Params": {"pass": "tonemap", "params": [["exposure_ev", "0.0", "0.5"]]}})
        ],
        "exactly tonemap's exposure"
    );
    let e = &json["graphs"][1]["error"];
    let flip = e["flip"]["mean"].as_f64().unwrap();
    assert!(flip > 0.01, "half a stop brighter is visible: FLIP {flip}");
    // The HDR before tonemapping is the same: exposure is applied in the tonemap pass.
    assert_eq!(e["rel_mse"], 0.0);
    // Quality gates: tripped above the error, not below it.
    let (tripped, _, err) = compare_json(&[
        "graphs/forward_plus.graph.ron",
        brighter,
        SCENE,
        "--fail-if",
        &format!("flip_mean>{}", flip * 0.5),
    ]);
    assert_eq!(tripped, 1, "{err}");
    assert!(err.contains("flip_mean>"), "{err}");
    let (passed, _, err) = compare_json(&[
        "graphs/forward_plus.graph.ron",
        brighter,
        SCENE,
        "--fail-if",
        &format!("flip_mean>{}", flip * 2.0),
        "--fail-if",
        "ms>+400%",
    ]);
    assert_eq!(passed, 0, "{err}");
    // A time gate relative to the first graph: more than 10% of its time trips `ms>-90%`.
    let (slow, _, err) = compare_json(&[
        "graphs/forward_plus.graph.ron",
        brighter,
        SCENE,
        "--fail-if",
        "ms>-90%",
    ]);
    assert_eq!(slow, 1, "{err}");
    assert!(err.contains("`ms>-90%`"), "{err}");
}

#[test]
fn the_report_folder_holds_the_frames_maps_and_reports_and_works_offline() {
    let out = root().join(format!(
        "target/cli-tests/compare-folder-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&out);
    let o = kiln(&[
        "compare",
        "graphs/forward_plus.graph.ron",
        "graphs/forward_plus_no_ao.graph.ron",
        SCENE,
        "--size",
        "160x90",
        "--frames",
        "2",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    // The terminal table names both graphs and the removed AO passes.
    let text = stdout(&o);
    assert!(
        text.contains("forward_plus_no_ao") && text.contains("- gtao\n"),
        "{text}"
    );
    for file in [
        "0_forward_plus.png",
        "1_forward_plus_no_ao.png",
        "1_forward_plus_no_ao.flip.png",
        "1_forward_plus_no_ao.difference.png",
        "side_by_side.png",
        "report.md",
        "report.json",
        "index.html",
    ] {
        assert!(out.join(file).is_file(), "{file} was not written");
    }
    let side = image::open(out.join("side_by_side.png")).unwrap();
    assert_eq!((side.width(), side.height()), (160 * 2 + 4, 90));
    let html = std::fs::read_to_string(out.join("index.html")).unwrap();
    assert!(
        !html.contains("http"),
        "index.html reaches out to the network"
    );
    assert!(html.contains("type=\"range\""));
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("(1_forward_plus_no_ao.flip.png)"));
}

#[test]
fn bad_requests_exit_2_and_broken_graphs_exit_1() {
    let o = kiln(&["compare", "graphs/forward_plus.graph.ron", SCENE]);
    assert_eq!(code(&o), 2, "one graph and no reference: {}", stderr(&o));
    let o = kiln(&[
        "compare",
        "graphs/forward_plus.graph.ron",
        "graphs/minimal.graph.ron",
        SCENE,
        "--fail-if",
        "speed>1",
    ]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("unknown metric"), "{}", stderr(&o));
    let broken = scratch("broken.graph.ron", b"Graph(name: \"x\", passes: [,")
        .to_str()
        .unwrap()
        .to_string();
    let o = kiln(&[
        "compare",
        "graphs/minimal.graph.ron",
        &broken,
        SCENE,
        "--size",
        "64x64",
        "--frames",
        "1",
    ]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("broken.graph.ron:1:"), "{}", stderr(&o));
    let o = kiln(&[
        "compare",
        "graphs/minimal.graph.ron",
        "graphs/nope.graph.ron",
        SCENE,
    ]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
}
