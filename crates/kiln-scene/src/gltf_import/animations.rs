//! glTF animations to clips: translation, rotation, scale and morph-weight channels with
//! their samplers. The file's clips are read once, aimed at its nodes; each placement of the
//! model aims a copy at the entities its nodes became. A weights channel of N weights
//! becomes ceil(N / 4) channels of four (`Property::Weights`).

use super::GltfFile;
use crate::animation::{Channel, Clip, Interpolation, Property, Sampler};
use crate::error::{SceneError, SceneErrorKind};
use crate::scene::Scene;
use crate::transform::Transform;
use glam::{Quat, Vec3, Vec4};
use gltf::accessor::{DataType, Dimensions};
use std::collections::HashMap;
use std::path::Path;

/// The file's clips, with node indices where a scene clip has entity indices.
pub fn read(file: &GltfFile, scene: &mut Scene) -> Result<Vec<Clip>, SceneError> {
    let mut clips = Vec::new();
    for animation in file.document.animations() {
        let a = animation.index();
        let name = animation
            .name()
            .map_or_else(|| format!("animation {a}"), str::to_string);
        let mut clip = Clip {
            name,
            samplers: Vec::new(),
            channels: Vec::new(),
            rest: Vec::new(),
        };
        // glTF sampler index to clip sampler index.
        let mut samplers: HashMap<usize, usize> = HashMap::new();
        // glTF sampler index of a weights channel to its first clip sampler.
        let mut weight_samplers: HashMap<(usize, usize), usize> = HashMap::new();
        for channel in animation.channels() {
            let what = format!("animation {a} channel {}", channel.index());
            let target = channel.target();
            let node = target.node();
            if target.property() == gltf::animation::Property::MorphTargetWeights {
                let Some(count) = morph_target_count(&node) else {
                    scene.warn(
                        file.path,
                        format!(
                            "{what}: animates the morph weights of node {}, whose mesh has no morph targets; skipped",
                            node.index()
                        ),
                    );
                    continue;
                };
                let gltf_sampler = (channel.sampler().index(), count);
                let first_sampler = match weight_samplers.get(&gltf_sampler) {
                    Some(&s) => s,
                    None => {
                        let chunks = read_weight_samplers(file, &channel, count, &what)?;
                        weight_samplers.insert(gltf_sampler, clip.samplers.len());
                        clip.samplers.extend(chunks);
                        weight_samplers[&gltf_sampler]
                    }
                };
                for chunk in 0..count.div_ceil(4) {
                    clip.channels.push(Channel {
                        entity: node.index(),
                        property: Property::Weights { first: 4 * chunk },
                        sampler: first_sampler + chunk,
                    });
                }
                continue;
            }
            let property = match target.property() {
                gltf::animation::Property::Translation => Property::Translation,
                gltf::animation::Property::Rotation => Property::Rotation,
                _ => Property::Scale,
            };
            let gltf_sampler = channel.sampler().index();
            let sampler = match samplers.get(&gltf_sampler) {
                Some(&s) => s,
                None => {
                    clip.samplers
                        .push(read_sampler(file, &channel, property, &what)?);
                    samplers.insert(gltf_sampler, clip.samplers.len() - 1);
                    clip.samplers.len() - 1
                }
            };
            if !clip.rest.iter().any(|(n, _)| *n == node.index()) {
                let (t, r, s) = node.transform().decomposed();
                let rotation = crate::transform::normalized_quat(Quat::from_array(r))
                    .unwrap_or(Quat::IDENTITY);
                clip.rest.push((
                    node.index(),
                    Transform {
                        translation: Vec3::from(t),
                        rotation,
                        scale: Vec3::from(s),
                    },
                ));
            }
            clip.channels.push(Channel {
                entity: node.index(),
                property,
                sampler,
            });
        }
        clips.push(clip);
    }
    Ok(clips)
}

