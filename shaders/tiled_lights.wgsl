// Tiled light culling (Forward+, Harada et al. 2012): one workgroup per 16 x 16 pixel tile
// finds the tile's nearest and farthest opaque depth, and lists every point and spot light
// whose reach overlaps the part of the view frustum between them. The layout of the list is
// in common/light_grid.wgsl.
//
// The contract is no false negatives: a light that lights any pixel of the tile is listed.
// Both tests are conservative, so each may list lights that light nothing there (the tests
// measure how many):
// - a point light reaches a sphere of its `range`, tested against the tile's frustum planes
//   and against the tile's bounding box in view space;
// - a spot light reaches a cone (its outer angle), tested against the sphere that bounds
//   the tile (Wronski's cone test).
// A light without a range reaches everywhere and is listed in every tile with geometry.
// Tiles of only sky list nothing. Transparent surfaces lie in front of the opaque depth, so
// the lists do not cover them: the transparent pass shades every light.
//
// A tile can list `max_lights_per_tile` lights, or as many as its slots hold if fewer. Past
// that the tile keeps the lowest-numbered lights, and its touching count says how many it
// dropped; `kiln render` reports such tiles every frame.
//
// Bindings by position: 0 the depth (reversed-Z or standard, either works), 1 the grid.
// Dispatch: one workgroup per tile, `dispatch: PerTile("depth", 16)`.

#import common::view::{view, lights}
#import common::light_grid::{TILE, LISTED_SLOT, TOUCHING_SLOT, FIRST_INDEX_SLOT, tiles_across, list_capacity}
#import common::reconstruct::{SKY_DEPTH, linear_depth, view_position, is_perspective}

@group(0) @binding(0) var depth: texture_depth_2d;
@group(0) @binding(1) var<storage, read_write> grid: array<u32>;

struct CullParams {
    max_lights_per_tile: u32,
}

@group(1) @binding(0) var<uniform> params: CullParams;

// Lights are tested in chunks of this many, one bit each in `chunk_bits`.
const CHUNK: u32 = 4096u;
const THREADS: u32 = 256u;
// Depth bounds widen by this fraction, and reaches by this fraction plus RANGE_SLACK_M, so
// the rounding of depth and of the tests never drops a light that touches a pixel.
const DEPTH_SLACK: f32 = 1e-3;
const RANGE_SLACK: f32 = 1e-3;
const RANGE_SLACK_M: f32 = 1e-4;

var<workgroup> nearest_bits: atomic<u32>;
var<workgroup> farthest_bits: atomic<u32>;
var<workgroup> chunk_bits: array<atomic<u32>, 128>;
var<workgroup> listed: array<u32, 512>;
var<workgroup> listed_count: u32;
var<workgroup> touching_count: u32;

struct TileBounds {
    // Side planes (inward normals, through the tile's edges) and the depth range.
    planes: array<vec4<f32>, 4>,
    z_near: f32,
    z_far: f32,
    box_min: vec3<f32>,
    box_max: vec3<f32>,
    sphere: vec4<f32>,
}

fn plane_through(a: vec3<f32>, b: vec3<f32>, inside: vec3<f32>) -> vec4<f32> {
    // The plane holding the segment a-b and, for a perspective view, the camera; for an
    // orthographic one, the view axis.
    var n: vec3<f32>;
    if is_perspective() {
        n = normalize(cross(a, b));
    } else {
        n = normalize(cross(b - a, vec3<f32>(0.0, 0.0, 1.0)));
    }
    var d = -dot(n, a);
    if dot(n, inside) + d < 0.0 {
        n = -n;
        d = -d;
    }
    return vec4<f32>(n, d);
}

fn tile_bounds(tile: vec2<u32>, size: vec2<u32>, z_near: f32, z_far: f32) -> TileBounds {
    var b: TileBounds;
    let lo = vec2<f32>(tile * TILE) / vec2<f32>(size);
    let hi = vec2<f32>(min((tile + 1u) * TILE, size)) / vec2<f32>(size);
    let corners_uv = array<vec2<f32>, 4>(lo, vec2<f32>(hi.x, lo.y), hi, vec2<f32>(lo.x, hi.y));
    b.z_near = z_near * (1.0 - DEPTH_SLACK);
    b.z_far = z_far * (1.0 + DEPTH_SLACK);
    var near_corners: array<vec3<f32>, 4>;
    var far_corners: array<vec3<f32>, 4>;
    b.box_min = vec3<f32>(3.0e38);
    b.box_max = vec3<f32>(-3.0e38);
    for (var i = 0u; i < 4u; i = i + 1u) {
        near_corners[i] = view_position(corners_uv[i], b.z_near);
        far_corners[i] = view_position(corners_uv[i], b.z_far);
        b.box_min = min(b.box_min, min(near_corners[i], far_corners[i]));
        b.box_max = max(b.box_max, max(near_corners[i], far_corners[i]));
    }
    let middle = (b.box_min + b.box_max) * 0.5;
    for (var i = 0u; i < 4u; i = i + 1u) {
        b.planes[i] = plane_through(far_corners[i], far_corners[(i + 1u) % 4u], middle);
    }
    b.sphere = vec4<f32>(middle, length(b.box_max - middle));
    return b;
}

fn sphere_touches(b: TileBounds, center: vec3<f32>, radius: f32) -> bool {
    for (var i = 0u; i < 4u; i = i + 1u) {
        if dot(b.planes[i].xyz, center) + b.planes[i].w < -radius {
            return false;
        }
    }
    let closest = clamp(center, b.box_min, b.box_max);
    let gap = closest - center;
    return dot(gap, gap) <= radius * radius;
}

