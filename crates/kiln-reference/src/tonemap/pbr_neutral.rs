//! Khronos PBR Neutral (KhronosGroup/ToneMapping, `PBR_Neutral`, Emmett Lalish 2024), as
//! `pbr_neutral` in `shaders/common/tonemapping.wgsl`. Colors whose peak stays below 0.76
//! after the offset pass through unchanged, so base colors of PBR materials survive;
//! brighter ones compress toward white, with a little desaturation.

use glam::DVec3;

/// Where compression starts: 0.8 minus the offset.
const START_COMPRESSION: f64 = 0.8 - 0.04;
const DESATURATION: f64 = 0.15;

pub fn pbr_neutral(rgb: [f64; 3]) -> [f64; 3] {
    let color_in = DVec3::from_array(rgb);
    let x = color_in.min_element();
    // A constant 0.04 above 0.08; below, a parabola that meets it there and brings black
    // to black.
    let offset = if x < 0.08 { x - 6.25 * x * x } else { 0.04 };
    let color = color_in - offset;
    let peak = color.max_element();
    if peak < START_COMPRESSION {
        return color.to_array();
    }
    let d = 1.0 - START_COMPRESSION;
    let new_peak = 1.0 - d * d / (peak + d - START_COMPRESSION);
    let g = 1.0 - 1.0 / (DESATURATION * (peak - new_peak) + 1.0);
    (color * (new_peak / peak))
        .lerp(DVec3::splat(new_peak), g)
        .to_array()
}
