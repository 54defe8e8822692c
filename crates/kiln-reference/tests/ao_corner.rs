//! Ray-traced AO in a 90° concave corner, against the blocked solid angle integrated by
//! quadrature with an analytic wall test: no ray is cast for the expected values.

mod support;

use glam::DVec3;
use kiln_reference::ao::{AoSettings, ao_at};
use kiln_reference::bvh::{Bvh, Sides};
use kiln_reference::hemisphere::{about, rotation};
use kiln_reference::quadrature::{gauss_legendre_on, hammersley};
use kiln_reference::surface::SurfacePoint;
use std::f64::consts::PI;
use support::{corner, tilted_corner};

/// The floor point at distance `d` from the wall, facing up.
fn floor_point(d: f64) -> SurfacePoint {
    SurfacePoint {
        position: DVec3::new(d, 0.0, 0.0),
        normal: DVec3::Y,
        distance: 1.0,
    }
}

/// AO at distance `d` from an infinite wall, by quadrature.
///
/// A direction at polar angle θ from the floor's normal and azimuth ψ from the wall's
/// normal (towards the wall) meets the wall at t = d / (sin θ cos ψ). With u = sin² θ the
/// cosine-weighted measure cos θ sin θ dθ dψ / π is du dψ / (2π), so by the symmetry in ψ
///
/// ```text
/// 1 - AO = (1/π) ∫₀^{π/2} ∫₀¹ w(d / (cos ψ √u)) du dψ.
/// ```
///
/// The inner integral is closed-form: w is 0 for u below (d / (R cos ψ))², 1 above
/// (d / (R (1 - f) cos ψ))², and (R - k/√u) / (R f) between (k = d / cos ψ), whose
/// integral is (R u - 2k√u) / (R f). The outer one is Gauss-Legendre, split where those
/// bounds cross 1 so that each piece is smooth.
fn corner_ao_by_quadrature(d: f64, s: &AoSettings) -> f64 {
    let (r, f) = (s.radius, s.falloff_range);
    let a = r * (1.0 - f);
    let inner = |psi: f64| {
        let k = d / psi.cos();
        let u0 = (k / r).powi(2).min(1.0);
        let u1 = (k / a).powi(2).min(1.0);
        let ramp = |u: f64| (r * u - 2.0 * k * u.sqrt()) / (r * f);
        (1.0 - u1) + (ramp(u1) - ramp(u0))
    };
    let mut kinks = vec![0.0, PI / 2.0];
    for bound in [r, a] {
        if d < bound {
            kinks.push((d / bound).acos());
        }
    }
    kinks.sort_by(f64::total_cmp);
    let occlusion: f64 = kinks
        .windows(2)
        .flat_map(|w| gauss_legendre_on(64, w[0], w[1]))
        .map(|(psi, weight)| weight * inner(psi))
        .sum();
    1.0 - occlusion / PI
}

const FINITE: AoSettings = AoSettings {
    radius: 0.5,
    falloff_range: 0.615,
    rays: 512,
};

const INFINITE: AoSettings = AoSettings {
    radius: f64::INFINITY,
    ..FINITE
};

/// The tolerance of a 512-ray estimate against the quadrature (measured: at most 0.0019 on
/// the points below; uniform weighting misses by 0.047, a 100° corner by 0.082).
const TOLERANCE: f64 = 0.005;

/// How far a 512-ray estimate may be from a 16,384-ray one (measured: at most 0.0008 at
/// four corner points; 64 rays differ by 0.0054).
const CONVERGED: f64 = 0.002;

#[test]
fn the_quadrature_knows_the_closed_cases() {
    // A point beyond the radius sees no wall; at the corner a hard cut is half blocked.
    assert_eq!(corner_ao_by_quadrature(0.6, &FINITE), 1.0);
    let hard = AoSettings {
        falloff_range: 1e-9,
        ..FINITE
    };
    assert!((corner_ao_by_quadrature(1e-12, &hard) - 0.5).abs() < 1e-6);
}

