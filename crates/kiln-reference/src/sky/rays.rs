//! Straight rays through a spherical planet and its atmosphere, in planet-centred metres.

use super::air::Air;
use glam::DVec3;

/// The distances along `origin + t · dir` (unit `dir`) where it crosses the sphere of
/// `radius` about the planet's centre, nearest first; `None` if it misses.
pub fn sphere_crossings(origin: DVec3, dir: DVec3, radius: f64) -> Option<(f64, f64)> {
    let b = origin.dot(dir);
    let c = origin.length_squared() - radius * radius;
    let discriminant = b * b - c;
    if discriminant < 0.0 {
        return None;
    }
    let root = discriminant.sqrt();
    Some((-b - root, -b + root))
}

/// Where the ray ends: the ground it meets first (true), or the top of the atmosphere.
/// `origin` is inside the atmosphere.
pub fn ray_end(air: &Air, origin: DVec3, dir: DVec3) -> (f64, bool) {
    if let Some((near, _)) = sphere_crossings(origin, dir, air.bottom_radius)
        && near >= 0.0
        && origin.dot(dir) < 0.0
    {
        return (near, true);
    }
    let (_, far) = sphere_crossings(origin, dir, air.top_radius).unwrap_or((0.0, 0.0));
    (far.max(0.0), false)
}

/// Whether the planet hides the sun (towards unit `to_sun`) from `point`.
pub fn in_shadow(air: &Air, point: DVec3, to_sun: DVec3) -> bool {
    point.dot(to_sun) < 0.0
        && point.length_squared() - point.dot(to_sun).powi(2)
            < air.bottom_radius * air.bottom_radius
}

/// The distances in (0, `end`) at which the ray's integrands may bend: crossings of the
/// air's shells, the closest approach to the centre (where the altitude turns), and, with a
/// sun, the edges of the planet's shadow and the levels of the sun's rays behind it. Sorted, with 0 and `end` at the two ends.
pub fn breaks(air: &Air, origin: DVec3, dir: DVec3, end: f64, to_sun: Option<DVec3>) -> Vec<f64> {
    let mut t = vec![0.0, end];
    for h in air.shells() {
        if let Some((a, b)) = sphere_crossings(origin, dir, air.bottom_radius + h) {
            t.extend([a, b]);
        }
    }
    t.push(-origin.dot(dir));
    if let Some(s) = to_sun {
        // The shadow is the half cylinder of the planet's radius behind it: |p|² − (p·s)²
        // < R² with p·s < 0. Its wall and its base plane, along the ray; and, behind the
        // planet, cylinders about the same axis at the shells and at multiples of the
        // Rayleigh scale height: the lowest altitude of the sun's ray from a point there,
        // which sets the transmittance towards a low sun, steeply.
        let (ds, os) = (dir.dot(s), origin.dot(s));
        let a = 1.0 - ds * ds;
        let b = 2.0 * (origin.dot(dir) - os * ds);
        let mut levels = vec![0.0];
        levels.extend(air.shells());
        levels.extend((1..=6).map(|k| f64::from(k) * air.rayleigh_scale_height));
        for h in levels {
            let radius = air.bottom_radius + h;
            let c = origin.length_squared() - os * os - radius * radius;
            let discriminant = b * b - 4.0 * a * c;
            if a > 1e-12 && discriminant >= 0.0 {
                let root = discriminant.sqrt();
                for x in [(-b - root) / (2.0 * a), (-b + root) / (2.0 * a)] {
                    if os + x * ds < 0.0 {
                        t.push(x);
                    }
                }
            }
        }
        if ds.abs() > 1e-12 {
            t.push(-os / ds);
        }
    }
    t.retain(|x| x.is_finite() && *x >= 0.0 && *x <= end);
    t.sort_by(f64::total_cmp);
    t.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * end.max(1.0));
    t
}
