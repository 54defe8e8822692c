// Bloom: a chain of downsamples and upsamples, as in Jimenez's "Next Generation Post
// Processing in Call of Duty: Advanced Warfare" (SIGGRAPH 2014). The tonemap blends the
// chain's last level into the frame with `mix(hdr, bloom, bloom_strength)`, so the chain
// keeps energy: each level has a DC gain of 1 (a constant image stays that constant).
//
// Entry points (each level a `fullscreen` pass; forward_plus.graph.ron runs five down and
// four up):
// - `downsample_first`: full-resolution HDR to the first level. The 13-tap filter below,
//   with the texels loaded and filtered here rather than by a sampler, so that a non-finite
//   texel can be dropped before it is mixed with anything: a NaN, +inf or -inf texel (any
//   channel) contributes 0, as if it were black, and reaches no other pixel; negative
//   channels are 0 and finite ones above the half-float maximum that maximum. With
//   `karis` set, the Karis average: each of the five 2x2 groups is weighted by
//   1 / (1 + luma), which keeps a single very bright texel (a firefly) from blooming as a
//   flickering square.
// - `downsample`: one level to the next, half its size, with the same 13 taps through the
//   hardware's clamp-to-edge bilinear filter (its inputs are finite: the first level is).
// - `upsample`: binding 0 is the coarser level (the previous upsample, or the last
//   downsample), binding 1 the downsampled level of this pass's size. The coarser one is
//   filtered by a 3x3 tent whose taps lie `radius` texels of the coarser level apart, and
//   the two are averaged, so the level keeps a DC gain of 1. Down level k (of L) reaches
//   the last upsample with weight 2^-k, the coarsest 2^-(L-1).
//
// Sizes: a `Scaled(f)` level is ceil(f * output) texels wide, so at odd sizes a level is
// not exactly half the one before it. Every tap is placed in uv from the destination
// texel's centre, with offsets in texels of the level read: the chain is symmetric under
// a mirror of the image at every size, with no half-texel shift.
//
// No threshold: with the energy-conserving blend, a threshold would remove
// `bloom_strength` of the light below it from the frame and give none of it back.
//
// Parameters a benchmark can sweep: `radius` (upsample tent spacing, in texels of the
// coarser level), `karis` (the Karis average on the first downsample, on in
// forward_plus), and the number of levels, which is the number of passes in the graph.
// `crates/kiln-reference/src/bloom.rs` is the same chain in f64.

#import common::color
#import common::samplers

@group(0) @binding(0) var source: texture_2d<f32>;
// `upsample` only: the downsampled level of the target's size.
@group(0) @binding(1) var detail: texture_2d<f32>;

struct BloomParams {
    // `upsample`: the spacing of the tent's taps, in texels of the coarser level.
    radius: f32,
    // `downsample_first`: 1 for the Karis average of the five groups, 0 for plain weights.
    karis: u32,
}

@group(1) @binding(0) var<uniform> params: BloomParams;

// The 13 taps of the downsample, in texels of the source, as five overlapping 2x2 groups:
// the inner group (offsets +-1) weighs 1/2, the four outer ones (offsets 0 and +-2) 1/8
// each. Each tap is a bilinear sample, so at an exact 2:1 ratio the filter covers 6x6
// source texels.
const INNER_WEIGHT: f32 = 0.5;
const OUTER_WEIGHT: f32 = 0.125;

// A channel as light: NaN, infinities and negative values are none.
fn finite_or_zero(x: f32) -> f32 {
    // On the bits, because WGSL lets implementations assume floats are finite.
    let bits = bitcast<u32>(x);
    if (bits & 0x7f800000u) == 0x7f800000u || (bits & 0x80000000u) != 0u {
        return 0.0;
    }
    return min(x, color::HALF_MAX);
}

fn is_non_finite(x: f32) -> bool {
    return (bitcast<u32>(x) & 0x7f800000u) == 0x7f800000u;
}

// Texel `t` of the first level's source, clamped to the edge, as light to spread: a texel
// with any non-finite channel is black.
fn source_light(t: vec2<i32>) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(source));
    let c = textureLoad(source, clamp(t, vec2<i32>(0), size - 1), 0).rgb;
    if is_non_finite(c.r) || is_non_finite(c.g) || is_non_finite(c.b) {
        return vec3<f32>(0.0);
    }
    return vec3<f32>(finite_or_zero(c.r), finite_or_zero(c.g), finite_or_zero(c.b));
}

// Clamp-to-edge bilinear filtering of the source, done here on sanitized texels. `p` is in
// source texels, with texel centres at half-integers, as in a sampler.
fn bilinear_source(p: vec2<f32>) -> vec3<f32> {
    let q = p - 0.5;
    let base = floor(q);
    let f = q - base;
    let t = vec2<i32>(base);
    let top = mix(source_light(t), source_light(t + vec2<i32>(1, 0)), f.x);
    let bottom = mix(source_light(t + vec2<i32>(0, 1)), source_light(t + vec2<i32>(1, 1)), f.x);
    return mix(top, bottom, f.y);
}

fn hardware_bilinear(p: vec2<f32>, size: vec2<f32>) -> vec3<f32> {
    return textureSampleLevel(source, samplers::linear_clamp, p / size, 0.0).rgb;
}

