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
