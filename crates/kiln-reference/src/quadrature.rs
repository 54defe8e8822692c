//! Deterministic integration rules. A reference must give the same number on every run, so
//! it integrates with fixed point sets rather than random samples.

use std::f64::consts::PI;

/// The base-2 radical inverse of `i` (van der Corput's sequence): the bits of `i` mirrored
/// about the binary point, in [0, 1).
pub fn radical_inverse_2(i: u32) -> f64 {
    f64::from(i.reverse_bits()) / 4_294_967_296.0
}

/// Point `i` of the `n`-point Hammersley set in the unit square (Hammersley 1960):
/// ((i + ½) / n, radical_inverse_2(i)). The first coordinate is centered in its stratum, so
/// no point lies on the square's edge, where sample mappings tend to be singular.
pub fn hammersley(i: u32, n: u32) -> [f64; 2] {
    [(f64::from(i) + 0.5) / f64::from(n), radical_inverse_2(i)]
}

/// The `n`-point Gauss-Legendre rule on [-1, 1] as (node, weight) pairs, exact for
/// polynomials of degree up to 2n - 1. The nodes are the roots of the Legendre polynomial
/// P_n, found by Newton's method from Tricomi's approximation cos(π(i + ¾) / (n + ½)); the
/// weights are 2 / ((1 - x²) P_n'(x)²) (Abramowitz and Stegun 25.4.29).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    assert!(n > 0, "a Gauss-Legendre rule needs at least one node");
    let mut rule = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, dp) = legendre(n, x);
            let step = p / dp;
            x -= step;
            if step.abs() <= 1e-16 {
                break;
            }
        }
        let (_, derivative) = legendre(n, x);
        rule.push((x, 2.0 / ((1.0 - x * x) * derivative * derivative)));
    }
    rule.reverse();
    rule
}

/// P_n(x) and P_n'(x), by Bonnet's recurrence (k + 1) P_{k+1} = (2k + 1) x P_k - k P_{k-1}.
fn legendre(n: usize, x: f64) -> (f64, f64) {
    let (mut p_prev, mut p) = (1.0, x);
    if n == 0 {
        return (1.0, 0.0);
    }
    for k in 1..n {
        let k = k as f64;
        let next = ((2.0 * k + 1.0) * x * p - k * p_prev) / (k + 1.0);
        p_prev = p;
        p = next;
    }
    let n = n as f64;
    (p, n * (x * p - p_prev) / (x * x - 1.0))
}

/// The `n`-point Gauss-Legendre rule mapped onto [a, b].
pub fn gauss_legendre_on(n: usize, a: f64, b: f64) -> Vec<(f64, f64)> {
    let (mid, half) = ((a + b) / 2.0, (b - a) / 2.0);
    gauss_legendre(n)
        .into_iter()
        .map(|(x, w)| (mid + half * x, half * w))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radical_inverse_mirrors_the_bits() {
        assert_eq!(radical_inverse_2(0), 0.0);
        assert_eq!(radical_inverse_2(1), 0.5);
        assert_eq!(radical_inverse_2(2), 0.25);
        assert_eq!(radical_inverse_2(3), 0.75);
        assert_eq!(radical_inverse_2(5), 0.625);
        assert!(radical_inverse_2(u32::MAX) < 1.0);
    }

    #[test]
    fn hammersley_points_fill_each_stratum_once() {
        // With n a power of two, every interval [k/n, (k+1)/n) holds exactly one point in
        // each coordinate.
        let n = 64;
        let mut seen = [[false; 64]; 2];
        for i in 0..n {
            let p = hammersley(i, n);
            for (axis, c) in p.iter().enumerate() {
                let k = (c * f64::from(n)) as usize;
                assert!(!seen[axis][k], "two points in stratum {k} of axis {axis}");
                seen[axis][k] = true;
            }
        }
    }

    #[test]
    fn gauss_legendre_is_exact_to_degree_2n_minus_1() {
        for n in [1, 2, 3, 5, 8, 16, 33] {
            let rule = gauss_legendre(n);
            assert_eq!(rule.len(), n);
            for degree in 0..2 * n {
                let got: f64 = rule.iter().map(|(x, w)| w * x.powi(degree as i32)).sum();
                let want = if degree % 2 == 1 {
                    0.0
                } else {
                    2.0 / (degree as f64 + 1.0)
                };
                assert!(
                    (got - want).abs() < 1e-14,
                    "n = {n}, x^{degree}: {got} vs {want}"
                );
            }
        }
    }

    #[test]
    fn gauss_legendre_is_not_exact_beyond_its_degree() {
        // x^(2n) is the first monomial a rule of n nodes misses; this checks the test above
        // would notice a rule with too few distinct nodes.
        let rule = gauss_legendre(4);
        let got: f64 = rule.iter().map(|(x, w)| w * x.powi(8)).sum();
        assert!((got - 2.0 / 9.0).abs() > 1e-4);
    }

    #[test]
    fn mapped_rule_integrates_over_its_interval() {
        let got: f64 = gauss_legendre_on(12, 0.0, PI)
            .iter()
            .map(|(x, w)| w * x.sin())
            .sum();
        assert!((got - 2.0).abs() < 1e-13, "{got}");
    }
}
