// Forward PBR: Cook-Torrance with GGX, height-correlated Smith visibility and Schlick
// Fresnel; Lambert diffuse; directional, point and spot lights; the AO and sun-shadow
// inputs when the graph binds them. Clamps follow Filament: a minimum roughness, NoV of at
// least 1e-4, and normalizations guarded against zero vectors.

#import scene::frame::{view, instances, VertexIn, world_position, clip_position}
#import scene::environment::equirect_uv
#import scene::material::{material, base_color_at, pick_uv, metallic_roughness_texture, normal_texture, occlusion_texture, emissive_texture, material_sampler}

const PI: f32 = 3.14159265359;

struct Light {
    // xyz: position; w: range (0 for none).
    position_range: vec4<f32>,
    // rgb: color times intensity (candela).
    color_intensity: vec4<f32>,
    // xyz: direction the spot points to; w: 0 point, 1 spot.
    direction_kind: vec4<f32>,
    // x: cos(outer cone); y: 1 / (cos(inner) - cos(outer)).
    cone: vec4<f32>,
};

struct Shadows {
    light_from_world: array<mat4x4<f32>, 8>,
    // Far edge of each cascade, as view distance along the camera's forward axis.
    splits: array<vec4<f32>, 2>,
    // x: cascade count (0 when there are no shadows); y: texel size; z: PCF radius in texels;
    // w: normal offset in texels.
    params: vec4<f32>,
    camera_forward: vec4<f32>,
    // x: minimum perceptual roughness; y: the pass's exposure compensation, 2^exposure_ev.
    shading: vec4<f32>,
};

@group(0) @binding(2) var<storage, read> lights: array<Light>;
@group(2) @binding(0) var ao_texture: texture_2d<f32>;
@group(2) @binding(1) var shadow_map: texture_depth_2d_array;
@group(2) @binding(2) var shadow_sampler: sampler_comparison;
@group(2) @binding(3) var<uniform> shadows: Shadows;

// Image-based lighting from the scene's environment map.
struct Ibl {
    // x: 1 when a map is bound; y: its intensity; z: its rotation; w: its highest mip level.
    map: vec4<f32>,
};

@group(2) @binding(4) var environment: texture_2d<f32>;
@group(2) @binding(5) var environment_sampler: sampler;
@group(2) @binding(6) var<uniform> ibl: Ibl;
// E(n) / π for each normal n, in map space: the map summed against the clamped cosine.
@group(2) @binding(7) var irradiance_map: texture_2d<f32>;

struct ForwardOut {
    @invariant @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) tangent: vec4<f32>,
    @location(3) uv_a: vec2<f32>,
    @location(4) uv_b: vec2<f32>,
    @location(5) color: vec4<f32>,
};

fn safe_normalize(v: vec3<f32>) -> vec3<f32> {
    return v * inverseSqrt(max(dot(v, v), 1e-20));
}

