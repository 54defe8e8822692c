//! glTF skins: each skin's joints (node indices) and inverse bind matrices are read once;
//! each placement of the model gives the entities of its skinned nodes a scene skin whose
//! joints are the entities their joint nodes became. The skin's `skeleton` is only a hint
//! of the joints' common root in glTF and changes no vertex, so it is not kept.

use super::GltfFile;
use crate::error::{SceneError, SceneErrorKind};
use crate::scene::Scene;
use crate::skin::Skin;
use glam::Mat4;
use gltf::accessor::{DataType, Dimensions};
use std::path::Path;

/// The file's skins, with node indices where a scene skin has entity indices.
pub fn read(file: &GltfFile) -> Result<Vec<Skin>, SceneError> {
    let invalid = |m: String| SceneError::new(file.path, SceneErrorKind::Gltf(m));
    let mut skins = Vec::new();
    for skin in file.document.skins() {
        let what = match skin.name() {
            Some(n) => format!("skin {} (`{n}`)", skin.index()),
            None => format!("skin {}", skin.index()),
        };
        let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
        if joints.is_empty() {
            return Err(invalid(format!("{what} has no joints")));
        }
        if joints.len() > u16::MAX as usize + 1 {
            return Err(invalid(format!(
                "{what} has {} joints; vertices can name at most {}",
                joints.len(),
                u16::MAX as usize + 1
            )));
        }
        // Without inverse bind matrices, each is the identity (glTF 2.0, 3.7.3.2).
        let inverse_bind = match skin.inverse_bind_matrices() {
            None => vec![Mat4::IDENTITY; joints.len()],
            Some(a) => {
                if (a.data_type(), a.dimensions()) != (DataType::F32, Dimensions::Mat4) {
                    return Err(invalid(format!(
                        "{what}: its inverse bind matrices are {:?} {:?}, not float MAT4",
                        a.data_type(),
                        a.dimensions()
                    )));
                }
                if a.count() < joints.len() {
                    return Err(invalid(format!(
                        "{what}: {} inverse bind matrices for {} joints",
                        a.count(),
                        joints.len()
                    )));
                }
                let reader = skin.reader(|b| file.buffers.get(b.index()).map(|d| &d.0[..]));
                let matrices: Vec<Mat4> = reader
                    .read_inverse_bind_matrices()
                    .ok_or_else(|| {
                        SceneError::new(
                            file.path,
                            SceneErrorKind::OutOfRange(format!(
                                "{what}: its inverse bind matrices lie outside their buffer"
                            )),
                        )
                    })?
                    .take(joints.len())
                    .map(|m| Mat4::from_cols_array_2d(&m))
                    .collect();
                if let Some(i) = matrices.iter().position(|m| !m.is_finite()) {
                    return Err(SceneError::new(
                        file.path,
                        SceneErrorKind::NonFinite(format!(
                            "{what}: inverse bind matrix {i} is not finite"
                        )),
                    ));
                }
                matrices
            }
        };
        skins.push(Skin {
            name: skin
                .name()
                .map_or_else(|| format!("skin {}", skin.index()), str::to_string),
            joints,
            inverse_bind,
        });
    }
    Ok(skins)
}

/// Gives every placed node that has a mesh and a skin its skin, aimed at the entities the
/// joint nodes became. A skin whose joints lie outside the placed scene cannot be posed:
/// the mesh is then drawn unskinned, with a warning. A vertex that names a joint the skin
/// does not have is an error.
pub fn place(
    skins: &[Skin],
    document: &gltf::Document,
    node_entities: &[Option<usize>],
    path: &Path,
    scene: &mut Scene,
) -> Result<(), SceneError> {
    // The scene skin of each file skin, made when a node first uses it.
    let mut placed: Vec<Option<usize>> = vec![None; skins.len()];
    for node in document.nodes() {
        let (Some(skin), Some(entity)) = (node.skin(), node_entities[node.index()]) else {
            continue;
        };
        let Some(mesh) = scene.entities[entity].mesh else {
            continue;
        };
        let label = format!("node {}", node.index());
        let file_skin = &skins[skin.index()];
        let skinned = scene.meshes[mesh]
            .primitives
            .iter()
            .filter_map(|p| p.skin.as_ref())
            .collect::<Vec<_>>();
        if skinned.is_empty() {
            scene.warn(
                path,
                format!(
                    "{label}: has skin {} but its mesh has no JOINTS_0 / WEIGHTS_0; drawn unskinned",
                    skin.index()
                ),
            );
            continue;
        }
        if let Some(j) = skinned.iter().filter_map(|w| w.max_joint()).max()
            && j as usize >= file_skin.joints.len()
        {
            return Err(SceneError::new(
                path,
                SceneErrorKind::OutOfRange(format!(
                    "{label}: its mesh gives weight to joint {j}, but skin {} has {} joints",
                    skin.index(),
                    file_skin.joints.len()
                )),
            ));
        }
        let index = match placed[skin.index()] {
            Some(i) => i,
            None => {
                let joints: Option<Vec<usize>> =
                    file_skin.joints.iter().map(|&n| node_entities[n]).collect();
                let Some(joints) = joints else {
                    scene.warn(
                        path,
                        format!(
                            "{label}: skin {} has joints outside the scene; drawn unskinned",
                            skin.index()
                        ),
                    );
                    continue;
                };
                scene.skins.push(Skin {
                    joints,
                    ..file_skin.clone()
                });
                placed[skin.index()] = Some(scene.skins.len() - 1);
                scene.skins.len() - 1
            }
        };
        scene.entities[entity].skin = Some(index);
    }
    Ok(())
}
