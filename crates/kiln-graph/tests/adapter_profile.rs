//! `--limits adapter`: a plan held to one device's limits, features and format table
//! instead of what every device guarantees. Each input here is refused under the default
//! profile and accepted on a device that offers what it needs, and a device that offers
//! less refuses what the default accepts.

use kiln_graph::device_profile::AdapterProfile;
use kiln_graph::{CompileOptions, LimitsProfile, compile_text};
use std::sync::Arc;
use wgpu_types::{Features, Limits, TextureFormat, TextureFormatFeatureFlags};

fn graph(resources: &str, passes: &str) -> String {
    format!(
        r#"Graph(name: "a", output: "ldr", resources: {{"ldr": Texture(format: Rgba8UnormSrgb), {resources}}},
    passes: [{passes}
        Pass(name: "present", kind: "fullscreen", shader: "p.wgsl", writes: {{"ldr": Color(DontCare)}}),
    ])"#
    )
}

/// The error codes of compiling `text` under `limits`.
fn error_codes(text: &str, limits: LimitsProfile) -> Vec<&'static str> {
    let options = CompileOptions {
        limits,
        ..CompileOptions::default()
    };
    let (_, diags, _) = compile_text("a.graph.ron", text, &options);
    diags
        .items
        .iter()
        .filter(|d| d.is_error())
        .map(|d| d.code)
        .collect()
}

/// A device like every other, with `features`, `limits` and the formats' tables changed by
/// `edit`.
fn device(
    features: Features,
    limits: Limits,
    edit: impl Fn(TextureFormat, &mut wgpu_types::TextureFormatFeatures),
) -> LimitsProfile {
    let formats = kiln_graph::formats::FORMATS
        .iter()
        .map(|&f| {
            let mut table = f.guaranteed_format_features(features);
            edit(f, &mut table);
            (f, table)
        })
        .collect();
    LimitsProfile::Adapter(Arc::new(AdapterProfile {
        name: "test device".into(),
        limits,
        features,
        formats,
    }))
}

fn plain() -> LimitsProfile {
    device(Features::empty(), Limits::default(), |_, _| {})
}

#[test]
fn a_device_with_larger_textures_takes_a_texture_past_the_default_limit() {
    let text = graph(
        r#""wide": Texture(format: Rgba8Unorm, size: Fixed(12000, 16)),"#,
        r#"Pass(name: "draw", kind: "fullscreen", shader: "d.wgsl", side_effect: true, writes: {"wide": Color(DontCare)}),"#,
    );
    assert!(!error_codes(&text, LimitsProfile::Default).is_empty());
    let big = Limits {
        max_texture_dimension_2d: 16384,
        ..Limits::default()
    };
    assert_eq!(
        error_codes(&text, device(Features::empty(), big, |_, _| {})),
        Vec::<&str>::new()
    );
}

#[test]
fn a_device_with_the_feature_takes_a_format_that_needs_it() {
    // Sampled, which is what 16-bit norm formats allow with their feature (wgpu does not
    // let them be rendered to).
    let text = r#"Graph(name: "a", output: "ldr", resources: {
        "ldr": Texture(format: Rgba8UnormSrgb),
        "n16": Texture(format: Rgba16Unorm, origin: Imported),
    }, passes: [
        Pass(name: "present", kind: "fullscreen", shader: "p.wgsl", reads: {"n16": Sampled},
             writes: {"ldr": Color(DontCare)}),
    ])"#;
    assert_eq!(
        error_codes(text, LimitsProfile::Default),
        ["format-feature"]
    );
    assert_eq!(error_codes(text, plain()), ["format-feature"]);
    let with_feature = device(
        Features::TEXTURE_FORMAT_16BIT_NORM,
        Limits::default(),
        |_, _| {},
    );
    assert_eq!(error_codes(text, with_feature.clone()), Vec::<&str>::new());
    // Rendering to it stays refused on that device too, as wgpu refuses it.
    let drawn = graph(
        r#""n16": Texture(format: Rgba16Unorm),"#,
        r#"Pass(name: "draw", kind: "fullscreen", shader: "d.wgsl", side_effect: true, writes: {"n16": Color(DontCare)}),"#,
    );
    assert_eq!(error_codes(&drawn, with_feature), ["format-usage"]);
}

#[test]
fn a_device_whose_table_allows_four_samples_takes_them() {
    let text = graph(
        r#""ms": Texture(format: Rgba32Float, samples: 4),"#,
        r#"Pass(name: "draw", kind: "fullscreen", shader: "d.wgsl", side_effect: true, writes: {"ms": Color(DontCare)}),"#,
    );
    assert_eq!(error_codes(&text, LimitsProfile::Default), ["samples"]);
    let multisampled = device(Features::empty(), Limits::default(), |f, t| {
        if f == TextureFormat::Rgba32Float {
            t.flags |= TextureFormatFeatureFlags::MULTISAMPLE_X4;
        }
    });
    assert_eq!(error_codes(&text, multisampled), Vec::<&str>::new());
}

#[test]
fn a_device_whose_table_lacks_a_usage_refuses_it() {
    let text = graph(
        r#""color": Texture(format: Rgba8Unorm),"#,
        r#"Pass(name: "draw", kind: "fullscreen", shader: "d.wgsl", side_effect: true, writes: {"color": Color(DontCare)}),"#,
    );
    assert_eq!(
        error_codes(&text, LimitsProfile::Default),
        Vec::<&str>::new()
    );
    assert_eq!(error_codes(&text, plain()), Vec::<&str>::new());
    let no_targets = device(Features::empty(), Limits::default(), |f, t| {
        if f == TextureFormat::Rgba8Unorm {
            t.allowed_usages -= wgpu_types::TextureUsages::RENDER_ATTACHMENT;
        }
    });
    assert_eq!(error_codes(&text, no_targets), ["format-usage"]);
}
