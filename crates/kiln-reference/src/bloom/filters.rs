//! The two filters of the chain, as taps and weights.
//!
//! The downsample is Jimenez's 13 taps: bilinear samples at offsets 0, +-1 and +-2 source
//! texels, arranged as five overlapping 2x2 groups. The inner group (+-1) weighs 1/2, the
//! four outer ones (corners of the 5x5 grid of offsets 0, +-2) 1/8 each. Each group is the
//! mean of its four taps, so the filter sums to 1.
//!
//! The upsample is a 3x3 tent, weights (1 2 1) x (1 2 1) / 16, its taps `radius` texels of
//! the coarser level apart, blended with the down level of the same size.

use super::image::Image;
use super::sampling::{bilinear_clamp, texel_centre_uv};

/// Taps (four in Jimenez's filter), averaged, then weighted.
#[derive(Clone, Debug, PartialEq)]
pub struct Group {
    pub weight: f64,
    /// Offsets from the destination texel's centre, in source texels.
    pub taps: Vec<[f64; 2]>,
}

#[derive(Clone, Debug, PartialEq)]
pub struct DownFilter {
    pub groups: Vec<Group>,
}

impl DownFilter {
    /// Jimenez's 13-tap downsample.
    pub fn jimenez() -> DownFilter {
        let quad =
            |x0: f64, y0: f64, d: f64| vec![[x0, y0], [x0 + d, y0], [x0, y0 + d], [x0 + d, y0 + d]];
        DownFilter {
            groups: vec![
                Group {
                    weight: 0.5,
                    taps: quad(-1.0, -1.0, 2.0),
                },
                Group {
                    weight: 0.125,
                    taps: quad(-2.0, -2.0, 2.0),
                },
                Group {
                    weight: 0.125,
                    taps: quad(0.0, -2.0, 2.0),
                },
                Group {
                    weight: 0.125,
                    taps: quad(-2.0, 0.0, 2.0),
                },
                Group {
                    weight: 0.125,
                    taps: quad(0.0, 0.0, 2.0),
                },
            ],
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

/// `source` filtered down to `width` x `height`. With `karis`, each group's weight is
/// multiplied by 1 / (1 + luminance of its mean), and the weights renormalised.
pub fn downsample(
    source: &Image,
    width: usize,
    height: usize,
    filter: &DownFilter,
    karis: bool,
) -> Image {
    let mut out = Image::constant(width, height, [0.0; 3]);
    for y in 0..height {
        for x in 0..width {
            let cx = texel_centre_uv(x, width) * source.width as f64;
            let cy = texel_centre_uv(y, height) * source.height as f64;
            let mut sum = [0.0; 3];
            let mut total = 0.0;
            for group in &filter.groups {
                let mut mean = [0.0; 3];
                let n = group.taps.len() as f64;
                for [dx, dy] in &group.taps {
                    let s = bilinear_clamp(source, cx + dx, cy + dy);
                    for c in 0..3 {
                        mean[c] += s[c] / n;
                    }
                }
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
