//! `kiln render --time T` and `--frames N --fps F` on an animated glTF model: the moment
//! rendered is the one asked for.

mod support;

use support::*;

const MODEL: &str = "../shared/assets/gltf/BoxAnimated/glTF-Binary/BoxAnimated.glb";

fn frame(name: &str, extra: &[&str]) -> Vec<u8> {
    let out = std::env::temp_dir().join(format!("kiln-time-{}-{name}.png", std::process::id()));
    let mut args = vec![
        "render",
        "graphs/minimal.graph.ron",
        MODEL,
        "-o",
        out.to_str().unwrap(),
        "--size",
        "96x96",
    ];
    args.extend_from_slice(extra);
    let o = kiln(&args);
    assert_eq!(code(&o), 0, "{}{}", stdout(&o), stderr(&o));
    image::open(&out)
        .expect("the frame was written")
        .to_rgba8()
        .into_raw()
}

#[test]
fn the_time_asked_for_is_the_moment_rendered() {
    let start = frame("t0", &["--time", "0"]);
    let later = frame("t1", &["--time", "1.5"]);
    assert_ne!(start, later, "BoxAnimated moves between 0 and 1.5 s");
    // After the last keyframe every clip holds its last pose.
    assert_eq!(
        frame("t100", &["--time", "100"]),
        frame("t200", &["--time", "200"])
    );
    // Frame 3 of a 2 fps sequence from 0 s is the moment 1.5 s.
    assert_eq!(
        frame("seq", &["--time", "0", "--frames", "4", "--fps", "2"]),
        later
    );
}

#[test]
fn a_time_or_rate_that_is_not_a_number_is_refused() {
    for bad in [
        ["--time", "nan"],
        ["--time", "inf"],
        ["--fps", "0"],
        ["--fps", "-3"],
    ] {
        let mut args = vec!["render", "graphs/minimal.graph.ron", MODEL, "-o", "x.png"];
        args.extend_from_slice(&bad);
        let o = kiln(&args);
        assert_eq!(code(&o), 2, "{bad:?} is refused: {}", stderr(&o));
    }
}
