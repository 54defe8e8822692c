// Deferred lighting: one fullscreen pass that rebuilds each pixel's shading point from the
// G-buffer (scene/gbuffer.wgsl) and the depth, and lights it with the forward pass's code
// (scene/lighting.wgsl). Its output is blended additively onto the HDR target, which holds
// the G-buffer's emission. Pixels that no surface covered keep the far plane's depth and
// are left alone for the sky pass.

#import scene::frame::view
#import scene::octahedral::from_octahedral
#import scene::lighting::{ShadingPoint, exposed_radiance, ao_texture, environment_sampler, shadows}

struct GBufferParams {
    // x: depth of the far plane (0 with reversed-Z, 1 otherwise).
    far: vec4<f32>,
};

@group(1) @binding(0) var albedo_texture: texture_2d<f32>;
@group(1) @binding(1) var normal_texture: texture_2d<f32>;
@group(1) @binding(2) var material_texture: texture_2d<f32>;
@group(1) @binding(3) var depth_texture: texture_depth_2d;
@group(1) @binding(4) var<uniform> gbuffer: GBufferParams;

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) frag: vec4<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<i32>(frag.xy);
    let depth = textureLoad(depth_texture, pixel, 0);
    if depth == gbuffer.far.x {
        discard;
    }
    let viewport = view.viewport_exposure_lights.xy;
    let screen_uv = frag.xy / viewport;
    let ndc = vec2<f32>(screen_uv.x * 2.0 - 1.0, 1.0 - screen_uv.y * 2.0);
    let h = view.world_from_clip * vec4<f32>(ndc, depth, 1.0);

    let albedo = textureLoad(albedo_texture, pixel, 0);
    // Unlit surfaces (alpha 0) show the emission the G-buffer pass wrote.
    if albedo.a == 0.0 {
        discard;
    }
    let m = textureLoad(material_texture, pixel, 0);
    let view_normal = from_octahedral(textureLoad(normal_texture, pixel, 0).xy);
    // The view matrix is a rotation and a translation: its transpose takes view-space
    // directions back to world space.
    let n = normalize((vec4<f32>(view_normal, 0.0) * view.view_from_world).xyz);

    var p: ShadingPoint;
    p.pixel = frag.xy;
    p.world = h.xyz / h.w;
    // The G-buffer keeps one normal: the shading normal stands in for the geometric one
    // in the shadow lookup's offset.
    p.geometric = n;
    p.n = n;
    p.base = albedo.rgb;
    p.metallic = m.r;
    p.perceptual = clamp(m.g, shadows.shading.x, 1.0);
    // The G-buffer keeps the dielectric's reflectance as one number: a specular color is
    // lost (its mean stays). Transmissive materials are drawn by the transparent pass.
    p.f0_dielectric = vec3<f32>(m.b * m.b);
    p.f90_dielectric = (albedo.a * 255.0 - 1.0) / 254.0;
    p.transmission = 0.0;
    let ssao = textureSampleLevel(ao_texture, environment_sampler, screen_uv, 0.0).r;
    p.ao = m.a * ssao;
    return vec4<f32>(exposed_radiance(p), 0.0);
}
