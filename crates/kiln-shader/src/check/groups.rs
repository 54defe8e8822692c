//! Which bind group holds what: `@group(0)` the pass's resources, `@group(1)` the `params`
//! uniform at binding 0, `@group(2)` the shared samplers at their fixed bindings, `@group(3)`
//! the view (`common/view.wgsl`). A binding anywhere else, or a name these groups do not
//! know, is an error.

use super::{PARAMS_GROUP, PARAMS_NAME, PassContext, RESOURCE_GROUP, VIEW_GROUP};
use crate::reflect::{BindingInfo, BindingKind, EntryPointInfo};
use crate::samplers::{SAMPLER_GROUP, SAMPLERS, named_sampler};
use crate::shader_span::ShaderDiagnostic;
use kiln_graph::diagnostic::did_you_mean;

pub(super) fn check_groups(
    ctx: &PassContext,
    entry: &EntryPointInfo,
    used: &[&BindingInfo],
    out: &mut Vec<ShaderDiagnostic>,
) {
    for (i, b) in used.iter().enumerate() {
        if let Some(first) = used[..i]
            .iter()
            .find(|o| o.group == b.group && o.binding == b.binding)
        {
            out.push(
                ShaderDiagnostic::error(
                    "binding-collision",
                    ctx.binding_place(b),
                    format!(
                        "`{}` and `{}` are both `@group({}) @binding({})` in entry point `{}`",
                        first.name, b.name, b.group, b.binding, entry.name
                    ),
                )
                .with_label(ctx.binding_place(first), "the other one"),
            );
            continue;
        }
        if let BindingKind::Unsupported { description } = &b.kind {
            out.push(ShaderDiagnostic::error(
                "binding-kind",
                ctx.binding_place(b),
                format!("`{}` is {description}, which no generic pass binds", b.name),
            ));
            continue;
        }
        match b.group {
            RESOURCE_GROUP => {}
            PARAMS_GROUP => check_params_binding(ctx, b, out),
            SAMPLER_GROUP => check_sampler(ctx, b, out),
            VIEW_GROUP => check_view_binding(ctx, b, out),
            other => out.push(
                ShaderDiagnostic::error(
                    "binding-group",
                    ctx.binding_place(b),
                    format!("`{}` is in `@group({other})`, which no pass provides", b.name),
                )
                .with_hint(
                    "group 0 holds the pass's resources, group 1 `params`, group 2 the shared samplers, group 3 the view",
                ),
            ),
        }
    }
}

/// Group 3 is `common/view.wgsl`'s: `view` at binding 0, `lights` at binding 1,
/// `common/cascades.wgsl`'s `cascades` at binding 2, and `common/clouds.wgsl`'s noise
/// textures at bindings 3 and 4, with their layouts, which the executor fills.
fn check_view_binding(ctx: &PassContext, b: &BindingInfo, out: &mut Vec<ShaderDiagnostic>) {
    let fits = match (b.binding, &b.kind) {
        (0, BindingKind::UniformBuffer { min_size }) => {
            b.name == VIEW_NAME && *min_size == VIEW_UNIFORM_BYTES
        }
        (
            1,
            BindingKind::StorageBuffer {
                access: crate::reflect::BufferAccess::Read,
                min_size,
            },
        ) => b.name == LIGHTS_NAME && *min_size == LIGHT_BYTES,
        (2, BindingKind::UniformBuffer { min_size }) => {
            b.name == CASCADES_NAME && *min_size == CASCADES_UNIFORM_BYTES
        }
        (
            3 | 4,
            BindingKind::SampledTexture {
                sample_type: crate::reflect::SampleType::Float,
                dimension: crate::reflect::TextureDimension::D3,
                multisampled: false,
            },
        ) => b.name == CLOUD_NOISE_NAMES[b.binding as usize - 3],
        _ => false,
    };
    if !fits {
        out.push(
            ShaderDiagnostic::error(
                "binding-group",
                ctx.binding_place(b),
                format!(
                    "`{}` is `@group(3) @binding({})`, but group 3 holds only the view: `view` at binding 0, `lights` at binding 1, `cascades` at binding 2 and `cloud_shape` and `cloud_erosion` at bindings 3 and 4, as `common/view.wgsl`, `common/cascades.wgsl` and `common/clouds.wgsl` declare them",
                    b.name, b.binding
                ),
            )
            .with_hint("import them: `#import common::view::{view, lights}`"),
        );
    }
}

