//! What a composed shader declares: its resource bindings and entry points, as plain data
//! (serde) for tools, the editor and the executor's bind group layouts.

mod build;

pub use build::{Locate, reflect_module};

use crate::shader_span::ShaderSpan;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ShaderReflection {
    /// The shader's path below the shader root.
    pub path: String,
    /// Every resource variable with `@group`/`@binding`, in declaration order, including
    /// those imported modules contribute.
    pub bindings: Vec<BindingInfo>,
    pub entry_points: Vec<EntryPointInfo>,
}

impl ShaderReflection {
    pub fn entry_point(&self, name: &str) -> Option<&EntryPointInfo> {
        self.entry_points.iter().find(|e| e.name == name)
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BindingInfo {
    pub group: u32,
    pub binding: u32,
    /// The variable's name as written.
    pub name: String,
    /// The import module that declares it (`common::samplers`); `None` for the shader's own.
    pub module: Option<String>,
    pub kind: BindingKind,
    pub declared_at: Option<ShaderSpan>,
    /// Index of the variable in the composed naga module's global variables.
    #[serde(skip)]
    pub global: usize,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BindingKind {
    SampledTexture {
        sample_type: SampleType,
        dimension: TextureDimension,
        multisampled: bool,
    },
    StorageTexture {
        /// The format as a graph names it (`Rgba16Float`).
        format: String,
        /// The format as the shader spells it (`rgba16float`).
        wgsl_format: String,
        access: StorageTextureAccess,
        dimension: TextureDimension,
    },
    UniformBuffer {
        /// Bytes the bound range must hold at least.
        min_size: u32,
    },
    StorageBuffer {
        access: BufferAccess,
        /// Bytes the bound range must hold at least (one element of a runtime-sized array).
        min_size: u32,
    },
    Sampler {
        comparison: bool,
    },
    /// Anything else a module may declare (external textures, acceleration structures,
    /// binding arrays); no generic pass can bind it.
    Unsupported {
        description: String,
    },
}

impl BindingKind {
    pub fn describe(&self) -> String {
        match self {
            BindingKind::SampledTexture {
                sample_type,
                dimension,
                multisampled,
            } => {
                let ms = if *multisampled { "multisampled " } else { "" };
                format!(
                    "a {ms}{} {} texture",
                    sample_type.describe(),
                    dimension.describe()
                )
            }
            BindingKind::StorageTexture {
                wgsl_format,
                access,
                dimension,
                ..
            } => format!(
                "a {} {} storage texture ({wgsl_format}, {})",
                access.describe(),
                dimension.describe(),
                access.wgsl()
            ),
            BindingKind::UniformBuffer { .. } => "a uniform buffer".into(),
            BindingKind::StorageBuffer { access, .. } => {
                format!("a storage buffer (`var<storage, {}>`)", access.wgsl())
            }
            BindingKind::Sampler { comparison: false } => "a sampler".into(),
            BindingKind::Sampler { comparison: true } => "a comparison sampler".into(),
            BindingKind::Unsupported { description } => description.clone(),
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SampleType {
    /// `texture_*<f32>`.
    Float,
    /// `texture_depth_*`.
    Depth,
    /// `texture_*<u32>`.
    Uint,
    /// `texture_*<i32>`.
    Sint,
}

impl SampleType {
    pub fn describe(self) -> &'static str {
        match self {
            SampleType::Float => "float",
            SampleType::Depth => "depth",
            SampleType::Uint => "uint",
            SampleType::Sint => "sint",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TextureDimension {
    D1,
    D2,
    D2Array,
    D3,
    Cube,
    CubeArray,
}

impl TextureDimension {
    pub fn describe(self) -> &'static str {
        match self {
            TextureDimension::D1 => "1D",
            TextureDimension::D2 => "2D",
            TextureDimension::D2Array => "2D array",
            TextureDimension::D3 => "3D",
            TextureDimension::Cube => "cube",
            TextureDimension::CubeArray => "cube array",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum StorageTextureAccess {
    Read,
    Write,
    ReadWrite,
}

impl StorageTextureAccess {
    pub fn wgsl(self) -> &'static str {
        match self {
            StorageTextureAccess::Read => "read",
            StorageTextureAccess::Write => "write",
            StorageTextureAccess::ReadWrite => "read_write",
        }
    }

    fn describe(self) -> &'static str {
        match self {
            StorageTextureAccess::Read => "read-only",
            StorageTextureAccess::Write => "write-only",
            StorageTextureAccess::ReadWrite => "read-write",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BufferAccess {
    Read,
    ReadWrite,
}

impl BufferAccess {
    pub fn wgsl(self) -> &'static str {
        match self {
            BufferAccess::Read => "read",
            BufferAccess::ReadWrite => "read_write",
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Stage {
    Vertex,
    Fragment,
    Compute,
    /// Mesh, task and ray-tracing stages, which no pass kind runs.
    Other,
}

impl Stage {
    pub fn attribute(self) -> &'static str {
        match self {
            Stage::Vertex => "@vertex",
            Stage::Fragment => "@fragment",
            Stage::Compute => "@compute",
            Stage::Other => "a mesh, task or ray-tracing stage",
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct EntryPointInfo {
    pub name: String,
    pub stage: Stage,
    /// For compute entry points whose `@workgroup_size` is a constant; `None` when it is
    /// left to pipeline overrides.
    pub workgroup_size: Option<[u32; 3]>,
    /// The bindings this entry point touches, directly or through the functions it calls.
    pub uses: Vec<BindingUse>,
    pub inputs: Vec<InterfaceValue>,
    pub outputs: Vec<InterfaceValue>,
    pub declared_at: Option<ShaderSpan>,
}

impl EntryPointInfo {
    pub fn use_of(&self, group: u32, binding: u32) -> Option<&BindingUse> {
        self.uses
            .iter()
            .find(|u| u.group == group && u.binding == binding)
    }
}

/// What an entry point does with one binding (naga's `GlobalUse`).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct BindingUse {
    pub group: u32,
    pub binding: u32,
    pub name: String,
    pub read: bool,
    pub write: bool,
    /// Only its size or other properties are queried (`textureDimensions`, `arrayLength`).
    pub query: bool,
    pub atomic: bool,
    /// Index of the variable in the composed naga module's global variables.
    #[serde(skip)]
    pub global: usize,
}

/// A value crossing a stage boundary: an entry point's argument or result.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InterfaceValue {
    BuiltIn {
        name: String,
    },
    Location {
        location: u32,
        scalar: ScalarType,
        components: u32,
    },
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ScalarType {
    Float,
    Uint,
    Sint,
    Bool,
}

impl ScalarType {
    pub fn wgsl(self) -> &'static str {
        match self {
            ScalarType::Float => "f32",
            ScalarType::Uint => "u32",
            ScalarType::Sint => "i32",
            ScalarType::Bool => "bool",
        }
    }
}
