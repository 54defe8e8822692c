//! `kiln tune` on lavapipe: the variant it writes extends the input, patches only the tuned
//! parameters, validates, and its point is within the budget; a budget nothing meets exits 1.

mod support;

use support::*;

#[test]
fn tune_writes_a_variant_within_the_budget_that_validates() {
    let dir = root().join(format!("target/cli-tests/tune-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("tuned.graph.ron");
    let o = kiln(&[
        "tune",
        "graphs/forward_plus.graph.ron",
        "assets/scenes/courtyard.scene.ron",
        "--param",
        "gtao.slices=1,2,3",
        "--param",
        "gtao.steps=2,4,6",
        "--budget",
        "flip_mean<=0.002",
        "--size",
        "128x72",
        "--frames",
        "2",
        "-o",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code(&o), 0, "{}{}", stdout(&o), stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    assert!(
        text.contains("extends: \"../../../graphs/forward_plus.graph.ron\""),
        "{text}"
    );
    assert!(
        text.contains("\"gtao\": Patch(params: {\"slices\": "),
        "{text}"
    );
    assert_eq!(
        text.matches("Patch(").count(),
        1,
        "only the tuned pass: {text}"
    );
    let line = stdout(&o);
    let error: f64 = line
        .split("error ")
        .nth(1)
        .and_then(|t| t.split(')').next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("{line}"));
    assert!(error <= 0.002, "{line}");
    let v = kiln(&["validate", out.to_str().unwrap()]);
    assert_eq!(code(&v), 0, "{}", stderr(&v));
}

#[test]
fn a_budget_nothing_meets_exits_1_and_a_bad_budget_2() {
    let o = kiln(&[
        "tune",
        "graphs/forward_plus.graph.ron",
        "assets/scenes/courtyard.scene.ron",
        "--param",
        "gtao.slices=1,2",
        "--budget",
        "psnr>=1000",
        "--size",
        "64x36",
        "--frames",
        "1",
        "--reference",
        "graphs/forward_plus_no_ao.graph.ron",
    ]);
    assert_eq!(code(&o), 1, "{}", stderr(&o));
    assert!(stderr(&o).contains("no setting measured is within the budget"));
    let o = kiln(&[
        "tune",
        "graphs/forward_plus.graph.ron",
        "assets/scenes/courtyard.scene.ron",
        "--param",
        "gtao.slices=1,2",
        "--budget",
        "flip<0.1",
    ]);
    assert_eq!(code(&o), 2, "{}", stderr(&o));
}