// The five groups' averages, each of four taps around `centre` (in source texels).
struct Groups {
    inner: vec3<f32>,
    outer: array<vec3<f32>, 4>,
}

fn groups_first(centre: vec2<f32>) -> Groups {
    let a = bilinear_source(centre + vec2<f32>(-2.0, -2.0));
    let b = bilinear_source(centre + vec2<f32>(0.0, -2.0));
    let c = bilinear_source(centre + vec2<f32>(2.0, -2.0));
    let d = bilinear_source(centre + vec2<f32>(-1.0, -1.0));
    let e = bilinear_source(centre + vec2<f32>(1.0, -1.0));
    let f = bilinear_source(centre + vec2<f32>(-2.0, 0.0));
    let g = bilinear_source(centre);
    let h = bilinear_source(centre + vec2<f32>(2.0, 0.0));
    let i = bilinear_source(centre + vec2<f32>(-1.0, 1.0));
    let j = bilinear_source(centre + vec2<f32>(1.0, 1.0));
    let k = bilinear_source(centre + vec2<f32>(-2.0, 2.0));
    let l = bilinear_source(centre + vec2<f32>(0.0, 2.0));
    let m = bilinear_source(centre + vec2<f32>(2.0, 2.0));
    return Groups(
        (d + e + i + j) * 0.25,
        array<vec3<f32>, 4>((a + b + f + g) * 0.25, (b + c + g + h) * 0.25, (f + g + k + l) * 0.25, (g + h + l + m) * 0.25),
    );
}

fn groups(centre: vec2<f32>, size: vec2<f32>) -> Groups {
    let a = hardware_bilinear(centre + vec2<f32>(-2.0, -2.0), size);
    let b = hardware_bilinear(centre + vec2<f32>(0.0, -2.0), size);
    let c = hardware_bilinear(centre + vec2<f32>(2.0, -2.0), size);
    let d = hardware_bilinear(centre + vec2<f32>(-1.0, -1.0), size);
    let e = hardware_bilinear(centre + vec2<f32>(1.0, -1.0), size);
    let f = hardware_bilinear(centre + vec2<f32>(-2.0, 0.0), size);
    let g = hardware_bilinear(centre, size);
    let h = hardware_bilinear(centre + vec2<f32>(2.0, 0.0), size);
    let i = hardware_bilinear(centre + vec2<f32>(-1.0, 1.0), size);
    let j = hardware_bilinear(centre + vec2<f32>(1.0, 1.0), size);
    let k = hardware_bilinear(centre + vec2<f32>(-2.0, 2.0), size);
    let l = hardware_bilinear(centre + vec2<f32>(0.0, 2.0), size);
    let m = hardware_bilinear(centre + vec2<f32>(2.0, 2.0), size);
    return Groups(
        (d + e + i + j) * 0.25,
        array<vec3<f32>, 4>((a + b + f + g) * 0.25, (b + c + g + h) * 0.25, (f + g + k + l) * 0.25, (g + h + l + m) * 0.25),
    );
}

// 1 / (1 + luma): the Karis weight of a group, or 1 without the Karis average.
fn group_weight(c: vec3<f32>, karis: bool) -> f32 {
    if karis {
        return 1.0 / (1.0 + color::luminance(c));
    }
    return 1.0;
}

// The groups combined with their weights, normalised so that the weights sum to 1.
fn combine(gs: Groups, karis: bool) -> vec3<f32> {
    var w = INNER_WEIGHT * group_weight(gs.inner, karis);
    var sum = gs.inner * w;
    var total = w;
    for (var n = 0; n < 4; n++) {
        w = OUTER_WEIGHT * group_weight(gs.outer[n], karis);
        sum += gs.outer[n] * w;
        total += w;
    }
    return sum / total;
}

@fragment
fn downsample_first(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    let size = vec2<f32>(textureDimensions(source));
    return vec4<f32>(combine(groups_first(uv * size), params.karis != 0u), 1.0);
}

@fragment
fn downsample(@location(0) uv: vec2<f32>) -> @location(0) vec4<f32> {
    let size = vec2<f32>(textureDimensions(source));
    return vec4<f32>(combine(groups(uv * size, size), false), 1.0);
}

// The 3x3 tent, weights (1 2 1) x (1 2 1) / 16, taps `radius` coarse texels apart.
fn tent(uv: vec2<f32>) -> vec3<f32> {
    let step = params.radius / vec2<f32>(textureDimensions(source));
    var sum = vec3<f32>(0.0);
    for (var y = -1; y <= 1; y++) {
        for (var x = -1; x <= 1; x++) {
            let weight = f32((2 - abs(x)) * (2 - abs(y))) / 16.0;
            let offset = vec2<f32>(f32(x), f32(y)) * step;
            sum += weight * textureSampleLevel(source, samplers::linear_clamp, uv + offset, 0.0).rgb;
        }
    }
    return sum;
}

@fragment
fn upsample(@location(0) uv: vec2<f32>, @builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    let here = textureLoad(detail, vec2<u32>(position.xy), 0).rgb;
    return vec4<f32>(0.5 * (here + tent(uv)), 1.0);
}
