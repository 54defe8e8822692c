//! The Plan: everything the compiler decided, as plain serializable data. The same value
//! is printed by `kiln compile`, snapshot-tested, drawn by the editor and executed.

pub mod access;
pub mod diff;
pub mod outcome;
pub mod wire;

use crate::desc::Origin;
pub use access::{Load, PlannedAccess, State, Store, Transition, Usages};
pub use outcome::{
    CulledPass, Lifetime, ParamValue, PhysicalTexture, ScheduleChoice, ScheduleStrategy,
};
use serde::Serialize;
use std::sync::Arc;

/// A name shared by every place in the plan that mentions it.
pub type Name = Arc<str>;

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Plan {
    pub graph: String,
    pub width: u32,
    pub height: u32,
    pub features: Vec<String>,
    pub limits: String,
    pub schedule: ScheduleStrategy,
    /// For `min-memory`: the order kept and the peak transient bytes of both candidate
    /// orders, each measured like `memory.lower_bound_bytes`. `None` for `declaration`.
    pub schedule_choice: Option<ScheduleChoice>,
    /// Kept passes in execution order.
    pub passes: Vec<PlannedPass>,
    /// Every pass of the composed graph, in declaration order: what `declared_index` and
    /// the passes of `edges` index.
    pub declared_passes: Vec<Name>,
    /// Every resource of the composed graph, in declaration order: what the resources of
    /// `edges` index.
    pub declared_resources: Vec<Name>,
    /// Every dependency edge between declared passes, culled ones included, from the
    /// rules in the format docs: an order through a culled pass still binds kept passes.
    /// Indices, not names: a graph may have millions of edges.
    pub edges: Vec<PlannedEdge>,
    pub culled: Vec<CulledPass>,
    /// Resources used by kept passes, in declaration order.
    pub resources: Vec<PlannedResource>,
    /// Declared resources no kept pass uses.
    pub unused_resources: Vec<Name>,
    pub physical_textures: Vec<PhysicalTexture>,
    pub buffer_arena_bytes: u64,
    pub memory: Memory,
    pub stats: Stats,
    /// The conventions the byte figures rest on.
    pub layout: Layout,
}

/// One dependency between two declared passes, by their index in `declared_passes`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct PlannedEdge {
    pub from: u32,
    pub to: u32,
    pub cause: EdgeCause,
    /// The resource the edge is about, by its index in `declared_resources`; `None` for
    /// `after`.
    pub resource: Option<u32>,
    /// `from` runs before `to`.
    pub orders: bool,
    /// Keeping `to` keeps `from` alive.
    pub keeps_alive: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum EdgeCause {
    /// A writer before its readers, or an overwriter before an updater.
    Data,
    /// `after: [...]`.
    After,
    /// A `History` resource: its readers (last frame's contents) before its writers, and
    /// the writers kept alive by the readers.
    History,
}

/// Alignments and texel sizes the memory figures use.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Layout {
    /// Every heap offset and transient's heap size is a multiple of this.
    pub heap_alignment: u64,
    /// Transient buffers are placed in the arena at multiples of this.
    pub arena_alignment: u64,
    /// Bytes per texel of the depth and stencil formats, which have no copy size in
    /// wgpu-types: the size drivers allocate.
    pub depth_stencil_texel_bytes: std::collections::BTreeMap<&'static str, u64>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlannedPass {
    pub name: Name,
    /// Its index in the composed graph's `passes` (after `extends`).
    pub declared_index: usize,
    pub kind: &'static str,
    pub shader: Option<String>,
    pub entry: Option<String>,
    pub label: Option<String>,
    pub group: Option<String>,
    pub side_effect: bool,
    pub params: Vec<(String, ParamValue)>,
    pub slots: Vec<(String, Name)>,
    /// Optional reads with no producer this frame: the executor binds a default.
    pub defaulted: Vec<Name>,
    pub accesses: Vec<PlannedAccess>,
    /// State changes needed before the pass runs.
    pub transitions: Vec<Transition>,
    /// A compute pass's `dispatch:`, resolved to sizes; absent when the pass has none.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub dispatch: Option<PlannedDispatch>,
}

/// How many workgroups a compute pass dispatches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum PlannedDispatch {
    /// One invocation per element of this extent, in workgroups of the shader's size.
    Invocations([u32; 3]),
    /// Exactly these workgroups.
    Workgroups([u32; 3]),
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlannedResource {
    pub name: Name,
    pub origin: Origin,
    pub desc: ResourceShape,
    pub usages: Usages,
    pub lifetime: Lifetime,
    /// Bytes of the resource itself.
    pub bytes: u64,
    /// Bytes it takes in the heap (aligned).
    pub heap_bytes: u64,
    pub transient_attachment: bool,
    /// Physical texture slot (textures) under physical reuse.
    pub physical_slot: Option<u32>,
    /// Offset in the buffer arena (buffers) under physical reuse.
    pub arena_offset: Option<u64>,
    /// Offset in the heap under heap placement.
    pub heap_offset: Option<u64>,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub enum ResourceShape {
    Texture {
        /// wgpu-types' own format; the JSON plan names it as graph files do.
        #[serde(serialize_with = "wire::format")]
        format: wgpu_types::TextureFormat,
        width: u32,
        height: u32,
        depth_or_layers: u32,
        /// `D2` (layers) or `D3` (depth slices).
        #[serde(serialize_with = "wire::dimension")]
        dimension: wgpu_types::TextureDimension,
        mips: u32,
        samples: u32,
    },
    Buffer {
        size: u64,
    },
}

/// The memory figures, for transients only; imported and history resources are counted
/// in `Stats::persistent_bytes`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Memory {
    /// Every transient in its own allocation.
    pub naive_bytes: u64,
    /// The most bytes alive at any step of the schedule.
    pub lower_bound_bytes: u64,
    /// The heap size heap placement reaches.
    pub heap_bytes: u64,
    /// What physical reuse allocates: shared textures plus the buffer arena.
    pub physical_bytes: u64,
    /// The transient attachments' share of `naive_bytes`: textures a tile-based GPU keeps
    /// in tile memory alone (the figures above count them, as other GPUs allocate them).
    pub transient_attachment_bytes: u64,
    /// `lower_bound_bytes` with the transient attachments taking no memory: the least a
    /// tile-based GPU needs.
    pub tiled_lower_bound_bytes: u64,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub struct Stats {
    pub declared_passes: usize,
    pub kept_passes: usize,
    pub culled_passes: usize,
    pub resources: usize,
    pub transients: usize,
    pub physical_textures: usize,
    pub transitions: usize,
    pub dependency_edges: usize,
    pub persistent_bytes: u64,
}

impl PlannedPass {
    /// A parameter's value. The compiler fills in the schema's default for every parameter
    /// the file leaves out, so a kind's own parameters are always present.
    pub fn param(&self, name: &str) -> Option<&ParamValue> {
        self.params.iter().find(|(n, _)| n == name).map(|(_, v)| v)
    }

    /// A numeric parameter (`F32` or `U32`) as f32.
    pub fn number(&self, name: &str) -> Option<f32> {
        match self.param(name)? {
            ParamValue::F32(x) => Some(*x),
            ParamValue::U32(x) => Some(*x as f32),
            _ => None,
        }
    }

    pub fn flag(&self, name: &str) -> Option<bool> {
        match self.param(name)? {
            ParamValue::Bool(b) => Some(*b),
            _ => None,
        }
    }
}

impl Plan {
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).expect("plans are plain data")
    }
}
