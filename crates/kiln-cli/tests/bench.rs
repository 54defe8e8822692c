//! `kiln bench --sweep` on lavapipe: one row per grid point, the highest setting is its own
//! reference, the outputs are written, and bad sweeps are refused.

mod support;

use support::*;

#[test]
fn a_grid_sweep_gives_one_row_per_point_and_writes_its_table_and_plot() {
    let out = root().join(format!("target/cli-tests/bench-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = kiln(&[
        "bench",
        "graphs/forward_plus.graph.ron",
        "assets/scenes/courtyard.scene.ron",
        "--sweep",
        "gtao.slices=1,3",
        "--sweep",
        "gtao.steps=2,6",
        "--size",
        "128x72",
        "--frames",
        "2",
        "--format",
        "json",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), 4, "2 x 2 grid");
    assert_eq!(
        json["axes"],
        serde_json::json!(["gtao.slices", "gtao.steps"])
    );
    assert_eq!(points[1]["values"], serde_json::json!(["1", "6"]));
    // The highest setting is the reference: no error; the cheapest has some.
    assert_eq!(points[3]["flip_mean"], 0.0);
    assert!(points[0]["flip_mean"].as_f64().unwrap() > 0.0);
    assert!(points.iter().any(|p| p["pareto"] == true));
    assert!(
        points[0]["ms"].as_f64().is_some(),
        "lavapipe has timestamps"
    );
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 5, "{csv}");
    assert!(csv.starts_with("gtao.slices,gtao.steps,swept_ms,"), "{csv}");
    let svg = std::fs::read_to_string(out.join("sweep.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("Pareto front"));
    assert!(out.join("sweep.json").is_file());
}

#[test]
fn bad_sweeps_are_refused() {
    for (sweep, wanted) in [
        ("gtao.slices", 2),
        ("gtao.slices=1}", 2),
        ("nope.slices=1,2", 1),
        ("gtao.slices=1.5", 1),
    ] {
        let o = kiln(&[
            "bench",
            "graphs/forward_plus.graph.ron",
            "assets/scenes/courtyard.scene.ron",
            "--sweep",
            sweep,
            "--size",
            "64x36",
            "--frames",
            "1",
        ]);
        assert_eq!(code(&o), wanted, "{sweep}: {}", stderr(&o));
    }
}

#[test]
fn a_resource_field_and_a_linked_parameter_are_swept_together() {
    // Cascades and the shadow map's layers must agree: one axis sets both.
    let o = kiln(&[
        "bench",
        "graphs/forward_plus.graph.ron",
        "assets/scenes/courtyard.scene.ron",
        "--sweep",
        "shadows.cascades+@shadow_map.layers=1,4",
        "--sweep",
        "@shadow_map.size=Fixed(256, 256),Fixed(1024, 1024)",
        "--size",
        "96x54",
        "--frames",
        "1",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), 4);
    assert_eq!(
        points[0]["values"],
        serde_json::json!(["1", "Fixed(256, 256)"])
    );
    assert_eq!(
        points[3]["flip_mean"], 0.0,
        "the highest setting is the reference"
    );
    assert!(
        points[0]["flip_mean"].as_f64().unwrap() > 0.0,
        "one small cascade differs"
    );
    // Without the link, one cascade against four layers is refused by the compiler.
    let o = kiln(&[
        "bench",
        "graphs/forward_plus.graph.ron",
        "assets/scenes/courtyard.scene.ron",
        "--sweep",
        "shadows.cascades=1,4",
        "--size",
        "64x36",
        "--frames",
        "1",
    ]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("cascades"), "{}", stderr(&o));
}

const LEVELS: [&str; 5] = [
    "docs/sweeps/bloom/levels_1.graph.ron",
    "docs/sweeps/bloom/levels_2.graph.ron",
    "docs/sweeps/bloom/levels_3.graph.ron",
    "docs/sweeps/bloom/levels_4.graph.ron",
    "docs/sweeps/bloom/levels_5.graph.ron",
];

#[test]
fn a_graph_axis_renders_each_variant_graph_and_costs_the_passes_they_change() {
    let out = root().join(format!(
        "target/cli-tests/bench-graphs-{}",
        std::process::id()
    ));
    let _ = std::fs::remove_dir_all(&out);
    let o = kiln(&[
        "bench",
        "graphs/forward_plus.graph.ron",
        "assets/scenes/courtyard.scene.ron",
        "--sweep",
        &format!("graph={}", LEVELS.join(",")),
        "--size",
        "128x72",
        "--frames",
        "2",
        "--format",
        "json",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(json["axes"], serde_json::json!(["graph"]));
    assert_eq!(json["cost"], "SweptPasses");
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), 5, "one point per graph");
    for (p, level) in points.iter().zip(LEVELS) {
        assert_eq!(p["values"], serde_json::json!([level]));
        assert!(p["ms"].as_f64().is_some_and(|ms| ms > 0.0), "{p}");
    }
    // The passes the levels cull or rewire, and nothing they all run alike.
    let mut costed = vec!["tonemap".to_string()];
    costed.extend((2..=5).map(|k| format!("bloom_down_{k}")));
    costed.extend((1..=4).map(|k| format!("bloom_up_{k}")));
    costed.sort();
    assert_eq!(json["costed_passes"], serde_json::json!(costed));
    // Five levels are the reference; one level blooms visibly less widely.
    assert_eq!(points[4]["flip_mean"], 0.0);
    assert!(points[0]["flip_mean"].as_f64().unwrap() > 0.0);
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 6, "{csv}");
    assert!(csv.starts_with("graph,swept_ms,"), "{csv}");
    let svg = std::fs::read_to_string(out.join("sweep.svg")).unwrap();
    assert!(svg.contains("levels_"), "points are labelled by file name");
}

