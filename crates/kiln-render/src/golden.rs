//! Comparing a rendered frame with its golden image. An RMSE hides small real changes (a
//! few dozen pixels appearing moves it by well under one step), so the criterion is the
//! largest per-channel difference together with the number of pixels that differ at all.
//!
//! Lavapipe renders the same frame to the same bytes (its run-to-run noise is exactly 0),
//! so there the criterion is exact. Other adapters round differently; for them a pixel may
//! be off by a few steps where a triangle edge or a filtered sample lands elsewhere, but
//! only on a small share of the frame.

/// How two 8-bit RGBA images of one size differ.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ImageDiff {
    /// The largest difference of any channel of any pixel, in 8-bit steps.
    pub max_channel: u8,
    /// Pixels with any channel different.
    pub differing_pixels: usize,
    pub pixels: usize,
}

pub fn diff(expected: &[u8], actual: &[u8]) -> ImageDiff {
    assert_eq!(expected.len(), actual.len(), "images of different sizes");
    let mut max_channel = 0u8;
    let mut differing_pixels = 0usize;
    for (e, a) in expected.chunks_exact(4).zip(actual.chunks_exact(4)) {
        let worst = e
            .iter()
            .zip(a)
            .map(|(x, y)| x.abs_diff(*y))
            .max()
            .unwrap_or(0);
        max_channel = max_channel.max(worst);
        differing_pixels += usize::from(worst > 0);
    }
    ImageDiff {
        max_channel,
        differing_pixels,
        pixels: expected.len() / 4,
    }
}

/// What a frame may differ from its golden by.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    pub max_channel: u8,
    /// The share of the frame's pixels that may differ at all.
    pub differing_share: f64,
}

impl Tolerance {
    /// Bit-exact: the frame must be its golden.
    pub const EXACT: Tolerance = Tolerance {
        max_channel: 0,
        differing_share: 0.0,
    };

    /// For adapters other than lavapipe: 2 steps covers a rounding difference in shading
    /// or in the sRGB encode; a thousandth of the frame covers edge pixels that rasterize
    /// to the other side. Not yet measured on such an adapter.
    pub const OTHER_ADAPTERS: Tolerance = Tolerance {
        max_channel: 2,
        differing_share: 1e-3,
    };

    /// The tolerance for frames rendered on `info`.
    pub fn for_adapter(info: &wgpu::AdapterInfo) -> Tolerance {
        if info.device_type == wgpu::DeviceType::Cpu && info.name.contains("llvmpipe") {
            Tolerance::EXACT
        } else {
            Tolerance::OTHER_ADAPTERS
        }
    }

    pub fn accepts(&self, d: &ImageDiff) -> bool {
        d.max_channel <= self.max_channel
            && d.differing_pixels as f64 <= self.differing_share * d.pixels as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(width: usize, height: usize) -> Vec<u8> {
        (0..width * height * 4)
            .map(|i| ((i * 7919) % 251) as u8)
            .collect()
    }

    #[test]
    fn forty_nine_pixels_moved_by_forty_steps_fail_every_tolerance() {
        // The size of a change this repository once made unnoticed: 49 pixels of goggle
        // lenses appearing in a 320x180 frame.
        let golden = frame(320, 180);
        let mut changed = golden.clone();
        for p in 0..49 {
            let i = (p * 997 % (320 * 180)) * 4;
            changed[i] = changed[i].wrapping_add(40);
        }
        let d = diff(&golden, &changed);
        assert_eq!(d.differing_pixels, 49);
        assert!(d.max_channel >= 40);
        assert!(!Tolerance::EXACT.accepts(&d));
        assert!(!Tolerance::OTHER_ADAPTERS.accepts(&d));
    }

    #[test]
    fn one_step_on_one_pixel_fails_exact_and_passes_other_adapters() {
        let golden = frame(320, 180);
        let mut changed = golden.clone();
        changed[4 * 1000 + 2] ^= 1;
        let d = diff(&golden, &changed);
        assert_eq!((d.max_channel, d.differing_pixels), (1, 1));
        assert!(!Tolerance::EXACT.accepts(&d));
        assert!(Tolerance::OTHER_ADAPTERS.accepts(&d));
        assert!(Tolerance::EXACT.accepts(&diff(&golden, &golden)));
    }
}
