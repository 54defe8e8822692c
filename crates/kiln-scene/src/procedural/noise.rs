//! Deterministic 2D gradient noise and fractal sums of it. Only integer hashing and plain
//! f32 arithmetic, so the same seed gives the same terrain on every machine.

use glam::Vec2;

/// A well-mixed 32-bit hash of a lattice point and a seed (the "lowbias32" finalizer).
pub fn hash(ix: i32, iy: i32, seed: u32) -> u32 {
    let mut h =
        seed ^ (ix as u32).wrapping_mul(0x8da6_b343) ^ (iy as u32).wrapping_mul(0xd816_3841);
    h ^= h >> 16;
    h = h.wrapping_mul(0x7feb_352d);
    h ^= h >> 15;
    h = h.wrapping_mul(0x846c_a68b);
    h ^= h >> 16;
    h
}

const D: f32 = std::f32::consts::FRAC_1_SQRT_2;

/// Eight unit gradients, 45 degrees apart.
const GRADIENTS: [Vec2; 8] = [
    Vec2::new(1.0, 0.0),
    Vec2::new(D, D),
    Vec2::new(0.0, 1.0),
    Vec2::new(-D, D),
    Vec2::new(-1.0, 0.0),
    Vec2::new(-D, -D),
    Vec2::new(0.0, -1.0),
    Vec2::new(D, -D),
];

fn gradient(ix: i32, iy: i32, seed: u32) -> Vec2 {
    GRADIENTS[(hash(ix, iy, seed) >> 29) as usize]
}

/// 6t^5 - 15t^4 + 10t^3: zero first and second derivatives at the lattice, so the surface
/// and its normals are continuous.
fn fade(t: f32) -> f32 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

/// Gradient (Perlin-style) noise in [-1, 1]; zero at every integer lattice point.
pub fn gradient_noise(p: Vec2, seed: u32) -> f32 {
    let cell = p.floor();
    let f = p - cell;
    // Far beyond any terrain size, coordinates wrap rather than overflow.
    let (ix, iy) = (cell.x as i64 as i32, cell.y as i64 as i32);
    let corner = |dx: i32, dy: i32| {
        let g = gradient(ix.wrapping_add(dx), iy.wrapping_add(dy), seed);
        g.dot(f - Vec2::new(dx as f32, dy as f32))
    };
    let (u, v) = (fade(f.x), fade(f.y));
    let bottom = corner(0, 0) + u * (corner(1, 0) - corner(0, 0));
    let top = corner(0, 1) + u * (corner(1, 1) - corner(0, 1));
    // Unit gradients bound 2D gradient noise by sqrt(1/2); scale that to 1.
    ((bottom + v * (top - bottom)) * std::f32::consts::SQRT_2).clamp(-1.0, 1.0)
}

/// Octaves of gradient noise, each at twice the frequency and half the amplitude of the one
/// before, divided by the total amplitude so the sum stays in [-1, 1].
pub fn fractal_noise(p: Vec2, octaves: u32, seed: u32) -> f32 {
    let mut sum = 0.0;
    let mut total = 0.0;
    let mut amplitude = 1.0;
    let mut frequency = 1.0;
    for octave in 0..octaves {
        sum += amplitude
            * gradient_noise(
                p * frequency,
                seed.wrapping_add(octave.wrapping_mul(0x9e37_79b9)),
            );
        total += amplitude;
        amplitude *= 0.5;
        frequency *= 2.0;
    }
    if total > 0.0 { sum / total } else { 0.0 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn noise_is_deterministic_bounded_and_seeded() {
        let points: Vec<Vec2> = (0..400)
            .map(|i| Vec2::new(i as f32 * 0.173 - 20.0, (i * 7 % 23) as f32 * 0.311 - 3.0))
            .collect();
        let a: Vec<f32> = points.iter().map(|&p| fractal_noise(p, 5, 42)).collect();
        let b: Vec<f32> = points.iter().map(|&p| fractal_noise(p, 5, 42)).collect();
        let c: Vec<f32> = points.iter().map(|&p| fractal_noise(p, 5, 43)).collect();
        assert_eq!(a, b);
        assert_ne!(a, c);
        assert!(a.iter().all(|v| (-1.0..=1.0).contains(v)));
        // It varies: not a constant.
        let spread =
            a.iter().cloned().fold(f32::MIN, f32::max) - a.iter().cloned().fold(f32::MAX, f32::min);
        assert!(spread > 0.5, "{spread}");
        assert_ne!(hash(1, 2, 3), hash(2, 1, 3));
    }

    #[test]
    fn noise_is_zero_on_the_lattice_and_continuous() {
        assert_eq!(gradient_noise(Vec2::new(3.0, -7.0), 9), 0.0);
        let mut previous = gradient_noise(Vec2::new(0.0, 0.5), 1);
        for i in 1..1000 {
            let v = gradient_noise(Vec2::new(i as f32 * 0.004, 0.5), 1);
            assert!((v - previous).abs() < 0.05, "jump at {i}");
            previous = v;
        }
    }
}
