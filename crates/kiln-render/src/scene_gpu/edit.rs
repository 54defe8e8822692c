//! Keeping an uploaded scene in step with its edited document. The caller edits the
//! `Scene` (moving an entity, retinting a light, adding an entity, …), updates its world
//! transforms, and tells the GPU copy what changed. Each edit writes only the GPU data it
//! touches: an instance row, a light entry, a material uniform. Geometry is uploaded once
//! per mesh and never again; meshes, materials and textures are append-only while a scene
//! is live, so an added entity may bring new ones.
//!
//! An edit that changes the scene's features (the first local light, a blended material)
//! asks for a re-plan, since which passes run depends on them.

use super::byte_diff::changed_ranges;
use super::instances::{self, INSTANCE_BYTES, Instances};
use super::lights::{self, LIGHT_BYTES};
use super::materials::GpuMaterial;
use super::{GpuScene, ibl_bytes, next_id, scene_camera, sky_of, storage_buffer, textures};
use kiln_scene::environment::Environment;
use kiln_scene::scene::Scene;
use std::fmt;

/// What changed in the document since the GPU copy last followed it.
#[derive(Clone, Debug, PartialEq)]
pub enum SceneEdit {
    /// An entity's transform: it and its descendants move, with the lights and cameras on
    /// them. The document's world transforms must be updated first
    /// (`Scene::update_world_transforms`).
    Transform(usize),
    /// A light: its colour, intensity, range, cone, kind or whether it casts shadows.
    Light(usize),
    /// A material's factors, alpha mode, sidedness or texture slots.
    Material(usize),
    /// The scene's camera.
    Camera,
    /// The environment: the sky's settings, or the map and its intensity and rotation.
    Environment,
    /// The clouds and the fog.
    Volumes,
    /// Entities added or removed; meshes, materials and textures may have been appended.
    Entities,
}

/// What the caller must do after an edit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct EditOutcome {
    /// The scene's features changed: compile the graph again for `features`.
    pub replan: bool,
    pub features: kiln_graph::SceneFeatures,
}

#[derive(Clone, Debug, PartialEq)]
pub enum EditError {
    /// An edit names an entity, light or material the document does not have.
    Missing { what: &'static str, index: usize },
    /// The document's entities no longer match the upload: a `SceneEdit::Entities` must
    /// come first.
    EntitiesChanged,
    /// Meshes or materials were removed from a live scene; upload it again instead.
    Removed(&'static str),
}

impl fmt::Display for EditError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EditError::Missing { what, index } => {
                write!(f, "the scene has no {what} {index}")
            }
            EditError::EntitiesChanged => write!(
                f,
                "entities were added or removed since the scene was uploaded; apply `SceneEdit::Entities` first"
            ),
            EditError::Removed(what) => write!(
                f,
                "{what} were removed from a live scene, which only appends them; upload the scene again"
            ),
        }
    }
}

impl std::error::Error for EditError {}

fn check(index: usize, len: usize, what: &'static str) -> Result<(), EditError> {
    if index < len {
        Ok(())
    } else {
        Err(EditError::Missing { what, index })
    }
}

impl GpuScene {
    /// Follow one edit of `scene`, the document this scene was uploaded from.
    pub fn apply(
        &mut self,
        gpu: &crate::Gpu,
        scene: &Scene,
        edit: &SceneEdit,
    ) -> Result<EditOutcome, EditError> {
        let (device, queue) = (&gpu.device, &gpu.queue);
        if *edit != SceneEdit::Entities && scene.entities.len() != self.row_of_entity.len() {
            return Err(EditError::EntitiesChanged);
        }
        match *edit {
            SceneEdit::Transform(entity) => {
                check(entity, scene.entities.len(), "entity")?;
                self.move_subtree(queue, scene, entity);
                // Joints may have moved, or the morph weights changed with the transform:
                // the next frame's `skinning` pass poses again.
                if let Some(s) = &self.skinning {
                    s.follow(gpu, scene, &mut self.draws);
                    self.pose.moved();
                }
                self.follow_lights(device, queue, scene);
                self.camera = scene_camera(scene);
                self.follow_bounds(scene);
            }
            SceneEdit::Light(light) => {
                check(light, scene.lights.len(), "light")?;
                self.follow_lights(device, queue, scene);
            }
            SceneEdit::Material(material) => {
                check(material, scene.materials.len(), "material")?;
                check(material, self.materials.len(), "uploaded material")?;
                self.materials[material].update(
                    device,
                    queue,
                    &self.material_layout,
                    &scene.materials[material],
                    &self.textures,
                );
            }
            SceneEdit::Camera => self.camera = scene_camera(scene),
            SceneEdit::Environment => self.follow_environment(gpu, scene),
            // The volumes reach the GPU through the view group, written every frame.
            SceneEdit::Volumes => {
                self.fog = scene.fog;
                self.clouds = scene.clouds;
            }
            SceneEdit::Entities => self.follow_entities(gpu, scene)?,
        }
        let features = scene.features();
        let replan = features != self.features;
        self.features = features;
        Ok(EditOutcome { replan, features })
    }

