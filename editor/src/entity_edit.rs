//! One edit of an entity from the inspector, applied twice: to the scene text (what is
//! saved and undone) and, in place, to the scene on the GPU, so a transform or light edit
//! reaches the next frame without loading the scene again.

use crate::scene_text_edit as text;
use glam::{Mat4, Vec3};
use kiln_graph::syntax::Step;
use kiln_render::scene_gpu::edit::SceneEdit;
use kiln_scene::Scene;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum EntityEdit {
    Translation(Vec3),
    /// Yaw, pitch and roll in degrees.
    Rotation([f32; 3]),
    Scale(Vec3),
    LightColor(Vec3),
    /// Candela for point and spot lights, lux for the sun.
    LightIntensity(f32),
}

impl EntityEdit {
    pub fn on_text(&self, scene_text: &str, path: &[Step], is_sun: bool) -> Result<String, String> {
        match *self {
            EntityEdit::Translation(t) => {
                text::set_entity_vector(scene_text, path, "translation", &t.to_array())
            }
            EntityEdit::Rotation(r) => text::set_entity_rotation(scene_text, path, r),
            EntityEdit::Scale(s) => {
                text::set_entity_vector(scene_text, path, "scale", &s.to_array())
            }
            EntityEdit::LightColor(c) => text::set_light_color(scene_text, path, c.to_array()),
            EntityEdit::LightIntensity(v) => text::set_light_number(
                scene_text,
                path,
                if is_sun { "illuminance" } else { "intensity" },
                v,
            ),
        }
    }

    /// The same edit on the loaded scene; what the GPU copy must follow.
    pub fn on_scene(&self, scene: &mut Scene, entity: usize) -> Option<SceneEdit> {
        let e = scene.entities.get_mut(entity)?;
        let (s, r, t) = e.local.to_scale_rotation_translation();
        match *self {
            EntityEdit::Translation(t) => e.local = Mat4::from_scale_rotation_translation(s, r, t),
            EntityEdit::Rotation([yaw, pitch, roll]) => {
                let r = kiln_scene::transform::euler_degrees(yaw, pitch, roll);
                e.local = Mat4::from_scale_rotation_translation(s, r, t)
            }
            EntityEdit::Scale(s) => e.local = Mat4::from_scale_rotation_translation(s, r, t),
            EntityEdit::LightColor(c) => {
                let l = e.light?;
                scene.lights.get_mut(l)?.color = c;
                return Some(SceneEdit::Light(l));
            }
            EntityEdit::LightIntensity(v) => {
                let l = e.light?;
                scene.lights.get_mut(l)?.intensity = v;
                return Some(SceneEdit::Light(l));
            }
        }
        Some(SceneEdit::Transform(entity))
    }
}
