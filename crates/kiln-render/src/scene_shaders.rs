//! The scene passes' WGSL, built into the binary and composed with kiln-shader, so scene
//! passes share their vertex transform through the same import mechanism as user shaders.

use kiln_shader::files::MemoryShaderFiles;
use kiln_shader::library::{ShaderLibrary, ShaderStatus};

const FILES: &[(&str, &str)] = &[
    (
        "scene/frame.wgsl",
        include_str!("../../../shaders/scene/frame.wgsl"),
    ),
    (
        "scene/material.wgsl",
        include_str!("../../../shaders/scene/material.wgsl"),
    ),
    (
        "scene/prepass.wgsl",
        include_str!("../../../shaders/scene/prepass.wgsl"),
    ),
    (
        "scene/forward.wgsl",
        include_str!("../../../shaders/scene/forward.wgsl"),
    ),
    (
        "scene/environment.wgsl",
        include_str!("../../../shaders/scene/environment.wgsl"),
    ),
    (
        "scene/sky.wgsl",
        include_str!("../../../shaders/scene/sky.wgsl"),
    ),
    (
        "scene/atmosphere.wgsl",
        include_str!("../../../shaders/scene/atmosphere.wgsl"),
    ),
    (
        "scene/sky_luts.wgsl",
        include_str!("../../../shaders/scene/sky_luts.wgsl"),
    ),
    (
        "scene/prefilter.wgsl",
        include_str!("../../../shaders/scene/prefilter.wgsl"),
    ),
    (
        "scene/cloud_noise.wgsl",
        include_str!("../../../shaders/scene/cloud_noise.wgsl"),
    ),
    (
        "common/cloud_noise.wgsl",
        include_str!("../../../shaders/common/cloud_noise.wgsl"),
    ),
    (
        "scene/vectors.wgsl",
        include_str!("../../../shaders/scene/vectors.wgsl"),
    ),
    (
        "scene/octahedral.wgsl",
        include_str!("../../../shaders/scene/octahedral.wgsl"),
    ),
    (
        "scene/surface.wgsl",
        include_str!("../../../shaders/scene/surface.wgsl"),
    ),
    (
        "common/light_grid.wgsl",
        include_str!("../../../shaders/common/light_grid.wgsl"),
    ),
    (
        "scene/lighting.wgsl",
        include_str!("../../../shaders/scene/lighting.wgsl"),
    ),
    (
        "scene/gbuffer.wgsl",
        include_str!("../../../shaders/scene/gbuffer.wgsl"),
    ),
    (
        "scene/deferred_lighting.wgsl",
        include_str!("../../../shaders/scene/deferred_lighting.wgsl"),
    ),
    (
        "scene/skinning.wgsl",
        include_str!("../../../shaders/scene/skinning.wgsl"),
    ),
];

/// A wgpu module for one of the scene shaders. They are tested to compose and validate, so
/// a failure here is a bug in the shipped shaders.
pub fn scene_module(device: &wgpu::Device, path: &str) -> Result<wgpu::ShaderModule, String> {
    let mut files = MemoryShaderFiles::new();
    for (p, text) in FILES {
        files.insert(p, text);
    }
    let mut library = ShaderLibrary::with_files(files);
    match library.load(path) {
        ShaderStatus::Ready(shader) => Ok(crate::generic::shader_module(device, &shader, path)),
        ShaderStatus::Missing => Err(format!("built-in shader `{path}` is missing")),
        ShaderStatus::Refused(r) => Err(format!(
            "built-in shader `{path}` cannot be read: {}",
            r.why
        )),
        ShaderStatus::Failed(d) => Err(format!("built-in shader `{path}` does not compile: {d:?}")),
    }
}
