//! Equirectangular (latitude-longitude) radiance maps, and the direction convention of
//! Kiln's environment, `equirect_uv` in `shaders/scene/environment.wgsl`:
//!
//! ```wgsl
//! let angle = atan2(dir.x, -dir.z) + rotation;
//! let u = fract(angle / TAU + 0.5);
//! let v = acos(clamp(dir.y, -1.0, 1.0)) / PI;
//! ```
//!
//! So v = 0 is +Y (up) and v = 1 is -Y; along the horizon, u = 0 looks down +Z, u = ¼
//! down -X, u = ½ down -Z and u = ¾ down +X. With polar angle θ = π·v from +Y and azimuth
//! φ = 2π·u, the inverse (at rotation 0) is
//!
//! direction(u, v) = (-sin θ · sin φ, cos θ, sin θ · cos φ).
//!
//! A texel is constant radiance over its patch of the sphere, θ ∈ π·[y, y + 1] / height,
//! φ ∈ 2π·[x, x + 1] / width, whose solid angle is (2π / width)(cos θ₀ - cos θ₁).

use glam::DVec3;
use std::f64::consts::{PI, TAU};

/// An equirectangular radiance map: linear RGB, `width * height` texels, row-major, row 0
/// at the top (+Y), column 0 starting at u = 0 (see the module documentation for the
/// directions).
#[derive(Clone, Debug, PartialEq)]
pub struct Equirect {
    pub width: usize,
    pub height: usize,
    pub texels: Vec<[f32; 3]>,
}

impl Equirect {
    /// A map whose texel (x, y) holds `f` of the direction through its center.
    pub fn from_fn(width: usize, height: usize, mut f: impl FnMut(DVec3) -> [f32; 3]) -> Equirect {
        let mut texels = Vec::with_capacity(width * height);
        for y in 0..height {
            for x in 0..width {
                let (u, v) = (
                    (x as f64 + 0.5) / width as f64,
                    (y as f64 + 0.5) / height as f64,
                );
                texels.push(f(equirect_direction(u, v, 0.0)));
            }
        }
        Equirect {
            width,
            height,
            texels,
        }
    }

    /// The texel at column `x`, row `y`.
    pub fn texel(&self, x: usize, y: usize) -> [f32; 3] {
        self.texels[y * self.width + x]
    }

    /// The direction through the center of texel (x, y).
    pub fn texel_direction(&self, x: usize, y: usize) -> DVec3 {
        let u = (x as f64 + 0.5) / self.width as f64;
        let v = (y as f64 + 0.5) / self.height as f64;
        equirect_direction(u, v, 0.0)
    }

    /// The solid angle of a texel of row `y` (all texels of a row have the same):
    /// Δφ·(cos θ₀ - cos θ₁), written as 2 sin((θ₀ + θ₁)/2) sin((θ₁ - θ₀)/2) so that the
    /// narrow rows at the poles do not lose digits to cancellation.
    pub fn texel_solid_angle(&self, y: usize) -> f64 {
        let [theta0, theta1] = self.row_bounds(y);
        let d_phi = TAU / self.width as f64;
        d_phi * 2.0 * ((theta0 + theta1) / 2.0).sin() * ((theta1 - theta0) / 2.0).sin()
    }

    /// The polar angles from +Y that bound row `y`.
    pub fn row_bounds(&self, y: usize) -> [f64; 2] {
        let h = self.height as f64;
        [PI * y as f64 / h, PI * (y + 1) as f64 / h]
    }

    /// The azimuths φ = 2π·u that bound column `x`.
    pub fn column_bounds(&self, x: usize) -> [f64; 2] {
        let w = self.width as f64;
        [TAU * x as f64 / w, TAU * (x + 1) as f64 / w]
    }

    /// Panics unless the texels fill the map.
    pub(crate) fn check(&self) {
        assert!(
            self.width > 0 && self.height > 0,
            "an equirect map needs at least one texel ({}x{})",
            self.width,
            self.height
        );
        assert_eq!(
            self.texels.len(),
            self.width * self.height,
            "{}x{} map with {} texels",
            self.width,
            self.height,
            self.texels.len()
        );
    }
}

/// The texture coordinates (u, v) of world direction `dir` in a map turned `rotation`
/// radians about +Y: the shader's `equirect_uv`, in f64.
pub fn equirect_uv(dir: DVec3, rotation: f64) -> [f64; 2] {
    let angle = dir.x.atan2(-dir.z) + rotation;
    let turns = angle / TAU + 0.5;
    // WGSL's fract: x - floor(x).
    let u = turns - turns.floor();
    let v = dir.y.clamp(-1.0, 1.0).acos() / PI;
    [u, v]
}

/// The unit world direction through texture coordinates (u, v) of a map turned `rotation`
/// radians about +Y: the inverse of [`equirect_uv`].
pub fn equirect_direction(u: f64, v: f64, rotation: f64) -> DVec3 {
    let theta = PI * v;
    let phi = TAU * u - rotation;
    let (sin_t, cos_t) = theta.sin_cos();
    let (sin_p, cos_p) = phi.sin_cos();
    DVec3::new(-sin_t * sin_p, cos_t, sin_t * cos_p)
}