#[test]
fn graph_axis_values_that_do_not_extend_the_input_or_escape_are_refused() {
    let run = |sweep: &str| {
        kiln(&[
            "bench",
            "graphs/forward_plus.graph.ron",
            "assets/scenes/courtyard.scene.ron",
            "--sweep",
            sweep,
            "--size",
            "64x36",
            "--frames",
            "1",
        ])
    };
    let o = run(&format!("graph={},graphs/minimal.graph.ron", LEVELS[0]));
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("minimal.graph.ron: the graph does not extend"),
        "{}",
        stderr(&o)
    );
    let o = run("graph=graphs/no_such.graph.ron");
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("no_such.graph.ron"), "{}", stderr(&o));
    // A graph outside the project whose base is the input: its `extends` leaves its root.
    let input = root().join("graphs/forward_plus.graph.ron");
    let escape = scratch(
        "escape.graph.ron",
        format!(
            "Graph(extends: {:?}, name: \"escape\")",
            input.canonicalize().unwrap().display().to_string()
        )
        .as_bytes(),
    );
    let o = run(&format!("graph={}", escape.display()));
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("path-outside-root"), "{}", stderr(&o));
    // Two graph axes, and a graph linked to a parameter.
    let o = kiln(&[
        "bench",
        "graphs/forward_plus.graph.ron",
        "assets/scenes/courtyard.scene.ron",
        "--sweep",
        &format!("graph={}", LEVELS[0]),
        "--sweep",
        &format!("graph={}", LEVELS[1]),
        "--size",
        "64x36",
    ]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("given twice"), "{}", stderr(&o));
    let o = run(&format!("graph+gtao.slices={}", LEVELS[0]));
    assert_eq!(code(&o), 2, "{}", stderr(&o));
}

const SPHERES: &str = "docs/sweeps/ibl_spheres.scene.ron";

