//! How far a frame is from a reference: FLIP (NVIDIA's perceptual error, through the
//! `nv-flip` bindings of the authors' library), PSNR on the 8-bit frames, and relMSE on
//! linear HDR values.

use serde::Serialize;

/// An 8-bit sRGB-encoded RGBA frame, as a graph's output is read back.
#[derive(Clone, Debug, PartialEq)]
pub struct Rgba8Frame {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

impl Rgba8Frame {
    pub fn rgb(&self) -> Vec<u8> {
        self.rgba
            .chunks_exact(4)
            .flat_map(|p| [p[0], p[1], p[2]])
            .collect()
    }
}

/// Linear HDR values, RGB per pixel.
#[derive(Clone, Debug, PartialEq)]
pub struct HdrFrame {
    pub width: u32,
    pub height: u32,
    pub rgb: Vec<f32>,
}

/// FLIP's error over a frame: each pixel's error in 0..=1, and its summary.
#[derive(Clone, Debug, Serialize)]
pub struct Flip {
    pub mean: f64,
    /// Weighted quartiles, as FLIP's own tool reports them.
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
    pub max: f64,
    #[serde(skip)]
    pub map: Vec<f32>,
}

/// The pixels per degree of visual angle FLIP assumes: a 0.7 m view of a 0.7 m wide 4K
/// monitor, the authors' default.
pub const PIXELS_PER_DEGREE: f32 = nv_flip::DEFAULT_PIXELS_PER_DEGREE;

fn same_size(a: (u32, u32), b: (u32, u32)) -> Result<(), String> {
    if a == b {
        Ok(())
    } else {
        Err(format!(
            "the frames differ in size: {}x{} and {}x{}",
            a.0, a.1, b.0, b.1
        ))
    }
}

/// FLIP of `test` against `reference` (LDR FLIP, on the sRGB-encoded frames).
pub fn flip(reference: &Rgba8Frame, test: &Rgba8Frame) -> Result<Flip, String> {
    same_size(
        (reference.width, reference.height),
        (test.width, test.height),
    )?;
    let image = |f: &Rgba8Frame| nv_flip::FlipImageRgb8::with_data(f.width, f.height, &f.rgb());
    let map = nv_flip::flip(image(reference), image(test), PIXELS_PER_DEGREE);
    let mut pool = nv_flip::FlipPool::from_image(&map);
    let map = map.to_vec();
    Ok(Flip {
        mean: pool.mean() as f64,
        q1: pool.get_percentile(0.25, true) as f64,
        median: pool.get_percentile(0.5, true) as f64,
        q3: pool.get_percentile(0.75, true) as f64,
        // From the map: the pool's maximum starts at the smallest positive float, not 0.
        max: map.iter().copied().fold(0.0f32, f32::max) as f64,
        map,
    })
}

/// Peak signal-to-noise ratio in dB over the RGB channels of two 8-bit frames; infinite
/// when they are equal.
pub fn psnr(reference: &Rgba8Frame, test: &Rgba8Frame) -> Result<f64, String> {
    same_size(
        (reference.width, reference.height),
        (test.width, test.height),
    )?;
    let (a, b) = (reference.rgb(), test.rgb());
    let squared: f64 = a
        .iter()
        .zip(&b)
        .map(|(&x, &y)| (x as f64 - y as f64).powi(2))
        .sum();
    let mse = squared / a.len().max(1) as f64;
    Ok(if mse == 0.0 {
        f64::INFINITY
    } else {
        10.0 * (255.0f64 * 255.0 / mse).log10()
    })
}

/// relMSE = mean((t − r)² / (r² + 0.01)) over every pixel and channel of linear HDR
/// values: the squared error relative to the reference's own brightness, with 0.01 keeping
/// black pixels from dividing by zero.
pub fn rel_mse(reference: &HdrFrame, test: &HdrFrame) -> Result<f64, String> {
    same_size(
        (reference.width, reference.height),
        (test.width, test.height),
    )?;
    let sum: f64 = reference
        .rgb
        .iter()
        .zip(&test.rgb)
        .map(|(&r, &t)| {
            let (r, t) = (r as f64, t as f64);
            (t - r).powi(2) / (r * r + 0.01)
        })
        .sum();
    Ok(sum / reference.rgb.len().max(1) as f64)
}

/// Per pixel, the largest difference of the RGB channels in 8-bit steps.
pub fn step_difference(reference: &Rgba8Frame, test: &Rgba8Frame) -> Result<Vec<u8>, String> {
    same_size(
        (reference.width, reference.height),
        (test.width, test.height),
    )?;
    Ok(reference
        .rgba
        .chunks_exact(4)
        .zip(test.rgba.chunks_exact(4))
        .map(|(a, b)| (0..3).map(|c| a[c].abs_diff(b[c])).max().unwrap_or(0))
        .collect())
}
