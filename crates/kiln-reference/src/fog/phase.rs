//! The Henyey–Greenstein phase function, per steradian.

use std::f64::consts::PI;

/// p(θ) = (1 − g²) / (4π (1 + g² − 2g cos θ)^{3/2}), θ the angle between the light's
/// direction of travel and the scattered direction; g > 0 scatters forwards.
pub fn henyey_greenstein(cos_theta: f64, g: f64) -> f64 {
    let denom = 1.0 + g * g - 2.0 * g * cos_theta;
    (1.0 - g * g) / (4.0 * PI * denom * denom.sqrt())
}

/// ∫ p dΩ = 2π ∫_{-1}^{1} p(μ) dμ of a phase function of cos θ, by Gauss–Legendre on
/// pieces that shrink geometrically towards μ = ±1, where a lobe of width ~(1 − |g|)² lives.
pub fn energy(phase: impl Fn(f64) -> f64) -> f64 {
    let mut edges = vec![-1.0, 0.0, 1.0];
    let mut gap: f64 = 1.0;
    while gap > 1e-14 {
        gap *= 0.5;
        edges.push(1.0 - gap);
        edges.push(gap - 1.0);
    }
    edges.sort_by(f64::total_cmp);
    let sum: f64 = edges
        .windows(2)
        .flat_map(|e| crate::quadrature::gauss_legendre_on(16, e[0], e[1]))
        .map(|(mu, w)| w * phase(mu))
        .sum();
    2.0 * PI * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normalized_up_to_near_one() {
        for g in [-0.9, 0.0, 0.5, 0.9, 0.99, 0.999] {
            let e = energy(|mu| henyey_greenstein(mu, g));
            assert!((e - 1.0).abs() < 1e-9, "g {g}: {e}");
        }
    }
}
