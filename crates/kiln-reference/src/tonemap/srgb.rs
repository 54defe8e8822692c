//! The sRGB transfer function (IEC 61966-2-1:1999), which the tonemap pass's sRGB target
//! applies in hardware when it stores display-linear color.

/// Encoded sRGB for display-linear `linear`. The target is unorm, so values outside [0, 1]
/// are clamped first, as the store does.
pub fn srgb_encode(linear: f64) -> f64 {
    let x = linear.clamp(0.0, 1.0);
    // The linear toe keeps the slope finite at 0; 0.0031308 is where the two pieces meet
    // (to within 3e-8, the standard's rounding of the constants).
    if x <= 0.0031308 {
        12.92 * x
    } else {
        1.055 * x.powf(1.0 / 2.4) - 0.055
    }
}
