//! AgX: Troy Sobotka's AgX base curve in Benjamin Wrensch's minimal implementation
//! ("Minimal AgX Implementation", 2023), as `agx` in `shaders/common/tonemapping.wgsl`.

use glam::{DMat3, DVec3};

/// Into the AgX working space. Column by column: Wrensch's GLSL builds it with the
/// column-major `mat3(...)` constructor and the shader keeps those columns, applying it as
/// `M * v`.
const INSET_COLUMNS: [[f64; 3]; 3] = [
    [0.842479062253094, 0.0423282422610123, 0.0423756549057051],
    [0.0784335999999992, 0.878468636469772, 0.0784336],
    [0.0792237451477643, 0.0791661274605434, 0.879142973793104],
];

/// Back out of the AgX working space, column by column.
const OUTSET_COLUMNS: [[f64; 3]; 3] = [
    [1.19687900512017, -0.0528968517574562, -0.0529716355144438],
    [-0.0980208811401368, 1.15190312990417, -0.0980434501171241],
    [-0.0990297440797205, -0.0989611768448433, 1.15107367264116],
];

/// The log2 exposure range the curve spans, about 16.5 stops.
const MIN_EV: f64 = -12.47393;
const MAX_EV: f64 = 4.026069;

/// Floor before the logarithm: log2(0) is -inf, and the clamp below needs a number.
const FLOOR: f64 = 1e-10;

/// Wrensch's 6th-order polynomial fit of AgX's default contrast curve, on [0, 1].
fn contrast(x: f64) -> f64 {
    let x2 = x * x;
    let x4 = x2 * x2;
    15.5 * x4 * x2 - 40.14 * x4 * x + 31.96 * x4 - 6.868 * x2 * x + 0.4298 * x2 + 0.1191 * x
        - 0.00232
}

/// AgX: inset, log2 encoding over [MIN_EV, MAX_EV], the contrast curve, outset, then the
/// 2.2 display EOTF to return to linear light.
pub fn agx(rgb: [f64; 3]) -> [f64; 3] {
    let inset = DMat3::from_cols_array_2d(&INSET_COLUMNS) * DVec3::from_array(rgb);
    let ev = inset
        .max(DVec3::splat(FLOOR))
        .map(f64::log2)
        .clamp(DVec3::splat(MIN_EV), DVec3::splat(MAX_EV));
    let encoded = ((ev - MIN_EV) / (MAX_EV - MIN_EV)).map(contrast);
    let outset = DMat3::from_cols_array_2d(&OUTSET_COLUMNS) * encoded;
    // The outset dips just below 0 near black (contrast(0) < 0), and a negative number has
    // no real 2.2 power; the shader saturates first for the same reason.
    outset
        .clamp(DVec3::ZERO, DVec3::ONE)
        .map(|c| c.powf(2.2))
        .to_array()
}
