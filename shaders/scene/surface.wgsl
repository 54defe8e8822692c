// A mesh's surface at one fragment: what the vertex stage passes on, and the material
// evaluated there (base color, metallic-roughness, the normal map, occlusion, emission, the
// dielectric's specular reflectance and the light transmitted).
// Forward shading lights it at once; the G-buffer pass stores it for deferred lighting, so
// both read the material with the same code.

#import scene::frame::{instances, VertexIn, world_position, clip_position}
#import scene::material::{material, base_color_at, slot_uv, METALLIC_ROUGHNESS_SLOT, NORMAL_SLOT, OCCLUSION_SLOT, EMISSIVE_SLOT, SPECULAR_SLOT, SPECULAR_COLOR_SLOT, TRANSMISSION_SLOT, THICKNESS_SLOT, metallic_roughness_texture, normal_texture, occlusion_texture, emissive_texture, specular_texture, specular_color_texture, transmission_texture, thickness_texture, material_sampler}
#import scene::vectors::safe_normalize

struct SurfaceVarying {
    @invariant @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) tangent: vec4<f32>,
    @location(3) uv_a: vec2<f32>,
    @location(4) uv_b: vec2<f32>,
    @location(5) color: vec4<f32>,
};

fn surface_varying(v: VertexIn) -> SurfaceVarying {
    var out: SurfaceVarying;
    let world = world_position(v);
    out.clip = clip_position(world);
    out.world = world.xyz;
    let n = instances[v.instance].normal_from_local;
    out.normal = (n * vec4<f32>(v.normal, 0.0)).xyz;
    out.tangent = vec4<f32>((instances[v.instance].world_from_local * vec4<f32>(v.tangent.xyz, 0.0)).xyz, v.tangent.w);
    out.uv_a = v.uv_a;
    out.uv_b = v.uv_b;
    out.color = v.color;
    return out;
}

struct Surface {
    // Base color times the texture and the vertex color; alpha for masking and blending.
    base: vec4<f32>,
    metallic: f32,
    // Perceptual roughness, before the shading pass's floor.
    roughness: f32,
    // The geometric normal of the side facing the camera, in world space.
    geometric: vec3<f32>,
    // The shading normal: the geometric one bent by the normal map.
    normal: vec3<f32>,
    // The occlusion texture at the material's strength; it scales only ambient light.
    occlusion: f32,
    // Display-referred emission.
    emissive: vec3<f32>,
    // The dielectric part's reflectance at normal incidence (KHR_materials_ior and
    // KHR_materials_specular) and at grazing incidence (the specular strength).
    f0_dielectric: vec3<f32>,
    f90_dielectric: f32,
    // The fraction of the dielectric part's light transmitted (KHR_materials_transmission).
    transmission: f32,
    // What the transmitted light keeps: the base color times the volume's attenuation
    // through its thickness (KHR_materials_volume), as at normal incidence.
    transmitted_tint: vec3<f32>,
};

fn surface_at(in: SurfaceVarying, front: bool) -> Surface {
    var s: Surface;
    s.base = base_color_at(in.uv_a, in.uv_b, in.color);
    let mrno = material.metallic_roughness_normal_occlusion;
    let mr = textureSample(metallic_roughness_texture, material_sampler, slot_uv(METALLIC_ROUGHNESS_SLOT, material.uv_sets.y, in.uv_a, in.uv_b));
    s.metallic = clamp(mrno.x * mr.b, 0.0, 1.0);
    s.roughness = mrno.y * mr.g;

    var geometric = safe_normalize(in.normal);
    if !front {
        geometric = -geometric;
    }
    s.geometric = geometric;
    // Normal map: tangent space to world, with the bitangent sign from the tangent's w.
    let t = safe_normalize(in.tangent.xyz - geometric * dot(geometric, in.tangent.xyz));
    let b = cross(geometric, t) * select(-1.0, 1.0, in.tangent.w >= 0.0);
    let tn = textureSample(normal_texture, material_sampler, slot_uv(NORMAL_SLOT, material.uv_sets.z, in.uv_a, in.uv_b)).xyz * 2.0 - 1.0;
    s.normal = safe_normalize(t * tn.x * mrno.z + b * tn.y * mrno.z + geometric * tn.z);

    s.occlusion = mix(1.0, textureSample(occlusion_texture, material_sampler, slot_uv(OCCLUSION_SLOT, material.uv_sets.w, in.uv_a, in.uv_b)).r, mrno.w);
    s.emissive = material.emissive_cutoff.rgb
        * textureSample(emissive_texture, material_sampler, slot_uv(EMISSIVE_SLOT, material.emissive_uv_set_unlit.x, in.uv_a, in.uv_b)).rgb;

    // KHR_materials_specular: F0 = min(F0(ior) * color, 1) * strength, F90 = strength.
    let uv_sets = material.extension_uv_sets;
    let strength = material.specular.a * textureSample(specular_texture, material_sampler, slot_uv(SPECULAR_SLOT, uv_sets.x, in.uv_a, in.uv_b)).a;
    let tint = textureSample(specular_color_texture, material_sampler, slot_uv(SPECULAR_COLOR_SLOT, uv_sets.y, in.uv_a, in.uv_b)).rgb;
    s.f0_dielectric = min(material.specular.rgb * tint, vec3<f32>(1.0)) * strength;
    s.f90_dielectric = strength;

    let transmission = material.transmission;
    s.transmission = clamp(transmission.x * textureSample(transmission_texture, material_sampler, slot_uv(TRANSMISSION_SLOT, uv_sets.z, in.uv_a, in.uv_b)).r, 0.0, 1.0);
    // Beer-Lambert through the thickness: attenuation_color ^ (thickness / distance). A
    // thin wall (thickness 0) or no attenuation (distance infinite) keeps everything.
    let path = transmission.y * textureSample(thickness_texture, material_sampler, slot_uv(THICKNESS_SLOT, uv_sets.w, in.uv_a, in.uv_b)).g * transmission.z;
    let kept = select(pow(material.attenuation_color.rgb, vec3<f32>(path)), vec3<f32>(1.0), path <= 0.0);
    s.transmitted_tint = s.base.rgb * kept;
    return s;
}
