//! The height fog medium and its optical depth.
//!
//! Along p(t) = p0 + t·d the density is ρ0·exp(a + s·t), with a = −k·(h0 − base) and
//! s = −k·d_y, so the optical depth over [0, D] is ρ0·e^a·(e^{sD} − 1)/s. Written that way it
//! cancels when s·D is small (uniform fog, horizontal rays) and overflows when s·D is large;
//! [`HeightFog::optical_depth`] factors out the larger end's density instead:
//! ρ0·e^{max(a, a+sD)}·D·(1 − e^{−y})/y with y = |s|·D ≥ 0, and 1 − e^{−y} by `exp_m1`.

use glam::DVec3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HeightFog {
    /// Extinction at `base_height`, per metre.
    pub density: f64,
    /// Per metre; 0 is uniform fog.
    pub height_falloff: f64,
    pub base_height: f64,
    /// Single-scattering albedo: scattering is extinction times this.
    pub albedo: DVec3,
}

impl HeightFog {
    pub fn of_scene(fog: &kiln_scene::volumes::Fog) -> HeightFog {
        HeightFog {
            density: f64::from(fog.density),
            height_falloff: f64::from(fog.height_falloff),
            base_height: f64::from(fog.base_height),
            albedo: fog.albedo.as_dvec3(),
        }
    }

    /// Extinction at height `h`, per metre.
    pub fn extinction(&self, h: f64) -> f64 {
        self.density * (-self.height_falloff * (h - self.base_height)).exp()
    }

    /// The optical depth from height `h0` over `distance` metres along a unit direction
    /// whose vertical part is `dir_y`.
    pub fn optical_depth(&self, h0: f64, dir_y: f64, distance: f64) -> f64 {
        if self.density == 0.0 || distance <= 0.0 {
            return 0.0;
        }
        let a = -self.height_falloff * (h0 - self.base_height);
        let s = -self.height_falloff * dir_y;
        let y = (s * distance).abs();
        let larger_end = a.max(a + s * distance);
        self.density * larger_end.exp() * distance * one_minus_exp_neg_over(y)
    }

    /// The optical depth from height `h0` to infinity along a unit direction whose vertical
    /// part is `dir_y`: finite only when the ray climbs out of fog that thins upwards.
    pub fn optical_depth_to_infinity(&self, h0: f64, dir_y: f64) -> f64 {
        if self.density == 0.0 {
            return 0.0;
        }
        let rate = self.height_falloff * dir_y;
        if rate <= 0.0 {
            return f64::INFINITY;
        }
        self.extinction(h0) / rate
    }
}

/// (1 − e^{−y}) / y for y ≥ 0, 1 at y = 0, without cancellation.
pub fn one_minus_exp_neg_over(y: f64) -> f64 {
    if y == 0.0 { 1.0 } else { -(-y).exp_m1() / y }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::quadrature::gauss_legendre_on;

    fn fog(k: f64) -> HeightFog {
        HeightFog {
            density: 0.03,
            height_falloff: k,
            base_height: 1.0,
            albedo: DVec3::ONE,
        }
    }

    /// The closed form against Gauss–Legendre quadrature of the density itself, the
    /// integral it stands for, split into pieces short against the density's scale.
    #[test]
    fn closed_form_is_the_integral_of_the_density() {
        for k in [0.0, 1e-7, 1e-3, 0.05, 1.0, 10.0] {
            for dir_y in [-1.0, -0.3, -1e-6, 0.0, 1e-6, 0.2, 1.0] {
                for distance in [0.01, 3.0, 250.0] {
                    let f = fog(k);
                    let h0 = 2.0;
                    let pieces = 400;
                    let step = distance / f64::from(pieces);
                    let numeric: f64 = (0..pieces)
                        .flat_map(|i| {
                            let a = f64::from(i) * step;
                            gauss_legendre_on(8, a, a + step)
                        })
                        .map(|(t, w)| w * f.extinction(h0 + t * dir_y))
                        .sum();
                    let closed = f.optical_depth(h0, dir_y, distance);
                    if numeric.is_infinite() {
                        // Past f64's range (e^2500 deep below the fog's base).
                        assert_eq!(closed, numeric);
                        continue;
                    }
                    let err = (closed - numeric).abs() / numeric.abs().max(1e-300);
                    assert!(
                        err < 1e-9,
                        "k {k} dy {dir_y} D {distance}: {closed} vs {numeric}"
                    );
                }
            }
        }
    }

    #[test]
    fn to_infinity_is_the_limit_of_long_segments() {
        let f = fog(0.2);
        let far = f.optical_depth(3.0, 0.5, 1e4);
        assert!((f.optical_depth_to_infinity(3.0, 0.5) - far).abs() < 1e-12 * far);
        assert_eq!(f.optical_depth_to_infinity(3.0, -0.1), f64::INFINITY);
    }
}
