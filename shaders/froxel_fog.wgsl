// Froxel volumetric fog: the scene's height fog, lit by the sun and the local lights, in a
// grid of froxels over the view (Wronski 2014, "Volumetric Fog", Assassin's Creed IV), then
// integrated front to back with the energy-conserving step of Hillaire 2015 ("Physically
// Based and Unified Volumetric Rendering in Frostbite"). `composite.wgsl` applies the result.
//
// The grid covers the screen in x and y (texel centres at the centres of the screen's
// cells) and view distance in z: w (0 to 1) is at distance d(w) = (1 + far_m)^w - 1, the
// same mapping as composite's `froxel_w`. Texel k of N sits at w_k = (k + 0.5) / N, where
// composite's linear filter takes it whole, so:
// - `froxel_light` texel k holds the fog between the camera and d(w_k), the last one up to
//   `far_m` (where composite clamps);
// - `froxel_media` texel k describes the segment that integration step k crosses, from
//   d(w_(k-1)) (0 for k = 0) to d(w_k): its mean extinction, exact from the closed-form
//   optical depth, and its in-scattering, lit at its midpoint in w, d(k / N).
//
// Bindings by position (docs/shader-bindings.md): `inject` 0 the sun's shadow map, 1
// `froxel_media`; `integrate` 0 `froxel_media`, 1 `froxel_light`.

#import common::view::{view, lights, Light}
#import common::cascades::sun_visibility
#import common::samplers::shadow_compare
#import common::height_fog
#import common::phase::henyey_greenstein

struct FogParams {
    // The far end of the grid in metres; composite's `fog_far_m`.
    far_m: f32,
    // Henyey–Greenstein anisotropy g of the fog's phase function (inject only).
    anisotropy: f32,
}

@group(1) @binding(0) var<uniform> params: FogParams;

// View distance of slice coordinate w.
fn slice_distance(w: f32) -> f32 {
    return exp2(w * log2(1.0 + params.far_m)) - 1.0;
}

// Unit world direction from the camera through screen position `uv` (0 to 1, rows down).
fn view_ray(uv: vec2<f32>) -> vec3<f32> {
    let ndc = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 1.0, 1.0);
    let p = view.world_from_clip * ndc;
    return normalize(p.xyz / p.w - view.camera_position.xyz);
}

// The segment that integration step k of n crosses: from the previous texel's distance (0
// for the first) to this texel's (`far_m` for the last).
fn segment_near(k: u32, n: u32) -> f32 {
    if k == 0u {
        return 0.0;
    }
    return slice_distance((f32(k) - 0.5) / f32(n));
}

fn segment_far(k: u32, n: u32) -> f32 {
    if k + 1u >= n {
        return params.far_m;
    }
    return slice_distance((f32(k) + 0.5) / f32(n));
}

// Intensity of `light` reaching distance² `d2` along unit `from_light`: inverse square with
// the range window and a spot's cone, as scene/lighting.wgsl's `local_light` applies them.
fn light_attenuation(light: Light, d2: f32, from_light: vec3<f32>) -> f32 {
    var window = 1.0;
    let range = light.position_range.w;
    if range > 0.0 {
        let ratio = d2 / (range * range);
        let s = clamp(1.0 - ratio * ratio, 0.0, 1.0);
        window = s * s;
    }
    var attenuation = window / max(d2, 1e-4);
    if light.direction_kind.w > 0.5 {
        let axis = light.direction_kind.xyz * inverseSqrt(max(dot(light.direction_kind.xyz, light.direction_kind.xyz), 1e-20));
        let s = clamp((dot(axis, from_light) - light.cone.x) * light.cone.y, 0.0, 1.0);
        attenuation = attenuation * s * s;
    }
    return attenuation;
}

// Radiance scattered towards the camera per metre at `p`, seen along `dir`, before the
// transmittance back to the camera: scattering (extinction times albedo) times the sun's
// light through the fog above `p`, times the fraction `lit` of the segment that the shadow
// cascades see lit, and each local light's through the fog between.
// How many points of a froxel's segment look up the sun's shadow: a shaft narrower than
// the segment is then seen in proportion, not all or nothing.
const SHADOW_TAPS: u32 = 8u;

