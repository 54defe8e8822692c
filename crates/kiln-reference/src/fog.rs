//! Exponential height fog and the light it scatters, in f64.
//!
//! - [`height`]: the medium, density(h) = density · exp(−falloff · (h − base)), and the
//!   optical depth of a straight segment through it in closed form.
//! - [`phase`]: the Henyey–Greenstein phase function.
//! - [`march`]: the radiance a view ray gathers through the fog from the sun and point
//!   lights, by quadrature of the single-scattering integral, with exact shadow rays.

pub mod height;
pub mod march;
pub mod phase;
