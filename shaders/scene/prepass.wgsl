// Depth prepass: opaque and masked geometry into depth, and optionally the view-space
// normals, octahedrally encoded, into an Rg16Float target for screen-space techniques. The
// position is @invariant and computed by the shared clip_position(), so the forward pass
// reproduces it exactly.

#import scene::frame::{view, instances, VertexIn, world_position, clip_position}
#import scene::material::{material, base_color_at}
#import scene::octahedral::octahedral

struct PrepassOut {
    @invariant @builtin(position) clip: vec4<f32>,
    @location(0) uv_a: vec2<f32>,
    @location(1) uv_b: vec2<f32>,
    @location(2) color: vec4<f32>,
    // The geometric normal in view space, interpolated.
    @location(3) view_normal: vec3<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> PrepassOut {
    var out: PrepassOut;
    out.clip = clip_position(world_position(v));
    out.uv_a = v.uv_a;
    out.uv_b = v.uv_b;
    out.color = v.color;
    let world_normal = (instances[v.instance].normal_from_local * vec4<f32>(v.normal, 0.0)).xyz;
    out.view_normal = (view.view_from_world * vec4<f32>(world_normal, 0.0)).xyz;
    return out;
}

fn cut_masked(in: PrepassOut) {
    let alpha = base_color_at(in.uv_a, in.uv_b, in.color).a;
    if alpha < material.emissive_cutoff.a {
        discard;
    }
}

fn encoded_normal(in: PrepassOut, front: bool) -> vec4<f32> {
    // The side facing the camera: a double-sided surface seen from behind shows its back.
    var n = normalize(in.view_normal);
    if !front {
        n = -n;
    }
    return vec4<f32>(octahedral(n), 0.0, 1.0);
}

@fragment
fn fs_masked(in: PrepassOut) {
    cut_masked(in);
}

@fragment
fn fs_normals(in: PrepassOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    return encoded_normal(in, front);
}

@fragment
fn fs_masked_normals(in: PrepassOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    cut_masked(in);
    return encoded_normal(in, front);
}
