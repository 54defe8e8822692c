//! Exact integrals over one texel's patch of the sphere, θ ∈ [θ₀, θ₁] (polar, from +Y),
//! φ ∈ [φ₀, φ₁] (azimuth, φ = 2π·u), with dω = sin θ dθ dφ and the direction
//! ω = (-sin θ sin φ, cos θ, sin θ cos φ) of `equirect`.
//!
//! A texel is constant radiance over its patch, so integrating the map against a function
//! is a sum, over texels, of the radiance times the function's integral over the patch.
//! Computing those integrals in closed form (rather than sampling at texel centers) makes
//! the references exact for the map as stored: a constant map has an irradiance of exactly
//! πL, at any resolution, for every normal.

use crate::quadrature::gauss_legendre;
use glam::DVec3;
use std::sync::OnceLock;

/// The integrals over [θ₀, θ₁] of the θ factors of the moments below, each with the
/// sin θ of the area element. Differences of trigonometric functions are written as
/// products (sum-to-product identities), so narrow rows do not lose digits to cancellation.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RowIntegrals {
    /// ∫ sin θ
    t0: f64,
    /// ∫ sin²θ
    s2: f64,
    /// ∫ cos θ sin θ
    cs: f64,
    /// ∫ sin³θ
    s3: f64,
    /// ∫ cos²θ sin θ
    c2s: f64,
    /// ∫ sin²θ cos θ
    s2c: f64,
}

impl RowIntegrals {
    pub(crate) fn new([theta0, theta1]: [f64; 2]) -> RowIntegrals {
        let (half_sum, half_diff) = ((theta0 + theta1) / 2.0, (theta1 - theta0) / 2.0);
        let (c0, c1) = (theta0.cos(), theta1.cos());
        let (s0, s1) = (theta0.sin(), theta1.sin());
        // cos θ₀ - cos θ₁ and sin θ₁ - sin θ₀.
        let d_cos = 2.0 * half_sum.sin() * half_diff.sin();
        let d_sin = 2.0 * half_sum.cos() * half_diff.sin();
        let cubes = (c0 * c0 + c0 * c1 + c1 * c1) / 3.0;
        RowIntegrals {
            t0: d_cos,
            s2: sin2_integral(theta0, theta1),
            cs: (theta1 - theta0).sin() * (theta0 + theta1).sin() / 2.0,
            // [-cos θ + cos³θ / 3] and [-cos³θ / 3], with a³ - b³ = (a - b)(a² + ab + b²).
            s3: d_cos * (1.0 - cubes),
            c2s: d_cos * cubes,
            // [sin³θ / 3].
            s2c: d_sin * (s1 * s1 + s1 * s0 + s0 * s0) / 3.0,
        }
    }
}

/// ∫ sin²t dt over [a, b] = [(t - sin t cos t) / 2] = (Δ - cos(a + b) sin Δ) / 2.
fn sin2_integral(a: f64, b: f64) -> f64 {
    let d = b - a;
    (d - (a + b).cos() * d.sin()) / 2.0
}

/// The integrals over [φ₀, φ₁] of the φ factors of the moments below.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ColumnIntegrals {
    /// ∫ 1
    p0: f64,
    /// ∫ sin φ
    s: f64,
    /// ∫ cos φ
    c: f64,
    /// ∫ sin²φ
    ss: f64,
    /// ∫ cos²φ
    cc: f64,
    /// ∫ sin φ cos φ
    sc: f64,
}

impl ColumnIntegrals {
    pub(crate) fn new([phi0, phi1]: [f64; 2]) -> ColumnIntegrals {
        let (half_sum, half_diff) = ((phi0 + phi1) / 2.0, (phi1 - phi0) / 2.0);
        let d = phi1 - phi0;
        let ss = sin2_integral(phi0, phi1);
        ColumnIntegrals {
            p0: d,
            s: 2.0 * half_sum.sin() * half_diff.sin(),
            c: 2.0 * half_sum.cos() * half_diff.sin(),
            ss,
            cc: d - ss,
            sc: d.sin() * (phi0 + phi1).sin() / 2.0,
        }
    }
}

/// The integrals over a patch of 1 and of the monomials of degree 1 and 2 in the direction
/// ω = (x, y, z): everything the SH basis up to l = 2 is made of.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Moments {
    pub one: f64,
    pub x: f64,
    pub y: f64,
    pub z: f64,
    pub xx: f64,
    pub yy: f64,
    pub zz: f64,
    pub xy: f64,
    pub yz: f64,
    pub xz: f64,
}

