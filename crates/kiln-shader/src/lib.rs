//! WGSL shaders for Kiln's generic passes: loading from the shader folder with shared
//! imports, validation with naga, reflection of bindings and entry points, and the check of
//! each `compute` and `fullscreen` pass of a graph against its shader. No GPU is needed.
//!
//! The import syntax and the binding convention are described in `docs/shader-bindings.md`.

pub mod check;
pub mod compose_errors;
pub mod declarations;
pub mod decoration;
pub mod files;
pub mod formats;
pub mod library;
pub mod module_path;
pub mod params;
pub mod reflect;
pub mod samplers;
pub mod shader_span;
pub mod text_map;

pub use check::{
    BoundResource, FULLSCREEN_VERTEX_OUTPUTS, PassInterface, check_graph, check_pass,
    check_shader_paths,
};
pub use files::{FsShaderFiles, MemoryShaderFiles, ShaderFiles};
pub use library::{ComposedShader, Refusal, ShaderLibrary, ShaderStatus};
pub use params::{ParamMember, ParamMemberType, ParamSource, ParamValue, ParamsLayout};
pub use reflect::{
    BindingInfo, BindingKind, EntryPointInfo, InterfaceValue, ScalarType, ShaderReflection, Stage,
};
pub use shader_span::{ShaderDiagnostic, ShaderSpan};
