//! What surrounds the scene: an analytic sky, or an equirectangular HDR map.

use crate::guard::catch_panic;
use glam::Vec3;
use serde::Serialize;
use std::path::PathBuf;

/// Parameters of an analytic daylight sky: a physical atmosphere (`crate::atmosphere`). The sun's direction comes
/// from the scene's directional light.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Sky {
    /// Haze: 2 is a clear day, 10 is hazy.
    pub turbidity: f32,
    /// Linear RGB reflectance of the ground below the horizon.
    pub ground_albedo: Vec3,
    /// Multiplier on the sky's radiance.
    pub intensity: f32,
}

impl Default for Sky {
    fn default() -> Self {
        Sky {
            turbidity: 2.5,
            ground_albedo: Vec3::splat(0.3),
            intensity: 1.0,
        }
    }
}

/// Levels of a map's specular chain that are prefiltered with the GGX lobe (perceptual
/// roughness 0.2, 0.4, ..., 1); level 0, roughness 0, is the map itself.
pub const PREFILTERED_LEVELS: usize = 5;

/// GGX samples per texel of each prefiltered level when the scene names none. Filtered
/// importance sampling reads each sample from the box mip whose texels match its share of
/// the lobe, so few give a smooth result; the narrow lobes of the large first levels need
/// fewest, and those levels hold most of the texels.
pub const DEFAULT_PREFILTER_SAMPLES: [u32; PREFILTERED_LEVELS] = [16, 32, 48, 48, 48];

/// The most samples per texel a scene may ask for: 1024 on every level of a 1k map is
/// 179 million lookups, seconds on a software rasterizer and past what any level needs.
pub const MAX_PREFILTER_SAMPLES: u32 = 1024;

/// An equirectangular (latitude-longitude) radiance map.
#[derive(Clone, PartialEq)]
pub struct EnvironmentMap {
    pub path: PathBuf,
    pub width: u32,
    pub height: u32,
    /// Linear RGB radiance, `width * height` texels, rows from the top (+Y) down.
    pub rgb: Vec<[f32; 3]>,
    /// Multiplier on the map's radiance.
    pub intensity: f32,
    /// Rotation about +Y, radians.
    pub rotation: f32,
    /// GGX samples per texel of each prefiltered level of the specular chain, each from 1
    /// to `MAX_PREFILTER_SAMPLES`.
    pub prefilter_samples: [u32; PREFILTERED_LEVELS],
}

impl std::fmt::Debug for EnvironmentMap {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EnvironmentMap")
            .field("path", &self.path)
            .field("width", &self.width)
            .field("height", &self.height)
            .field("intensity", &self.intensity)
            .field("rotation", &self.rotation)
            .field("prefilter_samples", &self.prefilter_samples)
            .finish_non_exhaustive()
    }
}

impl EnvironmentMap {
    /// The texel at column `x`, row `y`. Panics outside the map.
    pub fn texel(&self, x: u32, y: u32) -> [f32; 3] {
        self.rgb[(y * self.width + x) as usize]
    }

    /// The largest luminance (Rec. 709 weights) in the map.
    pub fn peak_luminance(&self) -> f32 {
        self.rgb
            .iter()
            .map(|[r, g, b]| 0.2126 * r + 0.7152 * g + 0.0722 * b)
            .fold(0.0, f32::max)
    }
}

#[derive(Clone, Debug, PartialEq)]
pub enum Environment {
    Sky(Sky),
    Map(EnvironmentMap),
}

/// Decodes Radiance `.hdr` bytes into f32 RGB. The error is a message for the caller to put
/// in context.
pub fn decode_hdr(bytes: &[u8]) -> Result<(u32, u32, Vec<[f32; 3]>), String> {
    let decoded =
        catch_panic(|| image::load_from_memory_with_format(bytes, image::ImageFormat::Hdr))
            .map_err(|panic| format!("the decoder failed: {panic}"))?
            .map_err(|e| e.to_string())?;
    let rgb = decoded.into_rgb32f();
    let (w, h) = (rgb.width(), rgb.height());
    let texels = rgb.pixels().map(|p| p.0).collect();
    Ok((w, h, texels))
}
