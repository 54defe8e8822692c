//! Skinned and morphed glTF meshes posed at a time, in f64, read from the file itself: the
//! ground truth for the GPU pre-pass that poses them. Nothing here goes through the scene
//! importer; the file's nodes, animations, skins and morph targets are read with the `gltf`
//! crate and evaluated from the glTF 2.0 specification:
//!
//! - every animation is sampled at the time, clamped to its keyframes (step, linear with
//!   spherical interpolation of rotations on the shorter arc, cubic Hermite splines with
//!   tangents scaled by the keyframe interval); animations play together, a later one
//!   winning where two drive the same property;
//! - node matrices are T * R * S (or the node's matrix), composed from the roots down;
//! - a vertex is morphed first: base position plus each target's offset times its weight
//!   (the node's weights, else the mesh's, else zero, unless animated);
//! - then skinned: the sum over its four influences of weight * joint world * inverse bind,
//!   with the weights divided by their sum (a vertex without weight is not skinned), which
//!   gives the world position; the skinned node's own transform is ignored. An unskinned
//!   vertex is placed by its node's world matrix.

use glam::{DMat4, DQuat, DVec3, DVec4};
use gltf::animation::util::ReadOutputs;
use std::path::Path;

/// One primitive of the posed mesh: a world position per vertex of the file's primitive
/// (before any unwelding), and its triangle list as the file indexes it.
#[derive(Clone, Debug)]
pub struct PosedPrimitive {
    pub positions: Vec<DVec3>,
    pub indices: Vec<u32>,
}

/// A node's local transform as the animations see it.
#[derive(Clone, Copy, Debug)]
enum Local {
    Matrix(DMat4),
    Trs(DVec3, DQuat, DVec3),
}

impl Local {
    fn matrix(&self) -> DMat4 {
        match *self {
            Local::Matrix(m) => m,
            Local::Trs(t, r, s) => {
                DMat4::from_translation(t) * DMat4::from_quat(r) * DMat4::from_scale(s)
            }
        }
    }
}

/// The nodes of a loaded file at one moment.
struct Posed {
    world: Vec<DMat4>,
    weights: Vec<Vec<f64>>,
}

