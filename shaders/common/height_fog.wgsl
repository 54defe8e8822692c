// Exponential height fog: extinction(h) = density * exp(-falloff * (h - base)) per metre.
//
// Along p(t) = p0 + t * d the extinction is density * exp(a + s * t), with
// a = -falloff * (h0 - base) and s = -falloff * d.y, so the optical depth over [0, D] is
// density * e^a * (e^(sD) - 1) / s. In f32 that form cancels when s * D is small (uniform
// fog, horizontal rays: `optical_depth_naive`) and overflows when s * D is large. Here the
// larger end's density is factored out: density * e^max(a, a + sD) * D * (1 - e^-y) / y with
// y = |s| D >= 0, and (1 - e^-y) / y from its series where the subtraction would cancel.

// (1 - e^-y) / y for y >= 0. Below 0.1 the series to y^5 is exact to 2e-10; above it
// 1 - e^-y loses at most 6e-7 to rounding.
fn one_minus_exp_neg_over(y: f32) -> f32 {
    if y < 0.1 {
        return 1.0 + y * (-1.0 / 2.0 + y * (1.0 / 6.0 + y * (-1.0 / 24.0 + y * (1.0 / 120.0 - y / 720.0))));
    }
    return (1.0 - exp(-y)) / y;
}

fn extinction(density: f32, falloff: f32, base: f32, h: f32) -> f32 {
    return density * exp(-falloff * (h - base));
}

// Optical depth from height `h0` over `distance` metres along a unit direction whose
// vertical part is `dir_y`.
fn optical_depth(density: f32, falloff: f32, base: f32, h0: f32, dir_y: f32, distance: f32) -> f32 {
    if density == 0.0 || distance <= 0.0 {
        return 0.0;
    }
    let a = -falloff * (h0 - base);
    let s = -falloff * dir_y;
    let y = abs(s * distance);
    let larger_end = max(a, a + s * distance);
    return density * exp(larger_end) * distance * one_minus_exp_neg_over(y);
}

// The textbook form, density * e^a * (1 - e^(sD)) / -s, with the uniform case split off
// only where s is exactly 0. Kept to measure what the stable form buys
// (crates/kiln-render/tests/height_fog.rs); nothing renders with it.
fn optical_depth_naive(density: f32, falloff: f32, base: f32, h0: f32, dir_y: f32, distance: f32) -> f32 {
    let a = -falloff * (h0 - base);
    let s = -falloff * dir_y;
    if s == 0.0 {
        return density * exp(a) * distance;
    }
    return density * exp(a) * (exp(s * distance) - 1.0) / s;
}

// Optical depth from height `h0` to infinity along a unit direction whose vertical part is
// `dir_y`: finite only when the ray climbs out of fog that thins upwards; 3e38 otherwise.
fn optical_depth_to_infinity(density: f32, falloff: f32, base: f32, h0: f32, dir_y: f32) -> f32 {
    if density == 0.0 {
        return 0.0;
    }
    let rate = falloff * dir_y;
    if rate <= 0.0 {
        return 3.0e38;
    }
    return min(extinction(density, falloff, base, h0) / rate, 3.0e38);
}
