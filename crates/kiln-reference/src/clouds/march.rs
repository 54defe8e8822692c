//! The radiance a view ray gathers through the cloud layer, in f64:
//!
//! L = ∫ T(0,t) σ(t) E Σᵢ aⁱ exp(−bⁱ τ_sun(t)) P(θ, cⁱ) dt,   T(0,t) = exp(−∫₀ᵗ σ),
//!
//! σ the layer's extinction ([`super::layer`]; clouds scatter all they extinguish),
//! τ_sun the optical depth from the point towards the sun to where that ray leaves the slab
//! (or a distance past which clouds cast no shadow), E the sun's illuminance, P the dual-lobe Henyey–Greenstein phase
//! w·p(θ, s g_f) + (1 − w)·p(θ, s g_b) at eccentricity scale s, and the sum Wrenninge's
//! multiple-scattering octaves ("Oz: The Great and Volumetric", 2013): each octave scatters
//! aⁱ as much, sees bⁱ of the optical depth and cⁱ of the anisotropy. One octave is single
//! scattering.
//!
//! Both integrals are evaluated by the midpoint rule on uniform steps, with the primary
//! steps integrated exactly for constant extinction and source over each step (T S (1 −
//! e^(−σΔt)) / σ). With enough steps this converges to the integral: the tests double the
//! steps and see it settle.

use super::layer::CloudField;
use crate::fog::phase::henyey_greenstein;
use glam::DVec3;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CloudLighting {
    /// Unit vector towards the sun.
    pub to_sun: DVec3,
    /// Lux times colour.
    pub illuminance: DVec3,
    /// The forward and backward lobes' anisotropy, and the forward lobe's weight.
    pub g_forward: f64,
    pub g_back: f64,
    pub forward_weight: f64,
    /// Octaves, and each octave's scattering, extinction and anisotropy factors (a, b, c).
    pub octaves: u32,
    pub octave_scattering: f64,
    pub octave_extinction: f64,
    pub octave_anisotropy: f64,
}

impl CloudLighting {
    /// The dual-lobe phase at the cosine between the view ray and the direction to the sun,
    /// with both lobes' anisotropy scaled by `scale`.
    pub fn phase(&self, cos_theta: f64, scale: f64) -> f64 {
        self.forward_weight * henyey_greenstein(cos_theta, scale * self.g_forward)
            + (1.0 - self.forward_weight) * henyey_greenstein(cos_theta, scale * self.g_back)
    }

    /// Σᵢ aⁱ exp(−bⁱ τ) P(θ, cⁱ): the light per unit illuminance and scattering coefficient
    /// that a point scatters towards the camera, behind optical depth `tau` to the sun.
    pub fn octave_sum(&self, tau: f64, cos_theta: f64) -> f64 {
        let (mut a, mut b, mut c) = (1.0, 1.0, 1.0);
        let mut sum = 0.0;
        for _ in 0..self.octaves {
            sum += a * (-b * tau).exp() * self.phase(cos_theta, c);
            a *= self.octave_scattering;
            b *= self.octave_extinction;
            c *= self.octave_anisotropy;
        }
        sum
    }
}

/// How finely the reference marches.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Steps {
    /// Uniform steps along the view ray's stretch inside the slab.
    pub view: u32,
    /// Uniform steps along each ray towards the sun.
    pub light: u32,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CloudScene {
    pub field: CloudField,
    pub lighting: CloudLighting,
    /// The view ray goes no further than this, metres.
    pub far_m: f64,
    /// Nor does the ray towards the sun: clouds further along it cast no shadow.
    pub light_far_m: f64,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gathered {
    /// Radiance scattered towards the origin (scene-linear, not exposed).
    pub inscattered: DVec3,
    pub transmittance: f64,
}

/// Past this transmittance a view ray stops: what is left behind can add at most this
/// fraction of the light already gathered per unit source, far below the errors measured.
const OPAQUE: f64 = 1e-7;

impl CloudScene {
    /// Optical depth from `p` towards the sun to where that ray leaves the slab, or to
    /// `light_far_m`.
    pub fn optical_depth_to_sun(&self, p: DVec3, light_steps: u32) -> f64 {
        let l = self.lighting.to_sun;
        let exit = if l.y > 1e-12 {
            (self.field.top - p.y) / l.y
        } else if l.y < -1e-12 {
            (self.field.bottom - p.y) / l.y
        } else {
            f64::INFINITY
        };
        let length = exit.min(self.light_far_m).max(0.0);
        if light_steps == 0 || length == 0.0 {
            return 0.0;
        }
        let ds = length / f64::from(light_steps);
        (0..light_steps)
            .map(|j| self.field.extinction(p + l * ((f64::from(j) + 0.5) * ds)))
            .sum::<f64>()
            * ds
    }

    /// The light gathered along unit `dir` from `origin` up to distance `end` (the surface
    /// the ray hits, or infinity).
    pub fn gather(&self, origin: DVec3, dir: DVec3, end: f64, steps: Steps) -> Gathered {
        let clear = Gathered {
            inscattered: DVec3::ZERO,
            transmittance: 1.0,
        };
        let Some((near, far)) = self.field.slab(origin, dir) else {
            return clear;
        };
        let far = far.min(end).min(self.far_m);
        if far <= near || self.field.coverage <= 0.0 {
            return clear;
        }
        let dt = (far - near) / f64::from(steps.view);
        let cos_theta = dir.dot(self.lighting.to_sun);
        let mut transmittance = 1.0;
        let mut light = 0.0;
        for k in 0..steps.view {
            let p = origin + dir * (near + (f64::from(k) + 0.5) * dt);
            let sigma = self.field.extinction(p);
            if sigma <= 0.0 {
                continue;
            }
            let tau = self.optical_depth_to_sun(p, steps.light);
            let source = self.lighting.octave_sum(tau, cos_theta);
            let step = (-sigma * dt).exp();
            // ∫ T σ S over the step for constant σ and S: T S (1 − e^(−σΔt)).
            light += transmittance * source * (1.0 - step);
            transmittance *= step;
            if transmittance < OPAQUE {
                break;
            }
        }
        Gathered {
            inscattered: self.lighting.illuminance * light,
            transmittance,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    fn lighting(octaves: u32) -> CloudLighting {
        CloudLighting {
            to_sun: DVec3::new(0.0, 0.5, -0.75f64.sqrt()),
            illuminance: DVec3::ONE,
            g_forward: 0.8,
            g_back: -0.3,
            forward_weight: 0.7,
            octaves,
            octave_scattering: 0.5,
            octave_extinction: 0.5,
            octave_anisotropy: 0.5,
        }
    }

    #[test]
    fn the_dual_lobe_phase_integrates_to_one_even_near_g_one() {
        for g in [0.0, 0.8, 0.99, 0.999] {
            let mut l = lighting(1);
            l.g_forward = g;
            let e = crate::fog::phase::energy(|mu| l.phase(mu, 1.0));
            assert!((e - 1.0).abs() < 1e-6, "g {g}: {e}");
        }
        assert!((lighting(1).phase(1.0, 0.0) - 1.0 / (4.0 * PI)).abs() < 1e-15);
    }

    #[test]
    fn octaves_add_light_behind_optical_depth() {
        let one = lighting(1);
        let four = lighting(4);
        assert_eq!(one.octave_sum(0.0, 0.3), one.phase(0.3, 1.0));
        // Deep inside a cloud a single scatter sees e^-20; the octaves see e^-2.5 and more.
        assert!(four.octave_sum(20.0, 0.3) > 1e3 * one.octave_sum(20.0, 0.3));
    }
}
