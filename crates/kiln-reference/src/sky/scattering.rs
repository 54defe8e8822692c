//! The radiance of a view ray through the atmosphere, per unit sun illuminance, in three
//! separate terms (Hillaire 2020, section 5):
//!
//! single   = ∫₀^D T(c, x) [σ_R(x) p_R(θ) + σ_M(x) p_M(θ)] T_sun(x) dt
//! multiple = ∫₀^D T(c, x) σ_s(x) Ψ_ms(x) dt
//! ground   = T(c, g) · (albedo / π) · max(n·s, 0) · T_sun(g)     (only where the ray meets it)
//!
//! with x = c + t·v, T the transmittance exp(−∫ σ_t), T_sun the transmittance from a point
//! to the top of the atmosphere towards the sun (0 in the planet's shadow), and
//!
//! Ψ_ms(x) = L_2nd(x) / (1 − f_ms(x)),
//! L_2nd(x) = ∫_Ω L′(x, ω) p_u dω,   f_ms(x) = ∫_Ω ∫₀^{D_ω} T(x, y) σ_s(y) dt p_u dω,
//! L′(x, ω) = ∫₀^{D_ω} T(x, y) σ_s(y) p_u T_sun(y) dt + ground of that ray,
//!
//! p_u = 1/4π the isotropic phase: the light of every order past the first, as Hillaire
//! approximates it, from its definition. Each integral is Gauss–Legendre of a fixed order
//! on the pieces [`super::rays::breaks`] cuts a ray into (shell crossings, the closest
//! approach, the shadow's edges), so each integrand is smooth on its piece. The sphere is
//! integrated in cos zenith on either side of the horizon, substituted so that the
//! tangent's square-root behaviour is smooth, and in azimuth over the half circle on the
//! sun's side (the integrand is mirror-symmetric about the sun's vertical plane).

use super::air::{Air, Medium};
use super::rays::{breaks, in_shadow, ray_end};
use crate::quadrature::gauss_legendre;
use glam::DVec3;
use std::f64::consts::PI;

/// A view ray's radiance per unit sun illuminance, by term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SkyRadiance {
    pub single: DVec3,
    pub multiple: DVec3,
    pub ground: DVec3,
}

impl SkyRadiance {
    pub fn total(&self) -> DVec3 {
        self.single + self.multiple + self.ground
    }
}

pub struct SkyReference {
    pub air: Air,
    /// Gauss–Legendre nodes per piece, at every level of the nested integrals.
    pub order: usize,
    rule: Vec<(f64, f64)>,
}

const ISOTROPIC: f64 = 1.0 / (4.0 * PI);

impl SkyReference {
    pub fn new(air: Air, order: usize) -> SkyReference {
        SkyReference {
            air,
            order,
            rule: gauss_legendre(order),
        }
    }

