//! The two filters of the chain.
//!
//! The downsample is Jimenez's 13 taps. At an exact 2:1 step each of its bilinear taps
//! lands on a texel corner and averages 2x2 texels, so its five groups of four taps are five
//! 4x4 boxes of source texels: the inner one, centred on the destination texel, weighs 1/2,
//! the four centred one texel diagonally off it 1/8 each. Where a level is not half the one
//! before (odd sizes), the taps would land elsewhere, on texel centres near the middle of the
//! image, and the taps' kernel is zero there at every other texel: an impulse would pass a
//! tenth of its light at some positions and all of it at others. So the boxes are the
//! definition, in destination texels: each source texel is weighted by the area it shares
//! with a box two destination texels wide, centred on the destination texel or half a texel
//! diagonally off it. That is the 13 taps at 2:1, and at any size the boxes of neighbouring
//! destination texels tile the source twice over, so an impulse passes the same light
//! wherever it is.
//!
//! The upsample is a 3x3 tent, weights (1 2 1) x (1 2 1) / 16, of bilinear taps `radius`
//! texels of the coarser level apart, blended with the down level of the same size.

use super::image::Image;
use super::sampling::{bilinear_clamp, texel_centre_uv};

/// A box of source texels, its weight and its centre's offset from the destination texel's
/// centre, in destination texels.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    pub weight: f64,
    pub centre: [f64; 2],
}

#[derive(Clone, Debug, PartialEq)]
pub struct DownFilter {
    pub groups: Vec<Group>,
    /// Half the width of each box, in destination texels (1: four source texels at a 2:1
    /// step).
    pub half_width: f64,
}

impl DownFilter {
    /// Jimenez's 13-tap downsample.
    pub fn jimenez() -> DownFilter {
        let group = |weight: f64, x: f64, y: f64| Group {
            weight,
            centre: [x, y],
        };
        DownFilter {
            groups: vec![
                group(0.5, 0.0, 0.0),
                group(0.125, -0.5, -0.5),
                group(0.125, 0.5, -0.5),
                group(0.125, -0.5, 0.5),
                group(0.125, 0.5, 0.5),
            ],
            half_width: 1.0,
        }
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct UpFilter {
    /// Offsets in units of `radius` texels of the coarser level, and weights.
    pub taps: Vec<([f64; 2], f64)>,
    /// The level is `detail_weight` times the down level of its size plus `coarse_weight`
    /// times the filtered coarser level.
    pub detail_weight: f64,
    pub coarse_weight: f64,
}

impl UpFilter {
    /// The 3x3 tent, averaged with the down level: a DC gain of 1.
    pub fn tent() -> UpFilter {
        let mut taps = Vec::new();
        for y in -1i32..=1 {
            for x in -1i32..=1 {
                let weight = f64::from((2 - x.abs()) * (2 - y.abs())) / 16.0;
                taps.push(([f64::from(x), f64::from(y)], weight));
            }
        }
        UpFilter {
            taps,
            detail_weight: 0.5,
            coarse_weight: 0.5,
        }
    }
}

/// Relative luminance of linear Rec. 709, as `common/color.wgsl`'s `luminance`.
pub fn luminance(c: [f64; 3]) -> f64 {
    0.2126 * c[0] + 0.7152 * c[1] + 0.0722 * c[2]
}

/// `source` filtered down to `width` x `height`: each group's box mean, the means weighted
/// (with `karis`, each weight multiplied by 1 / (1 + luminance of its mean)) and the
/// weights renormalised.
pub fn downsample(
    source: &Image,
    width: usize,
    height: usize,
    filter: &DownFilter,
    karis: bool,
) -> Image {
    let mut out = Image::constant(width, height, [0.0; 3]);
    // Source texels per destination texel: 2 at a 2:1 step, a little less at odd sizes.
    let rx = source.width as f64 / width as f64;
    let ry = source.height as f64 / height as f64;
    for y in 0..height {
        for x in 0..width {
            let cx = texel_centre_uv(x, width) * source.width as f64;
            let cy = texel_centre_uv(y, height) * source.height as f64;
            let mut sum = [0.0; 3];
            let mut total = 0.0;
            for group in &filter.groups {
                let [gx, gy] = group.centre;
                let mean = box_mean(
                    source,
                    [cx + gx * rx, cy + gy * ry],
                    [filter.half_width * rx, filter.half_width * ry],
                );
                let karis_weight = if karis {
                    1.0 / (1.0 + luminance(mean))
                } else {
                    1.0
                };
                let w = group.weight * karis_weight;
                for c in 0..3 {
                    sum[c] += w * mean[c];
                }
                total += w;
            }
            out.set(x, y, sum.map(|s| s / total));
        }
    }
    out
}

/// The mean of `source` over the rectangle of half-widths `h` centred at `c` (in source
/// texels): each texel weighted by the area it shares with the rectangle, texels beyond the
/// edge taking the edge texel's value (clamp to edge).
fn box_mean(source: &Image, c: [f64; 2], h: [f64; 2]) -> [f64; 3] {
    let overlap =
        |t: i64, c: f64, h: f64| ((t as f64 + 1.0).min(c + h) - (t as f64).max(c - h)).max(0.0);
    let mut sum = [0.0; 3];
    for j in ((c[1] - h[1]).floor() as i64)..=((c[1] + h[1]).floor() as i64) {
        let wy = overlap(j, c[1], h[1]);
        for i in ((c[0] - h[0]).floor() as i64)..=((c[0] + h[0]).floor() as i64) {
            let w = overlap(i, c[0], h[0]) * wy;
            if w == 0.0 {
                continue;
            }
            let texel = source.get(clamp(i, source.width), clamp(j, source.height));
            for c in 0..3 {
                sum[c] += w * texel[c];
            }
        }
    }
    sum.map(|s| s / (4.0 * h[0] * h[1]))
}

fn clamp(i: i64, n: usize) -> usize {
    i.clamp(0, n as i64 - 1) as usize
}

/// The level of `detail`'s size: `detail` blended with `coarse` filtered by `filter`, its
/// taps `radius` coarse texels apart.
pub fn upsample(coarse: &Image, detail: &Image, filter: &UpFilter, radius: f64) -> Image {
    let mut out = detail.clone();
    for y in 0..detail.height {
        for x in 0..detail.width {
            let cx = texel_centre_uv(x, detail.width) * coarse.width as f64;
            let cy = texel_centre_uv(y, detail.height) * coarse.height as f64;
            let mut tent = [0.0; 3];
            for ([dx, dy], w) in &filter.taps {
                let s = bilinear_clamp(coarse, cx + dx * radius, cy + dy * radius);
                for c in 0..3 {
                    tent[c] += w * s[c];
                }
            }
            let here = detail.get(x, y);
            out.set(
                x,
                y,
                std::array::from_fn(|c| {
                    filter.detail_weight * here[c] + filter.coarse_weight * tent[c]
                }),
            );
        }
    }
    out
}
