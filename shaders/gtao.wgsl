// Ground-truth ambient occlusion (Jimenez et al. 2016, "Practical Realtime Strategies for
// Accurate Indirect Occlusion"), in the form of Intel's XeGTAO: for a few screen-space
// slices around each pixel, find the highest horizon on both sides within a radius, then
// integrate the cosine-weighted visible arc between them analytically. Runs at half
// resolution, in two entry points:
//
// - `prefilter_depth`: linear depth at half resolution and three coarser levels;
// - `main`: the horizon search and the visibility integral, one value per half-res texel.
//
// `gtao_denoise.wgsl` then blurs away the per-pixel noise of the slice angles, and
// `bilateral_upsample.wgsl` brings the result to full resolution.
//
// The half-resolution texel t stands for the full-resolution pixel 2t: its depth and normal
// are that pixel's, and so is its position. Coarser levels keep this rule (level m, texel
// t stands for pixel 2^(m+1) t), so every depth the search reads is a real surface point
// at a known position, and a sample between texels interpolates inverse depth, which is
// exact on planes. A flat surface therefore occludes nothing, at any angle and level.
//
// Parameters of `main` (the quality knobs a benchmark sweeps):
// - `slices`: directions searched per pixel (each covers both sides);
// - `steps`: depth samples per side of a slice;
// - `radius_m`: how far an occluder can be, in metres;
// - `radius_multiplier`: the search reaches `radius_m` times this. Horizons see less
//   occlusion than rays do (a horizon sample weighs an occluder by its distance in the
//   slice only), and XeGTAO widens the search by 1.457 to make up for it; against the
//   ray-traced reference this halves the squared error on the hard cases;
// - `falloff`: the fraction of the radius over which an occluder's weight falls to 0
//   (XeGTAO's falloff range): full weight within radius * (1 - falloff);
// - `thickness`: XeGTAO's thin-occluder compensation; 0 treats every occluder as infinitely
//   thick, larger values let light pass behind thin ones.

#import common::view::view
#import common::reconstruct::{SKY_DEPTH, linear_depth, view_position, pixel_size_at, decode_octahedral}

const PI: f32 = 3.14159265359;
const HALF_PI: f32 = 1.57079632679;
// Samples bunch towards the pixel, where occluders matter most (XeGTAO's distribution
// power).
const SAMPLE_DISTRIBUTION_POWER: f32 = 2.0;
// Samples closer than this, in half-resolution texels, would read the pixel itself.
const MIN_SAMPLE_TEXELS: f32 = 1.0;
// Past this many texels of offset a coarser level serves the sample (XeGTAO's MIP offset).
const LEVEL_OFFSET: f32 = 3.3;

// prefilter_depth
@group(0) @binding(0) var scene_depth: texture_depth_2d;
@group(0) @binding(1) var out_level0: texture_storage_2d<r32float, write>;
@group(0) @binding(2) var out_level1: texture_storage_2d<r32float, write>;
@group(0) @binding(3) var out_level2: texture_storage_2d<r32float, write>;
@group(0) @binding(4) var out_level3: texture_storage_2d<r32float, write>;

@compute @workgroup_size(8, 8)
fn prefilter_depth(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(out_level0);
    if any(id.xy >= size) {
        return;
    }
    let full = textureDimensions(scene_depth);
    let pixel = min(id.xy * 2u, full - 1u);
    let uv = (vec2<f32>(pixel) + 0.5) / vec2<f32>(full);
    let z = linear_depth(uv, textureLoad(scene_depth, pixel, 0));
    textureStore(out_level0, id.xy, vec4<f32>(z));
    // Each coarser level point-samples the one below at even texels.
    if all(id.xy % 2u == vec2<u32>(0u)) {
        textureStore(out_level1, id.xy / 2u, vec4<f32>(z));
    }
    if all(id.xy % 4u == vec2<u32>(0u)) {
        textureStore(out_level2, id.xy / 4u, vec4<f32>(z));
    }
    if all(id.xy % 8u == vec2<u32>(0u)) {
        textureStore(out_level3, id.xy / 8u, vec4<f32>(z));
    }
}

// main
@group(0) @binding(0) var level0: texture_2d<f32>;
@group(0) @binding(1) var level1: texture_2d<f32>;
@group(0) @binding(2) var level2: texture_2d<f32>;
@group(0) @binding(3) var level3: texture_2d<f32>;
@group(0) @binding(4) var normals: texture_2d<f32>;
@group(0) @binding(5) var ao_out: texture_storage_2d<r32float, write>;

struct GtaoParams {
    slices: u32,
    steps: u32,
    radius_m: f32,
    radius_multiplier: f32,
    falloff: f32,
    thickness: f32,
}

@group(1) @binding(0) var<uniform> params: GtaoParams;

