//! The sun's visibility per pixel, by exact ray casts: the ground truth a shadow map
//! approximates.
//!
//! From the surface a pixel shows (see [`crate::surface::primary_hit`]), a shadow ray
//! leaves towards the sun, from just off the surface ([`SurfacePoint::ray_origin`]); the
//! pixel is lit when it meets nothing. A filtered shadow map blurs its edge over a
//! penumbra, where a lit/shadowed call is a matter of filter width, so the comparison
//! leaves out a band: the pixels whose verdict changes when the sun direction is tilted by
//! up to [`BandSettings::cone_half_angle`]. A direction at or below the surface's horizon
//! counts as shadowed, so the band also holds the terminator of curved surfaces.

pub mod metrics;

use crate::bvh::Bvh;
use crate::camera::Pinhole;
use crate::hemisphere::about;
use crate::surface::{SurfacePoint, primary_hit};
use glam::DVec3;
use kiln_scene::light::LightKind;
use kiln_scene::scene::Scene;
use std::f64::consts::PI;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Visibility {
    /// The sun ray meets nothing, and so do the tilted ones.
    Lit,
    /// The sun ray and the tilted ones meet something, or the sun is at or below the
    /// surface's horizon for all of them.
    Shadowed,
    /// The sun ray and some tilted one disagree: the penumbra band.
    Band,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandSettings {
    /// Radians. Choose it from the filter's world-space radius r at the occluder distances
    /// of interest D: about r / D. 0 gives no band.
    pub cone_half_angle: f64,
    /// Tilted directions tried, spread over the cone's disk (a Vogel spiral, which reaches
    /// its rim).
    pub samples: u32,
}

/// The direction towards the scene's first directional light, unit length.
pub fn sun_direction(scene: &Scene) -> Option<DVec3> {
    scene.lights.iter().find_map(|l| match l.kind {
        LightKind::Directional { .. } => Some(-l.direction.as_dvec3().normalize()),
        _ => None,
    })
}

/// Whether the sun along the unit `to_sun` reaches `surface`.
pub fn sun_reaches(bvh: &Bvh, surface: &SurfacePoint, to_sun: DVec3) -> bool {
    surface.normal.dot(to_sun) > 0.0
        && !bvh.any_hit(surface.ray_origin(), to_sun, 0.0, f64::INFINITY)
}

/// The tilted sun directions of the band test: `samples` directions within
/// `cone_half_angle` of `to_sun`.
pub fn tilted(to_sun: DVec3, band: &BandSettings) -> impl Iterator<Item = DVec3> {
    let golden_angle = PI * (3.0 - 5f64.sqrt());
    let n = band.samples;
    (0..n).map(move |i| {
        // The last sample lies on the rim, the others inside it by area.
        let r = (f64::from(i + 1) / f64::from(n)).sqrt() * band.cone_half_angle.sin();
        let phi = golden_angle * f64::from(i);
        let local = DVec3::new(r * phi.cos(), r * phi.sin(), (1.0 - r * r).sqrt());
        about(to_sun, local)
    })
}

/// The visibility of `surface` to the sun along the unit `to_sun`.
pub fn visibility_at(
    bvh: &Bvh,
    surface: &SurfacePoint,
    to_sun: DVec3,
    band: &BandSettings,
) -> Visibility {
    let lit = sun_reaches(bvh, surface, to_sun);
    if tilted(to_sun, band).any(|d| sun_reaches(bvh, surface, d) != lit) {
        Visibility::Band
    } else if lit {
        Visibility::Lit
    } else {
        Visibility::Shadowed
    }
}

/// The visibility at each of `pixels` of a `width` x `height` image through `camera`;
/// `None` where the pixel shows no surface.
pub fn sun_visibility_with(
    bvh: &Bvh,
    camera: &Pinhole,
    to_sun: DVec3,
    width: u32,
    height: u32,
    pixels: &[(u32, u32)],
    band: &BandSettings,
) -> Vec<Option<Visibility>> {
    crate::parallel::map(pixels, |&p| {
        let surface = primary_hit(bvh, camera, p, width, height)?;
        Some(visibility_at(bvh, &surface, to_sun, band))
    })
}

/// [`sun_visibility_with`] for every blocking triangle of `scene`, its first camera (as
/// [`Pinhole::of_scene`] sees it, so the pixels are the GPU frame's) and its sun.
///
/// # Panics
/// When the scene has no perspective camera or no directional light.
pub fn sun_visibility(
    scene: &Scene,
    width: u32,
    height: u32,
    pixels: &[(u32, u32)],
    band: &BandSettings,
) -> Vec<Option<Visibility>> {
    let camera = Pinhole::of_scene(scene, width, height)
        .expect("the shadow reference needs a scene with a perspective camera");
    let to_sun = sun_direction(scene).expect("the shadow reference needs a directional light");
    sun_visibility_with(
        &Bvh::of_scene(scene),
        &camera,
        to_sun,
        width,
        height,
        pixels,
        band,
    )
}