#[test]
fn a_scene_field_sweep_costs_the_ibl_prefilter() {
    let out = root().join(format!("target/cli-tests/bench-ibl-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = kiln(&[
        "bench",
        "graphs/forward_plus.graph.ron",
        SPHERES,
        "--sweep",
        "scene:environment.prefilter_samples=1,(2, 4, 8, 8, 8),16",
        "--size",
        "96x54",
        "--frames",
        "1",
        "--format",
        "json",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(json["cost"], "Prefilter");
    let points = json["points"].as_array().unwrap();
    assert_eq!(points.len(), 3);
    assert_eq!(points[1]["values"], serde_json::json!(["(2, 4, 8, 8, 8)"]));
    for p in points {
        assert!(p["ms"].as_f64().is_some_and(|ms| ms > 0.0), "{p}");
    }
    // 16 samples are the reference; one sample per texel is visibly wrong on the spheres.
    assert_eq!(points[2]["flip_mean"], 0.0);
    assert!(points[0]["flip_mean"].as_f64().unwrap() > 0.0);
    let csv = std::fs::read_to_string(out.join("sweep.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4, "{csv}");
    assert!(
        csv.starts_with("scene:environment.prefilter_samples,prefilter_build_ms,"),
        "{csv}"
    );
}

#[test]
fn bad_scene_field_sweeps_are_refused() {
    let run = |scene: &str, sweeps: &[&str]| {
        let mut args = vec!["bench", "graphs/forward_plus.graph.ron", scene];
        for s in sweeps {
            args.extend(["--sweep", s]);
        }
        args.extend(["--size", "64x36", "--frames", "1"]);
        kiln(&args)
    };
    // A count the scene format refuses, named with the file's line and column.
    let o = run(SPHERES, &["scene:environment.prefilter_samples=0,16"]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    let err = stderr(&o);
    assert!(
        err.contains("scene:environment.prefilter_samples=0: ")
            && err.contains("ibl_spheres.scene.ron:")
            && err.contains("expected a sample count from 1 to 1024, found 0"),
        "{err}"
    );
    // Build time and frame time are not summed.
    let o = run(
        SPHERES,
        &[
            "scene:environment.prefilter_samples=8,16",
            "gtao.slices=1,2",
        ],
    );
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("apart"), "{}", stderr(&o));
    // The courtyard's sky is no map: it has no prefilter to cost.
    let o = run(
        "assets/scenes/courtyard.scene.ron",
        &["scene:fog.density=0.01,0.02"],
    );
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("no Hdr environment"), "{}", stderr(&o));
    // kiln tune writes a graph: it takes no scene fields.
    let o = kiln(&[
        "tune",
        "graphs/forward_plus.graph.ron",
        SPHERES,
        "--param",
        "scene:environment.prefilter_samples=8,16",
        "--budget",
        "flip_mean<=0.1",
    ]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
    assert!(stderr(&o).contains("kiln bench"), "{}", stderr(&o));
}

/// `--cost frame-wall`: each point costs its whole frame's wall time, which holds every
/// pass's work, so it is at least the sum of the passes' timestamps; scene fields, which
/// cost a build, refuse it.
#[test]
fn the_frame_wall_cost_times_whole_frames_and_is_refused_for_scene_fields() {
    let o = kiln(&[
        "bench",
        "graphs/forward_plus.graph.ron",
        "assets/scenes/courtyard.scene.ron",
        "--sweep",
        "gtao.slices=1,2",
        "--cost",
        "frame-wall",
        "--size",
        "96x54",
        "--frames",
        "3",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0, "{}", stderr(&o));
    let json: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
    assert_eq!(json["cost"], "FrameWall");
    assert_eq!(json["costed_passes"], serde_json::json!([]));
    for p in json["points"].as_array().unwrap() {
        let wall = p["ms"].as_f64().unwrap();
        let passes = p["total_ms"]["median"].as_f64().unwrap();
        assert!(wall >= passes && passes > 0.0, "{p}");
    }
    let o = kiln(&[
        "bench",
        "graphs/forward_plus.graph.ron",
        SPHERES,
        "--sweep",
        "scene:environment.prefilter_samples=1,16",
        "--cost",
        "frame-wall",
        "--size",
        "64x36",
        "--frames",
        "1",
    ]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(
        stderr(&o).contains("scene fields cost the scene's build"),
        "{}",
        stderr(&o)
    );
}