#[test]
fn a_point_in_the_corner_with_an_infinite_radius_is_half_occluded() {
    let bvh = Bvh::new(corner(1e5));
    for d in [1e-6, 0.01, 0.3] {
        let ao = ao_at(&bvh, &floor_point(d), &INFINITE, 1);
        println!("d {d}: AO {ao}");
        assert!((ao - 0.5).abs() < TOLERANCE, "d {d}: AO {ao}");
    }
    // Known-bad: a corner of 100° is not told from one of 90° by symmetry alone. Its wall
    // blocks the cosine-weighted share (1 + cos α) / 2 of the hemisphere, 0.413.
    let open = Bvh::new(tilted_corner(1e5, 100f64.to_radians()));
    let ao = ao_at(&open, &floor_point(1e-6), &INFINITE, 1);
    let expected = 1.0 - (1.0 + 100f64.to_radians().cos()) / 2.0;
    println!("100°: AO {ao}, expected {expected}");
    assert!((ao - expected).abs() < TOLERANCE, "{ao} {expected}");
    assert!(
        (ao - 0.5).abs() > TOLERANCE,
        "a 100° corner passes for 90°: {ao}"
    );
}

/// AO by rays with uniform (not cosine-weighted) directions: a wrong estimator.
fn uniformly_weighted_ao(bvh: &Bvh, p: &SurfacePoint, s: &AoSettings) -> f64 {
    let rot = rotation(1);
    let occlusion: f64 = (0..s.rays)
        .map(|i| {
            let [u, v] = hammersley(i, s.rays);
            let (u, v) = ((u + rot[0]).fract(), (v + rot[1]).fract());
            let z = u;
            let r = (1.0 - z * z).sqrt();
            let local = DVec3::new(r * (2.0 * PI * v).cos(), r * (2.0 * PI * v).sin(), z);
            bvh.closest_hit(
                p.ray_origin(),
                about(p.normal, local),
                0.0,
                s.radius,
                Sides::Both,
            )
            .map_or(0.0, |h| s.weight(h.t))
        })
        .sum();
    1.0 - occlusion / f64::from(s.rays)
}

#[test]
fn a_point_near_the_wall_with_a_finite_radius_matches_the_quadrature() {
    let bvh = Bvh::new(corner(100.0));
    let mut uniform_worst = 0.0f64;
    for d in [0.02, 0.1, 0.2, 0.3, 0.45] {
        let expected = corner_ao_by_quadrature(d, &FINITE);
        let p = floor_point(d);
        let ao = ao_at(&bvh, &p, &FINITE, 1);
        let uniform = uniformly_weighted_ao(&bvh, &p, &FINITE);
        println!("d {d}: traced {ao}, quadrature {expected}, uniform {uniform}");
        assert!(
            (ao - expected).abs() < TOLERANCE,
            "d {d}: {ao} against {expected}"
        );
        uniform_worst = uniform_worst.max((uniform - expected).abs());
    }
    assert!(
        uniform_worst > TOLERANCE,
        "uniform weighting passes: {uniform_worst}"
    );
}

#[test]
fn five_hundred_and_twelve_stratified_rays_are_within_the_tolerance_of_sixteen_thousand() {
    let bvh = Bvh::new(corner(100.0));
    let rays = |n| AoSettings { rays: n, ..FINITE };
    let mut worst = [0.0f64; 2];
    for (seed, d) in [0.05, 0.15, 0.25, 0.35].into_iter().enumerate() {
        let p = floor_point(d);
        let converged = ao_at(&bvh, &p, &rays(16384), seed as u64);
        let truth = corner_ao_by_quadrature(d, &FINITE);
        println!("d {d}: 16384 rays {converged}, quadrature {truth}");
        // The converged estimate is itself the quadrature's value.
        assert!((converged - truth).abs() < 1e-4, "{converged} {truth}");
        for (k, n) in [512, 64].into_iter().enumerate() {
            worst[k] = worst[k].max((ao_at(&bvh, &p, &rays(n), seed as u64 + 7) - converged).abs());
        }
    }
    println!(
        "worst difference from 16384 rays: 512 rays {}, 64 rays {}",
        worst[0], worst[1]
    );
    assert!(worst[0] < CONVERGED, "512 rays: {}", worst[0]);
    // Known-bad: 64 rays.
    assert!(worst[1] > CONVERGED, "64 rays pass: {}", worst[1]);
}
