// Surfaces rebuilt from the depth and normal targets of the prepass, for screen-space
// techniques. Positions and normals are in view space: x right, y up, the camera looking
// down -z; "linear depth" is the distance along the view axis, -z, in metres.

#import common::view::view

// The sky's linear depth: farther than anything a technique should treat as a surface.
const SKY_DEPTH: f32 = 1.0e30;

fn is_perspective() -> bool {
    // A perspective projection copies -z into w; an orthographic one leaves w at 1.
    return view.clip_from_view[2][3] != 0.0;
}

// The linear depth of a depth-buffer value at `uv` (0 to 1, y down). The sky, and any point
// at or past the far plane, is SKY_DEPTH.
fn linear_depth(uv: vec2<f32>, device_depth: f32) -> f32 {
    let ndc = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, device_depth, 1.0);
    let p = view.view_from_clip * ndc;
    if p.w <= 0.0 {
        return SKY_DEPTH;
    }
    let z = -p.z / p.w;
    return select(z, SKY_DEPTH, z > SKY_DEPTH || z <= 0.0);
}

// The view-space point at `uv` with linear depth `z`.
fn view_position(uv: vec2<f32>, z: f32) -> vec3<f32> {
    // A point on the pixel's ray at the near plane of either depth convention; the ray then
    // runs through the camera (perspective) or along -z (orthographic).
    let ndc = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 0.5, 1.0);
    let q = view.view_from_clip * ndc;
    let on_ray = q.xyz / q.w;
    if is_perspective() {
        return on_ray * (z / -on_ray.z);
    }
    return vec3<f32>(on_ray.xy, -z);
}

// How many metres one pixel of the full-resolution viewport spans at linear depth `z`.
fn pixel_size_at(z: f32) -> f32 {
    let height_at_unit_depth = 2.0 / view.clip_from_view[1][1];
    let scale = select(1.0, z, is_perspective());
    return height_at_unit_depth * scale * view.viewport.w;
}

// The inverse of the prepass's octahedral encoding (Cigolle et al. 2014).
fn decode_octahedral(e: vec2<f32>) -> vec3<f32> {
    var n = vec3<f32>(e, 1.0 - abs(e.x) - abs(e.y));
    if n.z < 0.0 {
        let s = select(vec2<f32>(-1.0), vec2<f32>(1.0), n.xy >= vec2<f32>(0.0));
        n = vec3<f32>((1.0 - abs(n.yx)) * s, n.z);
    }
    return normalize(n);
}
