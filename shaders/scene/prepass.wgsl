// Depth prepass: opaque and masked geometry into depth. The position is @invariant and
// computed by the shared clip_position(), so the forward pass reproduces it exactly.

#import scene::frame::{VertexIn, world_position, clip_position}
#import scene::material::{material, base_color_at}

struct PrepassOut {
    @invariant @builtin(position) clip: vec4<f32>,
    @location(0) uv_a: vec2<f32>,
    @location(1) uv_b: vec2<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_main(v: VertexIn) -> PrepassOut {
    var out: PrepassOut;
    out.clip = clip_position(world_position(v));
    out.uv_a = v.uv_a;
    out.uv_b = v.uv_b;
    out.color = v.color;
    return out;
}

@fragment
fn fs_masked(in: PrepassOut) {
    let alpha = base_color_at(in.uv_a, in.uv_b, in.color).a;
    if alpha < material.emissive_cutoff.a {
        discard;
    }
}
