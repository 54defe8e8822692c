//! The `kiln` binary: exit codes, output formats, and no panics on bad input.

mod support;

use std::process::Command;
use support::{code, kiln, root, scratch, stderr, stdout};

#[test]
fn validate_shipped_graphs_succeeds() {
    let o = kiln(&["validate", "graphs/"]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("validated 5 graph file(s): 0 error(s)"),
        "{err}"
    );
    // The only warnings are shaders whose passes are implemented in a later step.
    assert!(
        err.lines()
            .filter(|l| l.starts_with("warning"))
            .all(|l| l.starts_with("warning[missing-shader]")),
        "{err}"
    );
    // minimal has every shader it names.
    let o = kiln(&[
        "validate",
        "--limits",
        "downlevel",
        "--deny-warnings",
        "graphs/minimal.graph.ron",
    ]);
    assert_eq!(code(&o), 0, "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn compile_json_has_exactly_the_four_memory_figures() {
    let o = kiln(&[
        "compile",
        "graphs/forward_plus.graph.ron",
        "--format",
        "json",
    ]);
    assert_eq!(code(&o), 0);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json plan");
    let memory = v["memory"].as_object().expect("memory object");
    let mut keys: Vec<&str> = memory.keys().map(String::as_str).collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "heap_bytes",
            "lower_bound_bytes",
            "naive_bytes",
            "physical_bytes",
            "tiled_lower_bound_bytes",
            "transient_attachment_bytes"
        ]
    );
    // forward_plus has no transient attachment: every target is stored or sampled.
    assert_eq!(memory["transient_attachment_bytes"], 0);
    assert!(
        memory
            .iter()
            .filter(|(k, _)| *k != "transient_attachment_bytes")
            .all(|(_, x)| x.as_u64().is_some_and(|b| b > 0))
    );
    // Deterministic across runs.
    let again = kiln(&[
        "compile",
        "graphs/forward_plus.graph.ron",
        "--format",
        "json",
    ]);
    assert_eq!(o.stdout, again.stdout);
}

#[test]
fn compile_text_lists_culled_passes_with_reasons() {
    let o = kiln(&[
        "compile",
        "graphs/forward_plus.graph.ron",
        "--features",
        "sun,sun_shadows",
        "--size",
        "320x180",
    ]);
    assert_eq!(code(&o), 0);
    let text = String::from_utf8_lossy(&o.stdout);
    assert!(text.contains("plan `forward_plus` at 320x180"));
    assert!(text.contains("light_cull: scene has no local lights"));
    assert!(text.contains("clouds: scene has no clouds"));
}

#[test]
fn dot_output_is_accepted_by_graphviz() {
    let o = kiln(&["compile", "graphs/deferred.graph.ron", "--format", "dot"]);
    assert_eq!(code(&o), 0);
    let dot = Command::new("dot")
        .arg("-Tsvg")
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn();
    // graphviz is installed by scripts/test.sh; without it this check cannot be made.
    let mut child = dot.expect("graphviz `dot` must be installed (scripts/test.sh installs it)");
    use std::io::Write;
    child.stdin.take().unwrap().write_all(&o.stdout).unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("<svg"));
}

#[test]
fn exit_codes() {
    let bad = scratch(
        "bad.graph.ron",
        b"Graph(name: \"x\", output: \"ldr\", resources: {}, passes: [])",
    );
    let o = kiln(&["validate", bad.to_str().unwrap()]);
    assert_eq!(code(&o), 1, "errors in the input");
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown resource `ldr`"));
    assert_eq!(
        code(&kiln(&["validate", "no/such/file.graph.ron"])),
        2,
        "missing file"
    );
    assert_eq!(
        code(&kiln(&[
            "compile",
            "graphs/minimal.graph.ron",
            "--size",
            "wide"
        ])),
        2,
        "bad option"
    );
    assert_eq!(
        code(&kiln(&[
            "compile",
            "graphs/minimal.graph.ron",
            "--features",
            "local_light"
        ])),
        2,
        "unknown feature"
    );
    assert_eq!(code(&kiln(&["frobnicate"])), 2, "unknown command");
    let unreadable_base = scratch(
        "v.graph.ron",
        b"Graph(extends: \"missing.graph.ron\", name: \"v\")",
    );
    assert_eq!(
        code(&kiln(&["validate", unreadable_base.to_str().unwrap()])),
        1,
        "a bad `extends` is an input error"
    );
}

