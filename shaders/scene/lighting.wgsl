// The lighting of a shading point, shared by forward shading and deferred lighting so the
// two differ only by what the G-buffer rounds: Cook-Torrance with GGX, height-correlated
// Smith visibility and Schlick Fresnel between the reflectance at normal and at grazing
// incidence (KHR_materials_specular's F0 and F90); Lambert diffuse, less the part a
// transmissive dielectric lets through; the sun with its cascaded-shadow
// visibility, the local point and spot lights, and ambient or image-based light scaled by
// ambient occlusion; then the exposure. Clamps follow Filament: a minimum roughness (applied
// by the caller), NoV of at least 1e-4, and normalizations guarded against zero vectors.
//
// Bindings: the view and its light list in group 0 (scene/frame.wgsl); the pass's AO, the
// sun's shadow map and the scene's environment in group 2, the same layout in both passes.

#import scene::frame::view
#import scene::environment::equirect_uv
#import scene::vectors::safe_normalize
#import common::light_grid::{TILE, LISTED_SLOT, FIRST_INDEX_SLOT, tiles_across, tile_of, slot_word, slot_value}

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
    // x: minimum perceptual roughness; y: the pass's exposure compensation, 2^exposure_ev;
    // z: 1 when a light grid is bound (`light_grid`), 0 to shade every light.
    shading: vec4<f32>,
};

@group(0) @binding(2) var<storage, read> lights: array<Light>;
// Screen-space ambient occlusion, at the output's size (a white texel when none is bound).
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
// The tiled light grid (common/light_grid.wgsl), when `shadows.shading.z` says one is bound.
@group(2) @binding(8) var<storage, read> light_grid: array<u32>;

// What lighting needs of a visible surface point.
struct ShadingPoint {
    // The pixel it covers (its centre, in target pixels): the light grid's tile.
    pixel: vec2<f32>,
    world: vec3<f32>,
    // The geometric normal of the side facing the camera, for the shadow lookup's offset.
    geometric: vec3<f32>,
    // The shading normal.
    n: vec3<f32>,
    base: vec3<f32>,
    metallic: f32,
    // Perceptual roughness, already floored at `shadows.shading.x`.
    perceptual: f32,
    // Reflectance of the dielectric part at normal incidence (from its index of refraction
    // and specular color) and at grazing incidence (its specular strength).
    f0_dielectric: vec3<f32>,
    f90_dielectric: f32,
    // The fraction of the dielectric's diffuse light that is transmitted instead
    // (KHR_materials_transmission): the transparent pass shows what is behind in its place.
    transmission: f32,
    // Material occlusion times screen-space AO: it scales only the ambient light.
    ao: f32,
};

// The point's BRDF inputs, derived once for every light.
struct Brdf {
    v: vec3<f32>,
    nov: f32,
    albedo: vec3<f32>,
    // Reflectance at normal incidence (F0) and at grazing incidence (F90).
    normal_reflectance: vec3<f32>,
    grazing_reflectance: f32,
    a: f32,
};

