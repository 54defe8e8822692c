//! Irradiance by nine spherical-harmonic coefficients (Ramamoorthi and Hanrahan 2001, "An
//! Efficient Representation for Irradiance Environment Maps"): project the radiance onto
//! the real SH basis up to l = 2, scale each band by the clamped cosine's coefficient
//! A_l, and evaluate. The cosine lobe is nearly band-limited, so the result is within a
//! few percent of the exact irradiance for most lighting.
//!
//! The basis is the standard real one in world coordinates (x, y, z), in the order of
//! Ramamoorthi and Hanrahan and of `irradiance` in `shaders/scene/forward.wgsl`:
//! Y₀₀; Y₁₋₁ ∝ y, Y₁₀ ∝ z, Y₁₁ ∝ x; Y₂₋₂ ∝ xy, Y₂₋₁ ∝ yz, Y₂₀ ∝ 3z² - 1, Y₂₁ ∝ xz,
//! Y₂₂ ∝ x² - y².

use super::Equirect;
use super::patch::{ColumnIntegrals, Moments, RowIntegrals};
use glam::DVec3;
use std::f64::consts::PI;

/// 1 / (2√π); the standard tables round it to 0.282095.
const Y00: f64 = 0.28209479177387814;
/// √(3 / 4π) ≈ 0.488603.
const Y1: f64 = 0.4886025119029199;
/// √(15 / 4π) ≈ 1.092548.
const Y2: f64 = 1.0925484305920792;
/// √(5 / 16π) ≈ 0.315392.
const Y20: f64 = 0.31539156525252005;
/// √(15 / 16π) ≈ 0.546274.
const Y22: f64 = 0.5462742152960396;

/// A_l per coefficient: the clamped cosine max(0, cos θ)'s zonal coefficients times
/// √(4π / (2l + 1)), A₀ = π, A₁ = 2π/3, A₂ = π/4 (Ramamoorthi and
/// Hanrahan 2001).
pub const SH9_BAND_FACTORS: [f64; 9] = [
    PI,
    2.0 * PI / 3.0,
    2.0 * PI / 3.0,
    2.0 * PI / 3.0,
    PI / 4.0,
    PI / 4.0,
    PI / 4.0,
    PI / 4.0,
    PI / 4.0,
];

/// The nine basis functions at unit direction `d`.
pub fn sh9_basis(d: DVec3) -> [f64; 9] {
    [
        Y00,
        Y1 * d.y,
        Y1 * d.z,
        Y1 * d.x,
        Y2 * d.x * d.y,
        Y2 * d.y * d.z,
        Y20 * (3.0 * d.z * d.z - 1.0),
        Y2 * d.x * d.z,
        Y22 * (d.x * d.x - d.y * d.y),
    ]
}

/// The basis functions' integrals over a patch, from its moments: the same polynomials.
fn basis_integrals(m: &Moments) -> [f64; 9] {
    [
        Y00 * m.one,
        Y1 * m.y,
        Y1 * m.z,
        Y1 * m.x,
        Y2 * m.xy,
        Y2 * m.yz,
        Y20 * (3.0 * m.zz - m.one),
        Y2 * m.xz,
        Y22 * (m.xx - m.yy),
    ]
}

/// The radiance's SH coefficients L_lm = ∫ L(ω) Y_lm(ω) dω, per RGB channel, with each
/// texel read as constant radiance over its patch and the basis integrated over the patch
/// exactly (so, for instance, a constant map has no l > 0 content at any resolution).
pub fn sh9_project(map: &Equirect) -> [[f64; 3]; 9] {
    map.check();
    let columns: Vec<ColumnIntegrals> = (0..map.width)
        .map(|x| ColumnIntegrals::new(map.column_bounds(x)))
        .collect();
    let mut coeffs = [[0.0; 3]; 9];
    for y in 0..map.height {
        let row = RowIntegrals::new(map.row_bounds(y));
        let mut row_sum = [[0.0; 3]; 9];
        for (x, col) in columns.iter().enumerate() {
            let weights = basis_integrals(&Moments::new(&row, col));
            let radiance = map.texel(x, y);
            for (sum, w) in row_sum.iter_mut().zip(weights) {
                for (s, l) in sum.iter_mut().zip(radiance) {
                    *s += f64::from(l) * w;
                }
            }
        }
        for (c, s) in coeffs.iter_mut().zip(row_sum) {
            for (c, s) in c.iter_mut().zip(s) {
                *c += s;
            }
        }
    }
    coeffs
}

/// The irradiance at unit normal `n` (normalized here) from radiance coefficients
/// `coeffs`: E(n) = Σ A_l L_lm Y_lm(n). Not clamped: where the truncated series rings
/// below zero it is negative here (the forward pass clamps it at 0).
pub fn sh9_irradiance(coeffs: &[[f64; 3]; 9], n: DVec3) -> [f64; 3] {
    let basis = sh9_basis(n.normalize());
    let mut e = [0.0; 3];
    for ((c, y), a) in coeffs.iter().zip(basis).zip(SH9_BAND_FACTORS) {
        for (e, c) in e.iter_mut().zip(c) {
            *e += a * c * y;
        }
    }
    e
}
