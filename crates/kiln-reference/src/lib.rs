//! CPU ground truth for Kiln's GPU techniques: everything in f64, from the published
//! formulas, so a GPU result can be measured against it.
//!
//! - [`tonemap`]: the display tone curves and the color helpers around them, as the
//!   tonemap pass applies them.
//! - [`bloom`]: the bloom chain's downsamples and upsamples, with the GPU's texture
//!   addressing, and the measures of its DC gain, light, symmetry and isotropy.
//! - [`brdf`]: the forward pass's Cook-Torrance + Lambert BRDF, and its directional albedo
//!   by quadrature.
//! - [`irradiance`]: diffuse irradiance of an equirectangular radiance map, exactly and by
//!   nine spherical-harmonic coefficients.
//! - [`camera`]: primary rays of a pinhole camera, without projection matrices.
//! - [`exposure`]: exposure from an incident-light meter reading.
//! - [`quadrature`]: the deterministic integration rules the others use.

pub mod bloom;
pub mod brdf;
pub mod camera;
pub mod exposure;
pub mod irradiance;
pub mod quadrature;
pub mod tonemap;
