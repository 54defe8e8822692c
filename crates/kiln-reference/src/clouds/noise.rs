//! The cloud noise in f64, from the one definition in `shaders/common/cloud_noise.wgsl`:
//! tileable Perlin gradient noise and inverted Worley noise over the unit cube, and the
//! channels of the shape and erosion textures made from them. The GPU stores these channels
//! in 8-bit 3D textures and filters them; evaluated here at every sample, they are the
//! field those textures approximate.

use glam::DVec3;

/// Chris Wellons' "lowbias32" integer finaliser, in wrapping u32 arithmetic as WGSL has it.
fn hash_u32(v: u32) -> u32 {
    let mut x = v;
    x ^= x >> 16;
    x = x.wrapping_mul(0x7feb_352d);
    x ^= x >> 15;
    x = x.wrapping_mul(0x846c_a68b);
    x ^= x >> 16;
    x
}

fn hash_cell(c: [u32; 3], seed: u32) -> u32 {
    hash_u32(c[0].wrapping_add(hash_u32(
        c[1].wrapping_add(hash_u32(c[2].wrapping_add(seed))),
    )))
}

/// The top 24 bits as a number in [0, 1).
fn unit_float(h: u32) -> f64 {
    f64::from(h >> 8) / 16_777_216.0
}

fn wrap_cell(i: [i64; 3], cells: u32) -> [u32; 3] {
    i.map(|v| v.rem_euclid(i64::from(cells)) as u32)
}

const GRADIENTS: [[f64; 3]; 12] = [
    [1.0, 1.0, 0.0],
    [-1.0, 1.0, 0.0],
    [1.0, -1.0, 0.0],
    [-1.0, -1.0, 0.0],
    [1.0, 0.0, 1.0],
    [-1.0, 0.0, 1.0],
    [1.0, 0.0, -1.0],
    [-1.0, 0.0, -1.0],
    [0.0, 1.0, 1.0],
    [0.0, -1.0, 1.0],
    [0.0, 1.0, -1.0],
    [0.0, -1.0, -1.0],
];

fn quintic(t: f64) -> f64 {
    t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
}

fn lerp(a: f64, b: f64, t: f64) -> f64 {
    a + (b - a) * t
}

/// Perlin's improved gradient noise, about −1 to 1, with `cells` lattice cells a tile.
pub fn perlin(u: DVec3, cells: u32, seed: u32) -> f64 {
    let x = u * f64::from(cells);
    let base = x.floor();
    let f = x - base;
    let i = [base.x as i64, base.y as i64, base.z as i64];
    let mut corners = [0.0; 8];
    for (k, corner) in corners.iter_mut().enumerate() {
        let o = [k & 1, (k >> 1) & 1, (k >> 2) & 1].map(|v| v as i64);
        let c = wrap_cell([i[0] + o[0], i[1] + o[1], i[2] + o[2]], cells);
        let g = DVec3::from_array(GRADIENTS[(hash_cell(c, seed) % 12) as usize]);
        *corner = g.dot(f - DVec3::new(o[0] as f64, o[1] as f64, o[2] as f64));
    }
    let (sx, sy, sz) = (quintic(f.x), quintic(f.y), quintic(f.z));
    let x00 = lerp(corners[0], corners[1], sx);
    let x10 = lerp(corners[2], corners[3], sx);
    let x01 = lerp(corners[4], corners[5], sx);
    let x11 = lerp(corners[6], corners[7], sx);
    lerp(lerp(x00, x10, sy), lerp(x01, x11, sy), sz)
}

/// Inverted Worley noise: 1 minus the distance, in cells, to the nearest of one random
/// feature point per cell, clamped to 0 to 1.
pub fn worley(u: DVec3, cells: u32, seed: u32) -> f64 {
    let x = u * f64::from(cells);
    let b = x.floor();
    let i = [b.x as i64, b.y as i64, b.z as i64];
    let mut nearest = f64::INFINITY;
    for k in 0..27i64 {
        let c = [i[0] + k % 3 - 1, i[1] + (k / 3) % 3 - 1, i[2] + k / 9 - 1];
        let h = hash_cell(wrap_cell(c, cells), seed);
        let point = DVec3::new(
            c[0] as f64 + unit_float(h),
            c[1] as f64 + unit_float(hash_u32(h)),
            c[2] as f64 + unit_float(hash_u32(h.wrapping_add(1))),
        );
        nearest = nearest.min((x - point).length_squared());
    }
    (1.0 - nearest.sqrt()).clamp(0.0, 1.0)
}

/// Worley noise at `cells`, twice and four times as many, weighted 0.625, 0.25, 0.125.
pub fn worley_fbm(u: DVec3, cells: u32, seed: u32) -> f64 {
    0.625 * worley(u, cells, seed)
        + 0.25 * worley(u, 2 * cells, seed + 1)
        + 0.125 * worley(u, 4 * cells, seed + 2)
}

/// Maps `v` from [from_low, from_high] to [to_low, to_high], without clamping.
pub fn remap(v: f64, from_low: f64, from_high: f64, to_low: f64, to_high: f64) -> f64 {
    to_low + (v - from_low) / (from_high - from_low) * (to_high - to_low)
}

/// The shape texture's two channels at `u`: Perlin–Worley, and Worley fBm at 8 cells.
pub fn shape_channels(u: DVec3) -> [f64; 2] {
    let p = perlin(u, 4, 11) + 0.5 * perlin(u, 8, 12) + 0.25 * perlin(u, 16, 13);
    let perlin01 = (0.5 + 0.5 * p).clamp(0.0, 1.0);
    let cells = worley_fbm(u, 4, 21);
    let perlin_worley = remap(perlin01, 1.0 - cells, 1.0, 0.0, 1.0).clamp(0.0, 1.0);
    [perlin_worley, worley_fbm(u, 8, 31)]
}

/// The erosion texture's channel at `u`: Worley fBm at 2 cells.
pub fn erosion_channel(u: DVec3) -> f64 {
    worley_fbm(u, 2, 41)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_channel_tiles_with_period_one() {
        for k in 0..50 {
            let u = DVec3::new(
                k as f64 * 0.137 % 1.0,
                k as f64 * 0.311 % 1.0,
                k as f64 * 0.079 % 1.0,
            );
            for shift in [DVec3::X, DVec3::Y, DVec3::Z, DVec3::new(-3.0, 2.0, 5.0)] {
                let (a, b) = (shape_channels(u), shape_channels(u + shift));
                assert!((a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9);
                assert!((erosion_channel(u) - erosion_channel(u + shift)).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn channels_span_most_of_zero_to_one() {
        let mut lo = [1.0f64; 3];
        let mut hi = [0.0f64; 3];
        for k in 0..4000 {
            let u = DVec3::new(
                (k as f64 * 0.618_034) % 1.0,
                (k as f64 * 0.414_214) % 1.0,
                (k as f64 * 0.732_051) % 1.0,
            );
            let s = shape_channels(u);
            let v = [s[0], s[1], erosion_channel(u)];
            for c in 0..3 {
                lo[c] = lo[c].min(v[c]);
                hi[c] = hi[c].max(v[c]);
            }
        }
        for c in 0..3 {
            assert!(lo[c] >= 0.0 && hi[c] <= 1.0, "{lo:?} {hi:?}");
            assert!(
                hi[c] - lo[c] > 0.5,
                "channel {c} spans only {} to {}",
                lo[c],
                hi[c]
            );
        }
    }
}
