// The cloud noise, defined once: tileable Perlin gradient noise and Worley cellular noise
// over the unit cube, and the two textures' channels made from them. `scene/cloud_noise.wgsl`
// writes these channels into the 3D textures that `common/clouds.wgsl` samples;
// kiln-reference's `clouds::noise` evaluates the same definition in f64 at every sample.
//
// Every function takes `u` in tile coordinates (one tile is the unit cube, repeating) and
// a lattice of `cells` cells along each axis; lattice indices wrap modulo `cells`, so each
// function repeats with period 1 and the textures tile.

// Bob Jenkins-style integer finaliser (Chris Wellons' "lowbias32"): a good avalanche from
// a few multiplies, the same bits in WGSL and in Rust's wrapping u32 arithmetic.
fn hash_u32(v: u32) -> u32 {
    var x = v;
    x = x ^ (x >> 16u);
    x = x * 0x7feb352du;
    x = x ^ (x >> 15u);
    x = x * 0x846ca68bu;
    x = x ^ (x >> 16u);
    return x;
}

fn hash_cell(c: vec3<u32>, seed: u32) -> u32 {
    return hash_u32(c.x + hash_u32(c.y + hash_u32(c.z + seed)));
}

// The top 24 bits of a hash as a number in [0, 1): exact in f32 and f64 alike.
fn unit_float(h: u32) -> f32 {
    return f32(h >> 8u) / 16777216.0;
}

// Lattice index `i` (possibly negative) modulo `cells`.
fn wrap_cell(i: vec3<i32>, cells: u32) -> vec3<u32> {
    let n = i32(cells);
    return vec3<u32>(((i % n) + n) % n);
}

// One of the 12 edge directions of a cube, as Perlin's improved noise picks them.
fn gradient(h: u32) -> vec3<f32> {
    switch h % 12u {
        case 0u: { return vec3<f32>(1.0, 1.0, 0.0); }
        case 1u: { return vec3<f32>(-1.0, 1.0, 0.0); }
        case 2u: { return vec3<f32>(1.0, -1.0, 0.0); }
        case 3u: { return vec3<f32>(-1.0, -1.0, 0.0); }
        case 4u: { return vec3<f32>(1.0, 0.0, 1.0); }
        case 5u: { return vec3<f32>(-1.0, 0.0, 1.0); }
        case 6u: { return vec3<f32>(1.0, 0.0, -1.0); }
        case 7u: { return vec3<f32>(-1.0, 0.0, -1.0); }
        case 8u: { return vec3<f32>(0.0, 1.0, 1.0); }
        case 9u: { return vec3<f32>(0.0, -1.0, 1.0); }
        case 10u: { return vec3<f32>(0.0, 1.0, -1.0); }
        default: { return vec3<f32>(0.0, -1.0, -1.0); }
    }
}

fn quintic(t: vec3<f32>) -> vec3<f32> {
    return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

// Perlin's improved gradient noise, about -1 to 1.
fn perlin(u: vec3<f32>, cells: u32, seed: u32) -> f32 {
    let x = u * f32(cells);
    let base = floor(x);
    let f = x - base;
    let i = vec3<i32>(base);
    var corners: array<f32, 8>;
    for (var k = 0u; k < 8u; k = k + 1u) {
        let o = vec3<u32>(k & 1u, (k >> 1u) & 1u, (k >> 2u) & 1u);
        let g = gradient(hash_cell(wrap_cell(i + vec3<i32>(o), cells), seed));
        corners[k] = dot(g, f - vec3<f32>(o));
    }
    let s = quintic(f);
    let x00 = mix(corners[0], corners[1], s.x);
    let x10 = mix(corners[2], corners[3], s.x);
    let x01 = mix(corners[4], corners[5], s.x);
    let x11 = mix(corners[6], corners[7], s.x);
    return mix(mix(x00, x10, s.y), mix(x01, x11, s.y), s.z);
}

// Inverted Worley noise: 1 minus the distance (in cells) to the nearest of one random
// feature point per cell, clamped to 0 to 1. 1 at the points, falling off between them.
fn worley(u: vec3<f32>, cells: u32, seed: u32) -> f32 {
    let x = u * f32(cells);
    let i = vec3<i32>(floor(x));
    var nearest = 1.0e9;
    for (var k = 0; k < 27; k = k + 1) {
        let c = i + vec3<i32>(k % 3 - 1, (k / 3) % 3 - 1, k / 9 - 1);
        let h = hash_cell(wrap_cell(c, cells), seed);
        let point = vec3<f32>(c) + vec3<f32>(unit_float(h), unit_float(hash_u32(h)), unit_float(hash_u32(h + 1u)));
        let d = x - point;
        nearest = min(nearest, dot(d, d));
    }
    return clamp(1.0 - sqrt(nearest), 0.0, 1.0);
}

// Three octaves of Worley noise at `cells`, twice and four times as many, weighted 0.625,
// 0.25, 0.125 (Schneider 2015, "The Real-time Volumetric Cloudscapes of Horizon Zero Dawn").
fn worley_fbm(u: vec3<f32>, cells: u32, seed: u32) -> f32 {
    return 0.625 * worley(u, cells, seed) + 0.25 * worley(u, 2u * cells, seed + 1u)
        + 0.125 * worley(u, 4u * cells, seed + 2u);
}

fn remap(v: f32, from_low: f32, from_high: f32, to_low: f32, to_high: f32) -> f32 {
    return to_low + (v - from_low) / (from_high - from_low) * (to_high - to_low);
}

// The shape texture's channels at `u`: r Perlin–Worley (three octaves of Perlin noise at 4,
// 8 and 16 cells, mapped to 0 to 1, then cut where Worley fBm at 4 cells is low, so the
// shapes gather into billows around the cells' points), g Worley fBm at 8 cells, which
// `common/clouds.wgsl` folds into the shape. Highest frequency 32 cells, four
// texels a cell in a 128³ texture.
fn shape_channels(u: vec3<f32>) -> vec2<f32> {
    let p = perlin(u, 4u, 11u) + 0.5 * perlin(u, 8u, 12u) + 0.25 * perlin(u, 16u, 13u);
    let perlin01 = clamp(0.5 + 0.5 * p, 0.0, 1.0);
    let cells = worley_fbm(u, 4u, 21u);
    let perlin_worley = clamp(remap(perlin01, 1.0 - cells, 1.0, 0.0, 1.0), 0.0, 1.0);
    return vec2<f32>(perlin_worley, worley_fbm(u, 8u, 31u));
}

// The erosion texture's channel at `u`: Worley fBm at 2 cells (highest 8 cells, four
// texels a cell in a 32³ texture).
fn erosion_channel(u: vec3<f32>) -> f32 {
    return worley_fbm(u, 2u, 41u);
}
