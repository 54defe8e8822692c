//! The import forms docs/shader-bindings.md shows compose, and imported globals are
//! reflected under their own names with the file that declares them.

mod common;

use common::{check, graph};

const SAMPLERS: &str = include_str!("../../../shaders/common/samplers.wgsl");
const CURVES: &str = include_str!("../../../shaders/common/tonemapping.wgsl");
const COLOR: &str = include_str!("../../../shaders/common/color.wgsl");

fn pass() -> String {
    graph(
        r#""hdr": Texture(format: Rgba16Float),"#,
        r#"Pass(name: "post", kind: "fullscreen", shader: "post.wgsl", reads: {"hdr": Sampled}, writes: {"ldr": Color(DontCare)})"#,
    )
}

#[test]
fn every_documented_import_form_composes() {
    let shader = "\
#import common::color
#import common::tonemapping as curves
#import common::samplers::{linear_clamp}
@group(0) @binding(0) var scene: texture_2d<f32>;
@fragment
fn fs_main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    let c = color::sanitize_hdr(textureSampleLevel(scene, linear_clamp, uv, 0.0).rgb);
    return vec4<f32>(curves::agx(c), 1.0);
}
";
    let c = check(
        &pass(),
        &[
            ("post.wgsl", shader),
            ("common/samplers.wgsl", SAMPLERS),
            ("common/tonemapping.wgsl", CURVES),
            ("common/color.wgsl", COLOR),
        ],
    );
    assert!(c.diags.items.is_empty(), "{}", c.render());
    assert_eq!(c.interface("post").samplers, ["linear_clamp"]);
}

#[test]
fn imported_globals_keep_their_names_and_files() {
    let shader = "\
#import common::samplers
@group(0) @binding(0) var scene: texture_2d<f32>;
@fragment
fn fs_main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    return textureSample(scene, samplers::point_clamp, uv);
}
";
    let mut library = kiln_shader::ShaderLibrary::with_files(
        kiln_shader::MemoryShaderFiles::new()
            .with("post.wgsl", shader)
            .with("common/samplers.wgsl", SAMPLERS),
    );
    let kiln_shader::ShaderStatus::Ready(composed) = library.load("post.wgsl") else {
        panic!("composes");
    };
    let sampler = composed
        .reflection
        .bindings
        .iter()
        .find(|b| b.group == 2)
        .unwrap();
    assert_eq!(sampler.name, "point_clamp");
    assert_eq!(sampler.module.as_deref(), Some("common::samplers"));
    let at = sampler.declared_at.as_ref().unwrap();
    assert_eq!(at.file, "common/samplers.wgsl");
    assert_eq!(&SAMPLERS[at.start as usize..at.end as usize], "point_clamp");
    // Unused samplers of the imported file are not part of the shader.
    assert_eq!(
        composed
            .reflection
            .bindings
            .iter()
            .filter(|b| b.group == 2)
            .count(),
        1
    );
}