/// Adds `clips` (aimed at nodes) to the scene, aimed at the entity each node became.
/// Channels on nodes outside the file's scene are dropped with a warning.
pub fn place(clips: &[Clip], node_entities: &[Option<usize>], path: &Path, scene: &mut Scene) {
    for clip in clips {
        let mut placed = clip.clone();
        let mut dropped = 0;
        placed
            .channels
            .retain_mut(|c| match node_entities[c.entity] {
                Some(e) => {
                    c.entity = e;
                    true
                }
                None => {
                    dropped += 1;
                    false
                }
            });
        placed.rest = clip
            .rest
            .iter()
            .filter_map(|(node, t)| Some((node_entities[*node]?, *t)))
            .collect();
        if dropped > 0 {
            scene.warn(
                path,
                format!(
                    "animation `{}`: {dropped} channel(s) drive nodes outside the scene; skipped",
                    clip.name
                ),
            );
        }
        scene.animations.push(placed);
    }
}

fn read_sampler(
    file: &GltfFile,
    channel: &gltf::animation::Channel,
    property: Property,
    what: &str,
) -> Result<Sampler, SceneError> {
    let invalid =
        |m: String| SceneError::new(file.path, SceneErrorKind::Gltf(format!("{what}: {m}")));
    let sampler = channel.sampler();
    let interpolation = match sampler.interpolation() {
        gltf::animation::Interpolation::Step => Interpolation::Step,
        gltf::animation::Interpolation::Linear => Interpolation::Linear,
        gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
    };
    // The `gltf` readers assume the formats glTF allows, and panic on others.
    let (input, output) = (sampler.input(), sampler.output());
    if (input.data_type(), input.dimensions()) != (DataType::F32, Dimensions::Scalar) {
        return Err(invalid(format!(
            "its times are {:?} {:?}, not float scalars",
            input.data_type(),
            input.dimensions()
        )));
    }
    let format_ok = match property {
        Property::Translation | Property::Scale => {
            (output.data_type(), output.dimensions()) == (DataType::F32, Dimensions::Vec3)
        }
        Property::Weights { .. } => false,
        Property::Rotation => {
            output.dimensions() == Dimensions::Vec4 && float_or_normalized(&output)
        }
    };
    if !format_ok {
        return Err(invalid(format!(
            "its {property:?} values are {:?} {:?}, which glTF does not allow",
            output.data_type(),
            output.dimensions()
        )));
    }
    let per_key = match interpolation {
        Interpolation::CubicSpline => 3,
        _ => 1,
    };
    if output.count() != input.count() * per_key {
        return Err(invalid(format!(
            "{} keyframe times but {} values (want {} per keyframe)",
            input.count(),
            output.count(),
            per_key
        )));
    }
    let times = read_times(file, channel, what)?;
    let reader = channel.reader(|b| file.buffers.get(b.index()).map(|d| &d.0[..]));
    use gltf::animation::util::ReadOutputs;
    let values: Vec<Vec4> = match reader
        .read_outputs()
        .ok_or_else(|| invalid("its values cannot be read".to_string()))?
    {
        ReadOutputs::Translations(v) | ReadOutputs::Scales(v) => {
            v.map(|x| Vec3::from(x).extend(0.0)).collect()
        }
        ReadOutputs::Rotations(v) => v.into_f32().map(Vec4::from).collect(),
        ReadOutputs::MorphTargetWeights(_) => {
            return Err(invalid("morph weights on a transform channel".to_string()));
        }
    };
    if values.len() != output.count() {
        return Err(invalid("its accessors read short".to_string()));
    }
    if values.iter().any(|v| !v.is_finite()) {
        return Err(SceneError::new(
            file.path,
            SceneErrorKind::NonFinite(format!("{what}: a keyframe value is not finite")),
        ));
    }
    Ok(Sampler {
        interpolation,
        times,
        values,
    })
}

/// The morph target count of the node's mesh, when it has targets.
/// Rotations and morph weights may be floats or normalized integers of 8 or 16 bits
/// (glTF 2.0, section 3.11).
fn float_or_normalized(output: &gltf::Accessor) -> bool {
    output.data_type() == DataType::F32
        || (output.normalized()
            && matches!(
                output.data_type(),
                DataType::I8 | DataType::U8 | DataType::I16 | DataType::U16
            ))
}

fn morph_target_count(node: &gltf::Node) -> Option<usize> {
    let mesh = node.mesh()?;
    let count = mesh.primitives().map(|p| p.morph_targets().len()).max()?;
    (count > 0).then_some(count)
}