fn brdf_of(p: ShadingPoint) -> Brdf {
    var b: Brdf;
    b.a = p.perceptual * p.perceptual;
    b.v = safe_normalize(view.camera_position.xyz - p.world);
    b.nov = max(dot(p.n, b.v), 1e-4);
    b.albedo = p.base * (1.0 - p.metallic) * (1.0 - p.transmission);
    b.normal_reflectance = mix(p.f0_dielectric, p.base, p.metallic);
    b.grazing_reflectance = mix(p.f90_dielectric, 1.0, p.metallic);
    return b;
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

fn f_schlick(voh: f32, f0: vec3<f32>, f90: f32) -> vec3<f32> {
    let f = pow(1.0 - voh, 5.0);
    return f0 + (vec3<f32>(f90) - f0) * f;
}

// Radiance-independent part of one light: BRDF times cos(theta).
fn brdf_cos(n: vec3<f32>, v: vec3<f32>, l: vec3<f32>, albedo: vec3<f32>, f0: vec3<f32>, f90: f32, a: f32, nov: f32) -> vec3<f32> {
    let h = safe_normalize(v + l);
    let nol = clamp(dot(n, l), 0.0, 1.0);
    let noh = clamp(dot(n, h), 0.0, 1.0);
    let voh = clamp(dot(v, h), 0.0, 1.0);
    let specular = d_ggx(noh, a) * v_smith_ggx_correlated(nov, nol, a) * f_schlick(voh, f0, f90);
    let diffuse = albedo / PI;
    return (diffuse + specular) * nol;
}

// Karis' fit of the split-sum environment BRDF, for the ambient specular term: the scale of
// F0 and the bias, which Schlick's form weights with F90.
fn env_brdf_approx(f0: vec3<f32>, f90: f32, roughness: f32, nov: f32) -> vec3<f32> {
    let c0 = vec4<f32>(-1.0, -0.0275, -0.572, 0.022);
    let c1 = vec4<f32>(1.0, 0.0425, 1.04, -0.04);
    let r = roughness * c0 + c1;
    let a004 = min(r.x * r.x, exp2(-9.28 * nov)) * r.x + r.y;
    let ab = vec2<f32>(-1.04, 1.04) * a004 + r.zw;
    return f0 * ab.x + vec3<f32>(f90 * ab.y);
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

// One point or spot light's reflected radiance.
fn local_light(light: Light, p: ShadingPoint, b: Brdf) -> vec3<f32> {
    let to_light = light.position_range.xyz - p.world;
    let d2 = dot(to_light, to_light);
    let l = to_light * inverseSqrt(max(d2, 1e-8));
    var attenuation = distance_attenuation(d2, light.position_range.w);
    if light.direction_kind.w > 0.5 {
        let cd = dot(safe_normalize(light.direction_kind.xyz), -l);
        let s = clamp((cd - light.cone.x) * light.cone.y, 0.0, 1.0);
        attenuation = attenuation * s * s;
    }
    return brdf_cos(p.n, b.v, l, b.albedo, b.normal_reflectance, b.grazing_reflectance, b.a, b.nov) * light.color_intensity.rgb * attenuation;
}

// `radiance` plus the light of the point and spot lights that reach the point: the lights
// its tile lists when a light grid is bound, otherwise every light of the view's list. The
// grid lists lights in increasing order and leaves out only lights that add exactly 0 here,
// so both ways add the same numbers in the same order.
fn add_local_lights(radiance: vec3<f32>, p: ShadingPoint, b: Brdf) -> vec3<f32> {
    var sum = radiance;
    if shadows.shading.z > 0.5 {
        let size = vec2<u32>(view.viewport_exposure_lights.xy);
        let tiles = tiles_across(size.x) * ((size.y + TILE - 1u) / TILE);
        let words = arrayLength(&light_grid) / tiles;
        let tile = tile_of(min(vec2<u32>(p.pixel), size - 1u), size.x);
        let listed = slot_value(light_grid[slot_word(tile, LISTED_SLOT, words)], LISTED_SLOT);
        for (var k = 0u; k < listed; k = k + 1u) {
            let slot = FIRST_INDEX_SLOT + k;
            let index = slot_value(light_grid[slot_word(tile, slot, words)], slot);
            sum = sum + local_light(lights[index], p, b);
        }
        return sum;
    }
    let count = u32(view.viewport_exposure_lights.w);
    for (var i = 0u; i < count; i = i + 1u) {
        sum = sum + local_light(lights[i], p, b);
    }
    return sum;
}

// Light from everything around: the environment map's when there is one, otherwise a
// uniform surround of the scene's ambient radiance; scaled by the point's AO.
fn ambient_radiance(p: ShadingPoint, b: Brdf) -> vec3<f32> {
    var diffuse_light = view.ambient.rgb;
    var specular_light = view.ambient.rgb;
    if ibl.map.x > 0.5 {
        diffuse_light = diffuse_radiance(p.n);
        specular_light = prefiltered_radiance(reflect(-b.v, p.n), p.perceptual);
    }
    return (diffuse_light * b.albedo + specular_light * env_brdf_approx(b.normal_reflectance, b.grazing_reflectance, p.perceptual, b.nov)) * p.ao;
}

// The light the point reflects towards the camera, exposed: lights are in physical units
// and scaled by the view's exposure and the pass's compensation. Emission, display-referred,
// is the caller's to add.
fn exposed_radiance(p: ShadingPoint) -> vec3<f32> {
    let b = brdf_of(p);
    var radiance = vec3<f32>(0.0);
    if view.sun_direction.w > 0.0 {
        let l = safe_normalize(view.sun_direction.xyz);
        radiance = radiance + brdf_cos(p.n, b.v, l, b.albedo, b.normal_reflectance, b.grazing_reflectance, b.a, b.nov) * view.sun_illuminance.rgb * sun_visibility(p.world, p.geometric, l);
    }
    radiance = add_local_lights(radiance, p, b);
    let ambient = ambient_radiance(p, b);
    return (radiance + ambient) * view.viewport_exposure_lights.z * shadows.shading.y;
}
