// Color helpers for post-processing passes.

// The largest finite half float: HDR targets are Rgba16Float, so no real pixel is brighter.
const HALF_MAX: f32 = 65504.0;

// An HDR color with every component finite and non-negative: NaN and negative values
// (-inf included) become 0, +inf and anything above HALF_MAX become HALF_MAX. The tests
// look at the bits, because WGSL lets implementations assume floats are finite, which may
// fold a comparison such as `x != x` away.
fn sanitize_hdr(c: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(sanitize_channel(c.r), sanitize_channel(c.g), sanitize_channel(c.b));
}

fn sanitize_channel(x: f32) -> f32 {
    let bits = bitcast<u32>(x);
    let exponent_all_ones = (bits & 0x7f800000u) == 0x7f800000u;
    let is_nan = exponent_all_ones && (bits & 0x007fffffu) != 0u;
    let is_negative = (bits & 0x80000000u) != 0u;
    if is_nan || is_negative {
        return 0.0;
    }
    if exponent_all_ones {
        return HALF_MAX;
    }
    return min(x, HALF_MAX);
}

// Relative luminance of a linear Rec. 709 / sRGB color.
fn luminance(c: vec3<f32>) -> f32 {
    return dot(c, vec3<f32>(0.2126, 0.7152, 0.0722));
}

// The factor an exposure in EV applies: +1 EV doubles the light.
fn exposure_scale(ev: f32) -> f32 {
    return exp2(ev);
}
