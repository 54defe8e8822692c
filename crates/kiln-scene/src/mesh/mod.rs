//! Meshes: indexed triangle lists with every attribute a renderer needs filled in.

pub mod deform;
pub mod normals;
pub mod tangents;
pub mod topology;

use crate::aabb::Aabb;
use crate::error::SceneErrorKind;
use deform::{MorphTarget, SkinWeights};
use glam::{Vec2, Vec3, Vec4};

/// A mesh is one or more primitives, each with its own material. Entities refer to meshes by
/// index, so a mesh used by several entities is stored once.
#[derive(Clone, Debug)]
pub struct Mesh {
    pub name: String,
    pub primitives: Vec<Primitive>,
}

impl Mesh {
    /// The box around every primitive, in the mesh's own space.
    pub fn bounds(&self) -> Option<Aabb> {
        self.primitives.iter().map(|p| p.bounds).reduce(Aabb::union)
    }
}

/// Where a primitive's tangents came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TangentSource {
    /// Read from the file (glTF `TANGENT`), kept unchanged.
    Supplied,
    /// Generated with MikkTSpace.
    Generated,
}

/// An indexed triangle list. Every per-vertex array has `positions.len()` entries.
#[derive(Clone, Debug)]
pub struct Primitive {
    pub positions: Vec<Vec3>,
    /// Unit length.
    pub normals: Vec<Vec3>,
    /// xyz unit length, w = +1 or -1 for the bitangent's sign (glTF convention).
    pub tangents: Vec<Vec4>,
    pub uv0: Option<Vec<Vec2>>,
    pub uv1: Option<Vec<Vec2>>,
    /// Linear RGBA.
    pub colors: Option<Vec<Vec4>>,
    /// Three per triangle, counter-clockwise front faces.
    pub indices: Vec<u32>,
    /// Index into `Scene::materials`.
    pub material: usize,
    /// The bind-pose box.
    pub bounds: Aabb,
    pub tangent_source: TangentSource,
    /// The file gave no normals, so each triangle has its own three vertices (in order) and
    /// their face normal; a posed copy gets the face normals of its posed triangles.
    pub flat_normals: bool,
    /// Joint influences, when the primitive can be skinned; only an entity with a skin
    /// applies them.
    pub skin: Option<SkinWeights>,
    /// At most [`deform::MAX_MORPH_TARGETS`]; the entity's `morph_weights` weigh them.
    pub morph_targets: Vec<MorphTarget>,
}

impl Primitive {
    pub fn vertex_count(&self) -> usize {
        self.positions.len()
    }

    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

/// Vertex data as a loader read it, before the missing normals and tangents are made.
#[derive(Clone, Debug, Default)]
pub struct VertexData {
    pub positions: Vec<Vec3>,
    pub normals: Option<Vec<Vec3>>,
    pub tangents: Option<Vec<Vec4>>,
    pub uv0: Option<Vec<Vec2>>,
    pub uv1: Option<Vec<Vec2>>,
    pub colors: Option<Vec<Vec4>>,
    /// Joint indices and weights (`JOINTS_0`, `WEIGHTS_0`), both or neither.
    pub joints: Option<Vec<[u16; 4]>>,
    pub weights: Option<Vec<Vec4>>,
    pub morph_targets: Vec<MorphTarget>,
    /// A triangle list (strips and fans already converted).
    pub indices: Vec<u32>,
}

impl VertexData {
    /// Checks the data and fills in what is missing: flat normals when there are none (the
    /// glTF rule), MikkTSpace tangents when there are none. `what` names the primitive in
    /// errors.
    pub fn into_primitive(
        mut self,
        material: usize,
        what: &str,
    ) -> Result<Primitive, SceneErrorKind> {
        self.check(what)?;
        let flat_normals = self.normals.is_none();
        if flat_normals {
            self.unweld_for_flat_normals();
        }
        let normals: Vec<Vec3> = self
            .normals
            .take()
            .unwrap_or_default()
            .into_iter()
            .map(|n| n.try_normalize().unwrap_or(Vec3::Y))
            .collect();
        let (tangents, tangent_source) = match self.tangents.take() {
            Some(t) => (t, TangentSource::Supplied),
            None => (
                tangents::generate(
                    &self.positions,
                    &normals,
                    self.uv0.as_deref(),
                    &self.indices,
                ),
                TangentSource::Generated,
            ),
        };
        let skin = match (self.joints.take(), self.weights.take()) {
            (Some(j), Some(w)) => {
                Some(SkinWeights::new(j, w, what).map_err(SceneErrorKind::Invalid)?)
            }
            (None, None) => None,
            _ => {
                return Err(SceneErrorKind::Invalid(format!(
                    "{what}: JOINTS_0 and WEIGHTS_0 must come together"
                )));
            }
        };
        let bounds = Aabb::from_points(self.positions.iter().copied()).unwrap_or(Aabb {
            min: Vec3::ZERO,
            max: Vec3::ZERO,
        });
        Ok(Primitive {
            positions: self.positions,
            normals,
            tangents,
            uv0: self.uv0,
            uv1: self.uv1,
            colors: self.colors,
            indices: self.indices,
            material,
            bounds,
            tangent_source,
            flat_normals,
            skin,
            morph_targets: self.morph_targets,
        })
    }

