//! glTF 2.0 import (`.gltf` with external or embedded buffers, and `.glb`): meshes,
//! materials and their textures (with KHR_texture_transform,
//! KHR_materials_emissive_strength, KHR_materials_unlit, KHR_materials_ior,
//! KHR_materials_specular, KHR_materials_transmission and KHR_materials_volume), quantized
//! vertex attributes (KHR_mesh_quantization), the node hierarchy, skins (four joint
//! influences per vertex), morph targets with their default and animated weights, node
//! animations, cameras and KHR_lights_punctual lights. The other extensions are skipped
//! with a warning; a file that requires an unsupported extension is refused.

mod animations;

mod bounds;
mod buffers;
pub mod document;
mod images;
mod material_extensions;
mod materials;
mod meshes;
mod nodes;
mod quantized;
mod skins;
mod texture_transform;

use crate::animation::Clip;
use crate::error::{SceneError, SceneErrorKind};
use crate::guard::catch_panic;
use crate::progress::LoadProgress;
use crate::scene::Scene;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// A parsed, validated file with its buffers loaded.
pub(crate) struct GltfFile<'a> {
    pub path: &'a Path,
    /// The folder relative URIs are resolved against.
    pub base: &'a Path,
    pub document: gltf::Document,
    pub buffers: Vec<gltf::buffer::Data>,
    /// Counts each image decoded.
    pub progress: &'a LoadProgress,
    /// Threads that decode its images.
    pub decode_threads: usize,
}

/// Files already imported into one scene. Placing a model a second time adds only its
/// nodes: the meshes, materials and decoded textures are shared.
pub struct ImportedModels {
    by_path: HashMap<PathBuf, ImportedModel>,
    /// Counts each image decoded.
    progress: LoadProgress,
    /// Threads that decode a model's images.
    decode_threads: usize,
}

impl Default for ImportedModels {
    fn default() -> ImportedModels {
        ImportedModels::with_progress(LoadProgress::default())
    }
}

impl ImportedModels {
    pub fn with_progress(progress: LoadProgress) -> ImportedModels {
        ImportedModels {
            by_path: HashMap::new(),
            progress,
            decode_threads: images::decode_threads(),
        }
    }
}

struct ImportedModel {
    document: gltf::Document,
    /// Scene mesh index of each glTF mesh.
    meshes: Vec<Option<usize>>,
    /// The file's animations, aimed at its node indices.
    clips: Vec<Clip>,
    /// The file's skins, aimed at its node indices.
    skins: Vec<crate::skin::Skin>,
}

/// Loads a `.gltf` or `.glb` file as a scene of its own.
pub fn load_gltf(path: &Path) -> Result<Scene, SceneError> {
    load_gltf_with_progress(path, &LoadProgress::default())
}

/// [`load_gltf`] with its images decoded on `threads` threads (the import bench compares
/// one with many).
pub fn load_gltf_with_threads(path: &Path, threads: usize) -> Result<Scene, SceneError> {
    let mut scene = Scene::new(path);
    let mut imported = ImportedModels {
        decode_threads: threads.max(1),
        ..Default::default()
    };
    import_into(&mut scene, path, None, &mut imported)?;
    scene.update_world_transforms()?;
    Ok(scene)
}

/// [`load_gltf`], counting its work (the file, then each image) in `progress`.
pub fn load_gltf_with_progress(path: &Path, progress: &LoadProgress) -> Result<Scene, SceneError> {
    let mut scene = Scene::new(path);
    progress.expect(1);
    progress.begin(format!("reading {}", path.display()));
    import_into(
        &mut scene,
        path,
        None,
        &mut ImportedModels::with_progress(progress.clone()),
    )?;
    progress.finish_one();
    scene.update_world_transforms()?;
    Ok(scene)
}

/// Adds the file's scene to `scene`, its root nodes under the entity `parent`. World
/// transforms are left for the caller to update.
pub fn import_into(
    scene: &mut Scene,
    path: &Path,
    parent: Option<usize>,
    imported: &mut ImportedModels,
) -> Result<(), SceneError> {
    let key = std::fs::canonicalize(path).unwrap_or_else(|_| path.to_path_buf());
    // The checks before each step report what is known to trip the `gltf` readers; the
    // guard turns any panic left into an error about this file.
    let panicked = |m| SceneError::new(path, SceneErrorKind::Panicked(m));
    if let Some(model) = imported.by_path.get(&key) {
        let node_entities =
            catch_panic(|| nodes::import(&model.document, path, &model.meshes, parent, scene))
                .map_err(panicked)??;
        skins::place(&model.skins, &model.document, &node_entities, path, scene)?;
        animations::place(&model.clips, &node_entities, path, scene);
        return Ok(());
    }
    let bytes = std::fs::read(path).map_err(|e| SceneError::new(path, SceneErrorKind::Read(e)))?;
    scene.files.push(path.to_path_buf());
    let base = path.parent().unwrap_or(Path::new("."));
    let (progress, threads) = (&imported.progress, imported.decode_threads);
    let model = catch_panic(|| import_bytes(scene, &bytes, path, base, parent, progress, threads))
        .map_err(panicked)??;
    imported.by_path.insert(key, model);
    Ok(())
}

fn import_bytes(
    scene: &mut Scene,
    bytes: &[u8],
    path: &Path,
    base: &Path,
    parent: Option<usize>,
    progress: &LoadProgress,
    decode_threads: usize,
) -> Result<ImportedModel, SceneError> {
    let (document, blob) = document::open(bytes, path)?;
    let buffers = buffers::load(&document, blob, base, path)?;
    bounds::check(&document, &buffers, path)?;
    scene.files.extend(external_files(&document, base));
    progress.expect(document.images().len() as u64);
    let file = GltfFile {
        path,
        base,
        document,
        buffers,
        progress,
        decode_threads,
    };
    warn_about_unsupported(&file, scene);
    let materials = materials::import(&file, scene)?;
    let meshes = meshes::import(&file, &materials, scene)?;
    let node_entities = nodes::import(&file.document, path, &meshes, parent, scene)?;
    let skins = skins::read(&file)?;
    skins::place(&skins, &file.document, &node_entities, path, scene)?;
    let clips = animations::read(&file, scene)?;
    animations::place(&clips, &node_entities, path, scene);
    Ok(ImportedModel {
        document: file.document,
        meshes,
        clips,
        skins,
    })
}

/// The files beside the model that its buffers and images name (not `data:` URIs).
fn external_files(document: &gltf::Document, base: &Path) -> Vec<PathBuf> {
    let buffers = document.buffers().filter_map(|b| match b.source() {
        gltf::buffer::Source::Uri(uri) => Some(uri),
        gltf::buffer::Source::Bin => None,
    });
    // From the JSON: `Image::source()` unwraps a buffer view's mimeType, which a hostile
    // file may lack (reported when the image is decoded).
    let images = document
        .as_json()
        .images
        .iter()
        .filter_map(|i| i.uri.as_deref());
    buffers
        .chain(images)
        .filter(|uri| !uri.starts_with("data:"))
        .map(|uri| base.join(uri))
        .collect()
}

fn warn_about_unsupported(file: &GltfFile, scene: &mut Scene) {
    for ext in file.document.extensions_used() {
        if !document::SUPPORTED_EXTENSIONS.contains(&ext) {
            scene.warn(
                file.path,
                format!("extension `{ext}` is not supported; ignored"),
            );
        }
    }
}
