// Material bindings (group 1), shared by the prepass (for alpha masking) and forward shading.

struct Material {
    base_color: vec4<f32>,
    // x: metallic, y: perceptual roughness, z: normal scale, w: occlusion strength.
    metallic_roughness_normal_occlusion: vec4<f32>,
    // rgb: emissive; a: alpha cutoff (negative when the material is not masked).
    emissive_cutoff: vec4<f32>,
    // Which UV set each texture reads: base, metal-rough, normal, occlusion (emissive in w).
    uv_sets: vec4<u32>,
    emissive_uv_set: vec4<u32>,
};

@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var base_color_texture: texture_2d<f32>;
@group(1) @binding(2) var metallic_roughness_texture: texture_2d<f32>;
@group(1) @binding(3) var normal_texture: texture_2d<f32>;
@group(1) @binding(4) var occlusion_texture: texture_2d<f32>;
@group(1) @binding(5) var emissive_texture: texture_2d<f32>;
@group(1) @binding(6) var material_sampler: sampler;

fn pick_uv(uv_set: u32, uv_a: vec2<f32>, uv_b: vec2<f32>) -> vec2<f32> {
    return select(uv_a, uv_b, uv_set == 1u);
}

fn base_color_at(uv_a: vec2<f32>, uv_b: vec2<f32>, vertex_color: vec4<f32>) -> vec4<f32> {
    let t = textureSample(base_color_texture, material_sampler, pick_uv(material.uv_sets.x, uv_a, uv_b));
    return material.base_color * t * vertex_color;
}
