//! Measurements of a bloom level, the same for the reference and for a GPU readback.
//! Each uses the first channel (the tests light all three alike).

use super::image::Image;

/// The DC gain's allowed departure from 1, at every level.
pub const DC_GAIN_BOUND: f64 = 1e-3;
/// How far the centroid of a level's response to an impulse, or to a 32 x 32 block, may lie
/// from the input's centre, in texels of that level: a filter moved by a tenth of a texel
/// moves it about that much. The chain measures at most 0.032 (a block at 333x187; a single
/// impulse at most 0.012), from the aliasing of a sampled kernel and the image's edges.
pub const CENTROID_BOUND_TEXELS: f64 = 0.05;
/// How far the light of an impulse's response (see [`light`]) may be from the impulse's, at
/// any level and position away from the edges. The chain measures at most 0.0023.
pub const LIGHT_BOUND: f64 = 0.01;
/// The bound on [`anisotropy`] of forward_plus's chain where it is linear (the Karis
/// average of a light no brighter than 1, or without it), which measures at most 0.048.
/// The Karis average makes the response of a single texel of 100 a nearly single-texel
/// first level, square: 0.34.
pub const ANISOTROPY_BOUND: f64 = 0.06;

/// The largest relative departure of any texel from `value`: 0 for a gain of exactly 1.
pub fn dc_gain_error(image: &Image, value: f64) -> f64 {
    image
        .texels
        .iter()
        .map(|t| (t[0] / value - 1.0).abs())
        .fold(0.0, f64::max)
}

/// A `size` x `size` block of `rgb` at (`x`, `y`) on black, and its centre in uv.
pub fn block(
    width: usize,
    height: usize,
    x: usize,
    y: usize,
    size: usize,
    rgb: [f64; 3],
) -> (Image, [f64; 2]) {
    let mut image = Image::constant(width, height, [0.0; 3]);
    for j in y..y + size {
        for i in x..x + size {
            image.set(i, j, rgb);
        }
    }
    let half = size as f64 / 2.0;
    let centre = [
        (x as f64 + half) / width as f64,
        (y as f64 + half) / height as f64,
    ];
    (image, centre)
}

/// How far `image`'s centroid is from `uv`, in its own texels (the larger axis).
pub fn centroid_error(image: &Image, uv: [f64; 2]) -> f64 {
    let [u, v] = centroid(image);
    ((u - uv[0]) * image.width as f64)
        .abs()
        .max(((v - uv[1]) * image.height as f64).abs())
}

/// The light in `image` relative to one texel of value 1 in an input `width` x `height`:
/// the sum of its texels, each weighted by its area in input texels. A level with a DC
/// gain of 1 keeps an impulse's light when the light it passes does not depend on where
/// the impulse is.
pub fn light(image: &Image, width: usize, height: usize) -> f64 {
    let area = (width * height) as f64 / (image.width * image.height) as f64;
    image.texels.iter().map(|t| t[0]).sum::<f64>() * area
}

/// The response's centre of mass, in uv.
pub fn centroid(image: &Image) -> [f64; 2] {
    let (mut sx, mut sy, mut total) = (0.0, 0.0, 0.0);
    for y in 0..image.height {
        for x in 0..image.width {
            let v = image.get(x, y)[0];
            sx += v * (x as f64 + 0.5) / image.width as f64;
            sy += v * (y as f64 + 0.5) / image.height as f64;
            total += v;
        }
    }
    [sx / total, sy / total]
}

/// The largest difference between two images of one size, over the first's largest value.
pub fn relative_difference(a: &Image, b: &Image) -> f64 {
    assert_eq!((a.width, a.height), (b.width, b.height));
    let peak = a.max_channel();
    a.texels
        .iter()
        .zip(&b.texels)
        .map(|(p, q)| (p[0] - q[0]).abs())
        .fold(0.0, f64::max)
        / peak
}

/// How far a response centred on texel (`cx`, `cy`) is from round: for each contour at
/// 2^-5, 2^-6, ..., 2^-12 of the peak, the radius where the mean of the four diagonal
/// profiles crosses it against where the mean of the four axis profiles does (each found
/// by linear interpolation between texels), as max |r_diagonal / r_axis - 1|. Brighter
/// contours lie within three texels of the centre, where the finest level's peak is too
/// narrow for the grid to resolve a radius; the glow is in the dimmer ones.
pub fn anisotropy(image: &Image, cx: usize, cy: usize) -> f64 {
    let peak = image.get(cx, cy)[0];
    let profile = |directions: [(i64, i64); 4]| -> Vec<f64> {
        let mut values = Vec::new();
        for k in 0.. {
            let mut sum = 0.0;
            for (dx, dy) in directions {
                let (x, y) = (cx as i64 + k * dx, cy as i64 + k * dy);
                if x < 0 || y < 0 || x >= image.width as i64 || y >= image.height as i64 {
                    return values;
                }
                sum += image.get(x as usize, y as usize)[0];
            }
            values.push(sum / 4.0);
        }
        values
    };
    let axis = profile([(1, 0), (-1, 0), (0, 1), (0, -1)]);
    let diagonal = profile([(1, 1), (-1, 1), (1, -1), (-1, -1)]);
    let crossing = |values: &[f64], spacing: f64, level: f64| -> Option<f64> {
        let k = values.iter().position(|&v| v < level)?;
        let (a, b) = (values[k - 1], values[k]);
        Some(spacing * ((k - 1) as f64 + (a - level) / (a - b)))
    };
    let mut worst = 0.0f64;
    for n in 5..=12 {
        let level = peak * 0.5f64.powi(n);
        let (Some(ra), Some(rd)) = (
            crossing(&axis, 1.0, level),
            crossing(&diagonal, 2f64.sqrt(), level),
        ) else {
            panic!(
                "the response does not fall to 1/{} of its peak inside the image",
                1 << n
            );
        };
        worst = worst.max((rd / ra - 1.0).abs());
    }
    worst
}
