// Bloom: a chain of downsamples and upsamples, as in Jimenez's "Next Generation Post
// Processing in Call of Duty: Advanced Warfare" (SIGGRAPH 2014). The tonemap blends the
// chain's last level into the frame with `mix(hdr, bloom, bloom_strength)`, so the chain
// keeps energy: each level has a DC gain of 1 (a constant image stays that constant).
//
// Entry points (each level a `fullscreen` pass; forward_plus.graph.ron runs five down and
// four up):
// - `downsample_first`: full-resolution HDR to the first level, with the 13-tap filter
//   below. Texels are loaded, never sampled, so that a non-finite texel is dropped before it
//   is mixed with anything: a NaN, +inf or -inf texel (any channel) contributes 0, as if it
//   were black, and reaches no other pixel; negative channels are 0 and finite ones above
//   the half-float maximum that maximum. With `karis`, the Karis average: each of the five
//   groups is weighted by 1 / (1 + luma), which keeps a single very bright texel (a
//   firefly) from blooming as a flickering square.
// - `downsample`: one level to the next, with the same filter (its inputs are finite: the
//   first level is).
// - `upsample`: binding 0 is the coarser level (the previous upsample, or the last
//   downsample), binding 1 the downsampled level of this pass's size. The coarser one is
//   filtered by a 3x3 tent whose taps lie `radius` texels of the coarser level apart, and
//   the two are averaged, so the level keeps a DC gain of 1. Down level k (of L) reaches
//   the last upsample with weight 2^-k, the coarsest 2^-(L-1).
//
// The 13 taps: at an exact 2:1 step each bilinear tap of Jimenez's filter lands on a texel
// corner and averages 2x2 texels, so its five groups of four taps are five boxes of 4x4
// source texels, two destination texels wide: the inner one centred on the destination
// texel weighs 1/2, the four centred half a destination texel diagonally off it 1/8 each.
// Where a level is not half the one before (odd sizes) the taps would land elsewhere, near
// texel centres, where their kernel is zero at every other texel, and a small light would
// pass a tenth of its brightness at some positions and all of it at others. So the filter
// is the boxes, in destination texels: each source texel weighs the area it shares with
// each box. That is the 13 taps at 2:1, and at any size the boxes tile the source evenly.
//
// Sizes: a `Scaled(f)` level is ceil(f * output) texels wide, so at odd sizes a level is
// not exactly half the one before it. The boxes are placed from the destination texel's
// centre in destination texels, the tent's taps from it in texels of the coarser level:
// the chain is symmetric under a mirror of the image at every size, with no half-texel
// shift.
//
// No threshold: with the energy-conserving blend, a threshold would remove
// `bloom_strength` of the light below it from the frame and give none of it back.
//
// Parameters a benchmark can sweep: `radius` (upsample tent spacing, in texels of the
// coarser level), `karis` (the Karis average on the first downsample, on in
// forward_plus), and the number of levels, which is the number of passes in the graph: a
// variant ends the chain early by having an upsample (or the tonemap) read a downsample in
// place of the upsample before it, and the compiler culls the rest
// (docs/sweeps/bloom/levels_*.graph.ron). Every level has a DC gain of 1, so a shorter
// chain keeps the energy too; it only reaches less far.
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

// The weights of the inner box and of the four outer ones.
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

// Texel `t` of the source, clamped to the edge. For the first level, as light to spread: a
// texel with any non-finite channel is black.
fn source_texel(t: vec2<i32>, first: bool) -> vec3<f32> {
    let size = vec2<i32>(textureDimensions(source));
    let c = textureLoad(source, clamp(t, vec2<i32>(0), size - 1), 0).rgb;
    if !first {
        return c;
    }
    if is_non_finite(c.r) || is_non_finite(c.g) || is_non_finite(c.b) {
        return vec3<f32>(0.0);
    }
    return vec3<f32>(finite_or_zero(c.r), finite_or_zero(c.g), finite_or_zero(c.b));
}

