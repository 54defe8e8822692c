// GTAO's spatial denoise: a depth-aware 3x3 blur over the half-resolution AO. `gtao.wgsl`
// turns each pixel's slice directions and step offsets by interleaved gradient noise, whose
// values any 3x3 neighbourhood spreads evenly, so one pass of this blur averages the noise
// away; the depth weight keeps the blur from crossing onto other surfaces.
//
// Bindings by position: 0 the noisy AO, 1 the half-resolution linear depth, 2 the output.

#import common::reconstruct::SKY_DEPTH

@group(0) @binding(0) var noisy: texture_2d<f32>;
@group(0) @binding(1) var denoise_depth: texture_2d<f32>;
@group(0) @binding(2) var denoised: texture_storage_2d<r32float, write>;

struct DenoiseParams {
    // Neighbours whose linear depth differs by this fraction of the pixel's count half as
    // much; a larger value blurs across more of an edge.
    depth_sigma: f32,
}

@group(1) @binding(0) var<uniform> params: DenoiseParams;

@compute @workgroup_size(8, 8)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(denoised);
    if any(id.xy >= size) {
        return;
    }
    let center = vec2<i32>(id.xy);
    let z = textureLoad(denoise_depth, center, 0).r;
    if z >= SKY_DEPTH {
        textureStore(denoised, id.xy, vec4<f32>(1.0));
        return;
    }
    let tolerance = max(params.depth_sigma, 1e-6) * z;
    var sum = 0.0;
    var weights = 0.0;
    for (var dy = -1; dy <= 1; dy = dy + 1) {
        for (var dx = -1; dx <= 1; dx = dx + 1) {
            let texel = clamp(center + vec2<i32>(dx, dy), vec2<i32>(0), vec2<i32>(size) - 1);
            let zi = textureLoad(denoise_depth, texel, 0).r;
            // A binomial kernel, times a weight that halves per `tolerance` of depth.
            let spatial = f32((2 - abs(dx)) * (2 - abs(dy)));
            let w = spatial * exp2(-abs(zi - z) / tolerance);
            sum = sum + w * textureLoad(noisy, texel, 0).r;
            weights = weights + w;
        }
    }
    textureStore(denoised, id.xy, vec4<f32>(sum / weights));
}
