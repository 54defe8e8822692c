//! What deforms a primitive before it is drawn: skin influences (up to four joints per
//! vertex, glTF `JOINTS_0` / `WEIGHTS_0`) and morph targets (glTF `targets`: position,
//! normal and tangent offsets). glTF's order is morph first, then skin.

use crate::aabb::Aabb;
use glam::{Mat4, Vec3, Vec4};

/// The most morph targets one primitive may have; a file with more is refused. The GPU
/// pre-pass reads every target's offsets for every vertex, so the cost grows with the count.
pub const MAX_MORPH_TARGETS: usize = 64;

/// Four joints and their weights per vertex. The weights are non-negative and divided by
/// their sum at import, so each vertex's weights add up to 1; a vertex whose weights are all
/// zero is not skinned (it stays where the mesh puts it).
#[derive(Clone, Debug, PartialEq)]
pub struct SkinWeights {
    /// Indices into the skin's joint list.
    pub joints: Vec<[u16; 4]>,
    pub weights: Vec<Vec4>,
    /// Every joint some vertex gives a weight above zero, each once, in increasing order.
    pub used_joints: Vec<u16>,
    /// Whether some vertex has no weight at all.
    pub unweighted: bool,
}

impl SkinWeights {
    /// Checks and normalizes raw influences; `what` names the primitive in errors.
    pub fn new(joints: Vec<[u16; 4]>, mut weights: Vec<Vec4>, what: &str) -> Result<Self, String> {
        if joints.len() != weights.len() {
            return Err(format!(
                "{what}: JOINTS_0 has {} entries but WEIGHTS_0 has {}",
                joints.len(),
                weights.len()
            ));
        }
        let mut used = std::collections::BTreeSet::new();
        let mut unweighted = false;
        for (i, (w, j)) in weights.iter_mut().zip(&joints).enumerate() {
            if !w.is_finite() || w.min_element() < 0.0 {
                return Err(format!(
                    "{what}: vertex {i} has joint weights {w}; they must be finite and not negative"
                ));
            }
            let sum = w.element_sum();
            if sum > 0.0 {
                *w /= sum;
                for k in 0..4 {
                    if w[k] > 0.0 {
                        used.insert(j[k]);
                    }
                }
            } else {
                unweighted = true;
            }
        }
        Ok(SkinWeights {
            joints,
            weights,
            used_joints: used.into_iter().collect(),
            unweighted,
        })
    }

    /// The highest joint index a weighted vertex uses.
    pub fn max_joint(&self) -> Option<u16> {
        self.used_joints.last().copied()
    }
}

/// One morph target's offsets, one per vertex of the primitive; an attribute the target
/// does not move is `None`.
#[derive(Clone, Debug, PartialEq)]
pub struct MorphTarget {
    pub positions: Option<Vec<Vec3>>,
    pub normals: Option<Vec<Vec3>>,
    /// Offsets of the tangents' xyz; their sign (w) is not morphed.
    pub tangents: Option<Vec<Vec3>>,
    /// The box around the position offsets (zero when there are none), for bounds.
    pub offset_bounds: Aabb,
}

impl MorphTarget {
    pub fn new(
        positions: Option<Vec<Vec3>>,
        normals: Option<Vec<Vec3>>,
        tangents: Option<Vec<Vec3>>,
    ) -> MorphTarget {
        let offset_bounds = positions
            .as_ref()
            .and_then(|p| Aabb::from_points(p.iter().copied()))
            .unwrap_or(Aabb {
                min: Vec3::ZERO,
                max: Vec3::ZERO,
            });
        MorphTarget {
            positions,
            normals,
            tangents,
            offset_bounds,
        }
    }
}

/// A box holding every vertex of a primitive whose bind-pose box is `bounds`, once morphed
/// with `weights` (missing weights count as 0) and skinned with `joint_matrices` (when
/// skinned). Conservative: each morphed position lies in the box widened by every target's
/// weighted offset box, and a skinned position is a weighted mean of that point under the
/// joints it uses, so it lies in the union of the box under each of them.
pub fn posed_bounds(
    bounds: Aabb,
    targets: &[MorphTarget],
    weights: &[f32],
    skin: Option<(&SkinWeights, &[Mat4])>,
) -> Aabb {
    let mut morphed = bounds;
    for (t, &w) in targets.iter().zip(weights) {
        let (a, b) = (t.offset_bounds.min * w, t.offset_bounds.max * w);
        morphed.min += a.min(b);
        morphed.max += a.max(b);
    }
    let Some((skin, matrices)) = skin else {
        return morphed;
    };
    let mut out: Option<Aabb> = skin.unweighted.then_some(morphed);
    for &j in &skin.used_joints {
        let m = matrices.get(j as usize).copied().unwrap_or(Mat4::IDENTITY);
        let b = morphed.transformed(&m);
        out = Some(out.map_or(b, |o| o.union(b)));
    }
    out.unwrap_or(morphed)
}
