//! The shipped shaders against the shipped graphs: `tonemap.wgsl` checks clean against both
//! graphs that use it and `bloom.wgsl` against forward_plus's nine bloom passes, every other
//! generic pass names a shader still to be written and gets a `missing-shader` warning, and every file in `shaders/` composes and validates.

use kiln_graph::report::{DiagnosticFormat, render_diagnostics};
use kiln_graph::{Diagnostics, FsLoader, Sources, load_graph};
use kiln_shader::{
    InterfaceValue, ParamSource, ParamValue, PassInterface, ShaderLibrary, ShaderStatus, Stage,
    check_graph,
};
use std::path::PathBuf;

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn check(graph: &str) -> (Vec<PassInterface>, Diagnostics, Sources) {
    let mut sources = Sources::new();
    let mut diags = Diagnostics::default();
    let desc = load_graph(
        &repo().join("graphs").join(graph),
        &mut FsLoader,
        &mut sources,
        &mut diags,
    )
    .expect("the shipped graph loads");
    assert!(!diags.has_errors());
    let mut library = ShaderLibrary::new(repo().join("shaders"));
    let interfaces = check_graph(&desc, &mut library, &mut sources, &mut diags);
    (interfaces, diags, sources)
}

fn render(diags: &Diagnostics, sources: &Sources) -> String {
    render_diagnostics(&diags.items, sources, DiagnosticFormat::Human)
}

#[test]
fn tonemap_checks_clean_against_minimal() {
    let (interfaces, diags, sources) = check("minimal.graph.ron");
    assert!(diags.items.is_empty(), "{}", render(&diags, &sources));
    let [tonemap] = interfaces.as_slice() else {
        panic!("one generic pass: {interfaces:?}");
    };
    assert_eq!(tonemap.entry, "fs_main");
    assert_eq!(tonemap.stage, Stage::Fragment);
    assert_eq!(tonemap.resources[0].resource.as_deref(), Some("hdr"));
    // minimal has no bloom: binding 1 gets the default texture.
    assert_eq!(tonemap.resources[1].resource, None);
    // The bloom is filtered in the shader, from sanitized texels: no sampler.
    assert!(tonemap.samplers.is_empty(), "{:?}", tonemap.samplers);
    let params = tonemap.params.as_ref().unwrap();
    assert_eq!(
        params.member("operator_").unwrap().source,
        ParamSource::Graph(ParamValue::U32(0))
    );
    assert_eq!(
        params.member("bloom_strength").unwrap().source,
        ParamSource::Zero
    );
    assert_eq!(
        params.member("has_bloom").unwrap().source,
        ParamSource::Presence {
            binding: 1,
            resource: None
        }
    );
}

#[test]
fn tonemap_checks_clean_against_forward_plus() {
    let (interfaces, diags, sources) = check("forward_plus.graph.ron");
    assert!(!diags.has_errors(), "{}", render(&diags, &sources));
    let tonemap = interfaces.iter().find(|i| i.pass == "tonemap").unwrap();
    assert_eq!(tonemap.resources[0].resource.as_deref(), Some("hdr_final"));
    assert_eq!(tonemap.resources[1].resource.as_deref(), Some("bloom_up_1"));
    assert!(tonemap.resources[1].optional);
    let params = tonemap.params.as_ref().unwrap();
    assert_eq!(
        params.member("bloom_strength").unwrap().source,
        ParamSource::Graph(ParamValue::F32(0.04))
    );
    let packed = params.pack(&|r| r == "bloom_up_1");
    assert_eq!(packed.len(), 16);
    assert_eq!(&packed[0..4], &1u32.to_le_bytes()); // operator: U32(1), AgX
    assert_eq!(&packed[8..12], &0.04f32.to_le_bytes());
    assert_eq!(&packed[12..16], &1u32.to_le_bytes()); // has_bloom
    assert_eq!(&params.pack(&|_| false)[12..16], &0u32.to_le_bytes());
}