    fn check(&self, what: &str) -> Result<(), SceneErrorKind> {
        let n = self.positions.len();
        let lengths = [
            ("normals", self.normals.as_ref().map(Vec::len)),
            ("tangents", self.tangents.as_ref().map(Vec::len)),
            ("UV set 0", self.uv0.as_ref().map(Vec::len)),
            ("UV set 1", self.uv1.as_ref().map(Vec::len)),
            ("vertex colors", self.colors.as_ref().map(Vec::len)),
            ("JOINTS_0", self.joints.as_ref().map(Vec::len)),
            ("WEIGHTS_0", self.weights.as_ref().map(Vec::len)),
        ];
        for (name, len) in lengths {
            if let Some(len) = len
                && len != n
            {
                return Err(SceneErrorKind::Invalid(format!(
                    "{what}: {name} have {len} entries but there are {n} positions"
                )));
            }
        }
        if self.morph_targets.len() > deform::MAX_MORPH_TARGETS {
            return Err(SceneErrorKind::Invalid(format!(
                "{what}: {} morph targets; at most {} are supported",
                self.morph_targets.len(),
                deform::MAX_MORPH_TARGETS
            )));
        }
        for (t, target) in self.morph_targets.iter().enumerate() {
            for (name, offsets) in [
                ("POSITION", &target.positions),
                ("NORMAL", &target.normals),
                ("TANGENT", &target.tangents),
            ] {
                let Some(offsets) = offsets else { continue };
                if offsets.len() != n {
                    return Err(SceneErrorKind::Invalid(format!(
                        "{what}: morph target {t} has {} {name} offsets but there are {n} positions",
                        offsets.len()
                    )));
                }
                if let Some(i) = offsets.iter().position(|o| !o.is_finite()) {
                    return Err(SceneErrorKind::NonFinite(format!(
                        "{what}: morph target {t}'s {name} offset {i} is not finite"
                    )));
                }
            }
        }
        if let Some((i, &v)) = self
            .indices
            .iter()
            .enumerate()
            .find(|(_, v)| **v as usize >= n)
        {
            return Err(SceneErrorKind::OutOfRange(format!(
                "{what}: index {i} is {v} but there are only {n} vertices"
            )));
        }
        if let Some(i) = self.positions.iter().position(|p| !p.is_finite()) {
            return Err(SceneErrorKind::NonFinite(format!(
                "{what}: position {i} is not finite ({})",
                self.positions[i]
            )));
        }
        Ok(())
    }

    /// Gives every triangle its own vertices and their face normal.
    fn unweld_for_flat_normals(&mut self) {
        let idx = std::mem::take(&mut self.indices);
        self.positions = normals::unweld(&self.positions, &idx);
        self.normals = Some(normals::flat_normals(&self.positions));
        for v in [&mut self.uv0, &mut self.uv1].into_iter().flatten() {
            *v = normals::unweld(v, &idx);
        }
        if let Some(v) = &mut self.tangents {
            *v = normals::unweld(v, &idx);
        }
        if let Some(v) = &mut self.colors {
            *v = normals::unweld(v, &idx);
        }
        if let Some(v) = &mut self.joints {
            *v = normals::unweld(v, &idx);
        }
        if let Some(v) = &mut self.weights {
            *v = normals::unweld(v, &idx);
        }
        for target in &mut self.morph_targets {
            for v in [
                &mut target.positions,
                &mut target.normals,
                &mut target.tangents,
            ]
            .into_iter()
            .flatten()
            {
                *v = normals::unweld(v, &idx);
            }
        }
        self.indices = (0..self.positions.len() as u32).collect();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn triangle() -> VertexData {
        VertexData {
            positions: vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::new(1.0, 1.0, 0.0)],
            indices: vec![0, 1, 2, 1, 3, 2],
            uv0: Some(vec![Vec2::ZERO, Vec2::X, Vec2::Y, Vec2::ONE]),
            ..Default::default()
        }
    }

    #[test]
    fn missing_normals_become_flat_and_tangents_generated() {
        let p = triangle().into_primitive(0, "test").unwrap();
        assert_eq!(p.vertex_count(), 6, "unwelded for flat normals");
        assert_eq!(p.triangle_count(), 2);
        assert!(p.normals.iter().all(|n| *n == Vec3::Z));
        assert_eq!(p.tangent_source, TangentSource::Generated);
        assert!(
            p.tangents
                .iter()
                .all(|t| (t.truncate() - Vec3::X).length() < 1e-5)
        );
        assert_eq!(p.bounds.max, Vec3::new(1.0, 1.0, 0.0));
    }

    #[test]
    fn bad_data_is_an_error() {
        let mut d = triangle();
        d.indices.push(9);
        d.indices.extend([0, 0]);
        assert!(matches!(
            d.into_primitive(0, "p"),
            Err(SceneErrorKind::OutOfRange(m)) if m.contains("index 6 is 9 but there are only 4 vertices")
        ));
        let mut d = triangle();
        d.colors = Some(vec![Vec4::ONE]);
        assert!(matches!(
            d.into_primitive(0, "p"),
            Err(SceneErrorKind::Invalid(_))
        ));
        let mut d = triangle();
        d.positions[1].x = f32::NAN;
        assert!(matches!(
            d.into_primitive(0, "p"),
            Err(SceneErrorKind::NonFinite(_))
        ));
    }
}