fn load_level(level: u32, texel: vec2<i32>) -> f32 {
    switch level {
        case 0u: {
            return textureLoad(level0, clamp(texel, vec2<i32>(0), vec2<i32>(textureDimensions(level0)) - 1), 0).r;
        }
        case 1u: {
            return textureLoad(level1, clamp(texel, vec2<i32>(0), vec2<i32>(textureDimensions(level1)) - 1), 0).r;
        }
        case 2u: {
            return textureLoad(level2, clamp(texel, vec2<i32>(0), vec2<i32>(textureDimensions(level2)) - 1), 0).r;
        }
        default: {
            return textureLoad(level3, clamp(texel, vec2<i32>(0), vec2<i32>(textureDimensions(level3)) - 1), 0).r;
        }
    }
}

// The full-resolution uv of the pixel a half-resolution texel stands for.
fn texel_uv(half_texel: vec2<f32>) -> vec2<f32> {
    return (half_texel * 2.0 + 0.5) * view.viewport.zw;
}

fn level_size(level: u32) -> vec2<i32> {
    switch level {
        case 0u: {
            return vec2<i32>(textureDimensions(level0));
        }
        case 1u: {
            return vec2<i32>(textureDimensions(level1));
        }
        case 2u: {
            return vec2<i32>(textureDimensions(level2));
        }
        default: {
            return vec2<i32>(textureDimensions(level3));
        }
    }
}

// The view-space surface point a sample `offset` half-res texels from `center` reads, from
// the coarsest level whose texels are still small against the offset; w is 0 where there is
// no surface to read (the sky, or off the screen).
//
// The sample stays exactly on the slice's line: its depth comes from bilinear interpolation
// of inverse depth, which is exact on any plane, because 1/z of a plane is affine in screen
// position. Snapping samples to texels instead would move them off the slice, and on a
// tilted plane half of those land above its tangent and occlude it. Across a depth edge the
// interpolated point lies on the segment between the texels' points, whose horizon is no
// higher than theirs, so interpolation invents no occluder there either.
fn sample_point(center: vec2<i32>, offset: vec2<f32>) -> vec4<f32> {
    let q = vec2<f32>(center) + offset;
    let size0 = vec2<f32>(level_size(0u));
    if any(q < vec2<f32>(0.0)) || any(q > size0 - 1.0) {
        return vec4<f32>(0.0);
    }
    let level = u32(clamp(floor(log2(length(offset)) - LEVEL_OFFSET), 0.0, 3.0));
    // Texel i of this level stands for half-res texel i * stride.
    let g = q / f32(1u << level);
    let size = level_size(level);
    let i0 = min(vec2<i32>(floor(g)), size - 1);
    let i1 = min(i0 + 1, size - 1);
    let f = g - vec2<f32>(i0);
    // The sky's inverse depth is 0: the interpolation runs off to infinity there.
    let top = mix(inverse_depth(level, i0), inverse_depth(level, vec2<i32>(i1.x, i0.y)), f.x);
    let bottom = mix(inverse_depth(level, vec2<i32>(i0.x, i1.y)), inverse_depth(level, i1), f.x);
    let inverse = mix(top, bottom, f.y);
    if inverse * SKY_DEPTH <= 1.0 {
        return vec4<f32>(0.0);
    }
    return vec4<f32>(view_position(texel_uv(q), 1.0 / inverse), 1.0);
}

fn inverse_depth(level: u32, texel: vec2<i32>) -> f32 {
    let z = load_level(level, texel);
    return select(1.0 / z, 0.0, z >= SKY_DEPTH);
}

// Where a view-space point lands, in full-resolution pixels (y down).
fn to_pixel(point: vec3<f32>) -> vec2<f32> {
    let clip = view.clip_from_view * vec4<f32>(point, 1.0);
    let ndc = clip.xy / clip.w;
    return vec2<f32>(ndc.x * 0.5 + 0.5, 0.5 - ndc.y * 0.5) * view.viewport.xy;
}

// Interleaved gradient noise (Jimenez 2014): values that a 3x3 neighbourhood spreads evenly
// over [0, 1), which the denoise then averages away.
fn noise(pixel: vec2<f32>) -> f32 {
    return fract(52.9829189 * fract(dot(pixel, vec2<f32>(0.06711056, 0.00583715))));
}