impl Moments {
    /// x = -sin θ sin φ, y = cos θ, z = sin θ cos φ, so each monomial's integral is a θ
    /// integral times a φ integral.
    pub(crate) fn new(row: &RowIntegrals, col: &ColumnIntegrals) -> Moments {
        Moments {
            one: row.t0 * col.p0,
            x: -row.s2 * col.s,
            y: row.cs * col.p0,
            z: row.s2 * col.c,
            xx: row.s3 * col.ss,
            yy: row.c2s * col.p0,
            zz: row.s3 * col.cc,
            xy: -row.s2c * col.s,
            yz: row.s2c * col.c,
            xz: -row.s3 * col.sc,
        }
    }

    /// ∫ ω dω over the patch.
    pub(crate) fn vector(&self) -> DVec3 {
        DVec3::new(self.x, self.y, self.z)
    }
}

/// Gauss-Legendre nodes per step of the adaptive azimuth integral in [`clamped_cosine`].
const NODES: usize = 8;

/// The widest piece of azimuth one rule starts on, in radians: wider than the texels of
/// any useful map (2π/64 ≈ 0.098), so a texel starts as one piece between cuts.
const MAX_PIECE: f64 = 0.1;

/// How far the adaptive rule may halve a piece. Refinement only goes deep next to the
/// cuts, where each level adds a constant amount of work.
const MAX_DEPTH: u32 = 16;

fn rule() -> &'static [(f64, f64)] {
    static RULE: OnceLock<Vec<(f64, f64)>> = OnceLock::new();
    RULE.get_or_init(|| gauss_legendre(NODES))
}

/// ∫ max(0, n·ω) dω over the patch, for unit `n`, exactly up to rounding.
///
/// n·ω = B cos θ + A(φ) sin θ with B = n_y and A(φ) = n_z cos φ - n_x sin φ. For fixed φ,
/// the θ integral of its positive part has a closed form ([`column`]). As a function of φ
/// that closed form is analytic except where the zero of n·ω enters or leaves [θ₀, θ₁],
/// that is where n·ω vanishes on the row's edge θ₀ or θ₁; those azimuths are found in
/// closed form too. Between them an adaptive Gauss-Legendre rule integrates over φ: the
/// zero's position, atan2(B, -A(φ)), turns quickly where n is nearly horizontal (B small),
/// so a fixed rule would lose a few digits on wide texels there.
pub(crate) fn clamped_cosine(n: DVec3, theta: [f64; 2], phi: [f64; 2]) -> f64 {
    let b = n.y;
    let rho = n.x.hypot(n.z);
    // A(φ) = ρ cos(φ + δ).
    let delta = n.x.atan2(n.z);
    let mut cuts = [0.0; 6];
    cuts[0] = phi[0];
    let mut count = 1;
    for t in theta {
        let (sin_t, cos_t) = t.sin_cos();
        // On the poles n·ω does not depend on φ: no cut.
        if sin_t <= 0.0 || rho <= 0.0 {
            continue;
        }
        // B cos t + A(φ) sin t = 0  ⇔  cos(φ + δ) = -B cot t / ρ.
        let c = -b * cos_t / (sin_t * rho);
        if c.abs() > 1.0 {
            continue;
        }
        let spread = c.acos();
        for candidate in [-delta + spread, -delta - spread] {
            let p = phi[0] + (candidate - phi[0]).rem_euclid(std::f64::consts::TAU);
            if p > phi[0] && p < phi[1] {
                cuts[count] = p;
                count += 1;
            }
        }
    }
    cuts[count] = phi[1];
    count += 1;
    let cuts = &mut cuts[..count];
    cuts.sort_by(f64::total_cmp);
    let mut sum = 0.0;
    for piece in cuts.windows(2) {
        let width = piece[1] - piece[0];
        if width <= 0.0 {
            continue;
        }
        let parts = (width / MAX_PIECE).ceil().max(1.0) as usize;
        let step = width / parts as f64;
        for k in 0..parts {
            let a = piece[0] + step * k as f64;
            let f = |p: f64| column(n.z * p.cos() - n.x * p.sin(), b, theta);
            sum += adaptive(&f, a, a + step, gauss(&f, a, a + step), MAX_DEPTH);
        }
    }
    sum
}

/// The Gauss-Legendre estimate of ∫ f over [a, b].
fn gauss(f: &impl Fn(f64) -> f64, a: f64, b: f64) -> f64 {
    let (mid, half) = ((a + b) / 2.0, (b - a) / 2.0);
    half * rule()
        .iter()
        .map(|&(x, w)| w * f(mid + half * x))
        .sum::<f64>()
}

/// ∫ f over [a, b] given the estimate `whole`: accepted once the two halves agree with it
/// to a few rounding errors of the largest possible value (the integrand is at most 2, so
/// the integral is at most 2(b - a)), otherwise each half refined.
fn adaptive(f: &impl Fn(f64) -> f64, a: f64, b: f64, whole: f64, depth: u32) -> f64 {
    let mid = (a + b) / 2.0;
    let (left, right) = (gauss(f, a, mid), gauss(f, mid, b));
    if depth == 0 || (left + right - whole).abs() <= 4e-15 * (b - a) {
        return left + right;
    }
    adaptive(f, a, mid, left, depth - 1) + adaptive(f, mid, b, right, depth - 1)
}

