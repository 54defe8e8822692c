//! The node hierarchy of the file's scene to entities, with the cameras and
//! KHR_lights_punctual lights attached to nodes.

use crate::camera::{Camera, Projection};
use crate::error::{SceneError, SceneErrorKind};
use crate::light::{Light, LightKind};
use crate::scene::{Entity, Scene};
use glam::{Mat4, Quat, Vec3};
use std::path::Path;

/// Adds the nodes of the file's default scene (or its first scene; or, with no scenes,
/// every node that is nobody's child) under `parent`. Returns the entity of each node of
/// the file, `None` for nodes outside that scene.
pub fn import(
    document: &gltf::Document,
    path: &Path,
    meshes: &[Option<usize>],
    parent: Option<usize>,
    scene: &mut Scene,
) -> Result<Vec<Option<usize>>, SceneError> {
    let roots: Vec<gltf::Node> = match document
        .default_scene()
        .or_else(|| document.scenes().next())
    {
        Some(s) => s.nodes().collect(),
        None => {
            let mut is_child = vec![false; document.nodes().len()];
            for n in document.nodes() {
                for c in n.children() {
                    is_child[c.index()] = true;
                }
            }
            document.nodes().filter(|n| !is_child[n.index()]).collect()
        }
    };
    // An explicit stack, not recursion: a deep or cyclic hierarchy must not overflow it.
    let mut entities = vec![None; document.nodes().len()];
    let mut stack: Vec<(gltf::Node, Option<usize>)> =
        roots.into_iter().rev().map(|n| (n, parent)).collect();
    while let Some((node, parent)) = stack.pop() {
        if entities[node.index()].is_some() {
            return Err(SceneError::new(
                path,
                SceneErrorKind::Gltf(format!(
                    "node {} is reached twice: the node hierarchy has a cycle or a node with two parents",
                    node.index()
                )),
            ));
        }
        let entity = add_node(document, path, &node, meshes, parent, scene)?;
        entities[node.index()] = Some(entity);
        let children: Vec<gltf::Node> = node.children().collect();
        stack.extend(children.into_iter().rev().map(|c| (c, Some(entity))));
    }
    Ok(entities)
}

fn node_label(node: &gltf::Node) -> String {
    match node.name() {
        Some(name) => format!("node {} (`{name}`)", node.index()),
        None => format!("node {}", node.index()),
    }
}

fn add_node(
    document: &gltf::Document,
    path: &Path,
    node: &gltf::Node,
    meshes: &[Option<usize>],
    parent: Option<usize>,
    scene: &mut Scene,
) -> Result<usize, SceneError> {
    let label = node_label(node);
    let local = local_matrix(node, &label).map_err(|kind| SceneError::new(path, kind))?;
    let name = node
        .name()
        .map_or_else(|| format!("node {}", node.index()), str::to_string);
    let mut entity = Entity::new(name.clone(), local);
    entity.mesh = node.mesh().and_then(|m| meshes[m.index()]);
    if let Some(mesh) = entity.mesh {
        entity.morph_weights = morph_weights(node, &scene.meshes[mesh], &label)
            .map_err(|kind| SceneError::new(path, kind))?;
    }
    let index = scene.add_entity(entity, parent);
    if let Some(camera) = node.camera() {
        let projection = projection(&camera, document).map_err(|m| {
            SceneError::new(
                path,
                SceneErrorKind::Gltf(format!("camera {}: {m}", camera.index())),
            )
        })?;
        scene.cameras.push(Camera {
            name: camera.name().map_or_else(|| name.clone(), str::to_string),
            entity: index,
            projection,
            world_from_view: Mat4::IDENTITY,
        });
        scene.entities[index].camera = Some(scene.cameras.len() - 1);
    }
    if let Some(light) = node.light() {
        let light = convert_light(path, &light, index, &name)?;
        scene.lights.push(light);
        scene.entities[index].light = Some(scene.lights.len() - 1);
    }
    Ok(index)
}

