// The specular chain of image-based lighting on the GPU: one level of the environment map
// prefiltered with the GGX lobe for one roughness (n = v = r, the first sum of the split
// sum), by filtered importance sampling from the map's box mips (Křivánek and Colbert
// 2008). The same method, sample counts and sample sequence as kiln-render's CPU
// `ibl::specular_chain`; `ibl_gpu.rs` runs one dispatch per level.

#import scene::environment::equirect_uv

const TAU: f32 = 6.28318530718;
const PI: f32 = 3.14159265359;

struct Prefilter {
    // GGX alpha of the level (perceptual roughness squared).
    alpha: f32,
    samples: u32,
    // Solid angle of one texel of the finest box mip.
    texel_solid_angle: f32,
    // The coarsest box mip.
    top_lod: f32,
    // 0: resample the finest box mip (an enlarged level 0); 1: prefilter.
    mode: u32,
    pad0: u32,
    pad1: u32,
    pad2: u32,
};

@group(0) @binding(0) var boxes: texture_2d<f32>;
@group(0) @binding(1) var boxes_sampler: sampler;
@group(0) @binding(2) var level: texture_storage_2d<rgba16float, write>;
@group(0) @binding(3) var<uniform> params: Prefilter;

// The inverse of equirect_uv at rotation 0: the direction through (u, v).
fn direction(u: f32, v: f32) -> vec3<f32> {
    let theta = v * PI;
    let angle = (u - 0.5) * TAU;
    let s = sin(theta);
    return vec3<f32>(s * sin(angle), cos(theta), -s * cos(angle));
}

fn radical_inverse(i: u32) -> f32 {
    return f32(reverseBits(i)) * 2.3283064e-10;
}

fn fetch(dir: vec3<f32>, lod: f32) -> vec3<f32> {
    return textureSampleLevel(boxes, boxes_sampler, equirect_uv(dir, 0.0), clamp(lod, 0.0, params.top_lod)).rgb;
}

fn prefiltered(r: vec3<f32>) -> vec3<f32> {
    var up = vec3<f32>(0.0, 1.0, 0.0);
    if abs(r.y) >= 0.999 {
        up = vec3<f32>(1.0, 0.0, 0.0);
    }
    let tx = normalize(cross(up, r));
    let ty = cross(r, tx);
    let a2 = params.alpha * params.alpha;
    var sum = vec3<f32>(0.0);
    var weight = 0.0;
    let n = params.samples;
    for (var i = 0u; i < n; i++) {
        let e1 = (f32(i) + 0.5) / f32(n);
        let e2 = radical_inverse(i);
        // GGX half vector (Walter et al. 2007), around r.
        let cos_t = sqrt((1.0 - e1) / (1.0 + (a2 - 1.0) * e1));
        let sin_t = sqrt(max(1.0 - cos_t * cos_t, 0.0));
        let phi = TAU * e2;
        let h = tx * (sin_t * cos(phi)) + ty * (sin_t * sin(phi)) + r * cos_t;
        let l = h * (2.0 * dot(r, h)) - r;
        let nol = dot(r, l);
        if nol <= 0.0 {
            continue;
        }
        // With n = v, the density of l is D(h) / 4.
        let f = (cos_t * a2 - cos_t) * cos_t + 1.0;
        let pdf = a2 / (PI * f * f) / 4.0;
        let sample_solid_angle = 1.0 / (f32(n) * max(pdf, 1e-8));
        let lod = 0.5 * log2(sample_solid_angle / params.texel_solid_angle) + 1.0;
        sum += fetch(l, lod) * nol;
        weight += nol;
    }
    if weight > 0.0 {
        return sum / weight;
    }
    return fetch(r, 0.0);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(level);
    if id.x >= size.x || id.y >= size.y {
        return;
    }
    let r = direction((f32(id.x) + 0.5) / f32(size.x), (f32(id.y) + 0.5) / f32(size.y));
    var c: vec3<f32>;
    if params.mode == 0u {
        c = fetch(r, 0.0);
    } else {
        c = prefiltered(r);
    }
    textureStore(level, vec2<u32>(id.xy), vec4<f32>(c, 1.0));
}
