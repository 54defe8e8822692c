//! The `params` uniform against the pass's parameters. Members bind parameters by name; a
//! parameter named like a WGSL reserved word (`operator`) is the member with a trailing
//! underscore (`operator_`). Members the pass does not set are zero, and `has_<binding>`
//! members are set by the executor. A parameter with no member, or of another type, is an
//! error. The layout (offsets, sizes) is naga's.

use super::BoundResource;
use super::{PARAMS_GROUP, PARAMS_NAME, PassContext, RESOURCE_GROUP};
use crate::declarations::StructDeclared;
use crate::decoration::{split_decorated, undecorate_text};
use crate::module_path::module_file;
use crate::params::{ParamMember, ParamMemberType, ParamSource, ParamsLayout, typed_literal};
use crate::reflect::{BindingInfo, EntryPointInfo};
use crate::shader_span::{Place, ShaderDiagnostic, ShaderSpan};
use kiln_graph::desc::ParamDesc;
use kiln_graph::diagnostic::did_you_mean;
use naga::common::wgsl::TypeContext;
use naga::{ScalarKind, TypeInner, VectorSize};

/// The `params` binding the entry point uses, if any.
fn params_binding<'a>(used: &[&'a BindingInfo]) -> Option<&'a BindingInfo> {
    used.iter()
        .copied()
        .find(|b| b.group == PARAMS_GROUP && b.binding == 0 && b.name == PARAMS_NAME)
}

/// Member names of the `params` struct that start with `has_`.
pub(super) fn presence_flag_names(ctx: &PassContext, used: &[&BindingInfo]) -> Vec<String> {
    let Some(b) = params_binding(used) else {
        return Vec::new();
    };
    match struct_members(ctx, b) {
        Some((members, _)) => members
            .iter()
            .filter_map(|m| m.name.clone())
            .filter(|n| n.starts_with("has_"))
            .collect(),
        None => Vec::new(),
    }
}

fn struct_members<'a>(
    ctx: &PassContext<'a>,
    b: &BindingInfo,
) -> Option<(&'a [naga::StructMember], naga::Handle<naga::Type>)> {
    let module = &ctx.shader.module;
    let (_, var) = module.global_variables.iter().nth(b.global)?;
    match &module.types[var.ty].inner {
        TypeInner::Struct { members, .. } => Some((members, var.ty)),
        _ => None,
    }
}

/// The graph parameter a member stands for.
fn param_for_member<'p>(member: &str, params: &'p [ParamDesc]) -> Option<&'p ParamDesc> {
    params.iter().find(|p| {
        p.name.value == member
            || (is_reserved(&p.name.value)
                && member.strip_suffix('_') == Some(p.name.value.as_str()))
    })
}

fn is_reserved(name: &str) -> bool {
    naga::keywords::wgsl::RESERVED.contains(&name)
}

