// Volumetric clouds: a ray march through the scene's cloud layer (`common/clouds.wgsl`)
// at reduced resolution, towards the sun at every sample with cloud, written for
// composite to lay over the frame.
//
// Texel (i, j) of `clouds_half` holds full-resolution pixel (2i, 2j)'s ray (its scale is
// the output's over the pass's, whatever `Scaled` factor the graph gives), marched up to
// that pixel's depth, so composite's depth-aware upsample finds each texel's depth where
// the march stopped. rgb is the light scattered towards the camera times the view's
// exposure; a the transmittance.
//
// Along the ray: `steps` uniform steps over its stretch between the altitudes where the
// layer can hold cloud at its coverage (`cloud_support`; up to the depth and `far_m`). Each
// step takes the extinction at its quarter points, one for each half, and the light once,
// at the centroid of what the step scatters (T(t) sigma(t) over its two halves); each half
// is integrated exactly for constant extinction and source (Hillaire 2015), Beer–Lambert
// through it. The second extinction sample costs one more pair of texture reads against
// the light march's six, and took the relMSE of the default case from 7.7e-3 to 2.8e-3;
// the light at the centroid instead of the step's middle, free, took it to 1.8e-3. At each
// step with cloud, the optical depth towards the sun over `light_steps` samples up to where
// that ray leaves those altitudes (or `light_far_m`), by the trapezoid rule on stretches
// that grow geometrically from the point (`optical_depth_to_sun`); against the midpoint
// rule on quadratically spaced samples it measured 2.2e-3 on the default case and less on
// four of the other five (README, "Accuracy"). The sunlight scattered there
// is Wrenninge's multiple-scattering octaves (2013): octave i scatters
// `octave_scattering`^i as much, sees `octave_extinction`^i of the optical depth, and
// `octave_anisotropy`^i of the dual-lobe Henyey–Greenstein phase's anisotropy (`g_forward`
// weighted by `forward_weight`, and `g_back`). kiln-reference's `clouds::march` is this
// integral in f64, converged.
//
// Bindings by position (docs/shader-bindings.md): 0 the scene's depth, 1 `clouds_half`.

#import common::view::view
#import common::clouds::{cloud_extinction, cloud_slab, cloud_support}
#import common::phase::henyey_greenstein

struct CloudParams {
    steps: u32,
    light_steps: u32,
    // The view ray marches no further, metres.
    far_m: f32,
    // Nor does the ray towards the sun: clouds further along it cast no shadow.
    light_far_m: f32,
    // How much of the shape the detail noise erodes, 0 to 1.
    erosion: f32,
    g_forward: f32,
    g_back: f32,
    forward_weight: f32,
    octaves: u32,
    octave_scattering: f32,
    octave_extinction: f32,
    octave_anisotropy: f32,
}

@group(1) @binding(0) var<uniform> params: CloudParams;

@group(0) @binding(0) var depth: texture_depth_2d;
@group(0) @binding(1) var clouds_out: texture_storage_2d<rgba16float, write>;

// Past this transmittance the march stops: what lies behind adds at most this fraction.
const OPAQUE: f32 = 1e-5;

fn phase(cos_theta: f32, scale: f32) -> f32 {
    return params.forward_weight * henyey_greenstein(cos_theta, scale * params.g_forward)
        + (1.0 - params.forward_weight) * henyey_greenstein(cos_theta, scale * params.g_back);
}

// Optical depth from `p`, where the extinction is `sigma_here`, towards the sun, to where
// that ray leaves the clouds' altitudes or `light_far_m`.
// The trapezoid rule over light_steps + 1 stretches, each longer than the one before by the
// same factor, the last SPREAD times the first, with the samples at the joints between
// them: the first stretch ends close to the point, where the light's transmittance changes
// fastest, and the ray's two ends are known without a read (the point's own extinction,
// and 0 where the ray leaves the altitudes that can hold cloud). With the spread fixed,
// every stretch shrinks as light_steps grows, so the sum converges to the integral.
const SPREAD: f32 = 5.0;
// `stretches` is (r, the first stretch over the whole ray), the same for every ray
// (`light_stretches`).
fn optical_depth_to_sun(p: vec3<f32>, to_sun: vec3<f32>, sigma_here: f32, stretches: vec2<f32>) -> f32 {
    let bounds = cloud_support();
    var exit = 3.0e38;
    if to_sun.y > 1e-12 {
        exit = (bounds.y - p.y) / to_sun.y;
    } else if to_sun.y < -1e-12 {
        exit = (bounds.x - p.y) / to_sun.y;
    }
    let length = max(min(exit, params.light_far_m), 0.0);
    let n = params.light_steps;
    if n == 0u {
        return 0.0;
    }
    var h = length * stretches.y;
    var s = 0.0;
    var previous = sigma_here;
    var tau = 0.0;
    for (var j = 0u; j < n; j = j + 1u) {
        s = s + h;
        let sigma = cloud_extinction(p + to_sun * s, params.erosion);
        tau = tau + 0.5 * (previous + sigma) * h;
        previous = sigma;
        h = h * stretches.x;
    }
    // The last stretch ends at the layer's exit, where the extinction is 0, or at
    // light_far_m inside it, where it is taken as the last sample's.
    var last = 0.0;
    if exit > params.light_far_m {
        last = previous;
    }
    return tau + 0.5 * (previous + last) * max(length - s, 0.0);
}