/// ∫ max(0, B cos θ + A sin θ) sin θ dθ over [θ₀, θ₁] ⊂ [0, π].
///
/// On (0, π), B cos θ + A sin θ = sin θ (B cot θ + A), and cot θ falls strictly from +∞ to
/// -∞, so for B ≠ 0 the integrand changes sign exactly once, where cot θ = -A / B; for
/// B = 0 its sign is A's throughout. Hence the signs at the two ends decide: both
/// non-negative, the whole row counts; both non-positive, none of it; otherwise the part on
/// the positive side of the zero.
fn column(a: f64, b: f64, [theta0, theta1]: [f64; 2]) -> f64 {
    let g = |t: f64| b * t.cos() + a * t.sin();
    let (g0, g1) = (g(theta0), g(theta1));
    if g0 >= 0.0 && g1 >= 0.0 {
        return linear_integral(a, b, theta0, theta1);
    }
    if g0 <= 0.0 && g1 <= 0.0 {
        return 0.0;
    }
    // One end strictly positive and the other strictly negative, so B ≠ 0. The zero, with
    // sin θ > 0: (cos θ, sin θ) ∝ (-A, B) · sign(B).
    let zero = if b > 0.0 { b.atan2(-a) } else { (-b).atan2(a) };
    let zero = zero.clamp(theta0, theta1);
    if g0 > 0.0 {
        linear_integral(a, b, theta0, zero)
    } else {
        linear_integral(a, b, zero, theta1)
    }
}

