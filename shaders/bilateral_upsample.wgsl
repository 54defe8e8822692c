// The half-resolution AO brought to full resolution without bleeding across edges: each
// pixel blends the four half-resolution texels around it by their bilinear weights, times
// how close each one's depth and normal are to the pixel's own (a joint bilateral
// upsample). Where no neighbour is on the pixel's surface, the nearest in depth wins.
//
// Bindings by position: 0 the half-resolution AO, 1 the full-resolution depth, 2 the
// normals. Half-resolution texel t stands for full-resolution pixel 2t (see gtao.wgsl), so
// its depth and normal are read there, from the full-resolution targets.

#import common::reconstruct::{SKY_DEPTH, linear_depth, decode_octahedral}

@group(0) @binding(0) var ao_half: texture_2d<f32>;
@group(0) @binding(1) var depth: texture_depth_2d;
@group(0) @binding(2) var normals: texture_2d<f32>;

struct UpsampleParams {
    // A texel whose linear depth differs from the pixel's by this fraction of it weighs
    // half as much; smaller values keep edges sharper.
    depth_sigma: f32,
}

@group(1) @binding(0) var<uniform> params: UpsampleParams;

// How many times sharper the normal weight is than a cosine: 8 halves the weight at 24°.
const NORMAL_POWER: f32 = 8.0;

fn depth_at(pixel: vec2<u32>, full: vec2<u32>) -> f32 {
    let p = min(pixel, full - 1u);
    let uv = (vec2<f32>(p) + 0.5) / vec2<f32>(full);
    return linear_depth(uv, textureLoad(depth, p, 0));
}

@fragment
fn fs_main(@builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let full = textureDimensions(depth);
    let half_size = vec2<i32>(textureDimensions(ao_half));
    let pixel = vec2<u32>(position.xy);
    let z = depth_at(pixel, full);
    if z >= SKY_DEPTH {
        return vec4<f32>(1.0);
    }
    let n = decode_octahedral(textureLoad(normals, pixel, 0).xy);
    // The pixel's place among the texels' pixels (texel t sits at pixel 2t).
    let c = vec2<f32>(pixel) * 0.5;
    let base = vec2<i32>(floor(c));
    let f = c - vec2<f32>(base);
    let tolerance = max(params.depth_sigma, 1e-6) * z;
    var sum = 0.0;
    var weights = 0.0;
    var nearest_ao = 1.0;
    var nearest_gap = 3.0e38;
    for (var i = 0; i < 4; i = i + 1) {
        let o = vec2<i32>(i & 1, i >> 1u);
        let texel = clamp(base + o, vec2<i32>(0), half_size - 1);
        let source = vec2<u32>(texel * 2);
        let zi = depth_at(source, full);
        let ni = decode_octahedral(textureLoad(normals, min(source, full - 1u), 0).xy);
        let ao = textureLoad(ao_half, texel, 0).r;
        let bilinear = select(1.0 - f.x, f.x, o.x == 1) * select(1.0 - f.y, f.y, o.y == 1);
        let gap = abs(zi - z);
        let w = bilinear * exp2(-gap / tolerance) * pow(max(dot(n, ni), 0.0), NORMAL_POWER);
        sum = sum + w * ao;
        weights = weights + w;
        if gap < nearest_gap {
            nearest_gap = gap;
            nearest_ao = ao;
        }
    }
    if weights < 1e-4 {
        return vec4<f32>(nearest_ao);
    }
    return vec4<f32>(sum / weights);
}