pub(super) fn check_params(
    ctx: &PassContext,
    entry: &EntryPointInfo,
    used: &[&BindingInfo],
    resources: &[BoundResource],
    out: &mut Vec<ShaderDiagnostic>,
) -> Option<ParamsLayout> {
    let params = &ctx.pass.params;
    let Some(binding) = params_binding(used) else {
        report_no_params(ctx, entry, out);
        return None;
    };
    let module = &ctx.shader.module;
    let Some((members, ty)) = struct_members(ctx, binding) else {
        out.push(ShaderDiagnostic::error(
            "params-type",
            ctx.binding_place(binding),
            "`params` must be a struct, one member per parameter",
        ));
        return None;
    };
    let declared = struct_declaration(ctx, ty);
    let struct_place = declared
        .as_ref()
        .map(|(path, s)| Place::Shader(ShaderSpan::new(path, s.span.clone())))
        .unwrap_or_else(|| ctx.binding_place(binding));
    let member_place = |name: &str| -> Place {
        declared
            .as_ref()
            .and_then(|(path, s)| {
                let m = s.members.iter().find(|m| m.name == name)?;
                Some(Place::Shader(ShaderSpan::new(path, m.span.clone())))
            })
            .unwrap_or_else(|| struct_place.clone())
    };
    let member_names: Vec<&str> = members.iter().filter_map(|m| m.name.as_deref()).collect();
    let struct_name = undecorate_text(module.types[ty].name.as_deref().unwrap_or("params"));

    let mut layout_members = Vec::new();
    for m in members {
        let name = m.name.clone().unwrap_or_default();
        let Some(member_ty) = member_type(&module.types[m.ty].inner) else {
            out.push(ShaderDiagnostic::error(
                "param-type",
                member_place(&name),
                format!(
                    "`params` member `{name}` is `{}`; parameters are `u32`, `i32`, `f32` or `vec2/3/4<f32>`",
                    undecorate_text(&module.to_ctx().type_to_string(m.ty))
                ),
            ));
            continue;
        };
        let source = match param_for_member(&name, params) {
            Some(p) => match typed_literal(&p.value.value) {
                Some(value) if member_ty.accepts(&value) => ParamSource::Graph(value),
                Some(value) => {
                    out.push(
                        ShaderDiagnostic::error(
                            "param-type",
                            member_place(&name),
                            format!(
                                "`params.{name}` is `{}`, but pass `{}` gives `{}` a {}",
                                member_ty.wgsl(),
                                ctx.pass_name(),
                                p.name.value,
                                value.wgsl_type()
                            ),
                        )
                        .with_label(p.value.span, format!("this is a {}", value.wgsl_type()))
                        .with_hint(format!(
                            "a `{}` parameter is written as {}",
                            member_ty.wgsl(),
                            member_ty.literal_hint()
                        )),
                    );
                    ParamSource::Zero
                }
                // A literal the graph compiler rejects: reported there.
                None => ParamSource::Zero,
            },
            None => match name.strip_prefix("has_") {
                Some(target) => {
                    let binding = used
                        .iter()
                        .find(|b| b.group == RESOURCE_GROUP && b.name == target);
                    match binding {
                        Some(b) if member_ty == ParamMemberType::U32 => ParamSource::Presence {
                            binding: b.binding,
                            resource: resources
                                .iter()
                                .find(|r| r.binding == b.binding)
                                .and_then(|r| r.resource.clone()),
                        },
                        Some(_) => {
                            out.push(ShaderDiagnostic::error(
                                "param-type",
                                member_place(&name),
                                format!("`{name}` is a presence flag, so it must be `u32`"),
                            ));
                            ParamSource::Zero
                        }
                        None => ParamSource::Zero,
                    }
                }
                None => ParamSource::Zero,
            },
        };
        layout_members.push(ParamMember {
            offset: m.offset,
            size: ctx.shader.layouter[m.ty].size,
            ty: member_ty,
            source,
            name,
        });
    }

    for p in params {
        if members
            .iter()
            .filter_map(|m| m.name.as_deref())
            .any(|m| param_for_member(m, std::slice::from_ref(p)).is_some())
        {
            continue;
        }
        let mut d = ShaderDiagnostic::error(
            "unknown-param",
            p.name.span,
            format!(
                "pass `{}` sets `{}`, but `{struct_name}` has no such member",
                ctx.pass_name(),
                p.name.value
            ),
        )
        .with_label(
            struct_place.clone(),
            format!("`{struct_name}` declares {}", list(&member_names)),
        );
        if is_reserved(&p.name.value) {
            d = d.with_hint(format!(
                "`{0}` is reserved in WGSL: declare the member as `{0}_`",
                p.name.value
            ));
        } else if p.name.value.starts_with("has_") {
            d = d.with_hint("`has_` members are set by the executor, not by the graph");
        } else if let Some(h) = did_you_mean(&p.name.value, member_names.iter().copied()) {
            d = d.with_hint(h);
        } else {
            d = d.with_hint(format!("add `{}: <type>` to `{struct_name}`", p.name.value));
        }
        out.push(d);
    }

    Some(ParamsLayout {
        group: PARAMS_GROUP,
        binding: 0,
        size: ctx.shader.layouter[ty].size,
        members: layout_members,
    })
}

fn report_no_params(ctx: &PassContext, entry: &EntryPointInfo, out: &mut Vec<ShaderDiagnostic>) {
    let params = &ctx.pass.params;
    let Some(first) = params.first() else {
        return;
    };
    let declared = ctx
        .shader
        .reflection
        .bindings
        .iter()
        .any(|b| b.group == PARAMS_GROUP && b.name == PARAMS_NAME);
    if declared {
        out.push(
            ShaderDiagnostic::warning(
                "unused-param",
                first.name.span,
                format!(
                    "pass `{}` sets parameters, but entry point `{}` never reads `params`",
                    ctx.pass_name(),
                    entry.name
                ),
            )
            .with_label(ctx.entry_place(entry), "the entry point"),
        );
    } else {
        for p in params {
            out.push(
                ShaderDiagnostic::error(
                    "unknown-param",
                    p.name.span,
                    format!(
                        "pass `{}` sets `{}`, but shader `{}` declares no `params` uniform",
                        ctx.pass_name(),
                        p.name.value,
                        ctx.shader.path
                    ),
                )
                .with_label(ctx.entry_place(entry), "the entry point")
                .with_hint(
                    "declare `@group(1) @binding(0) var<uniform> params: Params;` with one member per parameter",
                ),
            );
        }
    }
}

/// The file and declaration of the params struct, which may come from an import.
fn struct_declaration(
    ctx: &PassContext,
    ty: naga::Handle<naga::Type>,
) -> Option<(String, StructDeclared)> {
    let item = split_decorated(ctx.shader.module.types[ty].name.as_deref()?);
    let path = match &item.module {
        Some(module) => module_file(module),
        None => ctx.shader.path.clone(),
    };
    let s = ctx
        .library
        .file(&path)?
        .declarations
        .structure(&item.name)?;
    Some((path, s.clone()))
}

fn member_type(inner: &TypeInner) -> Option<ParamMemberType> {
    match inner {
        TypeInner::Scalar(s) if s.width == 4 => match s.kind {
            ScalarKind::Uint => Some(ParamMemberType::U32),
            ScalarKind::Sint => Some(ParamMemberType::I32),
            ScalarKind::Float => Some(ParamMemberType::F32),
            _ => None,
        },
        TypeInner::Vector { size, scalar }
            if scalar.kind == ScalarKind::Float && scalar.width == 4 =>
        {
            Some(match size {
                VectorSize::Bi => ParamMemberType::Vec2F32,
                VectorSize::Tri => ParamMemberType::Vec3F32,
                VectorSize::Quad => ParamMemberType::Vec4F32,
            })
        }
        _ => None,
    }
}

fn list(names: &[&str]) -> String {
    if names.is_empty() {
        "no members".into()
    } else {
        names
            .iter()
            .map(|n| format!("`{n}`"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}
