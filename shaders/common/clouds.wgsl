// The cloud layer's extinction field, from the scene's `Clouds(...)` in the view group and
// the two noise textures the executor generates once per device
// (crates/kiln-render/src/cloud_noise.rs) from `common/cloud_noise.wgsl`'s definition:
// the shape (128³: r Perlin–Worley, g Worley fBm) and the erosion detail (32³: r Worley
// fBm), both tiling. kiln-reference's `clouds::layer` is the same field in f64, with the
// noise evaluated exactly instead of read from 8-bit texels.

#import common::view::view
#import common::samplers::linear_repeat
#import common::cloud_noise::remap

@group(3) @binding(3) var cloud_shape: texture_3d<f32>;
@group(3) @binding(4) var cloud_erosion: texture_3d<f32>;

// 4h(1 - h) at the height fraction h inside the layer: 0 at the base and the tops, 1 half
// way up; 0 outside.
fn height_gradient(y: f32) -> f32 {
    let h = (y - view.clouds.x) / (view.clouds.y - view.clouds.x);
    if h <= 0.0 || h >= 1.0 {
        return 0.0;
    }
    return 4.0 * h * (1.0 - h);
}

// Extinction per metre at world position `p`: the height gradient times the shape (the
// Perlin–Worley channel folded with the Worley channel, Schneider's base cloud), remapped
// so that only the top `coverage` of it stays, then eroded by `erosion` times the detail
// noise, times the density. Coverage 0 is no cloud anywhere.
fn cloud_extinction(p: vec3<f32>, erosion: f32) -> f32 {
    let coverage = view.clouds.z;
    if view.cloud_noise.w < 0.5 || coverage <= 0.0 || view.clouds.w <= 0.0 {
        return 0.0;
    }
    let gradient = height_gradient(p.y);
    if gradient == 0.0 {
        return 0.0;
    }
    let noise = textureSampleLevel(cloud_shape, linear_repeat, p * view.cloud_noise.x, 0.0);
    let shape = clamp(remap(noise.r, noise.g - 1.0, 1.0, 0.0, 1.0), 0.0, 1.0) * gradient;
    let base = clamp(remap(shape, 1.0 - coverage, 1.0, 0.0, 1.0), 0.0, 1.0);
    if base == 0.0 {
        return 0.0;
    }
    let detail = textureSampleLevel(cloud_erosion, linear_repeat, p * view.cloud_noise.y, 0.0).r;
    return view.clouds.w * clamp(remap(base, erosion * detail, 1.0, 0.0, 1.0), 0.0, 1.0);
}

// The altitudes between which `cloud_extinction` can be above 0: the shape is at most 1,
// so the coverage remap leaves something only where the height gradient 4h(1 - h) exceeds
// 1 - coverage, at h within (1 -+ sqrt(coverage)) / 2. Outside, the extinction is exactly 0,
// so a march may skip it.
fn cloud_support() -> vec2<f32> {
    let spread = 0.5 * sqrt(clamp(view.clouds.z, 0.0, 1.0));
    let height = view.clouds.y - view.clouds.x;
    return view.clouds.x + height * vec2<f32>(0.5 - spread, 0.5 + spread);
}

// The distances along unit `dir` from `origin` between altitudes `bounds.x` and
// `bounds.y`, from 0 on; empty (x >= y) when the ray never is between them.
fn cloud_slab(origin: vec3<f32>, dir: vec3<f32>, bounds: vec2<f32>) -> vec2<f32> {
    let bottom = bounds.x;
    let top = bounds.y;
    if abs(dir.y) < 1e-12 {
        if origin.y > bottom && origin.y < top {
            return vec2<f32>(0.0, 3.0e38);
        }
        return vec2<f32>(0.0);
    }
    let a = (bottom - origin.y) / dir.y;
    let b = (top - origin.y) / dir.y;
    return vec2<f32>(max(min(a, b), 0.0), max(a, b));
}