    /// Nodes and weights of the rule on [a, b].
    fn nodes(&self, a: f64, b: f64) -> impl Iterator<Item = (f64, f64)> + '_ {
        let (mid, half) = ((a + b) / 2.0, (b - a) / 2.0);
        self.rule
            .iter()
            .map(move |(x, w)| (mid + half * x, half * w))
    }

    fn medium_at(&self, p: DVec3) -> Medium {
        self.air.medium(p.length() - self.air.bottom_radius)
    }

    /// ∫ σ_t over [a, b] of the ray, a piece on which the medium is smooth.
    fn optical_depth(&self, origin: DVec3, dir: DVec3, a: f64, b: f64) -> DVec3 {
        self.nodes(a, b)
            .map(|(t, w)| self.medium_at(origin + dir * t).extinction * w)
            .sum()
    }

    /// Transmittance from `point` to the top of the atmosphere towards the sun; 0 where the
    /// planet hides the sun.
    pub fn sun_transmittance(&self, point: DVec3, to_sun: DVec3) -> DVec3 {
        if in_shadow(&self.air, point, to_sun) {
            return DVec3::ZERO;
        }
        let (end, ground) = ray_end(&self.air, point, to_sun);
        if ground {
            return DVec3::ZERO;
        }
        let cuts = breaks(&self.air, point, to_sun, end, None);
        let depth: DVec3 = cuts
            .windows(2)
            .map(|w| self.optical_depth(point, to_sun, w[0], w[1]))
            .sum();
        (-depth).exp()
    }

    /// ∫₀^D T(origin, x) · source(x) dt along the ray, and where it ends: the
    /// transmittance to its end, the end point and whether that is the ground.
    fn march(
        &self,
        origin: DVec3,
        dir: DVec3,
        to_sun: DVec3,
        mut source: impl FnMut(DVec3, &Medium) -> [DVec3; 2],
    ) -> ([DVec3; 2], DVec3, DVec3, bool) {
        let (end, ground) = ray_end(&self.air, origin, dir);
        let cuts = breaks(&self.air, origin, dir, end, Some(to_sun));
        let mut sum = [DVec3::ZERO; 2];
        let mut depth_before = DVec3::ZERO;
        for piece in cuts.windows(2) {
            let (a, b) = (piece[0], piece[1]);
            for (t, w) in self.nodes(a, b) {
                let depth = depth_before + self.optical_depth(origin, dir, a, t);
                let p = origin + dir * t;
                let m = self.medium_at(p);
                let s = source(p, &m);
                let weight = (-depth).exp() * w;
                sum[0] += s[0] * weight;
                sum[1] += s[1] * weight;
            }
            depth_before += self.optical_depth(origin, dir, a, b);
        }
        (sum, (-depth_before).exp(), origin + dir * end, ground)
    }

    /// The sunlit ground at `hit`, Lambertian, lit by the sun alone.
    fn ground_radiance(&self, hit: DVec3, to_sun: DVec3) -> DVec3 {
        let cos_sun = hit.normalize().dot(to_sun);
        if cos_sun <= 0.0 {
            return DVec3::ZERO;
        }
        self.sun_transmittance(hit, to_sun) * cos_sun * self.air.ground_albedo / PI
    }

    /// Single scattering along the view ray from `camera` (planet-centred) towards unit
    /// `dir`, with the sun towards unit `to_sun`.
    pub fn single(&self, camera: DVec3, dir: DVec3, to_sun: DVec3) -> DVec3 {
        let cos_theta = dir.dot(to_sun);
        let (phase_r, phase_m) = (
            Air::rayleigh_phase(cos_theta),
            self.air.mie_phase(cos_theta),
        );
        let (sum, ..) = self.march(camera, dir, to_sun, |p, m| {
            let s = (m.rayleigh * phase_r + DVec3::splat(m.mie * phase_m))
                * self.sun_transmittance(p, to_sun);
            [s, DVec3::ZERO]
        });
        sum[0]
    }

    /// The sunlit ground the view ray meets, seen through the air; 0 if it meets none.
    pub fn ground(&self, camera: DVec3, dir: DVec3, to_sun: DVec3) -> DVec3 {
        let (end, ground) = ray_end(&self.air, camera, dir);
        if !ground {
            return DVec3::ZERO;
        }
        let cuts = breaks(&self.air, camera, dir, end, None);
        let depth: DVec3 = cuts
            .windows(2)
            .map(|w| self.optical_depth(camera, dir, w[0], w[1]))
            .sum();
        (-depth).exp() * self.ground_radiance(camera + dir * end, to_sun)
    }

    /// The multiple-scattering term along the view ray.
    pub fn multiple(&self, camera: DVec3, dir: DVec3, to_sun: DVec3) -> DVec3 {
        let (sum, ..) = self.march(camera, dir, to_sun, |p, m| {
            [m.scattering() * self.psi_ms(p, to_sun), DVec3::ZERO]
        });
        sum[0]
    }

    pub fn radiance(&self, camera: DVec3, dir: DVec3, to_sun: DVec3) -> SkyRadiance {
        SkyRadiance {
            single: self.single(camera, dir, to_sun),
            multiple: self.multiple(camera, dir, to_sun),
            ground: self.ground(camera, dir, to_sun),
        }
    }

    /// Ψ_ms at `point`: L_2nd / (1 − f_ms), both integrated over the sphere.
    pub fn psi_ms(&self, point: DVec3, to_sun: DVec3) -> DVec3 {
        let r = point.length();
        let up = point / r;
        // The sun's side of the horizontal plane, or any horizontal axis under a zenith sun.
        let across = to_sun - up * up.dot(to_sun);
        let e1 = if across.length_squared() > 1e-24 {
            across.normalize()
        } else {
            up.any_orthonormal_vector()
        };
        let e2 = up.cross(e1);
        let horizon = -(1.0 - (self.air.bottom_radius / r).powi(2)).max(0.0).sqrt();
        let mut second_order = DVec3::ZERO;
        let mut transfer = DVec3::ZERO;
        // cos zenith = horizon ± span · u², on the sky's side and the ground's.
        for (span, sign) in [(1.0 - horizon, 1.0), (1.0 + horizon, -1.0)] {
            for (u, wu) in self.nodes(0.0, 1.0) {
                let mu = horizon + sign * span * u * u;
                let jacobian = 2.0 * span * u;
                let sin = (1.0 - mu * mu).max(0.0).sqrt();
                for (phi, wphi) in self.nodes(0.0, PI) {
                    let dir = up * mu + (e1 * phi.cos() + e2 * phi.sin()) * sin;
                    let (sum, throughput, end, ground) = self.march(point, dir, to_sun, |p, m| {
                        let sigma = m.scattering();
                        [sigma * ISOTROPIC * self.sun_transmittance(p, to_sun), sigma]
                    });
                    let mut light = sum[0];
                    if ground {
                        light += throughput * self.ground_radiance(end, to_sun);
                    }
                    // Both halves of the azimuth circle.
                    let weight = 2.0 * wu * jacobian * wphi;
                    second_order += light * weight;
                    transfer += sum[1] * weight;
                }
            }
        }
        second_order *= ISOTROPIC;
        transfer *= ISOTROPIC;
        second_order / (DVec3::ONE - transfer)
    }
}
