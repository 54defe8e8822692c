//! The directional albedo of the specular lobe with F = 1,
//! E(μ) = ∫ D(h) V(v, l) (n·l) dω_l over the hemisphere, for a viewer at NoV = μ: the
//! fraction of light a white microfacet surface reflects after one bounce. It is the
//! "white furnace" integral: at most 1, and below 1 by the energy that single-scattering
//! microfacet models lose (Kulla and Conty 2017, "Revisiting Physically Based Shading at
//! Imageworks").

use super::{MIN_NOV, v_smith_ggx_correlated};
use crate::quadrature::hammersley;
use glam::DVec3;
use std::f64::consts::PI;

/// E(μ) for perceptual roughness `perceptual_roughness` (alpha is its square, with no
/// minimum: pass the clamped value to match a shader) at NoV = `nov` (clamped to
/// [1e-4, 1] as the shader clamps it), by importance sampling the GGX distribution of
/// normals, D(h)(n·h), with the `samples`-point Hammersley set.
///
/// Sampling follows Walter et al. 2007 (eq. 35-36): θ_h = atan(α √(ξ₁ / (1 - ξ₁))),
/// φ_h = 2π ξ₂, which has density D(h)(n·h) in h and D(h)(n·h) / (4 v·h) in the reflected
/// l. The estimator of D·V·NoL is then V·NoL·4(v·h)/(n·h): D cancels, so the sharp peak
/// of a smooth surface costs no precision.
pub fn directional_albedo(perceptual_roughness: f64, nov: f64, samples: u32) -> f64 {
    assert!(samples > 0, "directional_albedo needs at least one sample");
    let alpha = perceptual_roughness * perceptual_roughness;
    assert!(
        alpha > 0.0,
        "roughness must be positive, not {perceptual_roughness}"
    );
    let a2 = alpha * alpha;
    let nov = nov.clamp(MIN_NOV, 1.0);
    // The surface's frame: n = +Z, the viewer in the XZ plane.
    let v = DVec3::new((1.0 - nov * nov).sqrt(), 0.0, nov);
    let mut sum = 0.0;
    for i in 0..samples {
        let [xi1, xi2] = hammersley(i, samples);
        // cos²θ_h = (1 - ξ₁) / (1 + (α² - 1) ξ₁); sin²θ_h computed directly rather than
        // as 1 - cos²θ_h, which would round to 0 for the narrow lobes of small alpha.
        let t = 1.0 - xi1 * (1.0 - a2);
        let cos_h = ((1.0 - xi1) / t).sqrt();
        let sin_h = (xi1 * a2 / t).sqrt();
        let phi = 2.0 * PI * xi2;
        let h = DVec3::new(sin_h * phi.cos(), sin_h * phi.sin(), cos_h);
        let voh = v.dot(h);
        let l = 2.0 * voh * h - v;
        let nol = l.z;
        // Reflections below the horizon carry no light; so does a half vector facing away
        // from the viewer, whose l always lies below it.
        if nol <= 0.0 || voh <= 0.0 {
            continue;
        }
        let nol = nol.min(1.0);
        sum += v_smith_ggx_correlated(nov, nol, alpha) * nol * 4.0 * voh / cos_h;
    }
    sum / f64::from(samples)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::brdf::d_ggx;

    /// E(μ) straight from its definition, ∫ D·V·NoL dω_l, by a product Gauss-Legendre rule
    /// over (θ_l, φ_l): slower and only accurate for rough lobes, but it shares nothing with
    /// the importance sampling above, so the two check each other.
    fn directional_albedo_by_grid(alpha: f64, nov: f64, nodes: usize) -> f64 {
        use crate::quadrature::gauss_legendre_on;
        let nov = nov.clamp(MIN_NOV, 1.0);
        let v = DVec3::new((1.0 - nov * nov).sqrt(), 0.0, nov);
        let thetas = gauss_legendre_on(nodes, 0.0, PI / 2.0);
        // The integrand is even in φ (v lies in the XZ plane): integrate over [0, π], double.
        let phis = gauss_legendre_on(2 * nodes, 0.0, PI);
        let mut sum = 0.0;
        for &(theta, wt) in &thetas {
            let (sin_t, cos_t) = theta.sin_cos();
            for &(phi, wp) in &phis {
                let l = DVec3::new(sin_t * phi.cos(), sin_t * phi.sin(), cos_t);
                let h = (v + l).normalize();
                let d = d_ggx(h.z.clamp(0.0, 1.0), alpha);
                let vis = v_smith_ggx_correlated(nov, cos_t, alpha);
                sum += wt * wp * d * vis * cos_t * sin_t;
            }
        }
        2.0 * sum
    }

    #[test]
    fn importance_sampling_agrees_with_the_grid_for_rough_lobes() {
        for (r, nov) in [(1.0, 1.0), (1.0, 0.3), (0.7, 0.5), (0.5, 0.8), (0.5, 0.2)] {
            let sampled = directional_albedo(r, nov, 1 << 16);
            let grid = directional_albedo_by_grid(r * r, nov, 256);
            assert!(
                (sampled - grid).abs() < 1e-3,
                "roughness {r}, NoV {nov}: sampled {sampled}, grid {grid}"
            );
        }
    }
}
