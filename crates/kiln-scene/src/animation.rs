//! Node animation, as glTF defines it: a clip's channels each drive one property
//! (translation, rotation or scale) of one entity's local transform, or four of its morph
//! weights, from the keyframes of a sampler. [`sample`] gives the clip's local transforms at
//! a time, [`sample_weights`] its morph weights; [`crate::Scene::apply_animation`] puts them
//! on the entities.

use crate::transform::Transform;
use glam::{Quat, Vec4};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Interpolation {
    /// The value of the keyframe at or before the time.
    Step,
    /// Straight between keyframes; rotations by spherical interpolation on the shorter arc.
    Linear,
    /// Cubic Hermite between keyframes, with each keyframe's in- and out-tangents.
    CubicSpline,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Property {
    Translation,
    Rotation,
    Scale,
    /// Morph weights `first` to `first + 3` (those that exist): a glTF weights channel of N
    /// weights is cut into ceil(N / 4) of these, each sampler's xyzw holding four, so they
    /// interpolate as translations do.
    Weights {
        first: usize,
    },
}

/// Keyframes: times in seconds, strictly increasing, and their values (xyz for translation
/// and scale, a quaternion's xyzw for rotation). With [`Interpolation::CubicSpline`] each
/// keyframe has three values in a row: in-tangent, value, out-tangent.
#[derive(Clone, Debug, PartialEq)]
pub struct Sampler {
    pub interpolation: Interpolation,
    pub times: Vec<f32>,
    pub values: Vec<Vec4>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Channel {
    /// Index into `Scene::entities`.
    pub entity: usize,
    pub property: Property,
    /// Index into the clip's `samplers`.
    pub sampler: usize,
}

#[derive(Clone, Debug, PartialEq)]
pub struct Clip {
    pub name: String,
    pub samplers: Vec<Sampler>,
    pub channels: Vec<Channel>,
    /// Every entity the clip animates, with its local transform when nothing animates it:
    /// the properties no channel drives keep these values.
    pub rest: Vec<(usize, Transform)>,
}

impl Clip {
    /// The time of the last keyframe of any sampler; 0 for a clip without keyframes.
    pub fn duration(&self) -> f32 {
        self.samplers
            .iter()
            .filter_map(|s| s.times.last().copied())
            .fold(0.0, f32::max)
    }
}

impl Sampler {
    /// The keyframe count.
    pub fn keyframes(&self) -> usize {
        self.times.len()
    }

    /// The value of keyframe `k` (for cubic splines, the middle of its three).
    fn value(&self, k: usize) -> Vec4 {
        match self.interpolation {
            Interpolation::CubicSpline => self.values[3 * k + 1],
            _ => self.values[k],
        }
    }

    /// The value at `time`. Before the first keyframe it is the first keyframe's value,
    /// after the last the last's (clamped, not extrapolated). Rotations come out as unit
    /// quaternions (the identity where a value has no length).
    pub fn sample(&self, time: f32, rotation: bool) -> Vec4 {
        let n = self.keyframes();
        let raw = if n == 1 || time <= self.times[0] {
            self.value(0)
        } else if time >= self.times[n - 1] {
            self.value(n - 1)
        } else {
            // The keyframe k with times[k] <= time < times[k + 1].
            let k = self.times.partition_point(|&t| t <= time) - 1;
            let dt = self.times[k + 1] - self.times[k];
            let s = (time - self.times[k]) / dt;
            match self.interpolation {
                Interpolation::Step => self.value(k),
                Interpolation::Linear if rotation => {
                    let (a, b) = (unit_quat(self.value(k)), unit_quat(self.value(k + 1)));
                    Vec4::from(shortest_slerp(a, b, s))
                }
                Interpolation::Linear => self.value(k).lerp(self.value(k + 1), s),
                Interpolation::CubicSpline => {
                    // glTF 2.0, appendix C: the tangents are scaled by the keyframe delta.
                    let (s2, s3) = (s * s, s * s * s);
                    let v0 = self.values[3 * k + 1];
                    let out0 = self.values[3 * k + 2];
                    let in1 = self.values[3 * (k + 1)];
                    let v1 = self.values[3 * (k + 1) + 1];
                    (2.0 * s3 - 3.0 * s2 + 1.0) * v0
                        + dt * (s3 - 2.0 * s2 + s) * out0
                        + (-2.0 * s3 + 3.0 * s2) * v1
                        + dt * (s3 - s2) * in1
                }
            }
        };
        if rotation {
            Vec4::from(unit_quat(raw))
        } else {
            raw
        }
    }
}

fn unit_quat(v: Vec4) -> Quat {
    crate::transform::normalized_quat(Quat::from_vec4(v)).unwrap_or(Quat::IDENTITY)
}

/// Spherical interpolation from `a` to `b` (unit quaternions) on the shorter of the two arcs
/// between their rotations: `b` and `-b` are the same rotation, and the one nearer `a` is
/// taken.
fn shortest_slerp(a: Quat, b: Quat, s: f32) -> Quat {
    let b = if a.dot(b) < 0.0 { -b } else { b };
    let cos = a.dot(b).min(1.0);
    if cos > 0.9995 {
        // Nearly the same rotation: the sine below would vanish; a normalized lerp is exact
        // to rounding here.
        return (a * (1.0 - s) + b * s).normalize();
    }
    let angle = cos.acos();
    let sin = angle.sin();
    a * (((1.0 - s) * angle).sin() / sin) + b * ((s * angle).sin() / sin)
}

/// The local transform of every entity the clip animates, at `time` seconds.
pub fn sample(clip: &Clip, time: f32) -> Vec<(usize, Transform)> {
    let mut poses = clip.rest.clone();
    for channel in &clip.channels {
        if matches!(channel.property, Property::Weights { .. }) {
            continue;
        }
        let Some((_, pose)) = poses.iter_mut().find(|(e, _)| *e == channel.entity) else {
            continue;
        };
        let sampler = &clip.samplers[channel.sampler];
        let value = sampler.sample(time, channel.property == Property::Rotation);
        match channel.property {
            Property::Translation => pose.translation = value.truncate(),
            Property::Rotation => pose.rotation = Quat::from_vec4(value),
            Property::Scale => pose.scale = value.truncate(),
            Property::Weights { .. } => {}
        }
    }
    poses
}

/// The morph weights the clip drives at `time` seconds: per weights channel, its entity, the
/// index of its first weight, and four values (those past the entity's weights are unused).
pub fn sample_weights(clip: &Clip, time: f32) -> Vec<(usize, usize, Vec4)> {
    clip.channels
        .iter()
        .filter_map(|channel| match channel.property {
            Property::Weights { first } => Some((
                channel.entity,
                first,
                clip.samplers[channel.sampler].sample(time, false),
            )),
            _ => None,
        })
        .collect()
}
