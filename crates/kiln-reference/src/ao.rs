//! Ray-traced ambient occlusion: the ground truth GTAO approximates.
//!
//! At a surface point p with geometric normal n, rays leave in cosine-weighted directions
//! ω over the hemisphere about n. A ray that meets any triangle (from either side) at
//! distance t occludes with the weight w(t) of XeGTAO's distance falloff:
//!
//! ```text
//! w(t) = clamp((radius - t) / (radius · falloff_range), 0, 1)
//! ```
//!
//! 1 up to `radius · (1 - falloff_range)`, falling linearly to 0 at `radius` (XeGTAO's
//! `falloffMul`/`falloffAdd`). The visibility is
//!
//! ```text
//! AO(p) = 1 - ∫ w(t(ω)) cos θ / π dω      (w = 0 for a ray that meets nothing)
//! ```
//!
//! estimated with [`AoSettings::rays`] stratified directions (see [`crate::hemisphere`]).
//! So AO = 1 on an open plane, 0 where every direction is blocked within
//! `radius · (1 - falloff_range)`. An infinite `radius` gives w = 1 for every hit. GTAO's
//! thickness heuristic has no counterpart: the rays see the true geometry, which is what
//! that heuristic guesses at.

pub mod metrics;

use crate::bvh::{Bvh, Sides};
use crate::camera::Pinhole;
use crate::hemisphere::{about, cosine_direction, rotation};
use crate::surface::{SurfacePoint, primary_hit};
use glam::DVec3;
use kiln_scene::scene::Scene;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AoSettings {
    /// Metres; `f64::INFINITY` for occlusion at any distance.
    pub radius: f64,
    /// Fraction of `radius`, in [0, 1], over which the weight falls from 1 to 0; 0 is a
    /// hard cut at `radius`. XeGTAO's default is 0.615.
    pub falloff_range: f64,
    /// Directions per point.
    pub rays: u32,
}

impl AoSettings {
    /// XeGTAO's default radius (0.5 m) and falloff range, with 512 rays.
    pub const XEGTAO_DEFAULT: AoSettings = AoSettings {
        radius: 0.5,
        falloff_range: 0.615,
        rays: 512,
    };

    /// The occlusion weight of a hit at distance `t`.
    pub fn weight(&self, t: f64) -> f64 {
        if self.radius.is_infinite() {
            return 1.0;
        }
        let range = self.radius * self.falloff_range;
        if range <= 0.0 {
            return if t < self.radius { 1.0 } else { 0.0 };
        }
        ((self.radius - t) / range).clamp(0.0, 1.0)
    }
}

/// AO at `surface`, with directions rotated by `seed` (see [`crate::hemisphere::rotation`]).
pub fn ao_at(bvh: &Bvh, surface: &SurfacePoint, settings: &AoSettings, seed: u64) -> f64 {
    ao_from(bvh, surface.ray_origin(), surface.normal, settings, seed)
}

/// AO for rays that start exactly at `origin`, about the unit `normal`. [`ao_at`] moves the
/// origin off the surface first; a point left on it occludes itself.
pub fn ao_from(bvh: &Bvh, origin: DVec3, normal: DVec3, settings: &AoSettings, seed: u64) -> f64 {
    let rotation = rotation(seed);
    let occlusion: f64 = (0..settings.rays)
        .map(|i| {
            let direction = about(normal, cosine_direction(i, settings.rays, rotation));
            bvh.closest_hit(origin, direction, 0.0, settings.radius, Sides::Both)
                .map_or(0.0, |hit| settings.weight(hit.t))
        })
        .sum();
    1.0 - occlusion / f64::from(settings.rays)
}

/// AO at each of `pixels` of a `width` x `height` image through `camera`, at the surface
/// its center shows (see [`crate::surface::primary_hit`]); `None` where it shows none.
/// Each pixel's directions are rotated by a seed made of its coordinates, so the result
/// does not depend on the list's order. The pixels are shared among the machine's cores.
pub fn traced_with(
    bvh: &Bvh,
    camera: &Pinhole,
    width: u32,
    height: u32,
    pixels: &[(u32, u32)],
    settings: &AoSettings,
) -> Vec<Option<f64>> {
    crate::parallel::map(pixels, |&(x, y)| {
        let surface = primary_hit(bvh, camera, (x, y), width, height)?;
        let seed = (u64::from(y) << 32) | u64::from(x);
        Some(ao_at(bvh, &surface, settings, seed))
    })
}

/// [`traced_with`] for every blocking triangle of `scene` (see
/// [`crate::triangles::scene_triangles`]), through its first camera as
/// [`Pinhole::of_scene`] sees it, so the pixels are the GPU frame's.
///
/// # Panics
/// When the scene has no perspective camera.
pub fn traced(
    scene: &Scene,
    width: u32,
    height: u32,
    pixels: &[(u32, u32)],
    settings: &AoSettings,
) -> Vec<Option<f64>> {
    let camera = Pinhole::of_scene(scene, width, height)
        .expect("the AO reference needs a scene with a perspective camera");
    traced_with(
        &Bvh::of_scene(scene),
        &camera,
        width,
        height,
        pixels,
        settings,
    )
}
