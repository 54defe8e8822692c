//! A planet's atmosphere and the light it scatters, in f64 (Hillaire 2020's model, from its
//! definitions, without lookup tables):
//!
//! - [`air`]: the atmosphere of a scene's `Sky(..)`: Rayleigh, Mie and ozone densities by
//!   altitude, and the sunlit ground.
//! - [`rays`]: straight rays through the planet: where they leave the atmosphere or meet
//!   the ground, where they cross the planet's shadow, and the pieces on which every
//!   integrand is smooth.
//! - [`scattering`]: the radiance of a view ray, per unit sun illuminance, as three
//!   separate terms: single scattering (transmittance to each point and from it to the sun,
//!   with the planet's shadow), the multiple-scattering term of Hillaire's isotropic
//!   approximation (Ψ_ms from its integrals over the sphere) and the sunlit ground.

pub mod air;
pub mod rays;
pub mod scattering;
