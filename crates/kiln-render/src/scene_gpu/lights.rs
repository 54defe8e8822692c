//! The scene's lights as the shading passes read them: the first directional light is the
//! sun (in the view uniform); point and spot lights fill the light list, 64 bytes each
//! (`Light` in scene/lighting.wgsl). Exposure and the ambient term follow from the same lights.

use super::bytes::Bytes;
use glam::Vec3;
use kiln_scene::environment::Environment;
use kiln_scene::light::{Light, LightKind};

/// One `Light` of scene/lighting.wgsl and of common/view.wgsl, which kiln-shader checks against.
pub const LIGHT_BYTES: usize = kiln_shader::check::LIGHT_BYTES as usize;

/// The sun as the shading passes see it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sun {
    /// Unit vector towards the sun.
    pub to_sun: Vec3,
    /// Illuminance (lux) times color.
    pub illuminance: Vec3,
    pub shadows: Option<kiln_scene::light::ShadowSettings>,
}

/// The lights of a scene, laid out for the GPU.
#[derive(Clone, Debug, PartialEq)]
pub struct LightTable {
    pub sun: Option<Sun>,
    /// The light list; one zeroed entry when it is empty, since a binding cannot be empty.
    pub bytes: Vec<u8>,
    pub count: u32,
    /// The brightest local light's intensity (candela), for metering without a sun.
    pub brightest: Option<f32>,
}

/// One `Light` entry: a point light, or a spot light with its axis and cone angles.
fn local_light(
    b: &mut Bytes,
    position: Vec3,
    range: Option<f32>,
    color: Vec3,
    spot: Option<(Vec3, f32, f32)>,
) {
    let (direction, kind, cone) = match spot {
        Some((axis, inner, outer)) => {
            let cos_outer = outer.cos();
            let inv = 1.0 / (inner.cos() - cos_outer).max(1e-4);
            (axis, 1.0, [cos_outer, inv])
        }
        None => (Vec3::NEG_Z, 0.0, [0.0, 0.0]),
    };
    b.f32s(&[position.x, position.y, position.z, range.unwrap_or(0.0)])
        .f32s(&[color.x, color.y, color.z, 0.0])
        .f32s(&[direction.x, direction.y, direction.z, kind])
        .f32s(&[cone[0], cone[1], 0.0, 0.0]);
}

pub fn light_table(lights: &[Light]) -> LightTable {
    let mut sun = None;
    let mut b = Bytes::default();
    let mut count = 0u32;
    let mut brightest: Option<f32> = None;
    for l in lights {
        let color = l.color * l.intensity;
        match l.kind {
            LightKind::Directional { shadows } if sun.is_none() => {
                sun = Some(Sun {
                    to_sun: -l.direction.normalize_or_zero(),
                    illuminance: color,
                    shadows,
                });
            }
            LightKind::Directional { .. } => {}
            LightKind::Point { range } => {
                local_light(&mut b, l.position, range, color, None);
                count += 1;
                brightest = Some(brightest.unwrap_or(0.0).max(l.intensity));
            }
            LightKind::Spot {
                range,
                inner_cone,
                outer_cone,
            } => {
                let cone = (l.direction, inner_cone, outer_cone);
                local_light(&mut b, l.position, range, color, Some(cone));
                count += 1;
                brightest = Some(brightest.unwrap_or(0.0).max(l.intensity));
            }
        }
    }
    if b.0.is_empty() {
        b.f32s(&[0.0; 16]);
    }
    LightTable {
        sun,
        bytes: b.0,
        count,
        brightest,
    }
}

/// Exposure from the light the scene is lit by, with the incident-light meter equation
/// EV100 = log2(E * S / C) for S = 100 and C = 250: the sun's illuminance, or else the
/// brightest local light's at 2 m, or else 1000 lux. Exposure = 1 / (1.2 * 2^EV100), so a
/// surface of albedo 0.18 lit by that light lands near middle grey.
pub fn exposure_for(sun_lux: Option<f32>, brightest_candela: Option<f32>) -> f32 {
    let lux = sun_lux
        .or(brightest_candela.map(|cd| cd / 4.0))
        .unwrap_or(1000.0)
        .max(1e-3);
    let ev100 = (lux * 100.0 / 250.0).log2();
    1.0 / (1.2 * 2f32.powf(ev100))
}

/// The metered exposure of a light table.
pub fn metered_exposure(table: &LightTable) -> f32 {
    exposure_for(
        table.sun.map(|s| s.illuminance.max_element()),
        table.brightest,
    )
}

/// The light of an analytic sky on surfaces is approximated by a constant: a clear sky
/// gives about a fifth of the sun's illuminance as diffuse light, at the sky's intensity.
/// With a map, forward shading uses its image-based lighting instead, and this is its mean
/// radiance.
pub fn ambient(sun: Option<Sun>, environment: Option<&Environment>, exposure: f32) -> Vec3 {
    let sky_intensity = match environment {
        Some(Environment::Sky(s)) => s.intensity,
        _ => 1.0,
    };
    match (sun, environment) {
        (_, Some(Environment::Map(m))) => {
            let sum = m
                .rgb
                .iter()
                .fold(Vec3::ZERO, |a, t| a + Vec3::from_array(*t));
            sum / m.rgb.len().max(1) as f32 * m.intensity
        }
        (Some(s), _) => {
            Vec3::new(0.55, 0.7, 1.0) * s.illuminance.max_element() * 0.2 * sky_intensity
                / std::f32::consts::PI
        }
        (None, _) => Vec3::splat(0.03) / exposure,
    }
}