    /// Rewrite the instance rows and world boxes of `root` and everything below it.
    fn move_subtree(&mut self, queue: &wgpu::Queue, scene: &Scene, root: usize) {
        let mut stack = vec![root];
        while let Some(e) = stack.pop() {
            let entity = &scene.entities[e];
            stack.extend(
                entity
                    .children
                    .iter()
                    .copied()
                    .filter(|c| *c < scene.entities.len()),
            );
            if let Some(row) = self.row_of_entity[e] {
                let at = row as usize * INSTANCE_BYTES;
                let bytes = instances::instance_row(entity.world).0;
                if self.instance_bytes[at..at + INSTANCE_BYTES] != bytes[..] {
                    queue.write_buffer(&self.instances, at as u64, &bytes);
                    self.instance_bytes[at..at + INSTANCE_BYTES].copy_from_slice(&bytes);
                }
            }
            for d in &mut self.draws[self.draws_of_entity[e].clone()] {
                let world = d.local_bounds.transformed(&entity.world);
                d.bounds_min = world.min;
                d.bounds_max = world.max;
            }
        }
    }

    fn follow_bounds(&mut self, scene: &Scene) {
        let bounds = super::drawn_bounds(scene);
        self.bounds_min = bounds.min;
        self.bounds_max = bounds.max;
    }

    /// Lay the lights out again and write the entries that changed; the sun, the metered
    /// exposure and the ambient term follow.
    fn follow_lights(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, scene: &Scene) {
        let table = lights::light_table(&scene.lights);
        if table.bytes.len() as u64 > self.lights.size() {
            self.lights = storage_buffer(device, "lights", &table.bytes);
            self.buffers_id = next_id();
        } else {
            for range in changed_ranges(&self.light_table.bytes, &table.bytes, LIGHT_BYTES) {
                queue.write_buffer(&self.lights, range.start as u64, &table.bytes[range]);
            }
        }
        self.exposure = lights::metered_exposure(&table);
        self.ambient = lights::ambient(table.sun, scene.environment.as_ref(), self.exposure);
        self.sun = table.sun;
        self.light_count = table.count;
        self.light_table = table;
    }

    fn follow_environment(&mut self, gpu: &crate::Gpu, scene: &Scene) {
        self.sky = sky_of(scene);
        let queue = &gpu.queue;
        match &scene.environment {
            Some(Environment::Map(m)) => {
                let prepared = super::ibl_cache::prepare(gpu, m)
                    .expect("the built-in prefilter shader is tested to compose");
                match &mut self.environment {
                    // The same texels: only the intensity and rotation change.
                    Some(e) if std::sync::Arc::ptr_eq(&e.source, &prepared) => {
                        e.intensity = m.intensity;
                        e.rotation = m.rotation;
                    }
                    _ => self.environment = Some(super::upload_environment(gpu, m)),
                }
            }
            _ => self.environment = None,
        }
        queue.write_buffer(&self.ibl, 0, &ibl_bytes(self.environment.as_ref()).0);
        self.ambient = lights::ambient(self.sun, scene.environment.as_ref(), self.exposure);
        self.environment_id = next_id();
    }

    /// Make the materials appended to the document; the stand-in of a scene uploaded
    /// without materials gives way to the first real ones.
    fn follow_material_list(
        &mut self,
        device: &wgpu::Device,
        scene: &Scene,
    ) -> Result<(), EditError> {
        if scene.materials.is_empty() {
            return Ok(());
        }
        if self.default_material {
            self.materials.clear();
            self.default_material = false;
        }
        if scene.materials.len() < self.materials.len() {
            return Err(EditError::Removed("materials"));
        }
        let start = self.materials.len();
        for m in &scene.materials[start..] {
            self.materials.push(GpuMaterial::new(
                device,
                &self.material_layout,
                m,
                &self.textures,
            ));
        }
        Ok(())
    }

    /// Follow added or removed entities: upload only the meshes, textures and materials
    /// appended since, then lay out the instance rows and draws again.
    fn follow_entities(&mut self, gpu: &crate::Gpu, scene: &Scene) -> Result<(), EditError> {
        let (device, queue) = (&gpu.device, &gpu.queue);
        if scene.meshes.len() < self.meshes.len() {
            return Err(EditError::Removed("meshes"));
        }
        if scene.textures.len() < self.textures.views.len() {
            return Err(EditError::Removed("textures"));
        }
        for t in &scene.textures[self.textures.views.len()..] {
            self.textures.views.push(textures::upload(device, queue, t));
        }
        for m in &scene.meshes[self.meshes.len()..] {
            self.meshes.push(instances::upload_mesh(device, m));
        }
        self.follow_material_list(device, scene)?;
        let Instances {
            bytes,
            draws,
            row_of_entity,
            draws_of_entity,
        } = instances::lay_out(scene, &self.meshes, self.materials.len());
        if bytes.len() as u64 > self.instances.size() {
            self.instances = storage_buffer(device, "instances", &bytes);
            self.buffers_id = next_id();
        } else {
            for range in changed_ranges(&self.instance_bytes, &bytes, INSTANCE_BYTES) {
                queue.write_buffer(&self.instances, range.start as u64, &bytes[range]);
            }
        }
        self.instance_bytes = bytes;
        self.draws = draws;
        let posed = scene.features().has(kiln_graph::SceneFeature::Skinning);
        self.posing_refused = posed.then(|| super::skinning::refusal(device)).flatten();
        self.skinning = match posed {
            true => super::skinning::Skinning::new(
                gpu,
                scene,
                &self.meshes,
                &mut self.draws,
                &draws_of_entity,
            ),
            false => None,
        };
        // New posed buffers hold nothing until a frame poses them.
        self.pose.moved();
        self.row_of_entity = row_of_entity;
        self.draws_of_entity = draws_of_entity;
        self.follow_lights(device, queue, scene);
        self.camera = scene_camera(scene);
        self.follow_bounds(scene);
        Ok(())
    }
}
