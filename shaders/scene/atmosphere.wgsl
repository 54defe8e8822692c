// The atmosphere of the analytic sky (kiln_scene::atmosphere::Atmosphere), and the mappings
// of its three lookup tables (Hillaire 2020, "A Scalable and Production Ready Sky and
// Atmosphere Rendering Technique"):
// - transmittance: to the top of the atmosphere from radius r along cos zenith mu, for rays
//   that miss the ground (Bruneton's mapping of r and the distance to the top);
// - multiple scattering: Hillaire's isotropic Psi_ms at radius r and cos sun zenith mu_s;
// - sky view: the radiance reaching the camera per unit sun illuminance, by view zenith
//   angle (non-linear, dense at the horizon) and azimuth from the sun (dense near it).
// Positions are planet-centred, in metres; +Y is up at the camera.

#define_import_path scene::atmosphere

struct Atmosphere {
    // x: bottom radius; y: top radius; z: Rayleigh scale height; w: Mie scale height.
    radii: vec4<f32>,
    // rgb: Rayleigh scattering; a: Mie scattering.
    scattering: vec4<f32>,
    // x: Mie extinction; y: Mie g; z: ozone centre altitude; w: ozone half width.
    mie_ozone: vec4<f32>,
    // rgb: ozone absorption; a: unused.
    ozone_absorption: vec4<f32>,
    // rgb: ground albedo; a: unused.
    ground_albedo: vec4<f32>,
};

const ATMOSPHERE_PI: f32 = 3.14159265359;
// The radiance tables (multiple scattering, sky view) hold radiance per unit illuminance
// times this, which keeps a twilight sky's 1e-6 per lux among the half floats' normal
// numbers while the brightest glow near the sun stays far below their 65504.
const ATMOSPHERE_RADIANCE_SCALE: f32 = 1024.0;

struct Medium {
    scattering: vec3<f32>,
    extinction: vec3<f32>,
    rayleigh: vec3<f32>,
    mie: f32,
};

fn medium_at(a: Atmosphere, altitude: f32) -> Medium {
    let h = max(altitude, 0.0);
    let rayleigh_density = exp(-h / a.radii.z);
    let mie_density = exp(-h / a.radii.w);
    let ozone_density = max(0.0, 1.0 - abs(h - a.mie_ozone.z) / a.mie_ozone.w);
    var m: Medium;
    m.rayleigh = a.scattering.rgb * rayleigh_density;
    m.mie = a.scattering.a * mie_density;
    m.scattering = m.rayleigh + vec3<f32>(m.mie);
    m.extinction = m.rayleigh + vec3<f32>(a.mie_ozone.x * mie_density)
        + a.ozone_absorption.rgb * ozone_density;
    return m;
}

// r² − R², computed as (r − R)(r + R), which keeps its precision a few metres above R.
fn squared_excess(r: f32, radius: f32) -> f32 {
    return (r - radius) * (r + radius);
}

// Distance from radius r along cos zenith mu to the sphere of `radius` above, where the
// ray starts inside it.
fn distance_to_top(r: f32, mu: f32, radius: f32) -> f32 {
    let discriminant = r * r * mu * mu - squared_excess(r, radius);
    return max(0.0, -r * mu + sqrt(max(discriminant, 0.0)));
}

// Whether the ray from radius r along cos zenith mu meets the ground.
fn hits_ground(r: f32, mu: f32, bottom: f32) -> bool {
    return mu < 0.0 && r * r * mu * mu - squared_excess(r, bottom) >= 0.0;
}

fn distance_to_ground(r: f32, mu: f32, bottom: f32) -> f32 {
    let discriminant = r * r * mu * mu - squared_excess(r, bottom);
    return max(0.0, -r * mu - sqrt(max(discriminant, 0.0)));
}

// A unit coordinate on [0, 1] to the texture coordinate of a table `size` texels wide whose
// first and last texel centres hold 0 and 1.
fn unit_to_texel_uv(x: f32, size: f32) -> f32 {
    return (x * (size - 1.0) + 0.5) / size;
}

// Texel `i` (0-based) of `size` to its unit coordinate.
fn texel_to_unit(i: f32, size: f32) -> f32 {
    return i / max(size - 1.0, 1.0);
}

