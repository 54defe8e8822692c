//! The comparison's pictures: each frame, the frames side by side, FLIP's error map and the
//! |difference| heatmap, both through FLIP's magma colour map.

use crate::metrics::Rgba8Frame;
use std::path::Path;

/// Differences of this many 8-bit steps or more show at the top of the heatmap's scale.
pub const HEATMAP_FULL_SCALE_STEPS: f32 = 32.0;

fn write_rgb(path: &Path, width: u32, height: u32, rgb: &[u8]) -> Result<(), String> {
    image::save_buffer(path, rgb, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| format!("cannot write `{}`: {e}", path.display()))
}

pub fn write_frame(path: &Path, frame: &Rgba8Frame) -> Result<(), String> {
    write_rgb(path, frame.width, frame.height, &frame.rgb())
}

/// Values in 0..=1 per pixel, through the magma colour map.
fn magma(width: u32, height: u32, values: &[f32]) -> Vec<u8> {
    nv_flip::FlipImageFloat::with_data(width, height, values)
        .apply_color_lut(&nv_flip::magma_lut())
        .to_vec()
}

pub fn write_flip_map(path: &Path, width: u32, height: u32, map: &[f32]) -> Result<(), String> {
    write_rgb(path, width, height, &magma(width, height, map))
}

/// The |difference| heatmap as RGB: `steps` is, per pixel, the largest channel difference
/// in 8-bit steps (`metrics::step_difference`).
pub fn heatmap_rgb(width: u32, height: u32, steps: &[u8]) -> Vec<u8> {
    let values: Vec<f32> = steps
        .iter()
        .map(|&s| (s as f32 / HEATMAP_FULL_SCALE_STEPS).min(1.0))
        .collect();
    magma(width, height, &values)
}

pub fn write_heatmap(path: &Path, width: u32, height: u32, steps: &[u8]) -> Result<(), String> {
    write_rgb(path, width, height, &heatmap_rgb(width, height, steps))
}

/// The frames left to right, 4 dark pixels apart; all must be of one height.
pub fn write_side_by_side(path: &Path, frames: &[&Rgba8Frame]) -> Result<(), String> {
    const GAP: u32 = 4;
    let height = frames.first().map_or(0, |f| f.height);
    if frames.iter().any(|f| f.height != height) {
        return Err("the frames differ in height".into());
    }
    let width: u32 =
        frames.iter().map(|f| f.width).sum::<u32>() + GAP * (frames.len() as u32).saturating_sub(1);
    let mut rgb = vec![24u8; (width * height * 3) as usize];
    let mut x0 = 0;
    for f in frames {
        for y in 0..f.height {
            for x in 0..f.width {
                let from = ((y * f.width + x) * 4) as usize;
                let to = ((y * width + x0 + x) * 3) as usize;
                rgb[to..to + 3].copy_from_slice(&f.rgba[from..from + 3]);
            }
        }
        x0 += f.width + GAP;
    }
    write_rgb(path, width, height, &rgb)
}
