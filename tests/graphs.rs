//! Every shipped graph compiles, and its text plan at 1920x1080 matches the reviewed
//! snapshot in `tests/snapshots/`. After an intended change, regenerate with
//! `UPDATE_SNAPSHOTS=1 cargo test -p kiln-tests --test graphs` and review the diff.

use kiln_graph::report::plan_to_text;
use kiln_graph::{
    CompileOptions, Diagnostics, FsLoader, LimitsProfile, SceneFeatures, Sources, compile,
    load_graph,
};
use kiln_tests::{root, shipped_graphs};
use std::path::Path;

fn compile_file(path: &Path, options: &CompileOptions) -> kiln_graph::Plan {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let plan = load_graph(path, &mut FsLoader, &mut sources, &mut diags)
        .and_then(|d| compile(&d, options, &mut diags));
    assert!(
        diags.items.is_empty(),
        "{}: {:#?}",
        path.display(),
        diags.items
    );
    plan.unwrap_or_else(|| panic!("{} did not compile", path.display()))
}

#[test]
fn text_plans_match_snapshots() {
    let update = std::env::var_os("UPDATE_SNAPSHOTS").is_some();
    let mut mismatches = Vec::new();
    for path in shipped_graphs() {
        let plan = compile_file(&path, &CompileOptions::default());
        let text = plan_to_text(&plan);
        let stem = path
            .file_name()
            .unwrap()
            .to_string_lossy()
            .replace(".graph.ron", "");
        let snap = root()
            .join("tests/snapshots")
            .join(format!("{stem}.1920x1080.txt"));
        if update {
            std::fs::write(&snap, &text).unwrap();
            continue;
        }
        let expected = std::fs::read_to_string(&snap).unwrap_or_else(|_| {
            panic!(
                "missing snapshot {}; run with UPDATE_SNAPSHOTS=1",
                snap.display()
            )
        });
        if expected != text {
            let first = expected
                .lines()
                .zip(text.lines())
                .position(|(a, b)| a != b)
                .unwrap_or(0);
            mismatches.push(format!(
                "{}: first difference at line {}:\n  snapshot: {}\n  now:      {}",
                stem,
                first + 1,
                expected.lines().nth(first).unwrap_or(""),
                text.lines().nth(first).unwrap_or("")
            ));
        }
    }
    assert!(
        mismatches.is_empty(),
        "plans changed:\n{}",
        mismatches.join("\n")
    );
}

#[test]
fn shipped_graphs_compile_for_every_scene_and_profile() {
    let feature_sets = [
        SceneFeatures::all(),
        SceneFeatures::none(),
        SceneFeatures::parse_list("sun,sun_shadows").unwrap(),
    ];
    for path in shipped_graphs() {
        for features in feature_sets {
            for limits in [LimitsProfile::Default, LimitsProfile::Downlevel] {
                for (width, height) in [(320, 180), (1920, 1080), (2048, 2048)] {
                    compile_file(
                        &path,
                        &CompileOptions {
                            width,
                            height,
                            features,
                            limits: limits.clone(),
                            ..CompileOptions::default()
                        },
                    );
                }
            }
        }
    }
}

#[test]
fn culling_follows_the_scene() {
    let fp = root().join("graphs/forward_plus.graph.ron");
    let plan = compile_file(
        &fp,
        &CompileOptions {
            features: SceneFeatures::none(),
            ..CompileOptions::default()
        },
    );
    let reason = |pass: &str| {
        plan.culled
            .iter()
            .find(|c| &*c.pass == pass)
            .map(|c| c.reason.clone())
    };
    assert_eq!(
        reason("light_cull").as_deref(),
        Some("scene has no local lights")
    );
    assert_eq!(
        reason("shadows").as_deref(),
        Some("scene has no sun shadows")
    );
    assert_eq!(reason("clouds").as_deref(), Some("scene has no clouds"));
    assert_eq!(reason("fog_inject").as_deref(), Some("scene has no fog"));
    let forward = plan.passes.iter().find(|p| &*p.name == "forward").unwrap();
    assert_eq!(
        forward.defaulted.iter().map(|s| &**s).collect::<Vec<_>>(),
        ["shadow_map", "light_grid"]
    );
    // The scene that needs everything culls nothing.
    assert!(
        compile_file(&fp, &CompileOptions::default())
            .culled
            .is_empty()
    );
}

