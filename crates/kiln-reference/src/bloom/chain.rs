//! The whole chain: `levels` downsamples from the input, then `levels - 1` upsamples back
//! to the first level's size, as forward_plus.graph.ron's `bloom_down_*` and `bloom_up_*`.

use super::filters::{DownFilter, UpFilter, downsample, upsample};
use super::image::Image;

/// The largest finite half float: the levels are Rgba16Float.
const HALF_MAX: f64 = 65504.0;

#[derive(Clone, Debug, PartialEq)]
pub struct BloomChain {
    /// Down levels (forward_plus: 5).
    pub levels: usize,
    /// The upsample's tap spacing, in texels of the coarser level (forward_plus: 0.85).
    pub radius: f64,
    /// The Karis average on the first downsample (forward_plus: on).
    pub karis: bool,
    /// Input texels with a non-finite channel are black, negative channels 0 and channels
    /// above the half-float maximum that maximum, as the first downsample loads them. Off
    /// only to show what it prevents.
    pub sanitize: bool,
    pub down: DownFilter,
    pub up: UpFilter,
}

impl BloomChain {
    /// forward_plus's chain.
    pub fn forward_plus() -> BloomChain {
        BloomChain {
            levels: 5,
            radius: 0.85,
            karis: true,
            sanitize: true,
            down: DownFilter::jimenez(),
            up: UpFilter::tent(),
        }
    }

    pub fn run(&self, input: &Image) -> Levels {
        let source = if self.sanitize {
            sanitized(input)
        } else {
            input.clone()
        };
        let mut down: Vec<Image> = Vec::with_capacity(self.levels);
        for k in 1..=self.levels {
            let from = down.last().unwrap_or(&source);
            let (w, h) = (level_size(input.width, k), level_size(input.height, k));
            down.push(downsample(from, w, h, &self.down, self.karis && k == 1));
        }
        let mut up: Vec<Image> = Vec::with_capacity(self.levels.saturating_sub(1));
        for k in (1..self.levels).rev() {
            let coarse = up.last().unwrap_or(&down[k]);
            up.push(upsample(coarse, &down[k - 1], &self.up, self.radius));
        }
        up.reverse();
        Levels { down, up }
    }
}

/// The chain's levels: `down[k]` is `bloom_{k+1}`, `up[k]` is `bloom_up_{k+1}`.
#[derive(Clone, Debug)]
pub struct Levels {
    pub down: Vec<Image>,
    pub up: Vec<Image>,
}

impl Levels {
    /// What the tonemap reads: the last upsample, or the only level.
    pub fn result(&self) -> &Image {
        self.up.first().unwrap_or(&self.down[0])
    }
}

/// Texels along one axis of level `k` of an input `n` wide: kiln-graph sizes `Scaled(f)`
/// as ceil(n * f), at least 1, and the levels are `Scaled(2^-k)`.
pub fn level_size(n: usize, k: usize) -> usize {
    ((n as f64) * 0.5f64.powi(k as i32)).ceil().max(1.0) as usize
}

fn sanitized(input: &Image) -> Image {
    let mut out = input.clone();
    for t in &mut out.texels {
        *t = if t.iter().all(|c| c.is_finite()) {
            t.map(|c| c.clamp(0.0, HALF_MAX))
        } else {
            [0.0; 3]
        };
    }
    out
}
