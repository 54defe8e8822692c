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
//! - [`clouds`]: the cloud noise and layer in f64, and a converged march through them.
//! - [`camera`]: primary rays of a pinhole camera, without projection matrices.
//! - [`exposure`]: exposure from an incident-light meter reading.
//! - [`quadrature`]: the deterministic integration rules the others use.
//! - [`triangles`], [`watertight`], [`bvh`], [`surface`]: a scene's triangles in world
//!   space, and closest-hit and any-hit ray casts against them through a BVH.
//! - [`ao`]: ray-traced ambient occlusion with XeGTAO's falloff, and its error metrics.
//! - [`shadows`]: the sun's visibility by shadow rays, with a penumbra band, and the
//!   misclassification metric.
//! - [`hemisphere`]: stratified cosine-weighted directions.
//! - [`sky`]: a planet's atmosphere (Rayleigh, Mie, ozone) and the single and multiple
//!   scattering of its view rays.
//! - [`skinning`]: skinned and morphed glTF meshes posed at a time, read from the file
//!   itself.
//! - [`fog`]: exponential height fog, its optical depth in closed form, the
//!   Henyey–Greenstein phase and the single-scattering march of a view ray through it.
//!
//! Pixels follow one convention throughout: pixel (x, y) of a `width` x `height` image has
//! its center at (x + 0.5, y + 0.5), rows from the top, and its primary ray is
//! [`camera::Pinhole::ray`] through that center.

pub mod ao;
pub mod bloom;
pub mod brdf;
pub mod bvh;
pub mod camera;
pub mod clouds;
pub mod exposure;
pub mod fog;
pub mod hemisphere;
pub mod irradiance;
mod parallel;
pub mod quadrature;
pub mod shadows;
pub mod skinning;
pub mod sky;
pub mod surface;
pub mod tonemap;
pub mod triangles;
pub mod watertight;