/// forward_plus's nine bloom passes bind as `shaders/bloom.wgsl` expects: the downsamples
/// load their one input (no sampler: the filter weighs texels itself, and the first drops a
/// NaN before anything is mixed with it), the first takes `karis`; each upsample binds the
/// coarser level first, then the down level of its own size, and takes `radius`.
#[test]
fn bloom_checks_clean_against_forward_plus() {
    let (interfaces, diags, sources) = check("forward_plus.graph.ron");
    let bloom_diags: Vec<_> = diags
        .items
        .iter()
        .filter(|d| d.span.is_some_and(|s| sources.slice(s).contains("bloom")))
        .collect();
    assert!(bloom_diags.is_empty(), "{}", render(&diags, &sources));
    let pass = |name: &str| interfaces.iter().find(|i| i.pass == name).unwrap();
    let bound = |i: &PassInterface| -> Vec<Option<String>> {
        i.resources.iter().map(|r| r.resource.clone()).collect()
    };
    let first = pass("bloom_down_1");
    assert_eq!(first.entry, "downsample_first");
    assert_eq!(bound(first), [Some("hdr_final".to_string())]);
    assert!(first.samplers.is_empty(), "{:?}", first.samplers);
    assert_eq!(
        first
            .params
            .as_ref()
            .unwrap()
            .member("karis")
            .unwrap()
            .source,
        ParamSource::Graph(ParamValue::Bool(true))
    );
    for level in 2..=5 {
        let down = pass(&format!("bloom_down_{level}"));
        assert_eq!(down.entry, "downsample");
        assert_eq!(bound(down), [Some(format!("bloom_{}", level - 1))]);
        assert!(down.samplers.is_empty(), "{:?}", down.samplers);
    }
    for level in 1..=4 {
        let up = pass(&format!("bloom_up_{level}"));
        assert_eq!(up.entry, "upsample");
        let coarser = if level == 4 {
            "bloom_5".to_string()
        } else {
            format!("bloom_up_{}", level + 1)
        };
        assert_eq!(bound(up), [Some(coarser), Some(format!("bloom_{level}"))]);
        assert_eq!(
            up.params.as_ref().unwrap().member("radius").unwrap().source,
            ParamSource::Graph(ParamValue::F32(0.85))
        );
    }
}

/// The generic passes of every shipped graph whose shaders come later are warnings, never
/// errors, and each names its pass's shader.
#[test]
fn shaders_still_to_write_are_missing_shader_warnings() {
    for graph in [
        "minimal.graph.ron",
        "forward_plus.graph.ron",
        "forward_plus_no_ao.graph.ron",
        "forward_plus_cheap_clouds.graph.ron",
        "deferred.graph.ron",
    ] {
        let (interfaces, diags, sources) = check(graph);
        assert!(
            diags
                .items
                .iter()
                .all(|d| d.code == "missing-shader" && !d.is_error()),
            "{graph}:\n{}",
            render(&diags, &sources)
        );
        let warned: Vec<&str> = diags
            .items
            .iter()
            .map(|d| sources.slice(d.span.unwrap()))
            .collect();
        assert!(!warned.iter().any(|s| s.contains("tonemap")), "{warned:?}");
        assert!(interfaces.iter().any(|i| i.pass == "tonemap"));
        if graph == "forward_plus.graph.ron" {
            // Every shader is written: GTAO, light culling, the fog, the clouds, composite
            // and the bloom check clean.
            assert_eq!(diags.warning_count(), 0, "{}", render(&diags, &sources));
            for shader in [
                "bloom",
                "gtao",
                "tiled_lights",
                "froxel_fog",
                "composite",
                "upsample",
            ] {
                assert!(!warned.iter().any(|s| s.contains(shader)), "{warned:?}");
            }
            assert!(
                [
                    "gtao",
                    "gtao_upsample",
                    "light_cull",
                    "fog_inject",
                    "clouds",
                    "composite",
                    "bloom_up_1"
                ]
                .iter()
                .all(|p| interfaces.iter().any(|i| i.pass == *p))
            );
        }
    }
}

#[test]
fn every_shipped_shader_validates() {
    let mut library = ShaderLibrary::new(repo().join("shaders"));
    let paths = library.shader_paths().unwrap();
    assert!(paths.contains(&"tonemap.wgsl".to_string()));
    for path in paths {
        match library.load(&path) {
            ShaderStatus::Ready(_) => {}
            ShaderStatus::Missing => panic!("{path} is listed but missing"),
            ShaderStatus::Refused(r) => panic!("{path} cannot be read: {r:?}"),
            ShaderStatus::Failed(d) => panic!("{path}: {d:?}"),
        }
    }
}

/// Fullscreen fragment shaders rely on what the shared vertex stage outputs.
#[test]
fn the_fullscreen_vertex_stage_outputs_position_and_uv() {
    let mut library = ShaderLibrary::new(repo().join("shaders"));
    let ShaderStatus::Ready(shader) = library.load("common/fullscreen.wgsl") else {
        panic!("common/fullscreen.wgsl composes");
    };
    let vs = shader.reflection.entry_point("vs_main").unwrap();
    assert_eq!(vs.stage, Stage::Vertex);
    assert!(vs.outputs.contains(&InterfaceValue::BuiltIn {
        name: "position".into()
    }));
    for &(location, scalar, components) in kiln_shader::FULLSCREEN_VERTEX_OUTPUTS {
        assert!(vs.outputs.contains(&InterfaceValue::Location {
            location,
            scalar,
            components
        }));
    }
}
