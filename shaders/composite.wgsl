// Composite: the shaded frame seen through the volumes in front of it. Both volume inputs
// hold what a march along each view ray leaves behind, premultiplied:
// rgb the radiance scattered towards the camera (already scaled by the exposure, like
// `hdr`), a the transmittance of the medium. A pixel is then `hdr * a + rgb`: the "over"
// operator of a premultiplied layer.
//
// Bindings by position (docs/shader-bindings.md): 0 the shaded frame (`hdr`), 1 the depth,
// 2 the reduced-resolution clouds (upsampled by depth, below), 3 the fog's integrated froxels. Clouds and fog are optional;
// without them their presence flags are 0 and the frame passes through unchanged.
//
// The froxel grid covers the screen in x and y, and view distance from 0 to `fog_far_m` in
// z, with slice w (0 to 1) at distance (1 + fog_far_m)^w - 1: exponential, so near slices
// are thin where fog changes fastest on screen. Past `fog_far_m` the last slice holds.

#import common::samplers::linear_clamp
#import common::view::view

@group(0) @binding(0) var scene: texture_2d<f32>;
@group(0) @binding(1) var depth: texture_depth_2d;
@group(0) @binding(2) var clouds: texture_2d<f32>;
@group(0) @binding(3) var fog: texture_3d<f32>;

struct CompositeParams {
    // The far end of the froxel grid in metres; the fog passes' `far_m`.
    fog_far_m: f32,
    // Set by the executor: 1 when the clouds and the fog are bound this frame.
    has_clouds: u32,
    has_fog: u32,
}

@group(1) @binding(0) var<uniform> params: CompositeParams;

// Distance from the camera to the surface under `pixel`, or a huge one for the sky.
fn view_distance(pixel: vec2<u32>, uv: vec2<f32>) -> f32 {
    let d = textureLoad(depth, pixel, 0);
    let ndc = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, d, 1.0);
    let p = view.view_from_clip * ndc;
    if abs(p.w) < 1e-30 {
        return 3.0e38;
    }
    return length(p.xyz / p.w);
}

// Whether the ray of `pixel` enters the cloud layer's slab before its surface: a frame
// without clouds there (no layer, coverage 0, or geometry nearer than the layer) passes
// through exactly.
fn reaches_cloud_layer(pixel: vec2<u32>, uv: vec2<f32>) -> bool {
    if view.cloud_noise.w < 0.5 || view.clouds.z <= 0.0 || view.clouds.w <= 0.0 {
        return false;
    }
    let camera = view.camera_position.xyz;
    let near = view.world_from_clip * vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 1.0, 1.0);
    let dir = normalize(near.xyz / near.w - camera);
    let end = camera.y + dir.y * min(view_distance(pixel, uv), 1.0e30);
    return max(camera.y, end) > view.clouds.x && min(camera.y, end) < view.clouds.y;
}

// The reduced-resolution clouds at full-resolution `pixel`, upsampled by depth: texel
// (i, j) was marched along pixel (scale i, scale j)'s ray to that pixel's depth
// (clouds.wgsl), so the texels around `pixel` are weighted bilinearly and by how close
// their depth is to this pixel's, and a texel across a depth edge (sky behind a roof)
// gives almost nothing. The blend is the first texel plus weighted differences from it,
// so equal texels give exactly that texel, and a pixel that is a texel's own gets it
// unchanged.
fn upsampled_clouds(pixel: vec2<u32>) -> vec4<f32> {
    let half_size = textureDimensions(clouds);
    let full = textureDimensions(depth);
    // As clouds.wgsl computes it: the output over the texture, rounded up.
    let scale = max((full + half_size - 1u) / half_size, vec2<u32>(1u));
    let at = vec2<f32>(pixel) / vec2<f32>(scale);
    let first = vec2<u32>(floor(at));
    let f = at - floor(at);
    let distance = view_distance(pixel, (vec2<f32>(pixel) + 0.5) / vec2<f32>(full));
    var texels: array<vec4<f32>, 4>;
    var weights: array<f32, 4>;
    var total = 0.0;
    for (var k = 0u; k < 4u; k = k + 1u) {
        let o = vec2<u32>(k & 1u, k >> 1u);
        let texel = min(first + o, half_size - 1u);
        let source = min(texel * scale, full - 1u);
        let d = view_distance(source, (vec2<f32>(source) + 0.5) / vec2<f32>(full));
        let bilinear = mix(1.0 - f.x, f.x, f32(o.x)) * mix(1.0 - f.y, f.y, f32(o.y));
        let similar = 1.0 / (1e-3 + abs(d - distance) / max(min(d, distance), 1e-3));
        weights[k] = bilinear * similar;
        texels[k] = textureLoad(clouds, texel, 0);
        total = total + weights[k];
    }
    var layer = texels[0];
    for (var k = 1u; k < 4u; k = k + 1u) {
        layer = layer + (texels[k] - texels[0]) * (weights[k] / total);
    }
    return layer;
}

// The froxel slice coordinate (0 to 1) of a view distance.
fn froxel_w(distance: f32) -> f32 {
    return clamp(log2(1.0 + distance) / log2(1.0 + params.fog_far_m), 0.0, 1.0);
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>, @location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    let pixel = vec2<u32>(position.xy);
    // Loaded rather than filtered, so an inf or NaN texel stays where it is for the tonemap
    // to sanitize, instead of spreading to its neighbours.
    var color = textureLoad(scene, pixel, 0).rgb;
    // The clouds first: the fog's grid ends at `fog_far_m`, nearer than any cloud deck, so
    // the fog lies in front of the clouds.
    if params.has_clouds != 0u && reaches_cloud_layer(pixel, uv) {
        let layer = upsampled_clouds(pixel);
        color = color * layer.a + layer.rgb;
    }
    if params.has_fog != 0u {
        let w = froxel_w(view_distance(pixel, uv));
        let layer = textureSampleLevel(fog, linear_clamp, vec3<f32>(uv, w), 0.0);
        color = color * layer.a + layer.rgb;
    }
    return vec4<f32>(color, 1.0);
}