// Σ a^i exp(-b^i tau) P(θ, c^i) over the octaves.
fn octave_sum(tau: f32, cos_theta: f32) -> f32 {
    var a = 1.0;
    var b = 1.0;
    var c = 1.0;
    var sum = 0.0;
    for (var i = 0u; i < params.octaves; i = i + 1u) {
        sum = sum + a * exp(-b * tau) * phase(cos_theta, c);
        a = a * params.octave_scattering;
        b = b * params.octave_extinction;
        c = c * params.octave_anisotropy;
    }
    return sum;
}

// Stretch i of the light march is h r^i with r = SPREAD^(1/n), so that the n + 1 of them
// add up to the ray when h is its length times (r - 1) / (r^(n+1) - 1) = (r - 1) / (SPREAD
// r - 1). Returns (r, that fraction).
fn light_stretches(n: u32) -> vec2<f32> {
    let r = pow(SPREAD, 1.0 / f32(max(n, 1u)));
    return vec2<f32>(r, (r - 1.0) / (SPREAD * r - 1.0));
}

// ∫₀ʰ u σ e^(−σu) du: the first moment of the light that a stretch of length `h` and
// constant extinction `sigma` scatters, from its start. (1 − e^(−x)(1 + x)) / σ at x = σh
// loses every digit in f32 for small x, where its series h (x/2 − x²/3 + x³/8) holds.
// `transmitted` is e^(−x), which the march has already.
fn scattering_moment(sigma: f32, h: f32, transmitted: f32) -> f32 {
    let x = sigma * h;
    if x < 1e-2 {
        return h * x * (0.5 - x * (1.0 / 3.0 - 0.125 * x));
    }
    return (1.0 - transmitted * (1.0 + x)) / sigma;
}

// Distance from the camera to the surface under `pixel` (along its ray), or a huge one
// where the depth is the cleared far plane.
fn surface_distance(pixel: vec2<u32>, uv: vec2<f32>) -> f32 {
    let d = textureLoad(depth, pixel, 0);
    if d <= 0.0 {
        return 3.0e38;
    }
    let p = view.view_from_clip * vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, d, 1.0);
    return length(p.xyz / p.w);
}

@compute @workgroup_size(8, 8, 1)
fn main(@builtin(global_invocation_id) id: vec3<u32>) {
    let size = textureDimensions(clouds_out);
    if any(id.xy >= size) {
        return;
    }
    let full = textureDimensions(depth);
    // The graph's `Scaled` sizes round up, so the output over this texture, rounded up,
    // is the scale (2 for 1281 pixels over 641 texels); composite computes the same.
    let scale = max((full + size - 1u) / size, vec2<u32>(1u));
    let pixel = min(id.xy * scale, full - 1u);
    let uv = (vec2<f32>(pixel) + 0.5) / vec2<f32>(full);
    let camera = view.camera_position.xyz;
    let ndc = vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 1.0, 1.0);
    let near = view.world_from_clip * ndc;
    let dir = normalize(near.xyz / near.w - camera);
    let slab = cloud_slab(camera, dir, cloud_support());
    let start = slab.x;
    let end = min(min(slab.y, params.far_m), surface_distance(pixel, uv));
    var transmittance = 1.0;
    var light = vec3<f32>(0.0);
    if view.cloud_noise.w > 0.5 && view.clouds.z > 0.0 && end > start && params.steps > 0u {
        let dt = (end - start) / f32(params.steps);
        let to_sun = view.sun_direction.xyz;
        let has_sun = view.sun_direction.w > 0.5;
        let cos_theta = dot(dir, to_sun);
        let stretches = light_stretches(params.light_steps);
        var gathered = 0.0;
        for (var k = 0u; k < params.steps; k = k + 1u) {
            let t = start + (f32(k) + 0.5) * dt;
            let sigma_near = cloud_extinction(camera + dir * (t - 0.25 * dt), params.erosion);
            let sigma_far = cloud_extinction(camera + dir * (t + 0.25 * dt), params.erosion);
            if sigma_near + sigma_far <= 0.0 {
                continue;
            }
            let half_dt = 0.5 * dt;
            let near_step = exp(-sigma_near * half_dt);
            let far_step = exp(-sigma_far * half_dt);
            if has_sun {
                let opacity = (1.0 - near_step) + near_step * (1.0 - far_step);
                // The light is taken where the step scatters on average: the centroid of
                // T(t) sigma(t) over it, for the two halves' constant extinctions.
                let moment = scattering_moment(sigma_near, half_dt, near_step)
                    + near_step * (half_dt * (1.0 - far_step) + scattering_moment(sigma_far, half_dt, far_step));
                // An opacity that rounds to 0 scatters nothing: any point will do.
                let at = select(half_dt, clamp(moment / opacity, 0.0, dt), opacity > 0.0);
                let p = camera + dir * (t - half_dt + at);
                let here = select(sigma_far, sigma_near, at < half_dt);
                let source = octave_sum(optical_depth_to_sun(p, to_sun, here, stretches), cos_theta);
                gathered = gathered + transmittance * source * opacity;
            }
            transmittance = transmittance * near_step * far_step;
            if transmittance < OPAQUE {
                break;
            }
        }
        light = view.sun_illuminance.rgb * gathered * view.exposure;
    }
    textureStore(clouds_out, id.xy, vec4<f32>(light, transmittance));
}
