//! Stratified, cosine-weighted directions over a hemisphere, deterministic from a seed.
//!
//! The n points of the Hammersley set (see [`crate::quadrature::hammersley`]), shifted
//! together modulo 1 by a seeded offset (a Cranley-Patterson rotation, which keeps their
//! stratification), are mapped by Malley's method: a point of the unit disk with uniform
//! density, lifted onto the hemisphere, has density cos θ / π. The first Hammersley
//! coordinate becomes sin²θ, so each of the n strata of the cosine-weighted measure holds
//! exactly one direction.

use crate::quadrature::hammersley;
use glam::DVec3;
use std::f64::consts::TAU;

/// Direction `i` of `n` about +Z, for `rotation` in [0, 1)².
pub fn cosine_direction(i: u32, n: u32, rotation: [f64; 2]) -> DVec3 {
    let [u, v] = hammersley(i, n);
    let (u, v) = ((u + rotation[0]).fract(), (v + rotation[1]).fract());
    let r = u.sqrt();
    let phi = TAU * v;
    DVec3::new(r * phi.cos(), r * phi.sin(), (1.0 - u).max(0.0).sqrt())
}

/// Two numbers in [0, 1) from `seed` (SplitMix64, Steele et al. 2014): a fixed rotation per
/// pixel, so neighboring pixels do not share one sampling error.
pub fn rotation(seed: u64) -> [f64; 2] {
    let mut state = seed;
    let mut next = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    };
    [next(), next()]
}

/// A right-handed orthonormal basis (t, b, n) around the unit vector `n` (Duff et al.
/// 2017, "Building an Orthonormal Basis, Revisited").
pub fn basis(n: DVec3) -> (DVec3, DVec3) {
    let sign = 1f64.copysign(n.z);
    let a = -1.0 / (sign + n.z);
    let b = n.x * n.y * a;
    (
        DVec3::new(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x),
        DVec3::new(b, sign + n.y * n.y * a, -n.y),
    )
}

/// `local` (about +Z) expressed about the unit vector `n`.
pub fn about(n: DVec3, local: DVec3) -> DVec3 {
    let (t, b) = basis(n);
    t * local.x + b * local.y + n * local.z
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_directions_have_the_cosine_distribution_moments() {
        // E[cos θ] = 2/3 and E[cos² θ] = 1/2 under cos θ / π; E[x] = E[y] = 0.
        let n = 4096;
        let dirs: Vec<DVec3> = (0..n)
            .map(|i| cosine_direction(i, n, rotation(7)))
            .collect();
        let mean =
            |f: &dyn Fn(DVec3) -> f64| dirs.iter().map(|d| f(*d)).sum::<f64>() / f64::from(n);
        assert!((mean(&|d| d.z) - 2.0 / 3.0).abs() < 1e-4);
        assert!((mean(&|d| d.z * d.z) - 0.5).abs() < 1e-4);
        assert!(mean(&|d| d.x).abs() < 1e-3 && mean(&|d| d.y).abs() < 1e-3);
        assert!(
            dirs.iter()
                .all(|d| (d.length() - 1.0).abs() < 1e-12 && d.z >= 0.0)
        );
        // Known-bad: uniform directions over the hemisphere (z = u), E[cos θ] = 1/2.
        let uniform = (0..n).map(|i| hammersley(i, n)[0]).sum::<f64>() / f64::from(n);
        assert!((uniform - 2.0 / 3.0).abs() > 1e-4);
    }

    #[test]
    fn the_basis_is_orthonormal_about_any_normal() {
        for n in [
            DVec3::Z,
            DVec3::NEG_Z,
            DVec3::X,
            DVec3::new(0.3, -0.5, 0.1).normalize(),
        ] {
            let (t, b) = basis(n);
            assert!(t.dot(b).abs() < 1e-12 && t.dot(n).abs() < 1e-12 && b.dot(n).abs() < 1e-12);
            assert!((t.cross(b) - n).length() < 1e-12);
        }
    }
}
