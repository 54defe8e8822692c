//! The fragment side of a `fullscreen` pass. Its color attachments (the `Color(...)` writes,
//! in order) are the fragment outputs `@location(0)`, `@location(1)`..., each of the
//! attachment's scalar type with at least its components. Its inputs are what the shared
//! fullscreen vertex stage provides (`common/fullscreen.wgsl`).

use super::PassContext;
use crate::formats::{TexelKind, component_count, texel_kind};
use crate::reflect::{EntryPointInfo, InterfaceValue, ScalarType};
use crate::shader_span::ShaderDiagnostic;
use kiln_graph::desc::{Access, ResourceKind};
use kiln_graph::formats::format_name;

/// The built-ins a fullscreen fragment entry point may read, besides the vertex outputs.
const FRAGMENT_BUILTINS: &[&str] = &["position", "front_facing", "sample_index", "sample_mask"];

/// What `common/fullscreen.wgsl`'s vertex stage outputs: the clip position and, at
/// location 0, `uv: vec2<f32>` with (0, 0) at the top-left corner of the target.
pub const FULLSCREEN_VERTEX_OUTPUTS: &[(u32, ScalarType, u32)] = &[(0, ScalarType::Float, 2)];

pub(super) fn check_color_outputs(
    ctx: &PassContext,
    entry: &EntryPointInfo,
    out: &mut Vec<ShaderDiagnostic>,
) {
    let targets = ctx
        .pass
        .writes
        .iter()
        .filter(|a| matches!(a.access.value, Access::Color(_)));
    for (location, access) in targets.enumerate() {
        let location = location as u32;
        let Some(resource) = ctx.resource(&access.resource.value) else {
            continue;
        };
        let ResourceKind::Texture(t) = &resource.kind else {
            continue;
        };
        let format = t.format.value;
        let wanted = match texel_kind(format) {
            Some(TexelKind::Float { .. }) => ScalarType::Float,
            Some(TexelKind::Uint) => ScalarType::Uint,
            Some(TexelKind::Sint) => ScalarType::Sint,
            // Depth targets as colors are the graph compiler's error.
            _ => continue,
        };
        let components = component_count(format);
        let output = entry.outputs.iter().find_map(|o| match o {
            InterfaceValue::Location {
                location: l,
                scalar,
                components,
            } if *l == location => Some((*scalar, *components)),
            _ => None,
        });
        let wanted_type = if components == 1 {
            wanted.wgsl().to_string()
        } else {
            format!("vec{components}<{}>", wanted.wgsl())
        };
        let problem = match output {
            None => Some(format!(
                "`{}` has no `@location({location})` output",
                entry.name
            )),
            Some((scalar, n)) if scalar != wanted || n < components => Some(format!(
                "`{}` writes `{}` at `@location({location})`",
                entry.name,
                if n == 1 {
                    scalar.wgsl().to_string()
                } else {
                    format!("vec{n}<{}>", scalar.wgsl())
                }
            )),
            _ => None,
        };
        if let Some(problem) = problem {
            out.push(
                ShaderDiagnostic::error(
                    "color-output",
                    ctx.entry_place(entry),
                    format!(
                        "{problem}, but color attachment {location} of pass `{}` is `{}` (`{}`)",
                        ctx.pass_name(),
                        access.resource.value,
                        format_name(format)
                    ),
                )
                .with_label(access.resource.span, format!("attachment {location}"))
                .with_hint(format!("return `@location({location}) {wanted_type}`")),
            );
        }
    }
}

pub(super) fn check_fragment_inputs(
    ctx: &PassContext,
    entry: &EntryPointInfo,
    out: &mut Vec<ShaderDiagnostic>,
) {
    for input in &entry.inputs {
        let provided = match input {
            InterfaceValue::BuiltIn { name } => FRAGMENT_BUILTINS.contains(&name.as_str()),
            InterfaceValue::Location {
                location,
                scalar,
                components,
            } => FULLSCREEN_VERTEX_OUTPUTS.contains(&(*location, *scalar, *components)),
        };
        if !provided {
            let what = match input {
                InterfaceValue::BuiltIn { name } => format!("`@builtin({name})`"),
                InterfaceValue::Location {
                    location,
                    scalar,
                    components,
                } => format!("`@location({location})` {}x{components}", scalar.wgsl()),
            };
            out.push(
                ShaderDiagnostic::error(
                    "fragment-input",
                    ctx.entry_place(entry),
                    format!(
                        "`{}` reads {what}, which the fullscreen vertex stage does not provide",
                        entry.name
                    ),
                )
                .with_label(
                    ctx.pass.kind.span,
                    format!("pass `{}` is fullscreen", ctx.pass_name()),
                )
                .with_hint(
                    "fullscreen passes get `@builtin(position)` and `@location(0) uv: vec2<f32>`",
                ),
            );
        }
    }
}
