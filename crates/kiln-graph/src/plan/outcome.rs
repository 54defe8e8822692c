//! What the compile stages decided, in the plan's words: which passes were culled and why,
//! the schedule chosen, each resource's lifetime, the physical textures, and the
//! parameters with their types settled.

use super::Name;
use serde::Serialize;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CulledPass {
    pub pass: Name,
    /// Why, as a stable code: `condition` (its `when:` is false for the scene),
    /// `no-producer` (a required input lost every producer) or `unused` (nothing it
    /// writes reaches the output or a side-effect pass).
    pub code: &'static str,
    pub reason: String,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Lifetime {
    pub first: u32,
    pub last: u32,
}

impl Lifetime {
    pub fn overlaps(self, other: Lifetime) -> bool {
        self.first <= other.last && other.first <= self.last
    }
}

#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ScheduleStrategy {
    /// Declaration order wherever dependencies allow: the order the author wrote.
    #[default]
    Declaration,
    /// Among ready passes, run the one that raises live memory least (frees most). The
    /// greedy choice is myopic, so the declaration order is kept when its peak is lower.
    MinMemory,
}

/// What `--schedule min-memory` compared: the peak of each candidate order, measured on
/// the lifetimes the plan itself would have with that order, and the order it kept.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct ScheduleChoice {
    pub chosen: ScheduleStrategy,
    pub declaration_peak_bytes: u64,
    pub min_memory_peak_bytes: u64,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhysicalTexture {
    pub slot: u32,
    #[serde(serialize_with = "super::wire::format")]
    pub format: wgpu_types::TextureFormat,
    pub width: u32,
    pub height: u32,
    pub depth_or_layers: u32,
    #[serde(serialize_with = "super::wire::dimension")]
    pub dimension: wgpu_types::TextureDimension,
    pub mips: u32,
    pub samples: u32,
    pub usages: super::access::Usages,
    pub transient_attachment: bool,
    pub bytes: u64,
    pub resources: Vec<Name>,
}

/// A parameter with its type settled and its default filled in.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum ParamValue {
    Bool(bool),
    U32(u32),
    I32(i32),
    F32(f32),
    Vec(Vec<f32>),
    Enum(String),
}
