//! Participating media: a cloud layer and height fog.

use glam::Vec3;
use serde::Serialize;

/// A layer of clouds between two altitudes, shaped by two noise scales. The cloud pass
/// reads every field (`shaders/common/clouds.wgsl`, through the view group).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CloudLayer {
    /// Altitude of the cloud base, metres.
    pub bottom: f32,
    /// Altitude of the cloud tops, metres; above `bottom`.
    pub top: f32,
    /// How much of the shape noise becomes cloud, 0 to 1; 0 is no cloud at all.
    pub coverage: f32,
    /// Extinction inside a cloud, per metre.
    pub density: f32,
    /// Tiles of the shape noise per metre: it repeats every 1 / `shape_scale` metres, and
    /// its largest billows are a quarter of that.
    pub shape_scale: f32,
    /// Tiles of the erosion detail noise per metre.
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
