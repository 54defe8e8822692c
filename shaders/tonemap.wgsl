// Tonemapping: scene-linear HDR to the display target, with optional bloom. The target is
// an sRGB format, so the output stays linear and the hardware encodes it.
//
// Resources bind by position (docs/shader-bindings.md): binding 0 is the pass's first
// resource, the scene color (`hdr` in minimal.graph.ron, `hdr_final` in
// forward_plus.graph.ron); binding 1 its second, the bloom (`bloom_up_1`). Passes without
// bloom leave binding 1 out, and `has_bloom` tells the shader so.

#import common::color
#import common::samplers
#import common::tonemapping

@group(0) @binding(0) var scene: texture_2d<f32>;
@group(0) @binding(1) var bloom: texture_2d<f32>;

struct TonemapParams {
    // The `operator` parameter (a reserved word in WGSL): 0 ACES (Hill's fit), 1 AgX,
    // 2 Khronos PBR Neutral; other values use ACES.
    operator_: u32,
    // Exposure in EV, applied before the curve.
    exposure_ev: f32,
    // How much of the color the bloom replaces: the energy-conserving blend of Jimenez's
    // bloom (Call of Duty: Advanced Warfare), where 0.04 is typical.
    bloom_strength: f32,
    // Set by the executor: 1 when a bloom texture is bound this frame.
    has_bloom: u32,
}

@group(1) @binding(0) var<uniform> params: TonemapParams;

@fragment
fn fs_main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    // The texel under the pixel, loaded rather than filtered: a filter weighs an inf or NaN
    // neighbor by 0, and 0 * inf is NaN, so one bad texel would blacken those around it.
    let size = textureDimensions(scene);
    let texel = min(vec2<u32>(uv * vec2<f32>(size)), size - 1u);
    var hdr = textureLoad(scene, texel, 0).rgb;
    if params.has_bloom != 0u {
        let glow = textureSampleLevel(bloom, samplers::linear_clamp, uv, 0.0).rgb;
        hdr = mix(hdr, glow, params.bloom_strength);
    }
    // Sanitized after exposure and bloom, so an inf or NaN from any of them (or from a huge
    // exposure) reaches the curve as a finite value.
    let exposed = color::sanitize_hdr(hdr * color::exposure_scale(params.exposure_ev));
    return vec4<f32>(tonemapping::apply(exposed, params.operator_), 1.0);
}