#[test]
fn variants_differ_from_their_base_only_where_they_say() {
    let base = compile_file(
        &root().join("graphs/forward_plus.graph.ron"),
        &CompileOptions::default(),
    );
    let no_ao = compile_file(
        &root().join("graphs/forward_plus_no_ao.graph.ron"),
        &CompileOptions::default(),
    );
    let names = |p: &kiln_graph::Plan| p.passes.iter().map(|x| x.name.clone()).collect::<Vec<_>>();
    let mut expected = names(&base);
    expected.retain(|n| !n.starts_with("gtao"));
    assert_eq!(names(&no_ao), expected);
    assert_eq!(
        no_ao
            .passes
            .iter()
            .find(|p| &*p.name == "forward")
            .unwrap()
            .defaulted
            .iter()
            .map(|s| &**s)
            .collect::<Vec<_>>(),
        ["ao"]
    );
    assert!(no_ao.unused_resources.iter().any(|r| &**r == "ao"));
    let cheap = compile_file(
        &root().join("graphs/forward_plus_cheap_clouds.graph.ron"),
        &CompileOptions::default(),
    );
    let clouds = cheap.passes.iter().find(|p| &*p.name == "clouds").unwrap();
    assert!(
        clouds
            .params
            .iter()
            .any(|(n, v)| n == "steps" && *v == kiln_graph::compile::validate::ParamValue::U32(32))
    );
    let res = cheap
        .resources
        .iter()
        .find(|r| &*r.name == "clouds_half")
        .unwrap();
    assert!(matches!(
        res.desc,
        kiln_graph::plan::ResourceShape::Texture {
            width: 480,
            height: 270,
            ..
        }
    ));
}

#[test]
fn transient_attachments_and_store_ops() {
    let plan = compile_file(
        &root().join("graphs/forward_plus.graph.ron"),
        &CompileOptions::default(),
    );
    // The prepass depth is sampled later, so it is stored and cannot be transient.
    let depth = plan.resources.iter().find(|r| &*r.name == "depth").unwrap();
    assert!(!depth.transient_attachment);
    let prepass = plan.passes.iter().find(|p| &*p.name == "prepass").unwrap();
    assert_eq!(
        prepass
            .accesses
            .iter()
            .find(|a| &*a.resource == "depth")
            .unwrap()
            .store,
        Some(kiln_graph::compile::usage::Store::Store)
    );
    // Every usage set is exactly what the accesses need.
    let hdr = plan.resources.iter().find(|r| &*r.name == "hdr").unwrap();
    assert_eq!(hdr.usages.names(), ["TEXTURE_BINDING", "RENDER_ATTACHMENT"]);
    let grid = plan
        .resources
        .iter()
        .find(|r| &*r.name == "light_grid")
        .unwrap();
    assert_eq!(grid.usages.names(), ["STORAGE"]);
}

#[test]
fn a_msaa_target_resolved_in_its_pass_is_a_transient_attachment() {
    let text = r#"Graph(name: "msaa", output: "ldr", resources: {
        "depth": Texture(format: Depth32Float, size: Output, samples: 4),
        "hdr_msaa": Texture(format: Rgba16Float, size: Output, samples: 4),
        "hdr": Texture(format: Rgba16Float, size: Output),
        "ldr": Texture(format: Rgba8UnormSrgb, size: Output),
    }, passes: [
        Pass(name: "forward", kind: "forward_pbr", writes: {"depth": Depth(Clear(0.0)), "hdr_msaa": Color(Clear((0.0, 0.0, 0.0, 1.0))), "hdr": Resolve}),
        Pass(name: "tonemap", kind: "fullscreen", shader: "t.wgsl", reads: {"hdr": Sampled}, writes: {"ldr": Color(DontCare)}),
    ])"#;
    let (plan, diags, _) =
        kiln_graph::compile_text("msaa.graph.ron", text, &CompileOptions::default());
    assert!(diags.items.is_empty(), "{:#?}", diags.items);
    let plan = plan.unwrap();
    let flag = |n: &str| {
        plan.resources
            .iter()
            .find(|r| &*r.name == n)
            .unwrap()
            .transient_attachment
    };
    assert!(flag("depth") && flag("hdr_msaa") && !flag("hdr"));
}
