//! The bloom chain of `shaders/bloom.wgsl` in f64: Jimenez's down/up chain (Call of Duty:
//! Advanced Warfare, SIGGRAPH 2014), on images of any size, with the GPU's texture
//! addressing emulated exactly (texel centres at half-integers, clamp-to-edge bilinear
//! filtering, each level ceil(n / 2^k) texels wide as kiln-graph sizes `Scaled(2^-k)`).
//!
//! - [`image`]: f64 RGB images.
//! - [`sampling`]: clamp-to-edge bilinear filtering, from the tent definition.
//! - [`filters`]: the 13-tap downsample as its five boxes (with the Karis average) and the
//!   tent upsample, their places and weights as data, so a test can move or reweigh one.
//! - [`chain`]: the levels, down then up, and their sizes.
//! - [`measure`]: the properties the chain must have: DC gain, an impulse's light wherever it
//!   is, centroid, mirror symmetry, isotropy; and their bounds.

pub mod chain;
pub mod filters;
pub mod image;
pub mod measure;
pub mod sampling;

pub use chain::{BloomChain, Levels, level_size};
pub use filters::{DownFilter, UpFilter};
pub use image::Image;
