// The sky's lookup tables (Hillaire 2020), one compute entry each, one invocation per texel:
// - `transmittance`: exp(−optical depth) to the top of the atmosphere, marched with
//   `samples.x` midpoint steps. Depends on the atmosphere alone.
// - `multiple_scattering`: Psi_ms = L_2nd / (1 − f_ms), the light of all orders past the
//   first as an isotropic source, from `samples.y`² directions over the sphere marched with
//   `samples.z` steps each. Depends on the atmosphere alone.
// - `sky_view`: the radiance reaching a camera at altitude `view.x` with the sun at cos
//   zenith `view.y`, per unit sun illuminance, marched with `samples.w` steps. Depends on
//   those two besides the atmosphere.
// Radiance tables hold their values times ATMOSPHERE_RADIANCE_SCALE.

#import scene::atmosphere::{Atmosphere, medium_at, distance_to_top, distance_to_ground, hits_ground, transmittance_coords, transmittance_r_mu, multiple_scattering_coords, multiple_scattering_mu_altitude, sky_view_angles, texel_to_unit, unit_to_texel_uv, rayleigh_phase, mie_phase, ATMOSPHERE_PI, ATMOSPHERE_RADIANCE_SCALE}

struct LutParams {
    atmosphere: Atmosphere,
    // x: transmittance steps; y: multiple-scattering directions per axis; z:
    // multiple-scattering steps; w: sky-view steps.
    samples: vec4<u32>,
    // x: camera altitude (m); y: cos of the sun's zenith angle.
    view: vec4<f32>,
    // Weights (0 or 1) of x: single scattering; y: multiple scattering; z: the ground lit
    // by the sun.
    terms: vec4<f32>,
};

@group(0) @binding(0) var<uniform> luts: LutParams;
@group(0) @binding(1) var transmittance_lut: texture_2d<f32>;
@group(0) @binding(2) var multiple_scattering_lut: texture_2d<f32>;
@group(0) @binding(3) var lut_sampler: sampler;
@group(0) @binding(4) var output: texture_storage_2d<rgba16float, write>;

fn texel_coords(id: vec2<u32>) -> vec2<f32> {
    let size = vec2<f32>(textureDimensions(output));
    return vec2<f32>(texel_to_unit(f32(id.x), size.x), texel_to_unit(f32(id.y), size.y));
}

fn in_target(id: vec2<u32>) -> bool {
    let size = textureDimensions(output);
    return id.x < size.x && id.y < size.y;
}

@compute @workgroup_size(8, 8)
fn transmittance(@builtin(global_invocation_id) id: vec3<u32>) {
    if !in_target(id.xy) {
        return;
    }
    let a = luts.atmosphere;
    let r_mu = transmittance_r_mu(a, texel_coords(id.xy));
    let r = r_mu.x;
    let mu = r_mu.y;
    let ray_length = distance_to_top(r, mu, a.radii.y);
    let steps = max(luts.samples.x, 1u);
    let dt = ray_length / f32(steps);
    var depth = vec3<f32>(0.0);
    for (var i = 0u; i < steps; i++) {
        let t = (f32(i) + 0.5) * dt;
        // Radius at distance t along mu, without forming the large position vector.
        let radius = sqrt(t * t + 2.0 * r * mu * t + r * r);
        depth += medium_at(a, radius - a.radii.x).extinction * dt;
    }
    textureStore(output, id.xy, vec4<f32>(exp(-depth), 1.0));
}

// Transmittance to the top from radius r along cos zenith mu; 0 where the ground is in the
// way (the planet's shadow, for a ray towards the sun).
fn transmittance_to_top(r: f32, mu: f32) -> vec3<f32> {
    let a = luts.atmosphere;
    if hits_ground(r, mu, a.radii.x) {
        return vec3<f32>(0.0);
    }
    let c = transmittance_coords(a, r, mu);
    let size = vec2<f32>(textureDimensions(transmittance_lut));
    let uv = vec2<f32>(unit_to_texel_uv(c.x, size.x), unit_to_texel_uv(c.y, size.y));
    return textureSampleLevel(transmittance_lut, lut_sampler, uv, 0.0).rgb;
}

fn psi_ms(altitude: f32, mu_s: f32) -> vec3<f32> {
    let c = multiple_scattering_coords(luts.atmosphere, altitude, mu_s);
    let size = vec2<f32>(textureDimensions(multiple_scattering_lut));
    let uv = vec2<f32>(unit_to_texel_uv(c.x, size.x), unit_to_texel_uv(c.y, size.y));
    return textureSampleLevel(multiple_scattering_lut, lut_sampler, uv, 0.0).rgb / ATMOSPHERE_RADIANCE_SCALE;
}

// The sunlit ground at `hit` seen with `throughput`: Lambert, direct sun only.
fn ground_radiance(hit: vec3<f32>, to_sun: vec3<f32>) -> vec3<f32> {
    let a = luts.atmosphere;
    let up = normalize(hit);
    let cos_sun = dot(up, to_sun);
    return transmittance_to_top(a.radii.x, cos_sun) * max(cos_sun, 0.0) * a.ground_albedo.rgb
        / ATMOSPHERE_PI;
}

struct Gathered {
    light: vec3<f32>,
    // ∫ σs T dt: the light a unit isotropic source along the ray would send back.
    transfer: vec3<f32>,
};

