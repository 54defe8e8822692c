//! Comparing a rendered frame with its golden image. An RMSE hides small real changes (a
//! few dozen pixels appearing moves it by well under one step), so the criterion is the
//! largest per-channel difference together with the number of pixels that differ at all.
//!
//! Lavapipe renders the same frame to the same bytes (its run-to-run noise is exactly 0),
//! so on the machine that made a golden the criterion is exact. It compiles shaders for
//! the host CPU, though, and CPUs differ in how they round: the goldens made on one 2-core
//! cloud machine came out 1 step off in 569 to 2,295 of 57,600 pixels on another with the
//! same driver (llvmpipe, LLVM 15.0.6, 256 bits). So each golden records the CPU and
//! driver that made it ([`renderer_identity`]), exact there and within 1 step on a small
//! share of the frame elsewhere. Other adapters round differently again; for them a pixel
//! may be off by a few steps where a triangle edge or a filtered sample lands elsewhere,
//! but only on a small share of the frame.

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

    /// For lavapipe on another CPU than the golden's: 1 step, on at most 5% of the
    /// pixels. Measured on another machine than the goldens': 1 step, on 1.0% to 4.0% of
    /// the pixels of all 17 goldens.
    pub const LAVAPIPE_ELSEWHERE: Tolerance = Tolerance {
        max_channel: 1,
        differing_share: 0.05,
    };

    /// The tolerance for frames rendered on `info` against a golden made on `made_on`
    /// (a [`renderer_identity`]; `None` when its maker was not recorded).
    pub fn for_golden(info: &wgpu::AdapterInfo, made_on: Option<&str>) -> Tolerance {
        if !(info.device_type == wgpu::DeviceType::Cpu && info.name.contains("llvmpipe")) {
            Tolerance::OTHER_ADAPTERS
        } else if made_on == Some(renderer_identity(info).as_str()) {
            Tolerance::EXACT
        } else {
            Tolerance::LAVAPIPE_ELSEWHERE
        }
    }

    pub fn accepts(&self, d: &ImageDiff) -> bool {
        d.max_channel <= self.max_channel
            && d.differing_pixels as f64 <= self.differing_share * d.pixels as f64
    }
}

/// The CPU and driver a frame is rendered with, as a golden records it: llvmpipe's output
/// depends on both.
pub fn renderer_identity(info: &wgpu::AdapterInfo) -> String {
    format!("{}; {} {}", cpu_identity(), info.driver, info.driver_info)
}

/// The CPU's vendor, model name, family and model, from `/proc/cpuinfo` (`unknown CPU`
/// where there is none).
fn cpu_identity() -> String {
    let info = std::fs::read_to_string("/proc/cpuinfo").unwrap_or_default();
    let field = |key: &str| {
        info.lines()
            .find(|l| l.split(':').next().is_some_and(|k| k.trim() == key))
            .and_then(|l| l.split_once(':'))
            .map(|(_, v)| v.trim().to_string())
    };
    match (field("vendor_id"), field("model name")) {
        (Some(vendor), Some(model)) => format!(
            "{vendor} {model} (family {}, model {})",
            field("cpu family").unwrap_or_default(),
            field("model").unwrap_or_default()
        ),
        _ => String::from("unknown CPU"),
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
        assert!(!Tolerance::LAVAPIPE_ELSEWHERE.accepts(&d));
    }

    /// `changed` steps added to the first channel of every `every`-th pixel.
    fn spread(golden: &[u8], every: usize, steps: u8) -> ImageDiff {
        let mut changed = golden.to_vec();
        for px in (0..golden.len() / 4).step_by(every) {
            changed[4 * px] = changed[4 * px].wrapping_add(steps);
        }
        diff(golden, &changed)
    }

    #[test]
    fn another_cpu_may_move_a_few_percent_of_the_pixels_by_one_step_and_no_more() {
        let golden = frame(320, 180);
        // What another CPU did to forward_plus on the courtyard: 2,005 pixels, 1 step.
        let measured = spread(&golden, 57_600 / 2_005, 1);
        assert!(measured.differing_pixels >= 2_005);
        assert!(Tolerance::LAVAPIPE_ELSEWHERE.accepts(&measured));
        assert!(!Tolerance::EXACT.accepts(&measured));
        // One step on a tenth of the frame, or two steps on one pixel, is a change.
        assert!(!Tolerance::LAVAPIPE_ELSEWHERE.accepts(&spread(&golden, 10, 1)));
        let mut two_steps = golden.clone();
        two_steps[4 * 1000] = two_steps[4 * 1000].wrapping_add(2);
        assert!(!Tolerance::LAVAPIPE_ELSEWHERE.accepts(&diff(&golden, &two_steps)));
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
