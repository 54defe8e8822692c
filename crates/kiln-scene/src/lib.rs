//! Scenes as data: `*.scene.ron` files and glTF 2.0 models become a [`Scene`] of entities,
//! meshes, PBR materials with decoded textures, lights, cameras, an environment and
//! volumes, from which the graph compiler's [`kiln_graph::SceneFeatures`] are derived. No
//! GPU is needed. Bad input is reported as a [`SceneError`] naming the file, never a panic.

pub mod aabb;
pub mod animation;
pub mod atmosphere;
pub mod camera;
pub mod environment;
pub mod error;
pub mod features;
pub mod gltf_import;
pub mod guard;
pub mod light;
pub mod load;
pub mod material;
pub mod mesh;
pub mod procedural;
pub mod progress;
pub mod scene;
pub mod scene_edit;
pub mod scene_file;
pub mod skin;
pub mod summary;
pub mod texture;
pub mod transform;
pub mod volumes;

pub use aabb::Aabb;
pub use animation::{Clip, Interpolation};
pub use camera::{Camera, Projection};
pub use environment::{Environment, EnvironmentMap, Sky};
pub use error::{Position, Reference, SceneError, SceneErrorKind, Warning};
pub use gltf_import::load_gltf;
pub use light::{Light, LightKind, ShadowSettings};
pub use load::{load, load_with_progress};
pub use material::{
    AlphaMode, Filter, Material, Sampler, Specular, TextureSlot, Transmission, UvTransform, Wrap,
};
pub use mesh::{Mesh, Primitive, TangentSource};
pub use progress::LoadProgress;
pub use scene::{Entity, Scene};
pub use scene_file::{load_scene_file, parse_scene_text, parse_scene_text_with_progress};
pub use skin::Skin;
pub use summary::SceneSummary;
pub use texture::{ColorSpace, Texture};
pub use volumes::{CloudLayer, Fog};