// Light of the second order towards (0, r, 0) from direction `dir`: single scattering with
// an isotropic phase, and the sunlit ground. Each step integrates exactly over a medium
// held constant along it.
fn gather_for_multiple_scattering(r: f32, dir: vec3<f32>, to_sun: vec3<f32>, steps: u32) -> Gathered {
    let a = luts.atmosphere;
    let origin = vec3<f32>(0.0, r, 0.0);
    let ground = hits_ground(r, dir.y, a.radii.x);
    var ray_length = distance_to_top(r, dir.y, a.radii.y);
    if ground {
        ray_length = distance_to_ground(r, dir.y, a.radii.x);
    }
    let dt = ray_length / f32(steps);
    let isotropic = 1.0 / (4.0 * ATMOSPHERE_PI);
    var throughput = vec3<f32>(1.0);
    var out: Gathered;
    out.light = vec3<f32>(0.0);
    out.transfer = vec3<f32>(0.0);
    for (var i = 0u; i < steps; i++) {
        let p = origin + dir * ((f32(i) + 0.5) * dt);
        let radius = length(p);
        let m = medium_at(a, radius - a.radii.x);
        let sun = transmittance_to_top(radius, dot(p, to_sun) / radius);
        let step = exp(-m.extinction * dt);
        let over_extinction = (1.0 - step) / max(m.extinction, vec3<f32>(1e-12));
        out.light += throughput * m.scattering * isotropic * sun * over_extinction;
        out.transfer += throughput * m.scattering * over_extinction;
        throughput *= step;
    }
    if ground {
        out.light += throughput * ground_radiance(origin + dir * ray_length, to_sun);
    }
    return out;
}

@compute @workgroup_size(8, 8)
fn multiple_scattering(@builtin(global_invocation_id) id: vec3<u32>) {
    if !in_target(id.xy) {
        return;
    }
    let a = luts.atmosphere;
    let mu_altitude = multiple_scattering_mu_altitude(a, texel_coords(id.xy));
    let mu_s = mu_altitude.x;
    let r = a.radii.x + mu_altitude.y;
    let to_sun = vec3<f32>(sqrt(max(1.0 - mu_s * mu_s, 0.0)), mu_s, 0.0);
    let n = max(luts.samples.y, 1u);
    let steps = max(luts.samples.z, 1u);
    var light = vec3<f32>(0.0);
    var transfer = vec3<f32>(0.0);
    // Directions uniform over the sphere: n azimuths by n bands of equal solid angle.
    for (var i = 0u; i < n; i++) {
        for (var j = 0u; j < n; j++) {
            let phi = 2.0 * ATMOSPHERE_PI * (f32(i) + 0.5) / f32(n);
            let cos_theta = 1.0 - 2.0 * (f32(j) + 0.5) / f32(n);
            let sin_theta = sqrt(max(1.0 - cos_theta * cos_theta, 0.0));
            let dir = vec3<f32>(sin_theta * cos(phi), cos_theta, sin_theta * sin(phi));
            let g = gather_for_multiple_scattering(r, dir, to_sun, steps);
            light += g.light;
            transfer += g.transfer;
        }
    }
    // Means over the sphere: ∫ · p_u dω with the isotropic phase p_u = 1 / 4π.
    let count = f32(n * n);
    let second_order = light / count;
    let f_ms = transfer / count;
    let psi = second_order / max(vec3<f32>(1.0) - f_ms, vec3<f32>(1e-3));
    textureStore(output, id.xy, vec4<f32>(psi * ATMOSPHERE_RADIANCE_SCALE, 1.0));
}

@compute @workgroup_size(8, 8)
fn sky_view(@builtin(global_invocation_id) id: vec3<u32>) {
    if !in_target(id.xy) {
        return;
    }
    let a = luts.atmosphere;
    let r = a.radii.x + luts.view.x;
    let angles = sky_view_angles(a, r, texel_coords(id.xy));
    let zenith = angles.x;
    let azimuth = angles.y;
    let mu_s = luts.view.y;
    let to_sun = vec3<f32>(sqrt(max(1.0 - mu_s * mu_s, 0.0)), mu_s, 0.0);
    let dir = vec3<f32>(sin(zenith) * cos(azimuth), cos(zenith), sin(zenith) * sin(azimuth));
    let origin = vec3<f32>(0.0, r, 0.0);
    let ground = hits_ground(r, dir.y, a.radii.x);
    var ray_length = distance_to_top(r, dir.y, a.radii.y);
    if ground {
        ray_length = distance_to_ground(r, dir.y, a.radii.x);
    }
    let cos_theta = dot(dir, to_sun);
    let phase_r = rayleigh_phase(cos_theta);
    let phase_m = mie_phase(a.mie_ozone.y, cos_theta);
    let steps = max(luts.samples.w, 1u);
    var throughput = vec3<f32>(1.0);
    var light = vec3<f32>(0.0);
    // Steps grow quadratically from the camera, where the air is densest along most rays.
    for (var i = 0u; i < steps; i++) {
        let t0 = ray_length * pow(f32(i) / f32(steps), 2.0);
        let t1 = ray_length * pow(f32(i + 1u) / f32(steps), 2.0);
        let dt = t1 - t0;
        let p = origin + dir * (0.5 * (t0 + t1));
        let radius = length(p);
        let m = medium_at(a, radius - a.radii.x);
        let local_mu_s = dot(p, to_sun) / radius;
        let single = (m.rayleigh * phase_r + vec3<f32>(m.mie * phase_m))
            * transmittance_to_top(radius, local_mu_s);
        let multiple = m.scattering * psi_ms(radius - a.radii.x, local_mu_s);
        let source = luts.terms.x * single + luts.terms.y * multiple;
        let step = exp(-m.extinction * dt);
        light += throughput * source * (1.0 - step) / max(m.extinction, vec3<f32>(1e-12));
        throughput *= step;
    }
    if ground {
        light += luts.terms.z * throughput * ground_radiance(origin + dir * ray_length, to_sun);
    }
    textureStore(output, id.xy, vec4<f32>(light * ATMOSPHERE_RADIANCE_SCALE, 1.0));
}