/// A sampler's keyframe times: float scalars, finite and increasing.
fn read_times(
    file: &GltfFile,
    channel: &gltf::animation::Channel,
    what: &str,
) -> Result<Vec<f32>, SceneError> {
    let invalid =
        |m: String| SceneError::new(file.path, SceneErrorKind::Gltf(format!("{what}: {m}")));
    let input = channel.sampler().input();
    if (input.data_type(), input.dimensions()) != (DataType::F32, Dimensions::Scalar) {
        return Err(invalid(format!(
            "its times are {:?} {:?}, not float scalars",
            input.data_type(),
            input.dimensions()
        )));
    }
    let reader = channel.reader(|b| file.buffers.get(b.index()).map(|d| &d.0[..]));
    let times: Vec<f32> = reader
        .read_inputs()
        .ok_or_else(|| invalid("its times cannot be read".to_string()))?
        .collect();
    if times.len() != input.count() {
        return Err(invalid("its accessors read short".to_string()));
    }
    if let Some(bad) = times.iter().find(|t| !t.is_finite()) {
        return Err(SceneError::new(
            file.path,
            SceneErrorKind::NonFinite(format!("{what}: keyframe time {bad}")),
        ));
    }
    if let Some(k) = times.windows(2).position(|w| w[1] <= w[0]) {
        return Err(invalid(format!(
            "keyframe times must increase: {} then {}",
            times[k],
            times[k + 1]
        )));
    }
    Ok(times)
}

/// The samplers of a weights channel over `count` morph targets: ceil(count / 4) of them,
/// the k-th holding weights 4k to 4k + 3 of every keyframe value (zero past the last).
fn read_weight_samplers(
    file: &GltfFile,
    channel: &gltf::animation::Channel,
    count: usize,
    what: &str,
) -> Result<Vec<Sampler>, SceneError> {
    let invalid =
        |m: String| SceneError::new(file.path, SceneErrorKind::Gltf(format!("{what}: {m}")));
    let sampler = channel.sampler();
    let interpolation = match sampler.interpolation() {
        gltf::animation::Interpolation::Step => Interpolation::Step,
        gltf::animation::Interpolation::Linear => Interpolation::Linear,
        gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
    };
    let output = sampler.output();
    let format_ok = output.dimensions() == Dimensions::Scalar && float_or_normalized(&output);
    if !format_ok {
        return Err(invalid(format!(
            "its weights are {:?} {:?}, which glTF does not allow",
            output.data_type(),
            output.dimensions()
        )));
    }
    let times = read_times(file, channel, what)?;
    let per_key = match interpolation {
        Interpolation::CubicSpline => 3,
        _ => 1,
    };
    let want = times.len() * per_key * count;
    if output.count() != want {
        return Err(invalid(format!(
            "{} keyframe times and {count} morph targets need {want} weights, but there are {}",
            times.len(),
            output.count()
        )));
    }
    let reader = channel.reader(|b| file.buffers.get(b.index()).map(|d| &d.0[..]));
    use gltf::animation::util::ReadOutputs;
    let weights: Vec<f32> = match reader
        .read_outputs()
        .ok_or_else(|| invalid("its values cannot be read".to_string()))?
    {
        ReadOutputs::MorphTargetWeights(w) => w.into_f32().collect(),
        _ => return Err(invalid("transform values on a weights channel".to_string())),
    };
    if weights.len() != want {
        return Err(invalid("its accessors read short".to_string()));
    }
    if weights.iter().any(|w| !w.is_finite()) {
        return Err(SceneError::new(
            file.path,
            SceneErrorKind::NonFinite(format!("{what}: a keyframe weight is not finite")),
        ));
    }
    // One value per keyframe entry (with cubic splines: in-tangent, value, out-tangent),
    // each `count` weights long.
    let entries: Vec<&[f32]> = weights.chunks_exact(count).collect();
    Ok((0..count.div_ceil(4))
        .map(|chunk| Sampler {
            interpolation,
            times: times.clone(),
            values: entries
                .iter()
                .map(|e| {
                    let mut v = [0.0; 4];
                    for (k, slot) in v.iter_mut().enumerate() {
                        *slot = e.get(4 * chunk + k).copied().unwrap_or(0.0);
                    }
                    Vec4::from(v)
                })
                .collect(),
        })
        .collect())
}
