//! The check of a graph's generic passes (`compute`, `fullscreen`) against their shaders,
//! and the interface each pass gets: its entry point, which resource sits at each binding,
//! and its parameter uniform's layout. The rules are in `docs/shader-bindings.md`.

mod attachments;
pub use attachments::FULLSCREEN_VERTEX_OUTPUTS;
mod bindings;
mod entry;
mod groups;
mod params;
mod sampling;
mod wgsl_types;

use crate::files::normalize_shader_path;
use crate::library::{ComposedShader, ShaderLibrary, ShaderStatus};
use crate::params::ParamsLayout;
use crate::reflect::{BindingInfo, BindingKind, EntryPointInfo, Stage};
use crate::shader_span::{Place, ShaderDiagnostic, ShaderSpan, to_diagnostic};
use kiln_graph::desc::{AccessDesc, GraphDesc, PassDesc, ResourceDesc};
use kiln_graph::diagnostic::Diagnostics;
use kiln_graph::source::Sources;
use serde::{Deserialize, Serialize};

/// The bind group of a pass's resources.
pub const RESOURCE_GROUP: u32 = 0;
/// The bind group of the parameter uniform, at binding 0.
pub const PARAMS_GROUP: u32 = 1;
/// The name of the parameter uniform.
pub const PARAMS_NAME: &str = "params";
/// The bind group of the view (`common/view.wgsl`), which the executor fills each frame.
pub const VIEW_GROUP: u32 = 3;
pub use groups::{
    CASCADES_NAME, CASCADES_UNIFORM_BYTES, CLOUD_NOISE_NAMES, LIGHT_BYTES, LIGHTS_NAME, VIEW_NAME,
    VIEW_UNIFORM_BYTES,
};

/// What the executor needs to run one generic pass.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PassInterface {
    pub pass: String,
    pub shader: String,
    pub entry: String,
    pub stage: Stage,
    pub workgroup_size: Option<[u32; 3]>,
    /// `@group(0)`, by binding.
    pub resources: Vec<BoundResource>,
    /// The shared samplers the entry point uses (`@group(2)`), by name.
    pub samplers: Vec<String>,
    pub params: Option<ParamsLayout>,
    /// The entry point reads the view group (`@group(3)`).
    #[serde(default)]
    pub uses_view: bool,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoundResource {
    pub binding: u32,
    /// The shader's name for it.
    pub name: String,
    /// The graph resource bound there; `None` when the pass provides none and the binding
    /// gets a default texture.
    pub resource: Option<String>,
    /// The pass's read is `Optional`: in frames where it is defaulted, the binding gets a
    /// default texture too.
    pub optional: bool,
    pub kind: BindingKind,
}

/// Check every generic pass of `desc` against its shader, loading shaders from `library`.
/// Diagnostics go to `diags`, with shader files added to `sources`. A shader file that does
/// not exist is a `missing-shader` warning: the graph is valid, but that pass cannot run
/// until the file is written. Returns the interface of every pass that checked cleanly
/// enough to have one.
pub fn check_graph(
    desc: &GraphDesc,
    library: &mut ShaderLibrary,
    sources: &mut Sources,
    diags: &mut Diagnostics,
) -> Vec<PassInterface> {
    let mut found = Vec::new();
    let mut interfaces = Vec::new();
    for pass in &desc.passes {
        if let Some(interface) = check_pass(desc, pass, library, &mut found) {
            interfaces.push(interface);
        }
    }
    for d in &found {
        let d = to_diagnostic(d, library, sources);
        // A broken shader used by several passes is reported once.
        if !diags.items.contains(&d) {
            diags.push(d);
        }
    }
    interfaces
}

/// Check one pass; `None` for passes that are not generic or cannot be checked.
pub fn check_pass(
    desc: &GraphDesc,
    pass: &PassDesc,
    library: &mut ShaderLibrary,
    out: &mut Vec<ShaderDiagnostic>,
) -> Option<PassInterface> {
    let stage = generic_stage(pass)?;
    let path = locate_shader(pass, stage, library, out)?;
    let shader = match library.load(&path) {
        ShaderStatus::Ready(shader) => shader,
        ShaderStatus::Failed(found) => {
            out.extend(found);
            return None;
        }
        // Reported by `locate_shader`.
        ShaderStatus::Missing | ShaderStatus::Refused(_) => return None,
    };

    let ctx = PassContext {
        desc,
        pass,
        shader: &shader,
        library,
    };
    let entry = entry::select_entry(&ctx, stage, out)?;
    let used: Vec<&BindingInfo> = entry
        .uses
        .iter()
        .filter_map(|u| {
            shader
                .reflection
                .bindings
                .iter()
                .find(|b| b.global == u.global)
        })
        .collect();
    groups::check_groups(&ctx, entry, &used, out);
    let presence_flags = params::presence_flag_names(&ctx, &used);
    let resources = bindings::check_resources(&ctx, entry, &used, &presence_flags, out);
    let params = params::check_params(&ctx, entry, &used, &resources, out);
    sampling::check_filtering(&ctx, entry, &resources, out);
    if stage == Stage::Fragment {
        attachments::check_color_outputs(&ctx, entry, out);
        attachments::check_fragment_inputs(&ctx, entry, out);
    }
    Some(PassInterface {
        pass: pass.name.value.to_string(),
        shader: path,
        entry: entry.name.clone(),
        stage,
        workgroup_size: entry.workgroup_size,
        resources,
        samplers: used
            .iter()
            .filter(|b| b.group == crate::samplers::SAMPLER_GROUP)
            .map(|b| b.name.clone())
            .collect(),
        params,
        uses_view: used.iter().any(|b| b.group == VIEW_GROUP),
    })
}