// The fraction of the segment [near, far] along `dir` from the camera that sees the sun.
fn segment_sun_visibility(dir: vec3<f32>, near: f32, far: f32) -> f32 {
    let camera = view.camera_position.xyz;
    var lit = 0.0;
    for (var i = 0u; i < SHADOW_TAPS; i = i + 1u) {
        let t = mix(near, far, (f32(i) + 0.5) / f32(SHADOW_TAPS));
        lit = lit + sun_visibility(shadow_map, shadow_compare, camera + dir * t, camera);
    }
    return lit / f32(SHADOW_TAPS);
}

fn in_scattering(p: vec3<f32>, dir: vec3<f32>, sigma_t: f32, lit: f32) -> vec3<f32> {
    let fog = view.fog;
    var light = vec3<f32>(0.0);
    if view.sun_direction.w > 0.5 {
        let to_sun = view.sun_direction.xyz;
        let tau = height_fog::optical_depth_to_infinity(fog.x, fog.y, fog.z, p.y, to_sun.y);
        light = light + view.sun_illuminance.rgb * (lit * exp(-tau)) * henyey_greenstein(dot(dir, to_sun), params.anisotropy);
    }
    for (var i = 0u; i < view.light_count; i = i + 1u) {
        let l = lights[i];
        let to_light = l.position_range.xyz - p;
        let d2 = dot(to_light, to_light);
        let d = sqrt(d2);
        let towards = to_light / max(d, 1e-20);
        let tau = height_fog::optical_depth(fog.x, fog.y, fog.z, l.position_range.y, -towards.y, d);
        light = light + l.color_intensity.rgb * light_attenuation(l, d2, -towards) * exp(-tau) * henyey_greenstein(dot(dir, towards), params.anisotropy);
    }
    return sigma_t * view.fog_albedo.rgb * light;
}

@group(0) @binding(0) var shadow_map: texture_depth_2d_array;
@group(0) @binding(1) var media_out: texture_storage_3d<rgba16float, write>;

// One froxel: rgb its in-scattered radiance per metre times the view's exposure (so it fits
// f16 and composite adds it to `hdr` as it is), a its extinction per metre.
@compute @workgroup_size(8, 8, 1)
fn inject(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(media_out);
    if any(id >= size) {
        return;
    }
    let uv = (vec2<f32>(id.xy) + 0.5) / vec2<f32>(size.xy);
    let dir = view_ray(uv);
    let camera = view.camera_position.xyz;
    let p = camera + dir * slice_distance(f32(id.z) / f32(size.z));
    var media = vec4<f32>(0.0);
    if view.fog.w > 0.5 {
        // The segment's mean extinction from the closed-form optical depth, so the
        // transmittance along the froxel's ray is exact however fast the density changes
        // within a slice (a layer thinner than a slice); the light is taken at the middle.
        let near = segment_near(id.z, size.z);
        let far = segment_far(id.z, size.z);
        let fog = view.fog;
        let tau = height_fog::optical_depth(fog.x, fog.y, fog.z, camera.y + dir.y * near, dir.y, far - near);
        let sigma_t = tau / max(far - near, 1e-20);
        let lit = segment_sun_visibility(dir, near, far);
        media = vec4<f32>(in_scattering(p, dir, sigma_t, lit) * view.exposure, sigma_t);
    }
    textureStore(media_out, id, media);
}

@group(0) @binding(0) var media_in: texture_3d<f32>;
@group(0) @binding(1) var light_out: texture_storage_3d<rgba16float, write>;

// One column of froxels, front to back. Over a segment of length dt with constant
// extinction sigma_t and source S, Hillaire's step adds T * S * (1 - e^(-sigma_t dt)) /
// sigma_t, the exact integral of S e^(-sigma_t t) over the segment, rather than S * dt,
// which adds more light than the segment lets through once it is optically thick.
@compute @workgroup_size(8, 8, 1)
fn integrate(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(light_out);
    if any(id.xy >= size.xy) {
        return;
    }
    var transmittance = 1.0;
    var radiance = vec3<f32>(0.0);
    for (var k = 0u; k < size.z; k = k + 1u) {
        let media = textureLoad(media_in, vec3<u32>(id.xy, k), 0);
        let dt = segment_far(k, size.z) - segment_near(k, size.z);
        let optical = media.a * dt;
        radiance = radiance + transmittance * media.rgb * dt * height_fog::one_minus_exp_neg_over(optical);
        transmittance = transmittance * exp(-optical);
        textureStore(light_out, vec3<u32>(id.xy, k), vec4<f32>(radiance, transmittance));
    }
}
