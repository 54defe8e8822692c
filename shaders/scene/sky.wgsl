// Sky: the background behind all geometry. Either the scene's physical atmosphere, lit by
// its sun, through the sky-view lookup table (`sky_luts.wgsl`: single and multiple
// scattering and the sunlit ground, per unit sun illuminance), or the scene's
// equirectangular HDR environment. Drawn at the far plane, so the depth test keeps it
// behind everything the prepass drew. Per pixel it costs one sky-view fetch, and one
// transmittance fetch on the sun's disk.

#import scene::frame::view
#import scene::environment::equirect_uv
#import scene::atmosphere::{Atmosphere, hits_ground, transmittance_coords, sky_view_coords, unit_to_texel_uv, ATMOSPHERE_PI, ATMOSPHERE_RADIANCE_SCALE}

struct SkyParams {
    atmosphere: Atmosphere,
    // x: sun disk scale; y: 1 to sample the environment map; z: environment intensity;
    // w: environment rotation about +Y, radians.
    settings: vec4<f32>,
    // x: depth of the far plane (0 with reversed-Z, 1 otherwise); y: the scene's
    // `Sky(intensity)`, scaling the analytic sky's radiance; z: the camera altitude (m)
    // the sky-view table was made for.
    far: vec4<f32>,
};

@group(1) @binding(0) var<uniform> sky: SkyParams;
@group(1) @binding(1) var environment: texture_2d<f32>;
@group(1) @binding(2) var environment_sampler: sampler;
@group(1) @binding(3) var sky_view_lut: texture_2d<f32>;
@group(1) @binding(4) var transmittance_lut: texture_2d<f32>;
@group(1) @binding(5) var lut_sampler: sampler;

struct SkyOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) ndc: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) index: u32) -> SkyOut {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    let ndc = vec2<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0);
    var out: SkyOut;
    out.clip = vec4<f32>(ndc, sky.far.x, 1.0);
    out.ndc = ndc;
    return out;
}

fn lut_uv(lut: texture_2d<f32>, coords: vec2<f32>) -> vec2<f32> {
    let size = vec2<f32>(textureDimensions(lut));
    return vec2<f32>(unit_to_texel_uv(coords.x, size.x), unit_to_texel_uv(coords.y, size.y));
}

// Radiance per unit sun illuminance towards `dir`, from the sky-view table: its rows are
// view zenith angles, its columns azimuths from the sun.
fn atmosphere_radiance(dir: vec3<f32>, to_sun: vec3<f32>, r: f32) -> vec3<f32> {
    let zenith = acos(clamp(dir.y, -1.0, 1.0));
    let across = vec2<f32>(dir.x, dir.z);
    let sun_across = vec2<f32>(to_sun.x, to_sun.z);
    let lengths = length(across) * length(sun_across);
    // Straight up or down, or a sun at the zenith: every azimuth is the same.
    var azimuth = 0.0;
    if lengths > 1e-6 {
        azimuth = acos(clamp(dot(across, sun_across) / lengths, -1.0, 1.0));
    }
    let coords = sky_view_coords(sky.atmosphere, r, zenith, azimuth);
    let texel = textureSampleLevel(sky_view_lut, lut_sampler, lut_uv(sky_view_lut, coords), 0.0);
    return texel.rgb / ATMOSPHERE_RADIANCE_SCALE;
}

// The sun's disk (0.53 degrees across times the scale), dimmed by the atmosphere in front
// of it and hidden by the ground.
fn sun_disk(dir: vec3<f32>, to_sun: vec3<f32>, r: f32) -> vec3<f32> {
    let cos_edge = cos(0.00465 * max(sky.settings.x, 0.0));
    if dot(dir, to_sun) <= cos_edge || hits_ground(r, dir.y, sky.atmosphere.radii.x) {
        return vec3<f32>(0.0);
    }
    let solid_angle = 2.0 * ATMOSPHERE_PI * (1.0 - cos_edge);
    let coords = transmittance_coords(sky.atmosphere, r, dir.y);
    let t = textureSampleLevel(transmittance_lut, lut_sampler, lut_uv(transmittance_lut, coords), 0.0);
    return t.rgb / max(solid_angle, 1e-9);
}

fn environment_radiance(dir: vec3<f32>) -> vec3<f32> {
    let uv = equirect_uv(dir, sky.settings.w);
    return textureSampleLevel(environment, environment_sampler, uv, 0.0).rgb * sky.settings.z;
}

@fragment
fn fs_main(in: SkyOut) -> @location(0) vec4<f32> {
    // The pixel's point on the far plane, homogeneous: with an infinite far plane its w is
    // 0 and its xyz the direction. Subtracting the camera from a point near it instead
    // would lose the direction to f32 rounding once the camera is kilometres from the
    // origin.
    let far = view.world_from_clip * vec4<f32>(in.ndc, sky.far.x, 1.0);
    let dir = normalize(far.xyz - view.camera_position.xyz * far.w);
    var radiance = vec3<f32>(0.0);
    if sky.settings.y > 0.5 {
        radiance = environment_radiance(dir);
    } else if view.sun_direction.w > 0.0 {
        let to_sun = normalize(view.sun_direction.xyz);
        let r = sky.atmosphere.radii.x + sky.far.z;
        let per_lux = atmosphere_radiance(dir, to_sun, r) * sky.far.y + sun_disk(dir, to_sun, r);
        radiance = per_lux * view.sun_illuminance.rgb;
    }
    return vec4<f32>(radiance * view.viewport_exposure_lights.z, 1.0);
}
