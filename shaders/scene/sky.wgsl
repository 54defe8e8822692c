// Sky: the background behind all geometry. Either single scattering in a Rayleigh + Mie
// atmosphere, lit by the scene's sun (16 steps along the view ray, 4 towards the sun), or
// the scene's equirectangular HDR environment. Drawn at the far plane, so the depth test
// keeps it behind everything the prepass drew.
//
// Single scattering alone gives the sky's colors but misses the light scattered more than
// once, which makes a real sky several times brighter. Its brightness is therefore scaled so
// that the zenith matches the zenith luminance of Preetham, Shirley and Smits (1999) for the
// turbidity and sun elevation, for a sun of 100,000 lux.

#import scene::frame::view
#import scene::environment::equirect_uv

struct SkyParams {
    // x: turbidity (scales the Mie density); y: sun disk scale; z: 1 to sample the
    // environment map; w: environment intensity.
    settings: vec4<f32>,
    // rgb: ground albedo; a: environment rotation about +Y, radians.
    ground_rotation: vec4<f32>,
    // x: depth of the far plane (0 with reversed-Z, 1 otherwise); y: the scene's
    // `Sky(intensity)`, scaling the analytic sky's radiance.
    far: vec4<f32>,
};

@group(1) @binding(0) var<uniform> sky: SkyParams;
@group(1) @binding(1) var environment: texture_2d<f32>;
@group(1) @binding(2) var environment_sampler: sampler;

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

const PI: f32 = 3.14159265359;
const EARTH: f32 = 6360e3;
const TOP: f32 = 6420e3;
const RAYLEIGH: vec3<f32> = vec3<f32>(5.8e-6, 13.5e-6, 33.1e-6);
const RAYLEIGH_HEIGHT: f32 = 8000.0;
const MIE: f32 = 21e-6;
const MIE_HEIGHT: f32 = 1200.0;
const MIE_G: f32 = 0.76;

// Distance from `origin` along `dir` to the sphere of radius `r` about the planet center.
fn exit_distance(origin: vec3<f32>, dir: vec3<f32>, r: f32) -> f32 {
    let b = dot(origin, dir);
    let c = dot(origin, origin) - r * r;
    let d = b * b - c;
    if d < 0.0 {
        return 0.0;
    }
    return -b + sqrt(d);
}

fn densities(p: vec3<f32>) -> vec2<f32> {
    let h = max(length(p) - EARTH, 0.0);
    return vec2<f32>(exp(-h / RAYLEIGH_HEIGHT), exp(-h / MIE_HEIGHT) * sky.settings.x / 2.0);
}

fn extinction(optical: vec2<f32>) -> vec3<f32> {
    return exp(-(RAYLEIGH * optical.x + vec3<f32>(MIE * 1.11 * optical.y)));
}

// Radiance per unit sun illuminance, towards `dir`.
fn scattered(dir: vec3<f32>, to_sun: vec3<f32>) -> vec3<f32> {
    let origin = vec3<f32>(0.0, EARTH + 2.0, 0.0);
    let length_view = exit_distance(origin, dir, TOP);
    let steps = 16;
    let ds = length_view / f32(steps);
    var optical_view = vec2<f32>(0.0);
    var rayleigh = vec3<f32>(0.0);
    var mie = vec3<f32>(0.0);
    for (var i = 0; i < steps; i = i + 1) {
        let p = origin + dir * (f32(i) + 0.5) * ds;
        let d = densities(p) * ds;
        optical_view = optical_view + d;
        // Towards the sun; samples in the planet's shadow get no light.
        let length_sun = exit_distance(p, to_sun, TOP);
        let dl = length_sun / 4.0;
        var optical_sun = vec2<f32>(0.0);
        for (var j = 0; j < 4; j = j + 1) {
            optical_sun = optical_sun + densities(p + to_sun * (f32(j) + 0.5) * dl) * dl;
        }
        let lit = select(1.0, 0.0, exit_distance(p, to_sun, EARTH) > 0.0 && dot(p, to_sun) < 0.0);
        let t = extinction(optical_view + optical_sun) * lit;
        rayleigh = rayleigh + t * d.x;
        mie = mie + t * d.y;
    }
    let mu = dot(dir, to_sun);
    let phase_r = 3.0 / (16.0 * PI) * (1.0 + mu * mu);
    let g2 = MIE_G * MIE_G;
    let phase_m = 3.0 / (8.0 * PI) * (1.0 - g2) * (1.0 + mu * mu) / ((2.0 + g2) * pow(max(1.0 + g2 - 2.0 * MIE_G * mu, 1e-4), 1.5));
    var l = rayleigh * RAYLEIGH * phase_r + mie * MIE * phase_m;
    // The sun's disk (0.53 degrees across), dimmed by the atmosphere in front of it.
    let disk = cos(0.00465 * max(sky.settings.y, 0.0));
    if mu > disk && dir.y > 0.0 {
        let solid_angle = 2.0 * PI * (1.0 - disk);
        l = l + extinction(optical_view) / max(solid_angle, 1e-9);
    }
    return l;
}

// Preetham's zenith luminance (cd/m^2) over the single-scattering zenith luminance.
fn zenith_calibration(to_sun: vec3<f32>) -> f32 {
    let t = sky.settings.x;
    let theta_s = acos(clamp(to_sun.y, 0.0, 1.0));
    let chi = (4.0 / 9.0 - t / 120.0) * (PI - 2.0 * theta_s);
    let preetham = 1000.0 * ((4.0453 * t - 4.9710) * tan(chi) - 0.2155 * t + 2.4192);
    let ss = scattered(vec3<f32>(0.0, 1.0, 0.0), to_sun);
    let ss_luminance = dot(ss, vec3<f32>(0.2126, 0.7152, 0.0722)) * 100000.0;
    return clamp(max(preetham, 0.0) / max(ss_luminance, 1e-3), 1.0, 20.0);
}

fn environment_radiance(dir: vec3<f32>) -> vec3<f32> {
    let uv = equirect_uv(dir, sky.ground_rotation.a);
    return textureSampleLevel(environment, environment_sampler, uv, 0.0).rgb * sky.settings.w;
}

@fragment
fn fs_main(in: SkyOut) -> @location(0) vec4<f32> {
    let world = view.world_from_clip * vec4<f32>(in.ndc, 0.5, 1.0);
    let dir = normalize(world.xyz / world.w - view.camera_position.xyz);
    var radiance = vec3<f32>(0.0);
    if sky.settings.z > 0.5 {
        radiance = environment_radiance(dir);
    } else if view.sun_direction.w > 0.0 {
        let to_sun = normalize(view.sun_direction.xyz);
        let e = view.sun_illuminance.rgb;
        if dir.y >= 0.0 {
            radiance = scattered(dir, to_sun) * e * zenith_calibration(to_sun) * sky.far.y;
        } else {
            // Below the horizon: the ground, lit by the sun and the sky (a fifth of the
            // sun's illuminance at the sky's own intensity).
            let cos_sun = max(to_sun.y, 0.0);
            radiance = sky.ground_rotation.rgb * e * (cos_sun + 0.2 * sky.far.y) / PI;
        }
    }
    return vec4<f32>(radiance * view.viewport_exposure_lights.z, 1.0);
}
