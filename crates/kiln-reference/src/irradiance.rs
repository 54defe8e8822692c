//! Diffuse irradiance of an equirectangular radiance map,
//! E(n) = ∫ L(ω) max(0, n·ω) dω over the sphere: exactly, texel by texel ([`irradiance`]),
//! and by its nine-coefficient spherical-harmonic approximation ([`sh9_project`],
//! [`sh9_irradiance`]; Ramamoorthi and Hanrahan 2001), which GPU techniques use.
//!
//! Directions follow Kiln's environment map (`shaders/scene/environment.wgsl`); see
//! [`Equirect`]'s module for the convention.

mod equirect;
mod patch;
mod sh9;

pub use equirect::{Equirect, equirect_direction, equirect_uv};
pub use sh9::{SH9_BAND_FACTORS, sh9_basis, sh9_irradiance, sh9_project};

use glam::DVec3;
use patch::{ColumnIntegrals, Moments, RowIntegrals, clamped_cosine};
use std::f64::consts::{PI, TAU};

/// The irradiance E(n) at unit normal `n` (normalized here) of `map`, read as constant
/// radiance over each texel: the sum over every texel of its radiance times
/// ∫ max(0, n·ω) dω over its patch, that integral in closed form (see `patch`). Exact up to
/// rounding for the map as stored, whatever its resolution; a texel-center sum would be
/// off by O(1/height²).
pub fn irradiance(map: &Equirect, n: DVec3) -> [f64; 3] {
    map.check();
    let n = n.normalize();
    let columns: Vec<(ColumnIntegrals, [f64; 2], f64, f64)> = (0..map.width)
        .map(|x| {
            let bounds = map.column_bounds(x);
            let (sin_c, cos_c) = ((bounds[0] + bounds[1]) / 2.0).sin_cos();
            (ColumnIntegrals::new(bounds), bounds, sin_c, cos_c)
        })
        .collect();
    // Every point of a patch lies within (Δθ + Δφ)/2 of its center along the sphere (along
    // the center's parallel, sin θ·Δφ/2 ≤ Δφ/2, then along the meridian, Δθ/2), so n·ω is
    // within that of its center value. Patches farther than that from the terminator are
    // lit or unlit throughout; only the rest need the general integral.
    let reach = 0.5 * (PI / map.height as f64 + TAU / map.width as f64) + 1e-12;
    let mut e = [0.0; 3];
    for y in 0..map.height {
        let theta = map.row_bounds(y);
        let row = RowIntegrals::new(theta);
        let (sin_t, cos_t) = ((theta[0] + theta[1]) / 2.0).sin_cos();
        let mut row_sum = [0.0; 3];
        for (x, (col, phi, sin_p, cos_p)) in columns.iter().enumerate() {
            let center = DVec3::new(-sin_t * sin_p, cos_t, sin_t * cos_p);
            let c = n.dot(center);
            let weight = if c > reach {
                n.dot(Moments::new(&row, col).vector())
            } else if c < -reach {
                continue;
            } else {
                clamped_cosine(n, theta, *phi)
            };
            let radiance = map.texel(x, y);
            for (s, l) in row_sum.iter_mut().zip(radiance) {
                *s += f64::from(l) * weight;
            }
        }
        for (e, s) in e.iter_mut().zip(row_sum) {
            *e += s;
        }
    }
    e
}