/// ∫ (B cos θ + A sin θ) sin θ dθ over [t0, t1] = B [sin²θ / 2] + A [(θ - sin θ cos θ) / 2].
fn linear_integral(a: f64, b: f64, t0: f64, t1: f64) -> f64 {
    b * (t1 - t0).sin() * (t0 + t1).sin() / 2.0 + a * sin2_integral(t0, t1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::irradiance::equirect_direction;
    use std::f64::consts::{PI, TAU};

    /// The midpoint rule on a k×k grid of sub-patches: slow and only O(1/k²) accurate,
    /// but independent of every closed form above.
    fn supersampled(theta: [f64; 2], phi: [f64; 2], k: usize, f: impl Fn(DVec3) -> f64) -> f64 {
        let mut sum = 0.0;
        for i in 0..k {
            let t0 = theta[0] + (theta[1] - theta[0]) * i as f64 / k as f64;
            let t1 = theta[0] + (theta[1] - theta[0]) * (i + 1) as f64 / k as f64;
            let area_per_phi = t0.cos() - t1.cos();
            for j in 0..k {
                let p = phi[0] + (phi[1] - phi[0]) * (j as f64 + 0.5) / k as f64;
                let dir = equirect_direction(p / TAU, (t0 + t1) / 2.0 / PI, 0.0);
                sum += f(dir) * area_per_phi * (phi[1] - phi[0]) / k as f64;
            }
        }
        sum
    }

    /// A moment's name, its closed form, and the monomial it integrates.
    type Check = (&'static str, f64, fn(DVec3) -> f64);

    const PATCHES: &[([f64; 2], [f64; 2])] = &[
        ([0.0, 0.3], [0.0, 0.5]),
        ([0.2, 0.9], [1.0, 2.5]),
        ([1.4, 1.8], [3.0, 3.4]),
        ([2.9, PI], [5.5, TAU]),
        ([0.0, PI], [0.0, TAU]),
    ];

    #[test]
    fn moments_match_the_midpoint_rule() {
        let k = 400;
        for &(theta, phi) in PATCHES {
            let m = Moments::new(&RowIntegrals::new(theta), &ColumnIntegrals::new(phi));
            let checks: [Check; 10] = [
                ("1", m.one, |_| 1.0),
                ("x", m.x, |d| d.x),
                ("y", m.y, |d| d.y),
                ("z", m.z, |d| d.z),
                ("xx", m.xx, |d| d.x * d.x),
                ("yy", m.yy, |d| d.y * d.y),
                ("zz", m.zz, |d| d.z * d.z),
                ("xy", m.xy, |d| d.x * d.y),
                ("yz", m.yz, |d| d.y * d.z),
                ("xz", m.xz, |d| d.x * d.z),
            ];
            for (name, exact, f) in checks {
                let approx = supersampled(theta, phi, k, f);
                assert!(
                    (exact - approx).abs() < 2e-5 * m.one,
                    "{name} over {theta:?} x {phi:?}: closed form {exact}, midpoint {approx}"
                );
            }
        }
    }

    #[test]
    fn whole_sphere_moments_are_exact() {
        let m = Moments::new(
            &RowIntegrals::new([0.0, PI]),
            &ColumnIntegrals::new([0.0, TAU]),
        );
        let eps = 1e-14;
        assert!((m.one - 4.0 * PI).abs() < eps);
        for odd in [m.x, m.y, m.z, m.xy, m.yz, m.xz] {
            assert!(odd.abs() < eps, "{m:?}");
        }
        for square in [m.xx, m.yy, m.zz] {
            assert!((square - 4.0 * PI / 3.0).abs() < eps, "{m:?}");
        }
    }

    #[test]
    fn clamped_cosine_matches_the_midpoint_rule_on_straddling_patches() {
        let normals = [
            DVec3::new(0.3, 0.8, -0.5),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, 0.0, -1.0),
            DVec3::new(-0.6, -0.1, 0.2),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        for n in normals.map(DVec3::normalize) {
            for &(theta, phi) in PATCHES {
                let exact = clamped_cosine(n, theta, phi);
                let approx = supersampled(theta, phi, 600, |d| n.dot(d).max(0.0));
                assert!(
                    (exact - approx).abs() < 1e-5 * (phi[1] - phi[0]) * (theta[1] - theta[0]),
                    "n {n}, {theta:?} x {phi:?}: {exact} vs {approx}"
                );
            }
        }
    }

    #[test]
    fn clamped_cosine_of_a_lit_patch_is_its_mean_direction() {
        // Entirely on the positive side, max(0, n·ω) = n·ω, whose integral is n·∫ω.
        let (theta, phi) = ([0.2, 0.5], [0.1, 0.4]);
        let m = Moments::new(&RowIntegrals::new(theta), &ColumnIntegrals::new(phi));
        let n = m.vector().normalize();
        let exact = clamped_cosine(n, theta, phi);
        assert!((exact - n.dot(m.vector())).abs() < 1e-15, "{exact}");
        assert!((clamped_cosine(-n, theta, phi)).abs() < 1e-15);
    }

    #[test]
    fn clamped_cosine_over_the_sphere_is_pi() {
        // ∫ max(0, n·ω) dω = π, whether the sphere is one patch or many.
        for n in [
            DVec3::new(0.3, 0.8, -0.5),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(0.0, -1.0, 0.0),
            DVec3::new(0.6, 0.0, 0.8),
        ] {
            let n = n.normalize();
            let whole = clamped_cosine(n, [0.0, PI], [0.0, TAU]);
            assert!((whole - PI).abs() < 1e-12, "n {n}: {whole}");
            let (rows, columns) = (7, 13);
            let mut sum = 0.0;
            for i in 0..rows {
                let theta = [
                    PI * i as f64 / rows as f64,
                    PI * (i + 1) as f64 / rows as f64,
                ];
                for j in 0..columns {
                    let phi = [
                        TAU * j as f64 / columns as f64,
                        TAU * (j + 1) as f64 / columns as f64,
                    ];
                    sum += clamped_cosine(n, theta, phi);
                }
            }
            assert!(
                (sum - PI).abs() < 1e-12,
                "n {n}: {sum} over {rows}x{columns} patches"
            );
        }
    }

    #[test]
    fn clamped_cosine_is_additive_over_sub_patches() {
        // Splitting a patch moves every cut and every node, so agreement to rounding shows
        // the pieces and the closed forms are right, not just close.
        let normals = [
            DVec3::new(-0.5053947738603612, 0.03, 0.8623665824663165),
            DVec3::new(0.3, 0.8, -0.5),
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(0.7, -0.7, 0.1),
        ];
        let patches = [
            ([0.0, PI / 3.0], [0.0, TAU / 5.0]),
            (
                [PI / 3.0, 2.0 * PI / 3.0],
                [2.0 * TAU / 5.0, 3.0 * TAU / 5.0],
            ),
            ([1.2, 1.9], [4.0, 5.1]),
        ];
        for n in normals.map(DVec3::normalize) {
            for (theta, phi) in patches {
                let whole = clamped_cosine(n, theta, phi);
                let k = 9;
                let mut parts = 0.0;
                for i in 0..k {
                    let t = [
                        theta[0] + (theta[1] - theta[0]) * i as f64 / k as f64,
                        theta[0] + (theta[1] - theta[0]) * (i + 1) as f64 / k as f64,
                    ];
                    for j in 0..k {
                        let p = [
                            phi[0] + (phi[1] - phi[0]) * j as f64 / k as f64,
                            phi[0] + (phi[1] - phi[0]) * (j + 1) as f64 / k as f64,
                        ];
                        parts += clamped_cosine(n, t, p);
                    }
                }
                assert!(
                    (whole - parts).abs() < 1e-14,
                    "n {n}, {theta:?} x {phi:?}: whole {whole}, parts {parts}, diff {:e}",
                    whole - parts
                );
            }
        }
    }
}