@vertex
fn vs_main(v: VertexIn) -> ForwardOut {
    var out: ForwardOut;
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

fn d_ggx(noh: f32, a: f32) -> f32 {
    let a2 = a * a;
    let f = (noh * a2 - noh) * noh + 1.0;
    return a2 / (PI * f * f);
}

fn v_smith_ggx_correlated(nov: f32, nol: f32, a: f32) -> f32 {
    let a2 = a * a;
    let ggx_l = nov * sqrt((nol - nol * a2) * nol + a2);
    let ggx_v = nol * sqrt((nov - nov * a2) * nov + a2);
    return 0.5 / max(ggx_v + ggx_l, 1e-7);
}

fn f_schlick(voh: f32, f0: vec3<f32>) -> vec3<f32> {
    let f = pow(1.0 - voh, 5.0);
    return f0 + (vec3<f32>(1.0) - f0) * f;
}

// Radiance-independent part of one light: BRDF times cos(theta).
fn brdf_cos(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, albedo: vec3<f32>, f0: vec3<f32>, a: f32, nov: f32) -> vec3<f32> {
    let h = safe_normalize(v + l);
    let nol = clamp(dot(n, l), 0.0, 1.0);
    let noh = clamp(dot(n, h), 0.0, 1.0);
    let voh = clamp(dot(v, h), 0.0, 1.0);
    let specular = d_ggx(noh, a) * v_smith_ggx_correlated(nov, nol, a) * f_schlick(voh, f0);
    let diffuse = albedo / PI;
    return (diffuse + specular) * nol;
}

// Karis' fit of the split-sum environment BRDF, for the ambient specular term.
fn env_brdf_approx(f0: vec3<f32>, roughness: f32, nov: f32) -> vec3<f32> {
    let c0 = vec4<f32>(-1.0, -0.0275, -0.572, 0.022);
    let c1 = vec4<f32>(1.0, 0.0425, 1.04, -0.04);
    let r = roughness * c0 + c1;
    let a004 = min(r.x * r.x, exp2(-9.28 * nov)) * r.x + r.y;
    let ab = vec2<f32>(-1.04, 1.04) * a004 + r.zw;
    return f0 * ab.x + vec3<f32>(ab.y);
}

// The radiance a white Lambertian surface with normal `n` reflects: E(n) / π.
fn diffuse_radiance(n: vec3<f32>) -> vec3<f32> {
    let uv = equirect_uv(n, ibl.map.z);
    return textureSampleLevel(irradiance_map, environment_sampler, uv, 0.0).rgb * ibl.map.y;
}

// The map's radiance around reflection direction `r`, weighted by the GGX lobe: level k of
// the map's mips was prefiltered for perceptual roughness k / (levels - 1).
fn prefiltered_radiance(r: vec3<f32>, perceptual: f32) -> vec3<f32> {
    let lod = perceptual * ibl.map.w;
    let uv = equirect_uv(r, ibl.map.z);
    return textureSampleLevel(environment, environment_sampler, uv, lod).rgb * ibl.map.y;
}

fn distance_attenuation(d2: f32, range: f32) -> f32 {
    var window = 1.0;
    if range > 0.0 {
        let ratio = d2 / (range * range);
        let s = clamp(1.0 - ratio * ratio, 0.0, 1.0);
        window = s * s;
    }
    return window / max(d2, 1e-4);
}

fn sun_visibility(world: vec3<f32>, n: vec3<f32>, l: vec3<f32>) -> f32 {
    let count = u32(shadows.params.x);
    if count == 0u {
        return 1.0;
    }
    let depth = dot(world - view.camera_position.xyz, shadows.camera_forward.xyz);
    var cascade = count - 1u;
    for (var i = 0u; i < count; i = i + 1u) {
        if depth < shadows.splits[i / 4u][i % 4u] {
            cascade = i;
            break;
        }
    }
    // Offset along the normal, more at grazing angles, so surfaces do not shadow themselves.
    let texel = shadows.params.y;
    let slope = sqrt(max(1.0 - pow(dot(n, l), 2.0), 0.0));
    let offset = n * texel * shadows.params.w * (1.0 + slope) * f32(1u << cascade);
    let p = shadows.light_from_world[cascade] * vec4<f32>(world + offset, 1.0);
    let uv = vec2<f32>(p.x * 0.5 + 0.5, 0.5 - p.y * 0.5);
    if any(uv < vec2<f32>(0.0)) || any(uv > vec2<f32>(1.0)) || p.z > 1.0 {
        return 1.0;
    }
    let size = vec2<f32>(textureDimensions(shadow_map));
    let radius = i32(clamp(shadows.params.z, 0.0, 4.0));
    var lit = 0.0;
    var taps = 0.0;
    for (var y = -radius; y <= radius; y = y + 1) {
        for (var x = -radius; x <= radius; x = x + 1) {
            let o = vec2<f32>(f32(x), f32(y)) / size;
            lit = lit + textureSampleCompareLevel(shadow_map, shadow_sampler, uv + o, cascade, p.z);
            taps = taps + 1.0;
        }
    }
    return lit / taps;
}

fn shade(in: ForwardOut, front: bool) -> vec4<f32> {
    let base = base_color_at(in.uv_a, in.uv_b, in.color);
    let mrno = material.metallic_roughness_normal_occlusion;
    let mr = textureSample(metallic_roughness_texture, material_sampler, pick_uv(material.uv_sets.y, in.uv_a, in.uv_b));
    let metallic = clamp(mrno.x * mr.b, 0.0, 1.0);
    let perceptual = clamp(mrno.y * mr.g, shadows.shading.x, 1.0);
    let a = perceptual * perceptual;

    var geometric = safe_normalize(in.normal);
    if !front {
        geometric = -geometric;
    }
    // Normal map: tangent space to world, with the bitangent sign from the tangent's w.
    let t = safe_normalize(in.tangent.xyz - geometric * dot(geometric, in.tangent.xyz));
    let b = cross(geometric, t) * select(-1.0, 1.0, in.tangent.w >= 0.0);
    let tn = textureSample(normal_texture, material_sampler, pick_uv(material.uv_sets.z, in.uv_a, in.uv_b)).xyz * 2.0 - 1.0;
    let n = safe_normalize(t * tn.x * mrno.z + b * tn.y * mrno.z + geometric * tn.z);

    let v = safe_normalize(view.camera_position.xyz - in.world);
    let nov = max(dot(n, v), 1e-4);
    let albedo = base.rgb * (1.0 - metallic);
    let f0 = mix(vec3<f32>(0.04), base.rgb, metallic);

    var radiance = vec3<f32>(0.0);
    if view.sun_direction.w > 0.0 {
        let l = safe_normalize(view.sun_direction.xyz);
        radiance = radiance + brdf_cos(n, v, l, albedo, f0, a, nov) * view.sun_illuminance.rgb * sun_visibility(in.world, geometric, l);
    }
    let count = u32(view.viewport_exposure_lights.w);
    for (var i = 0u; i < count; i = i + 1u) {
        let light = lights[i];
        let to_light = light.position_range.xyz - in.world;
        let d2 = dot(to_light, to_light);
        let l = to_light * inverseSqrt(max(d2, 1e-8));
        var attenuation = distance_attenuation(d2, light.position_range.w);
        if light.direction_kind.w > 0.5 {
            let cd = dot(safe_normalize(light.direction_kind.xyz), -l);
            let s = clamp((cd - light.cone.x) * light.cone.y, 0.0, 1.0);
            attenuation = attenuation * s * s;
        }
        radiance = radiance + brdf_cos(n, v, l, albedo, f0, a, nov) * light.color_intensity.rgb * attenuation;
    }

    let screen_uv = in.clip.xy / view.viewport_exposure_lights.xy;
    let ssao = textureSampleLevel(ao_texture, material_sampler, screen_uv, 0.0).r;
    let occlusion = mix(1.0, textureSample(occlusion_texture, material_sampler, pick_uv(material.uv_sets.w, in.uv_a, in.uv_b)).r, mrno.w);
    let ao = occlusion * ssao;
    // Light from everything around: the environment map's when there is one, otherwise a
    // uniform surround of the scene's ambient radiance.
    var diffuse_light = view.ambient.rgb;
    var specular_light = view.ambient.rgb;
    if ibl.map.x > 0.5 {
        diffuse_light = diffuse_radiance(n);
        specular_light = prefiltered_radiance(reflect(-v, n), perceptual);
    }
    let ambient = (diffuse_light * albedo + specular_light * env_brdf_approx(f0, perceptual, nov)) * ao;

    let emissive = material.emissive_cutoff.rgb
        * textureSample(emissive_texture, material_sampler, pick_uv(material.emissive_uv_set.x, in.uv_a, in.uv_b)).rgb;
    // Lights are in physical units and scaled by the exposure; emission is display-referred.
    let color = (radiance + ambient) * view.viewport_exposure_lights.z * shadows.shading.y + emissive;
    return vec4<f32>(color, base.a);
}

@fragment
fn fs_main(in: ForwardOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let c = shade(in, front);
    if c.a < material.emissive_cutoff.a {
        discard;
    }
    return c;
}
