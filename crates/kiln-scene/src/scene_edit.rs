//! Removing an entity from a scene document: the entity and everything below it go, with
//! the lights and cameras on them, and every index into the entity list is renumbered.
//! Meshes, materials and textures stay, so an uploaded scene keeps its geometry.

use crate::scene::Scene;

impl Scene {
    /// Removes `index` and its descendants. Returns how many entities went, or `None` when
    /// there is no such entity.
    pub fn remove_entity(&mut self, index: usize) -> Option<usize> {
        if index >= self.entities.len() {
            return None;
        }
        let mut removed = vec![false; self.entities.len()];
        let mut stack = vec![index];
        while let Some(e) = stack.pop() {
            if removed[e] {
                continue;
            }
            removed[e] = true;
            stack.extend(self.entities[e].children.iter().copied());
        }
        // New index of every kept entity.
        let mut renumbered = Vec::with_capacity(self.entities.len());
        let mut next = 0usize;
        for &gone in &removed {
            renumbered.push((!gone).then(|| {
                next += 1;
                next - 1
            }));
        }
        if let Some(parent) = self.entities[index].parent {
            self.entities[parent].children.retain(|c| *c != index);
        }
        let mut light_index = Vec::with_capacity(self.lights.len());
        let mut kept_lights = 0usize;
        for light in &self.lights {
            light_index.push((!removed[light.entity]).then(|| {
                kept_lights += 1;
                kept_lights - 1
            }));
        }
        let mut camera_index = Vec::with_capacity(self.cameras.len());
        let mut kept_cameras = 0usize;
        for camera in &self.cameras {
            camera_index.push((!removed[camera.entity]).then(|| {
                kept_cameras += 1;
                kept_cameras - 1
            }));
        }
        let old = std::mem::take(&mut self.entities);
        for (i, mut e) in old.into_iter().enumerate() {
            if removed[i] {
                continue;
            }
            e.parent = e.parent.and_then(|p| renumbered[p]);
            e.children = e.children.iter().filter_map(|c| renumbered[*c]).collect();
            e.light = e.light.and_then(|l| light_index[l]);
            e.camera = e.camera.and_then(|c| camera_index[c]);
            self.entities.push(e);
        }
        self.lights.retain(|l| !removed[l.entity]);
        for l in &mut self.lights {
            l.entity = renumbered[l.entity].expect("kept lights are on kept entities");
        }
        self.cameras.retain(|c| !removed[c.entity]);
        for c in &mut self.cameras {
            c.entity = renumbered[c.entity].expect("kept cameras are on kept entities");
        }
        Some(removed.iter().filter(|r| **r).count())
    }
}

#[cfg(test)]
mod tests {
    use crate::light::{Light, LightKind};
    use crate::scene::{Entity, Scene};
    use glam::{Mat4, Vec3};

    #[test]
    fn a_removed_subtree_takes_its_lights_and_renumbers_the_rest() {
        let mut s = Scene::default();
        let a = s.add_entity(Entity::new("a", Mat4::IDENTITY), None);
        let b = s.add_entity(Entity::new("b", Mat4::IDENTITY), Some(a));
        let c = s.add_entity(Entity::new("c", Mat4::IDENTITY), Some(b));
        let d = s.add_entity(Entity::new("d", Mat4::IDENTITY), None);
        for (entity, name) in [(c, "on c"), (d, "on d")] {
            s.entities[entity].light = Some(s.lights.len());
            s.lights.push(Light {
                name: name.into(),
                entity,
                kind: LightKind::Point { range: None },
                color: Vec3::ONE,
                intensity: 1.0,
                position: Vec3::ZERO,
                direction: Vec3::NEG_Z,
            });
        }
        assert_eq!(s.remove_entity(b), Some(2));
        let names: Vec<&str> = s.entities.iter().map(|e| e.name.as_str()).collect();
        assert_eq!(names, ["a", "d"]);
        assert!(s.entities[0].children.is_empty());
        assert_eq!(s.lights.len(), 1);
        assert_eq!((s.lights[0].name.as_str(), s.lights[0].entity), ("on d", 1));
        assert_eq!(s.entities[1].light, Some(0));
        assert_eq!(s.remove_entity(7), None);
    }
}
