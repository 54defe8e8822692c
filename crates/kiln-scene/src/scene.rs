//! The scene: entities in a transform hierarchy, and the meshes, materials, textures,
//! lights, cameras, environment and volumes they use.

use crate::aabb::Aabb;
use crate::animation::{Clip, sample, sample_weights};
use crate::camera::Camera;
use crate::environment::Environment;
use crate::error::{SceneError, SceneErrorKind, Warning};
use crate::light::Light;
use crate::material::Material;
use crate::mesh::Mesh;
use crate::skin::Skin;
use crate::texture::Texture;
use crate::volumes::{CloudLayer, Fog};
use glam::{Mat4, Vec3};
use std::path::{Path, PathBuf};

#[derive(Clone, Debug, PartialEq)]
pub struct Entity {
    pub name: String,
    pub parent: Option<usize>,
    pub children: Vec<usize>,
    /// Parent from entity.
    pub local: Mat4,
    /// World from entity; filled in by [`Scene::update_world_transforms`].
    pub world: Mat4,
    /// Index into `Scene::meshes`.
    pub mesh: Option<usize>,
    /// Index into `Scene::lights`.
    pub light: Option<usize>,
    /// Index into `Scene::cameras`.
    pub camera: Option<usize>,
    /// Index into `Scene::skins`: the joints that bend its mesh's skinned primitives.
    pub skin: Option<usize>,
    /// The weight of each of its mesh's morph targets; animations change them.
    pub morph_weights: Vec<f32>,
}

impl Entity {
    pub fn new(name: impl Into<String>, local: Mat4) -> Entity {
        Entity {
            name: name.into(),
            parent: None,
            children: Vec::new(),
            local,
            world: local,
            mesh: None,
            light: None,
            camera: None,
            skin: None,
            morph_weights: Vec::new(),
        }
    }
}

#[derive(Debug, Default)]
pub struct Scene {
    /// The file the scene was loaded from.
    pub source: PathBuf,
    /// Every other file read to build it: models, their buffers and images, textures and
    /// the environment map, so a watcher can reload the scene when one changes.
    pub files: Vec<PathBuf>,
    /// Parents come before their children.
    pub entities: Vec<Entity>,
    pub meshes: Vec<Mesh>,
    pub materials: Vec<Material>,
    pub textures: Vec<Texture>,
    pub lights: Vec<Light>,
    /// The first is the one to render from.
    pub cameras: Vec<Camera>,
    pub environment: Option<Environment>,
    pub clouds: Option<CloudLayer>,
    pub fog: Option<Fog>,
    pub skins: Vec<Skin>,
    /// Node animation clips, imported from glTF; [`Scene::apply_animation`] plays them.
    pub animations: Vec<Clip>,
    /// What the loaders skipped, in the order they met it.
    pub warnings: Vec<Warning>,
}

impl Scene {
    pub fn new(source: &Path) -> Scene {
        Scene {
            source: source.to_path_buf(),
            ..Default::default()
        }
    }

    /// Adds an entity under `parent` and returns its index.
    pub fn add_entity(&mut self, mut entity: Entity, parent: Option<usize>) -> usize {
        let index = self.entities.len();
        entity.parent = parent;
        if let Some(p) = parent {
            self.entities[p].children.push(index);
        }
        self.entities.push(entity);
        index
    }

    pub fn warn(&mut self, file: &Path, message: impl Into<String>) {
        self.warnings.push(Warning {
            file: file.to_path_buf(),
            message: message.into(),
        });
    }

    /// Computes every entity's world matrix from its parent's, then places the lights and
    /// cameras on their entities. A matrix that overflows to infinity or NaN is an error.
    pub fn update_world_transforms(&mut self) -> Result<(), SceneError> {
        for i in 0..self.entities.len() {
            let parent_world = match self.entities[i].parent {
                Some(p) => self.entities[p].world,
                None => Mat4::IDENTITY,
            };
            let e = &mut self.entities[i];
            e.world = parent_world * e.local;
            if !e.world.is_finite() {
                return Err(SceneError::new(
                    &self.source,
                    SceneErrorKind::NonFinite(format!(
                        "the world transform of entity `{}` is not finite",
                        e.name
                    )),
                ));
            }
        }
        for light in &mut self.lights {
            let world = self.entities[light.entity].world;
            light.position = world.w_axis.truncate();
            // Directions ignore scale: only the orientation is inherited.
            light.direction = world
                .transform_vector3(Vec3::NEG_Z)
                .try_normalize()
                .unwrap_or(Vec3::NEG_Z);
        }
        for camera in &mut self.cameras {
            camera.world_from_view = self.entities[camera.entity].world;
        }
        Ok(())
    }

    /// Poses the scene at `time` seconds: every clip is sampled there (clamped to its first
    /// and last keyframes), the entities it animates get the sampled local transforms and
    /// morph weights, and the world transforms, lights and cameras follow. Clips play together from time 0;
    /// where two drive the same entity, the later clip in `animations` wins.
    pub fn apply_animation(&mut self, time: f32) -> Result<(), SceneError> {
        for clip in &self.animations {
            for (entity, transform) in sample(clip, time) {
                self.entities[entity].local = transform.matrix();
            }
            for (entity, first, values) in sample_weights(clip, time) {
                let weights = &mut self.entities[entity].morph_weights;
                for (k, v) in values.to_array().into_iter().enumerate() {
                    if let Some(w) = weights.get_mut(first + k) {
                        *w = v;
                    }
                }
            }
        }
        self.update_world_transforms()
    }

    /// The box around every mesh instance, in world space, with skinned and morphed meshes
    /// as posed now; `None` when nothing is drawn.
    pub fn world_bounds(&self) -> Option<Aabb> {
        (0..self.entities.len())
            .filter_map(|e| {
                Some(
                    self.posed_mesh_bounds(e)?
                        .transformed(&self.entities[e].world),
                )
            })
            .reduce(Aabb::union)
    }

    /// Entities that draw a mesh.
    pub fn mesh_instances(&self) -> usize {
        self.entities.iter().filter(|e| e.mesh.is_some()).count()
    }

    pub fn entity_named(&self, name: &str) -> Option<&Entity> {
        self.entities.iter().find(|e| e.name == name)
    }

    /// The materials some drawn primitive uses.
    pub fn used_materials(&self) -> impl Iterator<Item = &Material> {
        let mut used = vec![false; self.materials.len()];
        for e in &self.entities {
            if let Some(m) = e.mesh {
                for p in &self.meshes[m].primitives {
                    used[p.material] = true;
                }
            }
        }
        self.materials
            .iter()
            .zip(used)
            .filter_map(|(m, u)| u.then_some(m))
    }
}