// Wronski, "Cull that cone!" (2017): whether a cone from `apex` along `axis`, with half
// angle whose cosine is `cos_angle`, reaching `reach` (0: without end), misses a sphere.
fn cone_misses(apex: vec3<f32>, axis: vec3<f32>, cos_angle: f32, reach: f32, sphere: vec4<f32>) -> bool {
    let v = sphere.xyz - apex;
    let v_len_sq = dot(v, v);
    let v1 = dot(v, axis);
    let sin_angle = sqrt(max(1.0 - cos_angle * cos_angle, 0.0));
    let closest = cos_angle * sqrt(max(v_len_sq - v1 * v1, 0.0)) - v1 * sin_angle;
    let beyond_angle = closest > sphere.w;
    let beyond_reach = reach > 0.0 && v1 > sphere.w + reach;
    let behind = v1 < -sphere.w;
    return beyond_angle || beyond_reach || behind;
}

fn light_touches(b: TileBounds, index: u32) -> bool {
    let light = lights[index];
    let range = light.position_range.w;
    let center = (view.view_from_world * vec4<f32>(light.position_range.xyz, 1.0)).xyz;
    if range > 0.0 {
        let reach = range * (1.0 + RANGE_SLACK) + RANGE_SLACK_M;
        if !sphere_touches(b, center, reach) {
            return false;
        }
    }
    if light.direction_kind.w > 0.5 {
        let axis = normalize((view.view_from_world * vec4<f32>(light.direction_kind.xyz, 0.0)).xyz);
        let cos_outer = clamp(light.cone.x, -1.0, 1.0);
        // Widened like the ranges: a cone a little wider misses nothing the real one lights.
        let widened = cos(min(acos(cos_outer) + RANGE_SLACK, 3.14159265));
        let reach = select(0.0, range * (1.0 + RANGE_SLACK) + RANGE_SLACK_M, range > 0.0);
        let grown = vec4<f32>(b.sphere.xyz, b.sphere.w * (1.0 + RANGE_SLACK) + RANGE_SLACK_M);
        if cone_misses(center, axis, widened, reach, grown) {
            return false;
        }
    }
    return true;
}

@compute @workgroup_size(16, 16)
fn main(
    @builtin(workgroup_id) group: vec3<u32>,
    @builtin(local_invocation_index) local: u32,
    @builtin(local_invocation_id) local_id: vec3<u32>,
) {
    let size = textureDimensions(depth);
    let words_per_tile = arrayLength(&grid) / (tiles_across(size.x) * ((size.y + TILE - 1u) / TILE));
    let capacity = min(min(params.max_lights_per_tile, list_capacity(words_per_tile)), 512u);
    if local == 0u {
        atomicStore(&nearest_bits, bitcast<u32>(SKY_DEPTH));
        atomicStore(&farthest_bits, 0u);
        listed_count = 0u;
        touching_count = 0u;
    }
    workgroupBarrier();

    // The tile's depth range. Linear depths are positive, and positive floats order like
    // their bits, so integer atomics find the extremes.
    let pixel = group.xy * TILE + local_id.xy;
    if all(pixel < size) {
        let uv = (vec2<f32>(pixel) + 0.5) / vec2<f32>(size);
        let z = linear_depth(uv, textureLoad(depth, pixel, 0));
        if z < SKY_DEPTH {
            atomicMin(&nearest_bits, bitcast<u32>(z));
            atomicMax(&farthest_bits, bitcast<u32>(z));
        }
    }
    let z_near = bitcast<f32>(workgroupUniformLoad(&nearest_bits));
    let z_far = bitcast<f32>(atomicLoad(&farthest_bits));
    let tile_index = group.y * tiles_across(size.x) + group.x;
    let base_word = tile_index * words_per_tile;

    if z_near < SKY_DEPTH {
        let bounds = tile_bounds(group.xy, size, z_near, z_far);
        let count = view.light_count;
        for (var chunk = 0u; chunk < count; chunk = chunk + CHUNK) {
            for (var w = local; w < CHUNK / 32u; w = w + THREADS) {
                atomicStore(&chunk_bits[w], 0u);
            }
            workgroupBarrier();
            for (var i = chunk + local; i < min(chunk + CHUNK, count); i = i + THREADS) {
                if light_touches(bounds, i) {
                    atomicOr(&chunk_bits[(i - chunk) / 32u], 1u << ((i - chunk) % 32u));
                }
            }
            workgroupBarrier();
            // One thread appends the chunk's lights in increasing order.
            if local == 0u {
                for (var w = 0u; w < CHUNK / 32u; w = w + 1u) {
                    var bits = atomicLoad(&chunk_bits[w]);
                    while bits != 0u {
                        let bit = countTrailingZeros(bits);
                        bits = bits & (bits - 1u);
                        if listed_count < capacity {
                            listed[listed_count] = chunk + w * 32u + bit;
                            listed_count = listed_count + 1u;
                        }
                        touching_count = min(touching_count + 1u, 0xffffu);
                    }
                }
            }
            workgroupBarrier();
        }
    }
    workgroupBarrier();

    // Every thread writes whole words: two slots each.
    let n = workgroupUniformLoad(&listed_count);
    for (var w = local; w < words_per_tile; w = w + THREADS) {
        var halves = array<u32, 2>(0u, 0u);
        for (var h = 0u; h < 2u; h = h + 1u) {
            let slot = w * 2u + h;
            if slot == LISTED_SLOT {
                halves[h] = n;
            } else if slot == TOUCHING_SLOT {
                halves[h] = touching_count;
            } else if slot - FIRST_INDEX_SLOT < n {
                halves[h] = listed[slot - FIRST_INDEX_SLOT];
            }
        }
        grid[base_word + w] = halves[0] | (halves[1] << 16u);
    }
}
