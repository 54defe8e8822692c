//! `GraphDesc`: a graph file as written, before names are resolved. Every name and value
//! keeps its span so that later stages can point at it.

use crate::features::Condition;
use crate::source::{FileId, Span, Spanned};
use serde::Serialize;
use wgpu_types::TextureFormat;

#[derive(Clone, Debug)]
pub struct GraphDesc {
    pub file: FileId,
    pub name: Spanned<String>,
    /// The resource presented as the frame; always imported (the output target).
    pub output: Spanned<String>,
    pub resources: Vec<ResourceDesc>,
    pub passes: Vec<PassDesc>,
    /// `budgets:`, one per output size, in the order written (a base's first).
    pub budgets: Vec<BudgetDesc>,
    /// Names of resources and passes whose declarations had errors. References to them are
    /// not reported again as unknown names.
    pub broken: Vec<String>,
    /// Where a diagnostic about the graph as a whole points: the named file's `name:`, or
    /// its `extends:` when it gives no name.
    pub head: Span,
}

/// One entry of `budgets: {"3840x2160": "512MiB"}`: the most transient memory the plan may
/// take at that output size.
#[derive(Clone, Debug)]
pub struct BudgetDesc {
    /// The output size, from the entry's key.
    pub size: Spanned<(u32, u32)>,
    pub measure: BudgetMeasure,
    /// The budget in bytes, from the entry's value.
    pub bytes: Spanned<u64>,
    /// The whole entry, key to value: where a violation is reported.
    pub span: Span,
}

/// Which of the plan's memory figures a budget holds down.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum BudgetMeasure {
    /// `memory.heap_bytes`: the heap that byte-offset placement needs.
    Heap,
    /// `memory.physical_bytes`: what physical reuse allocates, textures plus buffer arena.
    Physical,
}

impl BudgetMeasure {
    /// The figure's name in the JSON plan's `memory`.
    pub fn figure(self) -> &'static str {
        match self {
            BudgetMeasure::Heap => "heap_bytes",
            BudgetMeasure::Physical => "physical_bytes",
        }
    }
}

#[derive(Clone, Debug)]
pub struct ResourceDesc {
    pub name: Spanned<crate::plan::Name>,
    pub kind: ResourceKind,
    pub origin: Spanned<Origin>,
    /// The whole declaration, for "defined here" labels.
    pub span: Span,
}

/// Where a resource's memory comes from and how long its contents live.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize)]
pub enum Origin {
    /// Lives within one frame; may share memory with other transients.
    Transient,
    /// Provided from outside the graph: the output target, or a scene input such as the
    /// environment map. Never aliased.
    Imported,
    /// Kept across frames for temporal passes: reads see the previous frame. Never aliased.
    History,
}

#[derive(Clone, Debug)]
pub enum ResourceKind {
    Texture(TextureDesc),
    Buffer(BufferDesc),
}

