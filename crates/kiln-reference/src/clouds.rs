//! Volumetric clouds in f64: the noise of `shaders/common/cloud_noise.wgsl` evaluated at
//! every sample, the layer's extinction field, and a converged march of a view ray through
//! it towards the sun.
//!
//! - [`noise`]: tileable Perlin and Worley noise and the channels built from them.
//! - [`layer`]: the extinction field of the scene's cloud layer.
//! - [`march`]: the single-scattering integral with Wrenninge's octaves and a dual-lobe
//!   Henyey–Greenstein phase.

pub mod layer;
pub mod march;
pub mod noise;

/// Σ (got − want)² / Σ want²: the squared error relative to the reference's own energy,
/// over paired samples. 0 when both are 0.
pub fn relative_mse(pairs: impl IntoIterator<Item = (f64, f64)>) -> f64 {
    let (mut error, mut energy) = (0.0, 0.0);
    for (got, want) in pairs {
        error += (got - want) * (got - want);
        energy += want * want;
    }
    if energy == 0.0 {
        return if error == 0.0 { 0.0 } else { f64::INFINITY };
    }
    error / energy
}