// Transmittance table: unit coordinates (x_mu, x_r) of (r, mu).
fn transmittance_coords(a: Atmosphere, r: f32, mu: f32) -> vec2<f32> {
    let top = a.radii.y;
    let bottom = a.radii.x;
    let h = sqrt(squared_excess(top, bottom));
    let rho = sqrt(max(squared_excess(r, bottom), 0.0));
    let d = distance_to_top(r, mu, top);
    let d_min = top - r;
    let d_max = rho + h;
    return vec2<f32>((d - d_min) / max(d_max - d_min, 1e-3), rho / h);
}

// The inverse: (r, mu) of unit coordinates.
fn transmittance_r_mu(a: Atmosphere, coords: vec2<f32>) -> vec2<f32> {
    let top = a.radii.y;
    let bottom = a.radii.x;
    let h = sqrt(squared_excess(top, bottom));
    let rho = h * coords.y;
    let r = sqrt(rho * rho + bottom * bottom);
    let d_min = top - r;
    let d_max = rho + h;
    let d = d_min + coords.x * (d_max - d_min);
    var mu = 1.0;
    if d > 0.0 {
        mu = (h * h - rho * rho - d * d) / (2.0 * r * d);
    }
    return vec2<f32>(r, clamp(mu, -1.0, 1.0));
}

// Multiple-scattering table: unit coordinates of (mu_s, altitude), the altitude as the
// square root of its fraction of the atmosphere, so that rows crowd near the ground where
// the haze is.
fn multiple_scattering_coords(a: Atmosphere, altitude: f32, mu_s: f32) -> vec2<f32> {
    return vec2<f32>(
        clamp(mu_s * 0.5 + 0.5, 0.0, 1.0),
        sqrt(clamp(altitude / (a.radii.y - a.radii.x), 0.0, 1.0)),
    );
}

// The inverse: (mu_s, altitude) of unit coordinates.
fn multiple_scattering_mu_altitude(a: Atmosphere, coords: vec2<f32>) -> vec2<f32> {
    return vec2<f32>(coords.x * 2.0 - 1.0, coords.y * coords.y * (a.radii.y - a.radii.x));
}

// Sky-view table: the view zenith angle of the horizon at radius r (pi/2 on the ground,
// more above it).
fn horizon_zenith_angle(a: Atmosphere, r: f32) -> f32 {
    let horizon_distance = sqrt(max(squared_excess(r, a.radii.x), 0.0));
    let beta = acos(clamp(horizon_distance / r, -1.0, 1.0));
    return ATMOSPHERE_PI - beta;
}

// Unit coordinates of a view (zenith angle, azimuth from the sun in [0, pi]): the upper
// half of v holds the sky, the lower the ground, each squeezed quadratically towards the
// horizon; u = sqrt(azimuth / pi), dense towards the sun.
fn sky_view_coords(a: Atmosphere, r: f32, zenith: f32, azimuth: f32) -> vec2<f32> {
    let horizon = horizon_zenith_angle(a, r);
    let beta = ATMOSPHERE_PI - horizon;
    var v: f32;
    if zenith < horizon {
        v = 0.5 * (1.0 - sqrt(max(1.0 - zenith / horizon, 0.0)));
    } else {
        v = 0.5 + 0.5 * sqrt(clamp((zenith - horizon) / beta, 0.0, 1.0));
    }
    return vec2<f32>(sqrt(clamp(azimuth / ATMOSPHERE_PI, 0.0, 1.0)), v);
}

// The inverse: (zenith angle, azimuth) of unit coordinates.
fn sky_view_angles(a: Atmosphere, r: f32, coords: vec2<f32>) -> vec2<f32> {
    let horizon = horizon_zenith_angle(a, r);
    let beta = ATMOSPHERE_PI - horizon;
    var zenith: f32;
    if coords.y < 0.5 {
        let s = 1.0 - 2.0 * coords.y;
        zenith = horizon * (1.0 - s * s);
    } else {
        let s = 2.0 * coords.y - 1.0;
        zenith = horizon + beta * s * s;
    }
    return vec2<f32>(zenith, ATMOSPHERE_PI * coords.x * coords.x);
}

fn rayleigh_phase(cos_theta: f32) -> f32 {
    return 3.0 / (16.0 * ATMOSPHERE_PI) * (1.0 + cos_theta * cos_theta);
}

// Cornette–Shanks.
fn mie_phase(g: f32, cos_theta: f32) -> f32 {
    let g2 = g * g;
    let k = 3.0 / (8.0 * ATMOSPHERE_PI) * (1.0 - g2) / (2.0 + g2);
    return k * (1.0 + cos_theta * cos_theta) / pow(max(1.0 + g2 - 2.0 * g * cos_theta, 1e-6), 1.5);
}
