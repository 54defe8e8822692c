//! The planet and atmosphere an analytic `Sky` stands for: the one set of physical
//! coefficients that the sky pass renders and the CPU reference integrates. Lengths are in
//! metres, coefficients per metre, per RGB channel (680, 550 and 440 nm).
//!
//! The values are Earth's as Hillaire (2020) gives them, with two scene inputs: the Mie
//! haze scales with the sky's turbidity, and the ground reflects with its albedo.

use crate::environment::Sky;
use glam::Vec3;
use serde::Serialize;

/// A spherical planet with an atmosphere of three constituents. Each density is a function
/// of the altitude h above the ground alone:
/// - Rayleigh: exp(−h / rayleigh_scale_height), scattering only.
/// - Mie: exp(−h / mie_scale_height), scattering and absorbing.
/// - ozone: a tent, 1 at `ozone_center` and 0 at `ozone_center ± ozone_half_width`,
///   absorbing only.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Atmosphere {
    pub bottom_radius: f32,
    pub top_radius: f32,
    pub rayleigh_scattering: Vec3,
    pub rayleigh_scale_height: f32,
    pub mie_scattering: f32,
    pub mie_extinction: f32,
    pub mie_scale_height: f32,
    /// Henyey–Greenstein asymmetry of the Cornette–Shanks Mie phase.
    pub mie_g: f32,
    pub ozone_absorption: Vec3,
    pub ozone_center: f32,
    pub ozone_half_width: f32,
    /// Lambertian reflectance of the ground.
    pub ground_albedo: Vec3,
}

/// Mie scattering at the ground per unit of turbidity. A turbidity of 2.5 (the default
/// sky) gives 26 per megametre, a light haze; 10 a hazy day.
pub const MIE_SCATTERING_PER_TURBIDITY: f32 = 10.5e-6;
/// Mie extinction over scattering: the haze's single-scattering albedo is 0.9.
pub const MIE_EXTINCTION_OVER_SCATTERING: f32 = 1.11;

impl Atmosphere {
    /// The atmosphere of a scene's `Sky(..)`.
    pub fn of_sky(sky: &Sky) -> Atmosphere {
        let mie_scattering = MIE_SCATTERING_PER_TURBIDITY * sky.turbidity;
        Atmosphere {
            bottom_radius: 6_360e3,
            top_radius: 6_460e3,
            rayleigh_scattering: Vec3::new(5.802e-6, 13.558e-6, 33.1e-6),
            rayleigh_scale_height: 8_000.0,
            mie_scattering,
            mie_extinction: mie_scattering * MIE_EXTINCTION_OVER_SCATTERING,
            mie_scale_height: 1_200.0,
            mie_g: 0.8,
            ozone_absorption: Vec3::new(0.650e-6, 1.881e-6, 0.085e-6),
            ozone_center: 25_000.0,
            ozone_half_width: 15_000.0,
            ground_albedo: sky.ground_albedo,
        }
    }

    /// The atmosphere's height above the ground.
    pub fn thickness(&self) -> f32 {
        self.top_radius - self.bottom_radius
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turbidity_scales_the_haze_alone() {
        let clear = Atmosphere::of_sky(&Sky {
            turbidity: 2.0,
            ..Sky::default()
        });
        let hazy = Atmosphere::of_sky(&Sky {
            turbidity: 10.0,
            ..Sky::default()
        });
        assert!((hazy.mie_scattering / clear.mie_scattering - 5.0).abs() < 1e-5);
        assert_eq!(hazy.rayleigh_scattering, clear.rayleigh_scattering);
        assert_eq!(hazy.ozone_absorption, clear.ozone_absorption);
        assert!(clear.mie_extinction > clear.mie_scattering);
    }
}