/// `View` in common/view.wgsl: nine matrices, five vec4s, four scalars, the fog's two
/// vec4s and the clouds' two.
pub const VIEW_UNIFORM_BYTES: u32 = 9 * 64 + 5 * 16 + 16 + 2 * 16 + 2 * 16;
/// The cloud noise textures of common/clouds.wgsl, at group 3's bindings 3 and 4.
pub const CLOUD_NOISE_NAMES: [&str; 2] = ["cloud_shape", "cloud_erosion"];
/// `Light` in common/view.wgsl.
pub const LIGHT_BYTES: u32 = 64;
pub const VIEW_NAME: &str = "view";
/// `Cascades` in common/cascades.wgsl: eight matrices, two vec4s of splits and one of
/// counts.
pub const CASCADES_UNIFORM_BYTES: u32 = 8 * 64 + 2 * 16 + 16;
pub const CASCADES_NAME: &str = "cascades";
pub const LIGHTS_NAME: &str = "lights";

fn check_params_binding(ctx: &PassContext, b: &BindingInfo, out: &mut Vec<ShaderDiagnostic>) {
    let is_uniform = matches!(b.kind, BindingKind::UniformBuffer { .. });
    if b.name == PARAMS_NAME && b.binding == 0 && is_uniform {
        return;
    }
    let mut d = ShaderDiagnostic::error(
        "binding-group",
        ctx.binding_place(b),
        format!(
            "`{}` is `@group(1) @binding({})`, but group 1 holds only `var<uniform> {PARAMS_NAME}` at binding 0",
            b.name, b.binding
        ),
    );
    if let Some(h) = did_you_mean(&b.name, [PARAMS_NAME]) {
        d = d.with_hint(h);
    } else if b.name == PARAMS_NAME {
        d = d.with_hint("declare it `@group(1) @binding(0) var<uniform> params: Params;`");
    } else {
        d = d.with_hint("resources of the pass go in group 0");
    }
    out.push(d);
}

fn check_sampler(ctx: &PassContext, b: &BindingInfo, out: &mut Vec<ShaderDiagnostic>) {
    let names: Vec<&str> = SAMPLERS.iter().map(|s| s.name).collect();
    let BindingKind::Sampler { comparison } = b.kind else {
        out.push(
            ShaderDiagnostic::error(
                "binding-group",
                ctx.binding_place(b),
                format!(
                    "`{}` is {}, but group 2 holds only the shared samplers",
                    b.name,
                    b.kind.describe()
                ),
            )
            .with_hint("resources of the pass go in group 0"),
        );
        return;
    };
    let Some(sampler) = named_sampler(&b.name) else {
        let d = ShaderDiagnostic::error(
            "unknown-sampler",
            ctx.binding_place(b),
            format!("there is no shared sampler `{}`", b.name),
        );
        let list = format!("the samplers: {}", names.join(", "));
        out.push(match did_you_mean(&b.name, names.iter().copied()) {
            Some(h) => d.with_hint(format!("{h} ({list})")),
            None => d.with_hint(list),
        });
        return;
    };
    if b.binding != sampler.binding {
        out.push(
            ShaderDiagnostic::error(
                "sampler-binding",
                ctx.binding_place(b),
                format!(
                    "`{}` is `@group(2) @binding({})`, not binding {}",
                    sampler.name, sampler.binding, b.binding
                ),
            )
            .with_hint("or import it from `common/samplers.wgsl`"),
        );
    }
    if comparison != sampler.comparison {
        let wanted = if sampler.comparison {
            "sampler_comparison"
        } else {
            "sampler"
        };
        out.push(ShaderDiagnostic::error(
            "sampler-kind",
            ctx.binding_place(b),
            format!("`{}` is a `{wanted}`: declare it so", sampler.name),
        ));
    }
}