#[test]
fn warnings_pass_unless_denied() {
    let text = std::fs::read_to_string(root().join("graphs/minimal.graph.ron")).unwrap();
    let with_unused = text.replace(
        "\"ldr\": Texture",
        "\"spare\": Texture(format: R8Unorm, size: Output),\n        \"ldr\": Texture",
    );
    let path = scratch("warn.graph.ron", with_unused.as_bytes());
    let p = path.to_str().unwrap();
    let o = kiln(&["validate", p]);
    assert_eq!(code(&o), 0);
    assert!(String::from_utf8_lossy(&o.stderr).contains("warning[unused-resource]"));
    assert_eq!(code(&kiln(&["validate", "--deny-warnings", p])), 1);
}

#[test]
fn json_and_github_diagnostics() {
    let path = scratch("typo.graph.ron", b"Graph(\n  name: \"x\",\n  output: \"ldr\",\n  resources: {\"ldr\": Texture(format: Rgba8Unorm, size: Outpt)},\n)\n");
    let p = path.to_str().unwrap();
    let o = kiln(&["validate", "--format", "json", p]);
    assert_eq!(code(&o), 1);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json array");
    let d = &v.as_array().unwrap()[0];
    for key in [
        "severity",
        "code",
        "message",
        "file",
        "line",
        "column",
        "end_line",
        "end_column",
        "hint",
    ] {
        assert!(d.get(key).is_some(), "missing {key} in {d}");
    }
    assert_eq!(
        (d["line"].as_u64(), d["column"].as_u64()),
        (Some(4), Some(56))
    );
    assert_eq!(
        d["hint"],
        "did you mean `Output`? (expected one of `Output`, `Scaled`, `Fixed` or `SameAs`)"
    );
    let o = kiln(&["validate", "--format", "github", p]);
    let line = String::from_utf8_lossy(&o.stdout);
    assert!(
        line.starts_with(&format!(
            "::error file={},line=4,col=56,",
            p.replace(':', "%3A")
        )),
        "{line}"
    );
}

#[test]
fn bad_inputs_never_panic() {
    let good = std::fs::read(root().join("graphs/forward_plus.graph.ron")).unwrap();
    let mut inputs: Vec<Vec<u8>> = vec![
        Vec::new(),
        vec![0xff, 0xfe, 0x00],
        b"[[[[[[".to_vec(),
        b"\"unterminated".to_vec(),
    ];
    for cut in (0..good.len()).step_by(good.len() / 12) {
        inputs.push(good[..cut].to_vec());
    }
    for (i, input) in inputs.iter().enumerate() {
        let path = scratch(&format!("bad{i}.graph.ron"), input);
        for args in [vec!["validate"], vec!["compile", "--format", "json"]] {
            let mut args = args.clone();
            args.push(path.to_str().unwrap());
            let o = kiln(&args);
            assert!(
                matches!(code(&o), 0 | 1),
                "{args:?} exited {}: {}",
                code(&o),
                String::from_utf8_lossy(&o.stderr)
            );
        }
    }
}

#[test]
fn validate_checks_every_scene() {
    let path = scratch(
        "sun.graph.ron",
        b"Graph(name: \"s\", output: \"ldr\", resources: {\"ldr\": Texture(format: Rgba8UnormSrgb)}, passes: [\n  Pass(name: \"sunlit\", kind: \"fullscreen\", shader: \"s.wgsl\", when: Has(Sun), writes: {\"ldr\": Color(DontCare)}),\n])",
    );
    let o = kiln(&["validate", path.to_str().unwrap()]);
    assert_eq!(code(&o), 1);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("nothing writes the output `ldr` (for a scene with features: none)"),
        "{err}"
    );
    // Compiling for a scene with a sun is fine.
    assert_eq!(
        code(&kiln(&[
            "compile",
            path.to_str().unwrap(),
            "--features",
            "sun"
        ])),
        0
    );
}

