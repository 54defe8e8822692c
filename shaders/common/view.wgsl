// The view group of generic passes: `@group(3)`, which the executor fills every frame from
// the frame's view and the scene. Import what a shader needs:
//
//     #import common::view::{view, lights}
//
// and read `view.clip_from_world`, `view.viewport`, `lights[i]` and so on. A pass that
// imports nothing from here gets no group 3. The sun's shadow cascades are binding 2,
// `common/cascades.wgsl`; the cloud noise textures bindings 3 and 4, `common/clouds.wgsl`.
// See docs/shader-bindings.md.

struct View {
    // With the frame's jitter: what the scene passes rasterized with.
    clip_from_world: mat4x4<f32>,
    world_from_clip: mat4x4<f32>,
    view_from_world: mat4x4<f32>,
    world_from_view: mat4x4<f32>,
    // The projection, with the jitter.
    clip_from_view: mat4x4<f32>,
    view_from_clip: mat4x4<f32>,
    // Without the jitter, this frame and the previous one (the current one on the first
    // frame), for reprojection.
    unjittered_clip_from_world: mat4x4<f32>,
    previous_clip_from_world: mat4x4<f32>,
    previous_view_from_world: mat4x4<f32>,
    // xyz: the camera's position in world space; w: 1.
    camera_position: vec4<f32>,
    // xy: the viewport in pixels; zw: one over it.
    viewport: vec4<f32>,
    // xy: the jitter in pixels; zw: unused.
    jitter: vec4<f32>,
    // xyz: unit vector towards the sun; w: 1 when the scene has a sun, else 0.
    sun_direction: vec4<f32>,
    // rgb: the sun's illuminance (lux) times its colour; a: unused.
    sun_illuminance: vec4<f32>,
    // Scene-linear radiance times this is what HDR targets hold.
    exposure: f32,
    // Seconds since the view started.
    time: f32,
    frame_index: u32,
    // How many entries of `lights` are valid.
    light_count: u32,
    // The scene's height fog (docs/scene-format.md, `Fog(...)`): x its extinction at the
    // base height (per metre), y the height falloff (per metre), z the base height
    // (metres), w 1 when the scene has fog (else all 0).
    fog: vec4<f32>,
    // rgb: the fog's single-scattering albedo; a: unused.
    fog_albedo: vec4<f32>,
    // The scene's cloud layer (docs/scene-format.md, `Clouds(...)`): x the base altitude and
    // y the tops' (metres), z the coverage (0 to 1), w the density (extinction per metre).
    clouds: vec4<f32>,
    // x: shape noise tiles per metre; y: erosion noise tiles per metre; z: unused; w: 1 when
    // the scene has clouds (else all 0, and `clouds` too).
    cloud_noise: vec4<f32>,
};

// A point or spot light, 64 bytes, as the scene passes read them.
struct Light {
    // xyz: position; w: range (0 for none).
    position_range: vec4<f32>,
    // rgb: colour times intensity (candela).
    color_intensity: vec4<f32>,
    // xyz: direction a spot points to; w: 0 point, 1 spot.
    direction_kind: vec4<f32>,
    // x: cos(outer cone); y: 1 / (cos(inner) - cos(outer)).
    cone: vec4<f32>,
};

@group(3) @binding(0) var<uniform> view: View;
@group(3) @binding(1) var<storage, read> lights: array<Light>;
