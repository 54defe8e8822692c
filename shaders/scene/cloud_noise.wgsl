// Writes the cloud noise textures that `common/clouds.wgsl` samples, once per device
// (crates/kiln-render/src/cloud_noise.rs): every texel holds `common/cloud_noise.wgsl`'s
// channels at its centre.

#import common::cloud_noise::{shape_channels, erosion_channel}

@group(0) @binding(0) var out: texture_storage_3d<rgba8unorm, write>;

fn texel_centre(id: vec3<u32>) -> vec3<f32> {
    return (vec3<f32>(id) + 0.5) / vec3<f32>(textureDimensions(out));
}

@compute @workgroup_size(4, 4, 4)
fn shape(@builtin(global_invocation_id) id: vec3<u32>) {
    if any(id >= textureDimensions(out)) {
        return;
    }
    textureStore(out, id, vec4<f32>(shape_channels(texel_centre(id)), 0.0, 1.0));
}

@compute @workgroup_size(4, 4, 4)
fn erosion(@builtin(global_invocation_id) id: vec3<u32>) {
    if any(id >= textureDimensions(out)) {
        return;
    }
    textureStore(out, id, vec4<f32>(erosion_channel(texel_centre(id)), 0.0, 0.0, 1.0));
}