#[derive(Clone, Debug)]
pub struct TextureDesc {
    pub format: Spanned<TextureFormat>,
    pub size: Spanned<SizeSpec>,
    pub mips: Spanned<Mips>,
    pub layers: Spanned<u32>,
    /// Depth of a 3D texture; `None` for 2D textures.
    pub slices: Option<Spanned<u32>>,
    pub samples: Spanned<u32>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum SizeSpec {
    Output,
    Scaled(f64),
    Fixed(u32, u32),
    SameAs { name: Spanned<String>, scale: f64 },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum Mips {
    Count(u32),
    Full,
}

#[derive(Clone, Debug)]
pub struct BufferDesc {
    pub size: Spanned<BufferSize>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum BufferSize {
    Bytes(u64),
    PerPixel(u64),
    PerTile { tile: u32, bytes_per_tile: u64 },
}

#[derive(Clone, Debug)]
pub struct PassDesc {
    pub name: Spanned<crate::plan::Name>,
    pub kind: Spanned<String>,
    pub shader: Option<Spanned<String>>,
    pub entry: Option<Spanned<String>>,
    pub reads: Vec<AccessDesc>,
    pub writes: Vec<AccessDesc>,
    pub params: Vec<ParamDesc>,
    pub when: Option<Spanned<Condition>>,
    pub side_effect: bool,
    /// Extra ordering: this pass runs after these passes.
    pub after: Vec<Spanned<String>>,
    /// Scene-kind input slots bound to resources: `"ao": "ao_full"`.
    pub slots: Vec<(Spanned<String>, Spanned<String>)>,
    pub label: Option<String>,
    pub group: Option<String>,
    /// How many workgroups a compute pass dispatches; `None` sizes it from the first
    /// resource it writes.
    pub dispatch: Option<Spanned<DispatchDesc>>,
    pub span: Span,
}

/// `dispatch:` of a compute pass.
#[derive(Clone, Debug, PartialEq)]
pub enum DispatchDesc {
    /// One invocation per texel of a texture the pass accesses (per 4-byte word of a
    /// buffer), in workgroups of the shader's size.
    PerTexel(Spanned<String>),
    /// One workgroup per `tile` x `tile` texels of a texture the pass accesses.
    PerTile(Spanned<String>, u32),
    /// Exactly these workgroups.
    Fixed([u32; 3]),
}

#[derive(Clone, Debug)]
pub struct AccessDesc {
    pub resource: Spanned<String>,
    pub access: Spanned<Access>,
    /// An optional read is dropped, and the pass uses a default, when nothing writes the
    /// resource in this frame (its producer was removed or culled).
    pub optional: bool,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum Access {
    Sampled(SampleKind),
    StorageRead,
    StorageWrite,
    StorageReadWrite,
    Color(LoadOp),
    Depth(LoadOp),
    DepthReadOnly,
    Resolve,
    CopySrc,
    CopyDst,
    Uniform,
    Vertex,
    Index,
    Indirect,
}

/// How a sampled texture is read in the shader.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
pub enum SampleKind {
    /// Inferred from the format.
    Auto,
    Float,
    UnfilterableFloat,
    Depth,
    Uint,
    Sint,
}

#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub enum LoadOp {
    Clear([f64; 4]),
    Load,
    DontCare,
}

impl Access {
    /// Whether the access writes the resource.
    pub fn writes(self) -> bool {
        matches!(
            self,
            Access::StorageWrite
                | Access::StorageReadWrite
                | Access::Color(_)
                | Access::Depth(_)
                | Access::Resolve
                | Access::CopyDst
        )
    }

    /// Whether the access sees the contents the resource had before this pass.
    pub fn reads_contents(self) -> bool {
        match self {
            Access::Color(op) | Access::Depth(op) => op == LoadOp::Load,
            Access::StorageWrite | Access::Resolve | Access::CopyDst => false,
            _ => true,
        }
    }

    pub fn is_attachment(self) -> bool {
        matches!(
            self,
            Access::Color(_) | Access::Depth(_) | Access::DepthReadOnly | Access::Resolve
        )
    }

    pub fn name(self) -> &'static str {
        match self {
            Access::Sampled(_) => "Sampled",
            Access::StorageRead => "StorageRead",
            Access::StorageWrite => "StorageWrite",
            Access::StorageReadWrite => "StorageReadWrite",
            Access::Color(_) => "Color",
            Access::Depth(_) => "Depth",
            Access::DepthReadOnly => "DepthReadOnly",
            Access::Resolve => "Resolve",
            Access::CopySrc => "CopySrc",
            Access::CopyDst => "CopyDst",
            Access::Uniform => "Uniform",
            Access::Vertex => "Vertex",
            Access::Index => "Index",
            Access::Indirect => "Indirect",
        }
    }

    /// Whether the access applies to textures (`true`), buffers (`false`) or both (`None`).
    pub fn texture_only(self) -> Option<bool> {
        match self {
            Access::Sampled(_)
            | Access::Color(_)
            | Access::Depth(_)
            | Access::DepthReadOnly
            | Access::Resolve => Some(true),
            Access::Uniform | Access::Vertex | Access::Index | Access::Indirect => Some(false),
            Access::StorageRead
            | Access::StorageWrite
            | Access::StorageReadWrite
            | Access::CopySrc
            | Access::CopyDst => None,
        }
    }
}

/// A parameter value as written.
#[derive(Clone, Debug, PartialEq)]
pub struct ParamDesc {
    pub name: Spanned<String>,
    pub value: Spanned<ParamLiteral>,
}

#[derive(Clone, Debug, PartialEq)]
pub enum ParamLiteral {
    Bool(bool),
    Int(i64),
    Float(f64),
    /// A bare name, for enum parameters: `operator: AgX`.
    Name(String),
    /// A string; no parameter takes one, but it is kept so the error can name the parameter.
    Text(String),
    Vector(Vec<f64>),
    /// A value with its type spelled out: `U32(3)`, `F32(1)`, `I32(-2)`.
    Typed(ParamType, f64),
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ParamType {
    Bool,
    U32,
    I32,
    F32,
    Vec2,
    Vec3,
    Vec4,
    Enum,
}