// The length texel [t, t + 1] shares with [c - h, c + h], along one axis.
fn overlap(t: f32, c: f32, h: f32) -> f32 {
    return max(0.0, min(t + 1.0, c + h) - max(t, c - h));
}

// The five boxes' means around `centre` (in source texels), each box `ratio` source texels
// (one destination texel) from its centre to its edge.
struct Groups {
    inner: vec3<f32>,
    outer: array<vec3<f32>, 4>,
}

fn box_means(centre: vec2<f32>, ratio: vec2<f32>, first: bool) -> Groups {
    let off = 0.5 * ratio;
    let lo = vec2<i32>(floor(centre - off - ratio));
    let hi = vec2<i32>(floor(centre + off + ratio));
    // Sums of differences from the texel under the centre, so that a flat region comes out
    // exactly flat: the levels round toward zero, where one ulp short in f32 would lose a
    // half-float step at every level.
    let pivot = source_texel(vec2<i32>(floor(centre)), first);
    var inner = vec3<f32>(0.0);
    var outer = array<vec3<f32>, 4>(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0));
    for (var y = lo.y; y <= hi.y; y++) {
        let ty = f32(y);
        let wy = overlap(ty, centre.y, ratio.y);
        let wy_up = overlap(ty, centre.y - off.y, ratio.y);
        let wy_down = overlap(ty, centre.y + off.y, ratio.y);
        for (var x = lo.x; x <= hi.x; x++) {
            let tx = f32(x);
            let wx = overlap(tx, centre.x, ratio.x);
            let wx_left = overlap(tx, centre.x - off.x, ratio.x);
            let wx_right = overlap(tx, centre.x + off.x, ratio.x);
            let c = source_texel(vec2<i32>(x, y), first) - pivot;
            inner += wx * wy * c;
            outer[0] += wx_left * wy_up * c;
            outer[1] += wx_right * wy_up * c;
            outer[2] += wx_left * wy_down * c;
            outer[3] += wx_right * wy_down * c;
        }
    }
    let area = 4.0 * ratio.x * ratio.y;
    return Groups(
        pivot + inner / area,
        array<vec3<f32>, 4>(pivot + outer[0] / area, pivot + outer[1] / area, pivot + outer[2] / area, pivot + outer[3] / area),
    );
}

// 1 / (1 + luma): the Karis weight of a group, or 1 without the Karis average.
fn group_weight(c: vec3<f32>, karis: bool) -> f32 {
    if karis {
        return 1.0 / (1.0 + color::luminance(c));
    }
    return 1.0;
}

// The boxes' means combined with their weights, normalised so that the weights sum to 1;
// as differences from the inner mean, so that equal means give exactly that mean.
fn combine(gs: Groups, karis: bool) -> vec3<f32> {
    var sum = vec3<f32>(0.0);
    var total = INNER_WEIGHT * group_weight(gs.inner, karis);
    for (var n = 0; n < 4; n++) {
        let w = OUTER_WEIGHT * group_weight(gs.outer[n], karis);
        sum += (gs.outer[n] - gs.inner) * w;
        total += w;
    }
    return gs.inner + sum / total;
}

// The filter at the destination texel under `uv`, whose centre is `position`.
fn downsample_at(uv: vec2<f32>, position: vec2<f32>, first: bool, karis: bool) -> vec3<f32> {
    // The target's size: the fragment's centre over its uv, (i + 0.5) over (i + 0.5) / n.
    let target_size = round(position / uv);
    let ratio = vec2<f32>(textureDimensions(source)) / target_size;
    return combine(box_means(position * ratio, ratio, first), karis);
}

@fragment
fn downsample_first(@location(0) uv: vec2<f32>, @builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(downsample_at(uv, position.xy, true, params.karis != 0u), 1.0);
}

@fragment
fn downsample(@location(0) uv: vec2<f32>, @builtin(position) position: vec4<f32>) -> @location(0) vec4<f32> {
    return vec4<f32>(downsample_at(uv, position.xy, false, false), 1.0);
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