/// The node's morph weights: its own `weights`, else its mesh's, else zeros; one per
/// morph target (none when the mesh has no targets).
fn morph_weights(
    node: &gltf::Node,
    mesh: &crate::mesh::Mesh,
    label: &str,
) -> Result<Vec<f32>, SceneErrorKind> {
    let targets = mesh.primitives.first().map_or(0, |p| p.morph_targets.len());
    if targets == 0 {
        return Ok(Vec::new());
    }
    let given = node
        .weights()
        .or_else(|| node.mesh().and_then(|m| m.weights()));
    match given {
        None => Ok(vec![0.0; targets]),
        Some(w) if w.len() != targets => Err(SceneErrorKind::Gltf(format!(
            "{label}: {} morph weights for a mesh with {targets} morph targets",
            w.len()
        ))),
        Some(w) if w.iter().any(|x| !x.is_finite()) => Err(SceneErrorKind::NonFinite(format!(
            "{label}: a morph weight is not finite"
        ))),
        Some(w) => Ok(w.to_vec()),
    }
}

/// The node's matrix. Decomposed transforms compose as T * R * S; every number must be
/// finite (a JSON number such as 1e39 overflows f32 to infinity).
fn local_matrix(node: &gltf::Node, label: &str) -> Result<Mat4, SceneErrorKind> {
    match node.transform() {
        gltf::scene::Transform::Matrix { matrix } => {
            let m = Mat4::from_cols_array_2d(&matrix);
            if m.is_finite() {
                Ok(m)
            } else {
                Err(SceneErrorKind::NonFinite(format!(
                    "{label}: its matrix is not finite: {:?}",
                    m.to_cols_array()
                )))
            }
        }
        gltf::scene::Transform::Decomposed {
            translation,
            rotation,
            scale,
        } => {
            let (t, r, s) = (
                Vec3::from(translation),
                Quat::from_array(rotation),
                Vec3::from(scale),
            );
            if !t.is_finite() || !r.is_finite() || !s.is_finite() {
                return Err(SceneErrorKind::NonFinite(format!(
                    "{label}: its transform is not finite (translation {t}, rotation {r}, scale {s})"
                )));
            }
            let r = crate::transform::normalized_quat(r).ok_or_else(|| {
                SceneErrorKind::Gltf(format!("{label}: its rotation quaternion has zero length"))
            })?;
            Ok(Mat4::from_scale_rotation_translation(s, r, t))
        }
    }
}

fn projection(camera: &gltf::Camera, document: &gltf::Document) -> Result<Projection, String> {
    use gltf::json::camera::Type;
    use gltf::json::validation::Checked;
    // `projection()` unwraps the object its type names; a mismatch is reported here.
    if let Some(json) = document.as_json().cameras.get(camera.index()) {
        let present = match json.type_ {
            Checked::Valid(Type::Perspective) => json.perspective.is_some(),
            Checked::Valid(Type::Orthographic) => json.orthographic.is_some(),
            Checked::Invalid => false,
        };
        if !present {
            return Err("its `type` names a projection the camera does not give".to_string());
        }
    }
    let projection = match camera.projection() {
        gltf::camera::Projection::Perspective(p) => Projection::Perspective {
            fov_y: p.yfov(),
            aspect_ratio: p.aspect_ratio(),
            near: p.znear(),
            far: p.zfar(),
            reversed_z: true,
        },
        gltf::camera::Projection::Orthographic(o) => Projection::Orthographic {
            xmag: o.xmag(),
            ymag: o.ymag(),
            near: o.znear(),
            far: o.zfar(),
            reversed_z: true,
        },
    };
    projection.check()?;
    Ok(projection)
}

fn convert_light(
    path: &Path,
    light: &gltf::khr_lights_punctual::Light,
    entity: usize,
    node_name: &str,
) -> Result<Light, SceneError> {
    use gltf::khr_lights_punctual::Kind;
    let kind = match light.kind() {
        Kind::Directional => LightKind::Directional { shadows: None },
        Kind::Point => LightKind::Point {
            range: light.range(),
        },
        Kind::Spot {
            inner_cone_angle,
            outer_cone_angle,
        } => LightKind::Spot {
            range: light.range(),
            inner_cone: inner_cone_angle,
            outer_cone: outer_cone_angle,
        },
    };
    let color = Vec3::from(light.color());
    if !color.is_finite() || !light.intensity().is_finite() {
        return Err(SceneError::new(
            path,
            SceneErrorKind::NonFinite(format!(
                "light {}: color or intensity is not finite",
                light.index()
            )),
        ));
    }
    Ok(Light {
        name: light
            .name()
            .map_or_else(|| node_name.to_string(), str::to_string),
        entity,
        kind,
        color,
        intensity: light.intensity(),
        position: Vec3::ZERO,
        direction: Vec3::NEG_Z,
    })
}
