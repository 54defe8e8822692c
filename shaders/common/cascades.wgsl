// The sun's shadow cascades of this frame, in the view group of generic passes
// (`@group(3) @binding(2)`): the `light_from_world` matrices and splits that the frame's
// `shadow_cascades` pass drew its map with. Import them with the map the pass reads:
//
//     #import common::cascades::{cascades, sun_visibility}
//
// Without a shadow pass this frame `count` is 0 and every point is lit.

struct Cascades {
    // Clip space of each cascade: x, y in -1..1, depth 0..1 (standard, cleared to 1).
    light_from_world: array<mat4x4<f32>, 8>,
    // Far edge of each cascade, as distance along the camera's forward axis.
    splits: array<vec4<f32>, 2>,
    // x: how many cascades are valid (0 to 8); yzw: the camera's forward axis.
    count_forward: vec4<f32>,
};

@group(3) @binding(2) var<uniform> cascades: Cascades;

// Whether the sun reaches `world` past the cascaded `map`, compared with `compare` (2x2
// PCF): 1 lit, 0 shadowed; 1 outside every cascade. `camera` is the eye's position.
fn sun_visibility(map: texture_depth_2d_array, compare: sampler_comparison, world: vec3<f32>, camera: vec3<f32>) -> f32 {
    let count = u32(cascades.count_forward.x);
    if count == 0u {
        return 1.0;
    }
    let depth = dot(world - camera, cascades.count_forward.yzw);
    var cascade = count;
    for (var i = 0u; i < count; i = i + 1u) {
        if depth < cascades.splits[i / 4u][i % 4u] {
            cascade = i;
            break;
        }
    }
    if cascade == count {
        return 1.0;
    }
    let p = cascades.light_from_world[cascade] * vec4<f32>(world, 1.0);
    let uv = vec2<f32>(p.x * 0.5 + 0.5, 0.5 - p.y * 0.5);
    if any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || p.z > 1.0 {
        return 1.0;
    }
    return textureSampleCompareLevel(map, compare, uv, cascade, p.z);
}
