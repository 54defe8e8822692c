//! The atmosphere of a scene's analytic sky, in f64: the scene's
//! `kiln_scene::atmosphere::Atmosphere`, read from the scene, and the medium at each
//! altitude.

use glam::DVec3;
use kiln_scene::atmosphere::Atmosphere;
use kiln_scene::environment::Environment;
use kiln_scene::scene::Scene;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Air {
    pub bottom_radius: f64,
    pub top_radius: f64,
    pub rayleigh_scattering: DVec3,
    pub rayleigh_scale_height: f64,
    pub mie_scattering: f64,
    pub mie_extinction: f64,
    pub mie_scale_height: f64,
    pub mie_g: f64,
    pub ozone_absorption: DVec3,
    pub ozone_center: f64,
    pub ozone_half_width: f64,
    pub ground_albedo: DVec3,
}

/// Scattering and extinction per metre at one point.
#[derive(Clone, Copy, Debug)]
pub struct Medium {
    pub rayleigh: DVec3,
    pub mie: f64,
    pub extinction: DVec3,
}

impl Medium {
    /// Rayleigh and Mie scattering together.
    pub fn scattering(&self) -> DVec3 {
        self.rayleigh + DVec3::splat(self.mie)
    }
}

impl Air {
    pub fn of_atmosphere(a: &Atmosphere) -> Air {
        Air {
            bottom_radius: f64::from(a.bottom_radius),
            top_radius: f64::from(a.top_radius),
            rayleigh_scattering: a.rayleigh_scattering.as_dvec3(),
            rayleigh_scale_height: f64::from(a.rayleigh_scale_height),
            mie_scattering: f64::from(a.mie_scattering),
            mie_extinction: f64::from(a.mie_extinction),
            mie_scale_height: f64::from(a.mie_scale_height),
            mie_g: f64::from(a.mie_g),
            ozone_absorption: a.ozone_absorption.as_dvec3(),
            ozone_center: f64::from(a.ozone_center),
            ozone_half_width: f64::from(a.ozone_half_width),
            ground_albedo: a.ground_albedo.as_dvec3(),
        }
    }

    /// The atmosphere of the scene's `Sky(..)`; `None` for a scene without one.
    pub fn of_scene(scene: &Scene) -> Option<Air> {
        match &scene.environment {
            Some(Environment::Sky(sky)) => Some(Air::of_atmosphere(&Atmosphere::of_sky(sky))),
            _ => None,
        }
    }

    pub fn thickness(&self) -> f64 {
        self.top_radius - self.bottom_radius
    }

    pub fn medium(&self, altitude: f64) -> Medium {
        let h = altitude.max(0.0);
        let rayleigh_density = (-h / self.rayleigh_scale_height).exp();
        let mie_density = (-h / self.mie_scale_height).exp();
        let ozone_density = (1.0 - (h - self.ozone_center).abs() / self.ozone_half_width).max(0.0);
        let rayleigh = self.rayleigh_scattering * rayleigh_density;
        Medium {
            rayleigh,
            mie: self.mie_scattering * mie_density,
            extinction: rayleigh
                + DVec3::splat(self.mie_extinction * mie_density)
                + self.ozone_absorption * ozone_density,
        }
    }

    /// Altitudes where a density's slope breaks (the ozone tent's corners) or falls fast
    /// (within the haze): rays are cut where they cross them, so each piece is smooth and
    /// short against the scale heights.
    pub fn shells(&self) -> Vec<f64> {
        let mut shells = vec![
            0.4 * self.mie_scale_height,
            1.25 * self.mie_scale_height,
            3.0 * self.mie_scale_height,
            self.rayleigh_scale_height,
            self.ozone_center - self.ozone_half_width,
            self.ozone_center,
            self.ozone_center + self.ozone_half_width,
        ];
        shells.retain(|h| *h > 0.0 && *h < self.thickness());
        shells.sort_by(f64::total_cmp);
        shells
    }

    /// Rayleigh's phase function.
    pub fn rayleigh_phase(cos_theta: f64) -> f64 {
        3.0 / (16.0 * std::f64::consts::PI) * (1.0 + cos_theta * cos_theta)
    }

    /// The Cornette–Shanks phase function of the haze.
    pub fn mie_phase(&self, cos_theta: f64) -> f64 {
        let g = self.mie_g;
        let g2 = g * g;
        let k = 3.0 / (8.0 * std::f64::consts::PI) * (1.0 - g2) / (2.0 + g2);
        k * (1.0 + cos_theta * cos_theta) / (1.0 + g2 - 2.0 * g * cos_theta).powf(1.5)
    }
}
