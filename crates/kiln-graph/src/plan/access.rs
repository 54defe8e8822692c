//! The plan's vocabulary for what passes do to resources: usage flags, states and the
//! transitions between them, and attachments' load and store operations. The compile
//! stages fill these in (`compile::usage`); the plan and its readers only use them.

use crate::desc::Access;
use serde::Serialize;

/// Usage flags, named as in wgpu's `TextureUsages` and `BufferUsages`.
pub const COPY_SRC: u32 = 1;
pub const COPY_DST: u32 = 2;
pub const TEXTURE_BINDING: u32 = 4;
pub const STORAGE_BINDING: u32 = 8;
pub const RENDER_ATTACHMENT: u32 = 16;
pub const UNIFORM: u32 = 32;
pub const STORAGE: u32 = 64;
pub const VERTEX: u32 = 128;
pub const INDEX: u32 = 256;
pub const INDIRECT: u32 = 512;

const USAGE_NAMES: [(u32, &str); 10] = [
    (COPY_SRC, "COPY_SRC"),
    (COPY_DST, "COPY_DST"),
    (TEXTURE_BINDING, "TEXTURE_BINDING"),
    (STORAGE_BINDING, "STORAGE_BINDING"),
    (RENDER_ATTACHMENT, "RENDER_ATTACHMENT"),
    (UNIFORM, "UNIFORM"),
    (STORAGE, "STORAGE"),
    (VERTEX, "VERTEX"),
    (INDEX, "INDEX"),
    (INDIRECT, "INDIRECT"),
];

pub fn usage_names(bits: u32) -> impl Iterator<Item = &'static str> {
    USAGE_NAMES
        .iter()
        .filter(move |(b, _)| bits & b != 0)
        .map(|(_, n)| *n)
}

/// A set of usage flags; serialized as the list of their wgpu names.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Usages(pub u32);

impl Usages {
    pub fn names(self) -> Vec<&'static str> {
        usage_names(self.0).collect()
    }

    /// As wgpu's texture usages.
    pub fn texture(self) -> wgpu_types::TextureUsages {
        use wgpu_types::TextureUsages as T;
        [
            (COPY_SRC, T::COPY_SRC),
            (COPY_DST, T::COPY_DST),
            (TEXTURE_BINDING, T::TEXTURE_BINDING),
            (STORAGE_BINDING, T::STORAGE_BINDING),
            (RENDER_ATTACHMENT, T::RENDER_ATTACHMENT),
        ]
        .into_iter()
        .filter(|(bit, _)| self.0 & bit != 0)
        .fold(T::empty(), |u, (_, t)| u | t)
    }

    /// As wgpu's buffer usages.
    pub fn buffer(self) -> wgpu_types::BufferUsages {
        use wgpu_types::BufferUsages as B;
        [
            (COPY_SRC, B::COPY_SRC),
            (COPY_DST, B::COPY_DST),
            (UNIFORM, B::UNIFORM),
            (STORAGE, B::STORAGE),
            (VERTEX, B::VERTEX),
            (INDEX, B::INDEX),
            (INDIRECT, B::INDIRECT),
        ]
        .into_iter()
        .filter(|(bit, _)| self.0 & bit != 0)
        .fold(B::empty(), |u, (_, b)| u | b)
    }
}

impl Serialize for Usages {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(usage_names(self.0))
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum State {
    /// A transient's contents before its first use.
    Undefined,
    /// An imported or history resource's contents from outside this frame.
    External,
    Sampled,
    StorageRead,
    StorageWrite,
    StorageReadWrite,
    ColorAttachment,
    DepthWrite,
    DepthRead,
    ResolveDst,
    CopySrc,
    CopyDst,
    Uniform,
    Vertex,
    Index,
    Indirect,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Hazard {
    /// Read after write.
    Raw,
    /// Write after read.
    War,
    /// Write after write.
    Waw,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Transition {
    pub resource: crate::plan::Name,
    /// The pass's access to `resource` that needs the new state.
    pub access: Access,
    pub before: State,
    pub after: State,
    /// `None` for a first use or a read-to-read state change.
    pub hazard: Option<Hazard>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Load {
    Clear,
    Load,
    DontCare,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Store {
    Store,
    Discard,
    /// A read-only depth attachment stores nothing.
    ReadOnly,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlannedAccess {
    pub resource: crate::plan::Name,
    pub access: Access,
    pub optional: bool,
    pub load: Option<Load>,
    pub store: Option<Store>,
}
