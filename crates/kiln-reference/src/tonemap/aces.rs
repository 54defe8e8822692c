//! ACES filmic: Stephen Hill's fit of the ACES reference rendering transform and sRGB output
//! transform (BakingLab, `ACES.hlsl`, MJP and Stephen Hill 2016), as `aces_fitted` in
//! `shaders/common/tonemapping.wgsl`.

use glam::{DMat3, DVec3};

/// sRGB to AP1, with the RRT's saturation folded in. Row by row, as in `ACES.hlsl`, where
/// `mul(M, v)` makes each row one output channel; the shader gets the same product as
/// `v * M` from a matrix whose columns are these rows.
const INPUT_ROWS: [[f64; 3]; 3] = [
    [0.59719, 0.35458, 0.04823],
    [0.07600, 0.90834, 0.01566],
    [0.02840, 0.13383, 0.83777],
];

/// AP1 back to sRGB (ODT and RRT_SAT inverse), row by row.
const OUTPUT_ROWS: [[f64; 3]; 3] = [
    [1.60475, -0.53108, -0.07367],
    [-0.10208, 1.10813, -0.00605],
    [-0.00327, -0.07276, 1.07602],
];

/// Hill's rational fit of the RRT followed by the ODT, per channel.
fn rrt_and_odt_fit(v: f64) -> f64 {
    let a = v * (v + 0.0245786) - 0.000090537;
    let b = v * (0.983729 * v + 0.4329510) + 0.238081;
    a / b
}

/// The matrix whose rows are `rows` (glam stores columns).
fn from_rows(rows: &[[f64; 3]; 3]) -> DMat3 {
    DMat3::from_cols_array_2d(rows).transpose()
}

/// Hill's ACES fit, saturated to [0, 1] as the shader does.
pub fn aces_fitted(rgb: [f64; 3]) -> [f64; 3] {
    let ap1 = from_rows(&INPUT_ROWS) * DVec3::from_array(rgb);
    let curved = ap1.map(rrt_and_odt_fit);
    (from_rows(&OUTPUT_ROWS) * curved)
        .clamp(DVec3::ZERO, DVec3::ONE)
        .to_array()
}