/// The triangles' primitives of `node`'s mesh posed at `time` seconds, in world space.
pub fn pose_node(path: &Path, node: usize, time: f64) -> Result<Vec<PosedPrimitive>, String> {
    let gltf = gltf::Gltf::open(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let buffers = gltf::import_buffers(&gltf.document, path.parent(), gltf.blob.clone())
        .map_err(|e| format!("{}: {e}", path.display()))?;
    let document = &gltf.document;
    let posed = pose_nodes(document, &buffers, time)?;
    let n = document
        .nodes()
        .nth(node)
        .ok_or_else(|| format!("no node {node}"))?;
    let mesh = n.mesh().ok_or_else(|| format!("node {node} has no mesh"))?;
    let joint_matrices: Option<Vec<DMat4>> = match n.skin() {
        None => None,
        Some(skin) => {
            let reader = skin.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let joints: Vec<usize> = skin.joints().map(|j| j.index()).collect();
            let inverse_bind: Vec<DMat4> = match reader.read_inverse_bind_matrices() {
                Some(m) => m
                    .map(|c| DMat4::from_cols_array_2d(&c.map(|r| r.map(f64::from))))
                    .collect(),
                None => vec![DMat4::IDENTITY; joints.len()],
            };
            Some(
                joints
                    .iter()
                    .zip(&inverse_bind)
                    .map(|(&j, ibm)| posed.world[j] * *ibm)
                    .collect(),
            )
        }
    };
    let weights = &posed.weights[node];
    let mut out = Vec::new();
    for primitive in mesh.primitives() {
        let reader = primitive.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
        let mut positions: Vec<DVec3> = reader
            .read_positions()
            .ok_or("no positions")?
            .map(|p| DVec3::from(p.map(f64::from)))
            .collect();
        for (t, (offsets, _, _)) in reader.read_morph_targets().enumerate() {
            let w = weights.get(t).copied().unwrap_or(0.0);
            if let Some(offsets) = offsets {
                for (p, d) in positions.iter_mut().zip(offsets) {
                    *p += w * DVec3::from(d.map(f64::from));
                }
            }
        }
        let influences = match (
            &joint_matrices,
            reader.read_joints(0),
            reader.read_weights(0),
        ) {
            (Some(m), Some(j), Some(w)) => Some((
                m,
                j.into_u16().collect::<Vec<_>>(),
                w.into_f32().collect::<Vec<_>>(),
            )),
            _ => None,
        };
        let positions: Vec<DVec3> = match influences {
            Some((matrices, joints, vertex_weights)) => positions
                .iter()
                .enumerate()
                .map(|(i, p)| {
                    let w = vertex_weights[i].map(f64::from);
                    let sum: f64 = w.iter().sum();
                    if sum <= 0.0 {
                        return posed.world[node].transform_point3(*p);
                    }
                    let mut skinned = DVec3::ZERO;
                    for k in 0..4 {
                        let m = matrices[joints[i][k] as usize];
                        skinned += (w[k] / sum) * m.transform_point3(*p);
                    }
                    skinned
                })
                .collect(),
            None => positions
                .iter()
                .map(|p| posed.world[node].transform_point3(*p))
                .collect(),
        };
        let indices = match reader.read_indices() {
            Some(i) => i.into_u32().collect(),
            None => (0..positions.len() as u32).collect(),
        };
        out.push(PosedPrimitive { positions, indices });
    }
    Ok(out)
}

/// Every node's world matrix and morph weights at `time`.
fn pose_nodes(
    document: &gltf::Document,
    buffers: &[gltf::buffer::Data],
    time: f64,
) -> Result<Posed, String> {
    let mut locals: Vec<Local> = document
        .nodes()
        .map(|n| match n.transform() {
            gltf::scene::Transform::Matrix { matrix } => {
                Local::Matrix(DMat4::from_cols_array_2d(&matrix.map(|c| c.map(f64::from))))
            }
            gltf::scene::Transform::Decomposed {
                translation,
                rotation,
                scale,
            } => Local::Trs(
                DVec3::from(translation.map(f64::from)),
                DQuat::from_array(rotation.map(f64::from)).normalize(),
                DVec3::from(scale.map(f64::from)),
            ),
        })
        .collect();
    let mut weights: Vec<Vec<f64>> = document
        .nodes()
        .map(|n| {
            let targets = n
                .mesh()
                .and_then(|m| m.primitives().next())
                .map_or(0, |p| p.morph_targets().len());
            match n.weights().or_else(|| n.mesh().and_then(|m| m.weights())) {
                Some(w) => w.iter().map(|&x| f64::from(x)).collect(),
                None => vec![0.0; targets],
            }
        })
        .collect();
    for animation in document.animations() {
        for channel in animation.channels() {
            let reader = channel.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
            let times: Vec<f64> = reader
                .read_inputs()
                .ok_or("animation times")?
                .map(f64::from)
                .collect();
            let (values, width): (Vec<f64>, usize) =
                match reader.read_outputs().ok_or("animation values")? {
                    ReadOutputs::Translations(v) | ReadOutputs::Scales(v) => {
                        (v.flat_map(|x| x.map(f64::from)).collect(), 3)
                    }
                    ReadOutputs::Rotations(v) => {
                        (v.into_f32().flat_map(|x| x.map(f64::from)).collect(), 4)
                    }
                    ReadOutputs::MorphTargetWeights(v) => {
                        let w: Vec<f64> = v.into_f32().map(f64::from).collect();
                        let node = channel.target().node().index();
                        let width = weights[node].len().max(1);
                        (w, width)
                    }
                };
            let interpolation = channel.sampler().interpolation();
            let node = channel.target().node().index();
            use gltf::animation::Property;
            let property = channel.target().property();
            let rotation = property == Property::Rotation;
            let value = sample(interpolation, &times, &values, width, time, rotation);
            let (t, r, s) = match locals[node] {
                Local::Trs(t, r, s) => (t, r, s),
                // glTF forbids animating a node that has a matrix.
                Local::Matrix(_) => continue,
            };
            locals[node] = match property {
                Property::Translation => Local::Trs(DVec3::from_slice(&value), r, s),
                Property::Rotation => Local::Trs(t, DQuat::from_slice(&value).normalize(), s),
                Property::Scale => Local::Trs(t, r, DVec3::from_slice(&value)),
                Property::MorphTargetWeights => {
                    weights[node] = value;
                    locals[node]
                }
            };
        }
    }
    let mut world = vec![DMat4::IDENTITY; locals.len()];
    let mut parent = vec![None; locals.len()];
    for n in document.nodes() {
        for c in n.children() {
            parent[c.index()] = Some(n.index());
        }
    }
    // Parents before children: walk down from each node to its root.
    fn world_of(
        i: usize,
        parent: &[Option<usize>],
        locals: &[Local],
        done: &mut [Option<DMat4>],
    ) -> DMat4 {
        if let Some(m) = done[i] {
            return m;
        }
        let m = match parent[i] {
            Some(p) => world_of(p, parent, locals, done) * locals[i].matrix(),
            None => locals[i].matrix(),
        };
        done[i] = Some(m);
        m
    }
    let mut done = vec![None; locals.len()];
    for (i, w) in world.iter_mut().enumerate() {
        *w = world_of(i, &parent, &locals, &mut done);
    }
    Ok(Posed { world, weights })
}

/// A sampler's value at `time`: `width` numbers per keyframe value (three values per
/// keyframe for cubic splines: in-tangent, value, out-tangent).
fn sample(
    interpolation: gltf::animation::Interpolation,
    times: &[f64],
    values: &[f64],
    width: usize,
    time: f64,
    rotation: bool,
) -> Vec<f64> {
    use gltf::animation::Interpolation::*;
    let cubic = interpolation == CubicSpline;
    let value = |k: usize| -> Vec<f64> {
        let entry = if cubic { 3 * k + 1 } else { k };
        values[entry * width..(entry + 1) * width].to_vec()
    };
    let last = times.len() - 1;
    if time <= times[0] {
        return value(0);
    }
    if time >= times[last] {
        return value(last);
    }
    let k = (0..last).rfind(|&k| times[k] <= time).unwrap_or(0);
    let dt = times[k + 1] - times[k];
    let s = (time - times[k]) / dt;
    match interpolation {
        Step => value(k),
        Linear if rotation => {
            let a = DQuat::from_slice(&value(k)).normalize();
            let b = DQuat::from_slice(&value(k + 1)).normalize();
            let q = slerp_shorter(a, b, s);
            vec![q.x, q.y, q.z, q.w]
        }
        Linear => value(k)
            .iter()
            .zip(value(k + 1))
            .map(|(a, b)| a + (b - a) * s)
            .collect(),
        CubicSpline => {
            let at = |entry: usize| &values[entry * width..(entry + 1) * width];
            let (v0, out0, in1, v1) = (
                at(3 * k + 1),
                at(3 * k + 2),
                at(3 * (k + 1)),
                at(3 * (k + 1) + 1),
            );
            let (s2, s3) = (s * s, s * s * s);
            (0..width)
                .map(|c| {
                    (2.0 * s3 - 3.0 * s2 + 1.0) * v0[c]
                        + (s3 - 2.0 * s2 + s) * dt * out0[c]
                        + (-2.0 * s3 + 3.0 * s2) * v1[c]
                        + (s3 - s2) * dt * in1[c]
                })
                .collect()
        }
    }
}

/// Spherical interpolation along the shorter arc, from the angle between the two.
fn slerp_shorter(a: DQuat, b: DQuat, s: f64) -> DQuat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    let angle = a.dot(b).clamp(-1.0, 1.0).acos();
    if angle < 1e-12 {
        return a;
    }
    let v = DVec4::from(a) * (((1.0 - s) * angle).sin() / angle.sin())
        + DVec4::from(b) * ((s * angle).sin() / angle.sin());
    DQuat::from_vec4(v).normalize()
}
