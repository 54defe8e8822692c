//! Participating media: a cloud layer and height fog.

use glam::Vec3;
use serde::Serialize;

/// A layer of clouds between two altitudes, shaped by two noise scales.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CloudLayer {
    /// Altitude of the cloud base, metres.
    pub bottom: f32,
    /// Altitude of the cloud tops, metres; above `bottom`.
    pub top: f32,
    /// Fraction of the sky covered, 0 to 1.
    pub coverage: f32,
    /// Extinction inside a cloud, per metre.
    pub density: f32,
    /// Frequency of the large shape noise, cycles per metre.
    pub shape_scale: f32,
    /// Frequency of the erosion detail noise, cycles per metre.
    pub detail_scale: f32,
}

/// Exponential height fog: density(h) = density * exp(-height_falloff * (h - base_height)).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Fog {
    /// Extinction at `base_height`, per metre.
    pub density: f32,
    /// Per metre; 0 is uniform fog.
    pub height_falloff: f32,
    /// Height where the density is `density`, metres.
    pub base_height: f32,
    /// Single-scattering albedo, linear RGB, 0 to 1.
    pub albedo: Vec3,
}
