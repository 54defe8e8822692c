//! glTF animations to clips: translation, rotation and scale channels with their samplers.
//! The file's clips are read once, aimed at its nodes; each placement of the model aims a
//! copy at the entities its nodes became. Morph-target weight channels are skipped with a
//! warning.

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
        for channel in animation.channels() {
            let what = format!("animation {a} channel {}", channel.index());
            let target = channel.target();
            let property = match target.property() {
                gltf::animation::Property::Translation => Property::Translation,
                gltf::animation::Property::Rotation => Property::Rotation,
                gltf::animation::Property::Scale => Property::Scale,
                gltf::animation::Property::MorphTargetWeights => {
                    scene.warn(
                        file.path,
                        format!("{what}: morph target weights are not animated; skipped"),
                    );
                    continue;
                }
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
            let node = target.node();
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
        Property::Rotation => {
            output.dimensions() == Dimensions::Vec4
                && (output.data_type() == DataType::F32
                    || (output.normalized()
                        && matches!(
                            output.data_type(),
                            DataType::I8 | DataType::U8 | DataType::I16 | DataType::U16
                        )))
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
    let reader = channel.reader(|b| file.buffers.get(b.index()).map(|d| &d.0[..]));
    let times: Vec<f32> = reader
        .read_inputs()
        .ok_or_else(|| invalid("its times cannot be read".to_string()))?
        .collect();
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
    if times.len() != input.count() || values.len() != output.count() {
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