#[test]
fn render_writes_a_frame_and_prints_pass_times() {
    let out = std::env::temp_dir().join(format!("kiln-render-{}.png", std::process::id()));
    let o = kiln(&[
        "render",
        "graphs/minimal.graph.ron",
        "assets/scenes/courtyard.scene.ron",
        "-o",
        out.to_str().unwrap(),
        "--size",
        "160x90",
        "--dump",
        "hdr",
        "--dump",
        "hdr.exr",
        "--dump",
        "depth.exr",
    ]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert_eq!(
        code(&o),
        0,
        "{stdout}{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for pass in ["prepass", "shadows", "forward", "tonemap", "total"] {
        assert!(
            stdout
                .lines()
                .any(|l| l.starts_with(pass) && l.ends_with(" ms")),
            "no time for {pass}: {stdout}"
        );
    }
    let png = std::fs::read(&out).expect("frame written");
    assert_eq!(&png[1..4], b"PNG");
    let dumped =
        |name: &str| out.with_file_name(format!("kiln-render-{}.{name}", std::process::id()));
    assert!(dumped("hdr.png").exists());
    // The EXR keeps what the PNG clamps: the sun-lit HDR target goes above 1.
    let hdr = image::open(dumped("hdr.exr"))
        .expect("hdr.exr")
        .to_rgba32f();
    assert_eq!(hdr.dimensions(), (160, 90));
    assert!(hdr.pixels().all(|p| p.0.iter().all(|c| c.is_finite())));
    assert!(hdr.pixels().any(|p| p.0[..3].iter().any(|&c| c > 1.0)));
    // Reversed-Z depth: everything in 0..=1, the sky at 0, geometry nearer than it.
    let depth = image::open(dumped("depth.exr"))
        .expect("depth.exr")
        .to_rgba32f();
    assert!(
        depth
            .pixels()
            .all(|p| (0.0..=1.0).contains(&p.0[0]) && p.0[0] == p.0[1])
    );
    assert!(depth.pixels().any(|p| p.0[0] == 0.0) && depth.pixels().any(|p| p.0[0] > 0.0));
}

#[test]
fn render_refuses_graphs_with_unimplemented_passes() {
    // forward_plus with its cloud pass pointed at a shader that is not written: a cloudy
    // scene keeps the pass.
    let forward_plus =
        std::fs::read_to_string(root().join("graphs/forward_plus.graph.ron")).unwrap();
    let unwritten = forward_plus.replace("shader: \"clouds.wgsl\"", "shader: \"not_written.wgsl\"");
    assert_ne!(unwritten, forward_plus);
    let graph = scratch("unwritten_clouds.graph.ron", unwritten.as_bytes());
    let scene = scratch(
        "cloudy.scene.ron",
        br#"Scene(entities: [Entity(name: "camera", camera: Perspective(fov_y_degrees: 50.0, near: 0.1))], clouds: Clouds())"#,
    );
    let o = kiln(&[
        "render",
        graph.to_str().unwrap(),
        scene.to_str().unwrap(),
        "-o",
        "/dev/null",
        "--size",
        "64x36",
    ]);
    assert_eq!(code(&o), 1);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("this graph cannot run yet")
            && err.contains(
                "clouds: shader `not_written.wgsl` is missing or does not check against the graph"
            ),
        "{err}"
    );
}

