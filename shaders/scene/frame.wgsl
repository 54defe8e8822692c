// Frame-wide bindings of the scene passes (group 0) and the vertex transform they share.
// Every scene pass imports this, so they all compute clip positions with the same code in
// the same order: depth from the prepass is then bit-identical to depth in the forward
// pass.

struct View {
    clip_from_world: mat4x4<f32>,
    world_from_clip: mat4x4<f32>,
    camera_position: vec4<f32>,
    // x, y: viewport size in pixels; z: exposure multiplier; w: number of lights.
    viewport_exposure_lights: vec4<f32>,
    // xyz: direction towards the sun; w: 1 when there is a sun.
    sun_direction: vec4<f32>,
    // rgb: sun illuminance (lux) times its color; a: unused.
    sun_illuminance: vec4<f32>,
    // rgb: ambient radiance for surfaces the sky lights; a: 1 when an environment map is bound.
    ambient: vec4<f32>,
    // The camera's view matrix, for view-space normals (identity in a shadow cascade).
    view_from_world: mat4x4<f32>,
};

struct Instance {
    world_from_local: mat4x4<f32>,
    // Inverse transpose of the upper 3x3, for normals; padded to columns of vec4.
    normal_from_local: mat4x4<f32>,
};

@group(0) @binding(0) var<uniform> view: View;
@group(0) @binding(1) var<storage, read> instances: array<Instance>;

struct VertexIn {
    @builtin(instance_index) instance: u32,
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) tangent: vec4<f32>,
    // TEXCOORD_0 and TEXCOORD_1.
    @location(3) uv_a: vec2<f32>,
    @location(4) uv_b: vec2<f32>,
    @location(5) color: vec4<f32>,
};

fn world_position(v: VertexIn) -> vec4<f32> {
    return instances[v.instance].world_from_local * vec4<f32>(v.position, 1.0);
}

fn clip_position(world: vec4<f32>) -> vec4<f32> {
    return view.clip_from_world * world;
}
