//! The entry point a pass runs: named by `entry:`, or the shader's only entry point of the
//! pass kind's stage. Compute entry points need a constant workgroup size, because the
//! executor divides the dispatch by it.

use super::PassContext;
use crate::reflect::{EntryPointInfo, Stage};
use crate::shader_span::ShaderDiagnostic;
use kiln_graph::diagnostic::{did_you_mean, one_of};

pub(super) fn select_entry<'a>(
    ctx: &PassContext<'a>,
    stage: Stage,
    out: &mut Vec<ShaderDiagnostic>,
) -> Option<&'a EntryPointInfo> {
    let reflection = &ctx.shader.reflection;
    let kind = &ctx.pass.kind;
    let of_stage: Vec<&str> = reflection
        .entry_points
        .iter()
        .filter(|e| e.stage == stage)
        .map(|e| e.name.as_str())
        .collect();
    let entry = match &ctx.pass.entry {
        Some(name) => match reflection.entry_point(&name.value) {
            Some(e) if e.stage == stage => e,
            Some(e) => {
                out.push(
                    ShaderDiagnostic::error(
                        "entry-stage",
                        ctx.entry_place(e),
                        format!(
                            "entry point `{}` is {}, but `{}` passes run a {} entry point",
                            e.name,
                            e.stage.attribute(),
                            kind.value,
                            stage.attribute()
                        ),
                    )
                    .with_label(
                        kind.span,
                        format!("pass `{}` is `{}`", ctx.pass_name(), kind.value),
                    )
                    .with_label(name.span, "the entry point is named here"),
                );
                return None;
            }
            None => {
                let mut d = ShaderDiagnostic::error(
                    "missing-entry",
                    name.span,
                    format!(
                        "shader `{}` has no entry point `{}`",
                        ctx.shader.path, name.value
                    ),
                );
                let hint = match did_you_mean(&name.value, of_stage.iter().copied()) {
                    Some(h) => Some(h),
                    None if of_stage.is_empty() => None,
                    None => Some(format!(
                        "its {} entry points: {}",
                        stage.attribute(),
                        one_of(&of_stage)
                    )),
                };
                if let Some(close) = of_stage
                    .iter()
                    .find(|n| {
                        hint.as_deref()
                            .is_some_and(|h| h.contains(&format!("`{n}`")))
                    })
                    .and_then(|n| reflection.entry_point(n))
                {
                    d = d.with_label(
                        ctx.entry_place(close),
                        "this entry point has a similar name",
                    );
                }
                out.push(match hint {
                    Some(h) => d.with_hint(h),
                    None => d.with_hint(format!(
                        "add a {} function named `{}`",
                        stage.attribute(),
                        name.value
                    )),
                });
                return None;
            }
        },
        None => {
            let shader_span = ctx.pass.shader.as_ref()?.span;
            match of_stage.as_slice() {
                [only] => reflection.entry_point(only)?,
                [] => {
                    out.push(ShaderDiagnostic::error(
                        "missing-entry",
                        shader_span,
                        format!(
                            "shader `{}` has no {} entry point for `{}` pass `{}`",
                            ctx.shader.path,
                            stage.attribute(),
                            kind.value,
                            ctx.pass_name()
                        ),
                    ));
                    return None;
                }
                several => {
                    out.push(
                        ShaderDiagnostic::error(
                            "ambiguous-entry",
                            shader_span,
                            format!(
                                "shader `{}` has several {} entry points: {}",
                                ctx.shader.path,
                                stage.attribute(),
                                one_of(several)
                            ),
                        )
                        .with_hint("name the one this pass runs with `entry:`"),
                    );
                    return None;
                }
            }
        }
    };
    if stage == Stage::Compute && entry.workgroup_size.is_none() {
        let mut d = ShaderDiagnostic::error(
            "workgroup-size",
            ctx.entry_place(entry),
            format!(
                "the workgroup size of `{}` is left to pipeline overrides",
                entry.name
            ),
        )
        .with_hint("write constants in `@workgroup_size(...)`: the executor needs the size to size its dispatches");
        if let Some(name) = &ctx.pass.entry {
            d = d.with_label(name.span, format!("pass `{}` runs it", ctx.pass_name()));
        }
        out.push(d);
        return None;
    }
    Some(entry)
}