#[test]
fn render_of_forward_plus_times_its_passes_and_dumps_its_intermediates() {
    let out = std::env::temp_dir().join(format!("kiln-fp-{}.png", std::process::id()));
    let o = kiln(&[
        "render",
        "graphs/forward_plus.graph.ron",
        "assets/scenes/many_lights.scene.ron",
        "-o",
        out.to_str().unwrap(),
        "--size",
        "160x90",
        "--dump",
        "ao",
        "--dump",
        "light_grid",
        "--dump",
        "bloom_3",
        "--dump",
        "bloom_up_1.exr",
    ]);
    let stdout = stdout(&o);
    assert_eq!(code(&o), 0, "{stdout}{}", stderr(&o));
    for pass in [
        "gtao_depth",
        "gtao",
        "gtao_denoise",
        "gtao_upsample",
        "light_cull",
        "forward",
        "composite",
        "bloom_down_1",
        "bloom_up_1",
        "tonemap",
    ] {
        assert!(
            stdout
                .lines()
                .any(|l| l.split_whitespace().next() == Some(pass) && l.ends_with(" ms")),
            "no time for {pass}: {stdout}"
        );
    }
    assert!(
        stdout.contains("light_cull: 0 of 60 tiles overflowed"),
        "{stdout}"
    );
    let dumped = |name: &str| out.with_file_name(format!("kiln-fp-{}.{name}", std::process::id()));
    let ao = image::open(dumped("ao.png")).expect("ao").to_luma8();
    assert_eq!(ao.dimensions(), (160, 90));
    // Stalls darken the floor at their feet (to 230 of 255 at this size); open floor is 1.
    assert!(ao.pixels().any(|p| p.0[0] < 240) && ao.pixels().any(|p| p.0[0] == 255));
    // The heat map: the sky's tiles list nothing (black), the floor's list lights.
    let grid = image::open(dumped("light_grid.png"))
        .expect("grid")
        .to_rgb8();
    assert_eq!(grid.dimensions(), (160, 90));
    assert_eq!(grid.get_pixel(0, 0).0, [0, 0, 0]);
    assert!(grid.pixels().any(|p| p.0 != [0, 0, 0]));
    let bloom = image::open(dumped("bloom_3.png")).expect("bloom_3");
    assert_eq!((bloom.width(), bloom.height()), (20, 12));
    let bloom_up = image::open(dumped("bloom_up_1.exr"))
        .expect("bloom_up_1")
        .to_rgba32f();
    assert_eq!(bloom_up.dimensions(), (80, 45));
    assert!(bloom_up.pixels().all(|p| p.0.iter().all(|c| c.is_finite())));
}

#[test]
fn a_problem_in_a_file_several_graphs_extend_is_reported_once() {
    let dir = std::env::temp_dir().join(format!("kiln-extends-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(
        dir.join("base.graph.ron"),
        r#"Graph(name: "base", output: "ldr", resources: {"ldr": Texture(format: Rgba8UnormSrgb)},
    passes: [Pass(name: "post", kind: "fullscreen", shader: "not_yet.wgsl", entry: "fs_main", writes: {"ldr": Color(DontCare)})])"#,
    )
    .unwrap();
    for child in ["a", "b"] {
        std::fs::write(
            dir.join(format!("{child}.graph.ron")),
            format!(r#"Graph(name: "{child}", extends: "base.graph.ron")"#),
        )
        .unwrap();
    }
    let o = kiln(&["validate", "--format", "json", dir.to_str().unwrap()]);
    let all: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON diagnostics");
    let missing: Vec<&serde_json::Value> = all
        .as_array()
        .expect("an array")
        .iter()
        .filter(|d| d["code"] == "missing-shader")
        .collect();
    // Three graphs load base.graph.ron; its one missing shader is one warning.
    assert_eq!(missing.len(), 1, "{all:#}");
    assert!(
        missing[0]["file"]
            .as_str()
            .unwrap()
            .ends_with("base.graph.ron")
    );
    assert_eq!(missing[0]["line"], 2);
}

#[test]
fn limits_adapter_holds_a_graph_to_this_machine_s_gpu() {
    // 12,000 texels wide: past `Limits::default()`'s 8,192, within lavapipe's 16,384.
    let graph = scratch(
        "wide.graph.ron",
        br#"Graph(name: "wide", output: "wide", resources: {
            "wide": Texture(format: Rgba8Unorm, size: Fixed(12000, 16)),
        }, passes: [
            Pass(name: "draw", kind: "fullscreen", shader: "d.wgsl", writes: {"wide": Color(DontCare)}),
        ])"#,
    );
    let default = kiln(&["compile", graph.to_str().unwrap()]);
    assert_eq!(code(&default), 1, "{}", stderr(&default));
    let adapter = kiln(&[
        "compile",
        graph.to_str().unwrap(),
        "--limits",
        "adapter",
        "--format",
        "json",
    ]);
    assert_eq!(code(&adapter), 0, "{}", stderr(&adapter));
    assert!(
        stdout(&adapter).contains(r#""limits": "adapter""#),
        "{}",
        stdout(&adapter)
    );
    let shipped = kiln(&["validate", "--limits", "adapter", "graphs/"]);
    assert_eq!(code(&shipped), 0, "{}", stderr(&shipped));
}
