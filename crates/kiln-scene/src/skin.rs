//! Skins (glTF `skins`): the joints, entities whose world transforms bend a skinned mesh,
//! and each joint's inverse bind matrix. An entity that draws a skinned mesh names its skin;
//! [`Scene::joint_matrices`] gives the matrices that take the mesh's bind-pose vertices to
//! their posed places, in the mesh's own space, so the entity's world transform still
//! places the result (it equals the glTF rule, which ignores the mesh node's transform:
//! world * inverse(world) * joint * inverse bind).

use crate::aabb::Aabb;
use crate::mesh::deform::posed_bounds;
use crate::scene::Scene;
use glam::Mat4;

#[derive(Clone, Debug, PartialEq)]
pub struct Skin {
    pub name: String,
    /// Indices into `Scene::entities`.
    pub joints: Vec<usize>,
    /// One per joint: the joint's space from the mesh's bind-pose space.
    pub inverse_bind: Vec<Mat4>,
}

impl Scene {
    /// Whether the entity's mesh is posed before it is drawn: it has a skin and skinned
    /// primitives, or morph targets.
    pub fn is_deformed(&self, entity: usize) -> bool {
        let e = &self.entities[entity];
        let Some(mesh) = e.mesh.and_then(|m| self.meshes.get(m)) else {
            return false;
        };
        mesh.primitives
            .iter()
            .any(|p| !p.morph_targets.is_empty() || (e.skin.is_some() && p.skin.is_some()))
    }

    /// The entity's joint matrices in its mesh's space (see the module notes); empty for an
    /// entity without a skin. The world transforms must be up to date.
    pub fn joint_matrices(&self, entity: usize) -> Vec<Mat4> {
        let e = &self.entities[entity];
        let Some(skin) = e.skin.and_then(|s| self.skins.get(s)) else {
            return Vec::new();
        };
        // A mesh node scaled to nothing draws nothing whatever its joints do.
        let mesh_from_world = Some(e.world.inverse())
            .filter(|m| m.is_finite())
            .unwrap_or(Mat4::IDENTITY);
        skin.joints
            .iter()
            .zip(&skin.inverse_bind)
            .map(|(&j, ibm)| mesh_from_world * self.entities[j].world * *ibm)
            .collect()
    }

    /// A box around the entity's mesh as posed now, in the mesh's space: the bind-pose box
    /// for a mesh that is not deformed, else a conservative box around the morphed and
    /// skinned vertices ([`posed_bounds`]).
    pub fn posed_mesh_bounds(&self, entity: usize) -> Option<Aabb> {
        let e = &self.entities[entity];
        let mesh = &self.meshes[e.mesh?];
        if !self.is_deformed(entity) {
            return mesh.bounds();
        }
        let joints = self.joint_matrices(entity);
        mesh.primitives
            .iter()
            .map(|p| self.posed_primitive_bounds(entity, p, &joints))
            .reduce(Aabb::union)
    }

    /// One primitive's posed box (see [`Scene::posed_mesh_bounds`]), with the entity's joint
    /// matrices already computed.
    pub fn posed_primitive_bounds(
        &self,
        entity: usize,
        primitive: &crate::mesh::Primitive,
        joint_matrices: &[Mat4],
    ) -> Aabb {
        let e = &self.entities[entity];
        let skin = match (&primitive.skin, e.skin) {
            (Some(w), Some(_)) => Some((w, joint_matrices)),
            _ => None,
        };
        posed_bounds(
            primitive.bounds,
            &primitive.morph_targets,
            &e.morph_weights,
            skin,
        )
    }
}
