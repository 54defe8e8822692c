//! `kiln render --time T` and `--frames N --fps F` on an animated glTF model: the moment
//! rendered is the one asked for; the `skinning` pass is timed where the scene has skins.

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

const SKIN: &str = "../shared/assets/gltf/SimpleSkin/glTF/SimpleSkin.gltf";

/// The pass lines `kiln render` prints, by name.
fn timed_passes(stdout: &str) -> Vec<String> {
    stdout
        .lines()
        .filter(|l| l.ends_with(" ms"))
        .filter_map(|l| l.split_whitespace().next().map(String::from))
        .collect()
}

#[test]
fn the_skinning_pass_is_timed_on_a_skinned_scene_and_culled_on_others() {
    let out = std::env::temp_dir().join(format!("kiln-time-{}-skin.png", std::process::id()));
    let render = |graph: &str, model: &str, shaders: &[&str]| {
        let mut args = vec![
            "render",
            graph,
            model,
            "-o",
            out.to_str().unwrap(),
            "--size",
            "96x96",
            "--time",
            "0.5",
            "--frames",
            "3",
        ];
        args.extend_from_slice(shaders);
        let o = kiln(&args);
        assert_eq!(code(&o), 0, "{}{}", stdout(&o), stderr(&o));
        o
    };
    let skinned = render("graphs/minimal.graph.ron", SKIN, &[]);
    assert!(
        timed_passes(&stdout(&skinned)).contains(&"skinning".to_string()),
        "{}",
        stdout(&skinned)
    );
    assert!(
        !stderr(&skinned).contains("warning"),
        "{}",
        stderr(&skinned)
    );
    // BoxAnimated moves nodes only: no skins, so no posing pass.
    let boxes = render("graphs/minimal.graph.ron", MODEL, &[]);
    let passes = timed_passes(&stdout(&boxes));
    assert!(passes.contains(&"prepass".to_string()), "{passes:?}");
    assert!(!passes.contains(&"skinning".to_string()), "{passes:?}");

    // A graph without the pass: the executor poses the skin, and says so.
    let text = std::fs::read_to_string(root().join("graphs/minimal.graph.ron")).unwrap();
    let start = text
        .find("        Pass(\n            name: \"skinning\"")
        .unwrap();
    let end = start + text[start..].find("        ),\n").unwrap() + "        ),\n".len();
    let without = text[..start].to_string() + &text[end..];
    let without = without
        .replace("after: [\"skinning\"], ", "")
        .replace("            after: [\"skinning\"],\n", "")
        .replace("after: [\"sky\", \"skinning\"]", "after: [\"sky\"]");
    let graph = scratch("no_skinning.graph.ron", without.as_bytes());
    let shaders = root().join("shaders");
    let bare = render(
        graph.to_str().unwrap(),
        SKIN,
        &["--shaders", shaders.to_str().unwrap()],
    );
    assert!(
        stderr(&bare).contains("warning: graph `minimal` has no kept `skinning` pass"),
        "{}",
        stderr(&bare)
    );
    assert!(!timed_passes(&stdout(&bare)).contains(&"skinning".to_string()));
}