fn fast_acos(x: f32) -> f32 {
    return acos(clamp(x, -1.0, 1.0));
}

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(ao_out);
    if any(id.xy >= size) {
        return;
    }
    let center = vec2<i32>(id.xy);
    let z = textureLoad(level0, center, 0).r;
    if z >= SKY_DEPTH {
        textureStore(ao_out, id.xy, vec4<f32>(1.0));
        return;
    }
    let uv = texel_uv(vec2<f32>(center));
    let p = view_position(uv, z);
    let full_pixel = vec2<i32>(id.xy * 2u);
    let n = decode_octahedral(textureLoad(normals, full_pixel, 0).xy);
    let v = normalize(-p);

    // The radius on screen, in half-resolution texels (two full-resolution pixels each).
    let radius = params.radius_m * params.radius_multiplier;
    let radius_texels = radius / (pixel_size_at(z) * 2.0);
    let falloff_range = max(params.falloff, 1e-4) * radius;
    let falloff_from = radius * (1.0 - params.falloff);
    let falloff_mul = -1.0 / falloff_range;
    let falloff_add = falloff_from / falloff_range + 1.0;

    let slice_noise = noise(vec2<f32>(id.xy));
    let step_noise = noise(vec2<f32>(id.xy) + vec2<f32>(17.0, 59.0));
    let slices = max(params.slices, 1u);
    let steps = max(params.steps, 1u);

    // Occlusion is summed rather than visibility: over all slice angles the open arcs
    // average to exactly 1 (a control variate), but a few slices of them would not, and a
    // flat surface at a grazing angle would then come out several percent dark. Summing
    // what the horizons hide makes any unoccluded surface exactly 1 with any slice count.
    var occlusion = 0.0;
    // Slices turn evenly about the view vector, as the integral over slice angles assumes.
    // (Even steps of the screen-space angle would crowd slices together off the screen's
    // centre, which biases the AO of a flat floor there by 2%.)
    let helper = select(vec3<f32>(0.0, 1.0, 0.0), vec3<f32>(1.0, 0.0, 0.0), abs(v.y) > 0.9);
    let tangent = normalize(cross(helper, v));
    let bitangent = cross(v, tangent);
    let p_pixel = to_pixel(p);
    for (var s = 0u; s < slices; s = s + 1u) {
        let phi = (f32(s) + slice_noise) / f32(slices) * PI;
        let ortho_direction = tangent * cos(phi) + bitangent * sin(phi);
        // The slice's plane holds the camera, so it is a line on screen: this one.
        let omega = normalize(to_pixel(p + ortho_direction * (0.01 * z)) - p_pixel);
        let axis = normalize(cross(ortho_direction, v));
        let projected_normal = n - axis * dot(n, axis);
        let projected_length = length(projected_normal);
        if projected_length < 1e-6 {
            continue;
        }
        let sign_n = select(-1.0, 1.0, dot(ortho_direction, projected_normal) >= 0.0);
        let cos_n = clamp(dot(projected_normal, v) / projected_length, 0.0, 1.0);
        let angle_n = sign_n * fast_acos(cos_n);
        // Horizons start at the tangent plane's, so no sample below it can occlude.
        let low0 = cos(angle_n + HALF_PI);
        let low1 = cos(angle_n - HALF_PI);
        var horizon0 = low0;
        var horizon1 = low1;
        for (var j = 0u; j < steps; j = j + 1u) {
            var t = (f32(j) + step_noise) / f32(steps);
            t = pow(t, SAMPLE_DISTRIBUTION_POWER);
            let distance = max(t * radius_texels, MIN_SAMPLE_TEXELS);
            let offset = omega * distance;
            for (var side = 0u; side < 2u; side = side + 1u) {
                let signed = select(-offset, offset, side == 0u);
                let sample = sample_point(center, signed);
                let delta = sample.xyz - p;
                let length_delta = length(delta);
                // The sky occludes nothing, nor does the screen's outside or the pixel itself.
                if sample.w == 0.0 || length_delta < 1e-6 {
                    continue;
                }
                let horizon_cos = dot(delta / length_delta, v);
                // Thin-occluder compensation stretches the distance along the view axis.
                let falloff_distance = length(vec3<f32>(delta.xy, delta.z * (1.0 + params.thickness)));
                let weight = clamp(falloff_distance * falloff_mul + falloff_add, 0.0, 1.0);
                if side == 0u {
                    horizon0 = max(horizon0, mix(low0, horizon_cos, weight));
                } else {
                    horizon1 = max(horizon1, mix(low1, horizon_cos, weight));
                }
            }
        }
        // Side 0 runs along +omega on screen, +ortho_direction in view space, where angles
        // are positive.
        var h0 = -fast_acos(horizon1);
        var h1 = fast_acos(horizon0);
        h0 = angle_n + clamp(h0 - angle_n, -HALF_PI, HALF_PI);
        h1 = angle_n + clamp(h1 - angle_n, -HALF_PI, HALF_PI);
        let sin_n = sin(angle_n);
        let arc0 = (cos_n + 2.0 * h0 * sin_n - cos(2.0 * h0 - angle_n)) * 0.25;
        let arc1 = (cos_n + 2.0 * h1 * sin_n - cos(2.0 * h1 - angle_n)) * 0.25;
        // What the horizons hide: the slice's open-hemisphere arc minus the visible one.
        let open_arc = cos_n + angle_n * sin_n;
        occlusion = occlusion + projected_length * max(open_arc - (arc0 + arc1), 0.0);
    }
    let visibility = clamp(1.0 - occlusion / f32(slices), 0.0, 1.0);
    textureStore(ao_out, id.xy, vec4<f32>(visibility));
}