/// The path checks alone, for every generic pass of `desc`: what `kiln compile` runs, so
/// that no plan names a shader path `kiln validate` would refuse. Shaders and the files
/// they import are read (inside the library's folder, within its size limit) but not
/// composed. Only the errors are
/// reported: a shader not written yet (`missing-shader`) is `validate`'s warning, and the
/// plan is still good for every other pass.
pub fn check_shader_paths(
    desc: &GraphDesc,
    library: &mut ShaderLibrary,
    sources: &mut Sources,
    diags: &mut Diagnostics,
) {
    let mut found = Vec::new();
    for pass in &desc.passes {
        if let Some(stage) = generic_stage(pass)
            && let Some(path) = locate_shader(pass, stage, library, &mut found)
        {
            for d in library.check_import_paths(&path) {
                // A file imported by several shaders is reported once.
                if !found.contains(&d) {
                    found.push(d);
                }
            }
        }
    }
    for d in found.iter().filter(|d| d.is_error()) {
        diags.push(to_diagnostic(d, library, sources));
    }
}

fn generic_stage(pass: &PassDesc) -> Option<Stage> {
    match pass.kind.value.as_str() {
        "compute" => Some(Stage::Compute),
        "fullscreen" => Some(Stage::Fragment),
        _ => None,
    }
}

/// The normalized path of a generic pass's shader if the file can be read. Otherwise the
/// reason, at the graph's `shader:`: a path that leaves the folder (`shader-path`), a file
/// that does not exist yet (`missing-shader`, a warning), or one that is refused
/// (`path-outside-root` through a symlink, `not-a-file`, `file-too-large`, `shader-io`).
fn locate_shader(
    pass: &PassDesc,
    stage: Stage,
    library: &mut ShaderLibrary,
    out: &mut Vec<ShaderDiagnostic>,
) -> Option<String> {
    // A generic pass without a shader is the graph compiler's error.
    let shader_name = pass.shader.as_ref()?;
    let path = match normalize_shader_path(&shader_name.value) {
        Ok(p) => p,
        Err(why) => {
            out.push(ShaderDiagnostic::error(
                "shader-path",
                shader_name.span,
                why,
            ));
            return None;
        }
    };
    match library.check_readable(&path) {
        Ok(()) => Some(path),
        Err(ShaderStatus::Refused(r)) => {
            let d = ShaderDiagnostic::error(
                r.code,
                shader_name.span,
                format!(
                    "pass `{}` names shader `{path}`, which cannot be read: {}",
                    pass.name.value, r.why
                ),
            );
            out.push(match r.hint {
                Some(h) => d.with_hint(h),
                None => d,
            });
            None
        }
        Err(_) => {
            let entry = pass
                .entry
                .as_ref()
                .map_or(String::new(), |e| format!(" `{}`", e.value));
            out.push(
                ShaderDiagnostic::warning(
                    "missing-shader",
                    shader_name.span,
                    format!(
                        "pass `{}` names shader `{path}`, which does not exist yet",
                        pass.name.value
                    ),
                )
                .with_hint(format!(
                    "the pass cannot run until the file exists with a {} entry point{entry}",
                    stage.attribute()
                )),
            );
            None
        }
    }
}

/// What the checks of one pass look at.
struct PassContext<'a> {
    desc: &'a GraphDesc,
    pass: &'a PassDesc,
    shader: &'a ComposedShader,
    library: &'a ShaderLibrary,
}

impl PassContext<'_> {
    fn resource(&self, name: &str) -> Option<&ResourceDesc> {
        self.desc
            .resources
            .iter()
            .find(|r| r.name.value.as_ref() == name)
    }

    /// Where a binding is declared, or the top of the shader when that is unknown.
    fn binding_place(&self, b: &BindingInfo) -> Place {
        Place::Shader(
            b.declared_at
                .clone()
                .unwrap_or_else(|| ShaderSpan::new(&self.shader.path, 0..0)),
        )
    }

    fn entry_place(&self, e: &EntryPointInfo) -> Place {
        Place::Shader(
            e.declared_at
                .clone()
                .unwrap_or_else(|| ShaderSpan::new(&self.shader.path, 0..0)),
        )
    }

    fn pass_name(&self) -> &str {
        &self.pass.name.value
    }
}

/// The accesses of a pass that are bindings of `@group(0)`, in binding order: reads as the
/// graph lists them, then writes.
fn bound_accesses(pass: &PassDesc) -> Vec<&AccessDesc> {
    use kiln_graph::desc::Access;
    pass.reads
        .iter()
        .chain(&pass.writes)
        .filter(|a| {
            matches!(
                a.access.value,
                Access::Sampled(_)
                    | Access::StorageRead
                    | Access::StorageWrite
                    | Access::StorageReadWrite
                    | Access::Uniform
            )
        })
        .collect()
}

/// How an access is written in a graph file: `Optional(Sampled(Depth))`.
fn access_text(a: &AccessDesc) -> String {
    use kiln_graph::desc::{Access, SampleKind};
    let inner = match a.access.value {
        Access::Sampled(SampleKind::Auto) => "Sampled".to_string(),
        Access::Sampled(kind) => format!("Sampled({kind:?})"),
        other => other.name().to_string(),
    };
    if a.optional {
        format!("Optional({inner})")
    } else {
        inner
    }
}
