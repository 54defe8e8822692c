//! The color helpers of `shaders/common/color.wgsl` that feed the tone curves.

/// The largest finite half float. HDR targets are Rgba16Float, so no real pixel is
/// brighter.
pub const HALF_MAX: f64 = 65504.0;

/// `rgb` with every component finite and non-negative, as the shader's `sanitize_hdr`
/// makes it: NaN and anything with the sign bit set (-inf and -0 included) become 0; +inf
/// and anything above [`HALF_MAX`] become `HALF_MAX`.
pub fn sanitize_hdr(rgb: [f64; 3]) -> [f64; 3] {
    rgb.map(sanitize_channel)
}

fn sanitize_channel(x: f64) -> f64 {
    // The shader reads the bits (WGSL may assume floats are finite and fold `x != x`); in
    // f64 the same tests are exact.
    if x.is_nan() || x.is_sign_negative() {
        return 0.0;
    }
    x.min(HALF_MAX)
}

/// The factor an exposure of `ev` stops applies: +1 EV doubles the light.
pub fn exposure_scale(ev: f64) -> f64 {
    ev.exp2()
}
