// Tonemapping: scene-linear HDR to the display target, with optional bloom. The target is
// an sRGB format, so the output stays linear and the hardware encodes it.
//
// Resources bind by position (docs/shader-bindings.md): binding 0 is the pass's first
// resource, the scene color (`hdr` in minimal.graph.ron, `hdr_final` in
// forward_plus.graph.ron); binding 1 its second, the bloom (`bloom_up_1`). Passes without
// bloom leave binding 1 out, and `has_bloom` tells the shader so.

#import common::color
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

// A bloom texel, clamped to the edge, sanitized like the scene color.
fn bloom_texel(t: vec2<i32>) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(bloom));
    return color::sanitize_hdr(textureLoad(bloom, clamp(t, vec2<i32>(0), size - 1), 0).rgb);
}

// The bloom (a lower resolution than the target) filtered bilinearly, clamped to the edge,
// from sanitized texels: a sampler would mix a NaN or inf texel into its neighbors before
// anything could sanitize it (0 * inf is NaN), and the mix with a NaN makes the pixel black.
fn sanitized_bloom(uv: vec2<f32>) -> vec3<f32> {
    let q = uv * vec2<f32>(textureDimensions(bloom)) - 0.5;
    let base = floor(q);
    let f = q - base;
    let t = vec2<i32>(base);
    let top = mix(bloom_texel(t), bloom_texel(t + vec2<i32>(1, 0)), f.x);
    let bottom = mix(bloom_texel(t + vec2<i32>(0, 1)), bloom_texel(t + vec2<i32>(1, 1)), f.x);
    return mix(top, bottom, f.y);
}

@fragment
fn fs_main(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    // The texel under the pixel, loaded rather than filtered: a filter weighs an inf or NaN
    // neighbor by 0, and 0 * inf is NaN, so one bad texel would blacken those around it.
    let size = textureDimensions(scene);
    let texel = min(vec2<u32>(uv * vec2<f32>(size)), size - 1u);
    var hdr = textureLoad(scene, texel, 0).rgb;
    if params.has_bloom != 0u {
        hdr = mix(hdr, sanitized_bloom(uv), params.bloom_strength);
    }
    // Sanitized after exposure and bloom, so an inf or NaN from the scene color (or from a
    // huge exposure) reaches the curve as a finite value. The bloom is sanitized before the
    // mix as well: a NaN there would make the mix NaN, and the pixel black.
    let exposed = color::sanitize_hdr(hdr * color::exposure_scale(params.exposure_ev));
    return vec4<f32>(tonemapping::apply(exposed, params.operator_), 1.0);
}
