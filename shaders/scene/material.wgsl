// Material bindings (group 1), shared by the prepass (for alpha masking) and forward shading.

// KHR_texture_transform of one texture slot: the texture is read at linear * uv + offset.
struct UvTransform {
    // The columns of the 2x2 linear part (rotation times scale).
    linear: vec4<f32>,
    // xy: the offset; zw: padding.
    offset: vec4<f32>,
};

// Indices of `Material::uv_transforms`.
const BASE_COLOR_SLOT: u32 = 0u;
const METALLIC_ROUGHNESS_SLOT: u32 = 1u;
const NORMAL_SLOT: u32 = 2u;
const OCCLUSION_SLOT: u32 = 3u;
const EMISSIVE_SLOT: u32 = 4u;
const SPECULAR_SLOT: u32 = 5u;
const SPECULAR_COLOR_SLOT: u32 = 6u;
const TRANSMISSION_SLOT: u32 = 7u;
const THICKNESS_SLOT: u32 = 8u;

struct Material {
    base_color: vec4<f32>,
    // x: metallic, y: perceptual roughness, z: normal scale, w: occlusion strength.
    metallic_roughness_normal_occlusion: vec4<f32>,
    // rgb: emissive (times its strength); a: alpha cutoff (negative when the material is
    // not masked).
    emissive_cutoff: vec4<f32>,
    // Which UV set each texture reads: base, metal-rough, normal, occlusion.
    uv_sets: vec4<u32>,
    // x: the emissive texture's UV set; y: 1 when the material is unlit; z: 1 when it is
    // drawn blended (alpha mode Blend, or transmissive), so the output is premultiplied;
    // w: 1 when the base color's alpha is the coverage (alpha mode Blend).
    emissive_uv_set_unlit: vec4<u32>,
    // KHR_materials_ior and KHR_materials_specular. rgb: the dielectric's reflectance at
    // normal incidence from its index of refraction, times the specular color factor
    // (before the texture and the clamp to 1); a: the specular factor.
    specular: vec4<f32>,
    // KHR_materials_transmission and KHR_materials_volume. x: transmission factor; y:
    // thickness factor; z: 1 / attenuation distance (0 for none).
    transmission: vec4<f32>,
    // rgb: the volume's attenuation color.
    attenuation_color: vec4<f32>,
    // Which UV set each texture reads: specular, specular color, transmission, thickness.
    extension_uv_sets: vec4<u32>,
    // Per texture slot, in the order of the *_SLOT constants.
    uv_transforms: array<UvTransform, 9>,
};

@group(1) @binding(0) var<uniform> material: Material;
@group(1) @binding(1) var base_color_texture: texture_2d<f32>;
@group(1) @binding(2) var metallic_roughness_texture: texture_2d<f32>;
@group(1) @binding(3) var normal_texture: texture_2d<f32>;
@group(1) @binding(4) var occlusion_texture: texture_2d<f32>;
@group(1) @binding(5) var emissive_texture: texture_2d<f32>;
@group(1) @binding(6) var material_sampler: sampler;
// Linear; the specular strength in A.
@group(1) @binding(7) var specular_texture: texture_2d<f32>;
// sRGB; the specular tint in RGB.
@group(1) @binding(8) var specular_color_texture: texture_2d<f32>;
// Linear; the transmission in R.
@group(1) @binding(9) var transmission_texture: texture_2d<f32>;
// Linear; the thickness in G.
@group(1) @binding(10) var thickness_texture: texture_2d<f32>;

fn pick_uv(uv_set: u32, uv_a: vec2<f32>, uv_b: vec2<f32>) -> vec2<f32> {
    return select(uv_a, uv_b, uv_set == 1u);
}

// Where the texture of `slot`, reading UV set `uv_set`, is sampled.
fn slot_uv(slot: u32, uv_set: u32, uv_a: vec2<f32>, uv_b: vec2<f32>) -> vec2<f32> {
    let t = material.uv_transforms[slot];
    return mat2x2<f32>(t.linear.xy, t.linear.zw) * pick_uv(uv_set, uv_a, uv_b) + t.offset.xy;
}

fn is_unlit() -> bool {
    return material.emissive_uv_set_unlit.y == 1u;
}

fn is_blended() -> bool {
    return material.emissive_uv_set_unlit.z == 1u;
}

fn alpha_is_coverage() -> bool {
    return material.emissive_uv_set_unlit.w == 1u;
}

fn base_color_at(uv_a: vec2<f32>, uv_b: vec2<f32>, vertex_color: vec4<f32>) -> vec4<f32> {
    let t = textureSample(base_color_texture, material_sampler, slot_uv(BASE_COLOR_SLOT, material.uv_sets.x, uv_a, uv_b));
    return material.base_color * t * vertex_color;
}
