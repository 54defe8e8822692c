//! `@group(0)`: binding N is the pass's N-th resource access (reads as listed, then
//! writes). Binding by position lets one shader serve passes whose resources have other
//! names (the bloom chain, tonemapping `hdr` or `hdr_final`); a binding named like another
//! of the pass's resources is caught as a likely swap. Each binding must have the kind the
//! access needs, with matching format, sample type, dimension and access mode, and the
//! entry point must use it the way the pass declares.

use super::wgsl_types::{sampled_texture, storage_texture};
use super::{BoundResource, PassContext, RESOURCE_GROUP, access_text, bound_accesses};
use crate::formats::{TexelKind, texel_kind, wgsl_storage_name};
use crate::reflect::{
    BindingInfo, BindingKind, BindingUse, BufferAccess, EntryPointInfo, SampleType,
    StorageTextureAccess, TextureDimension,
};
use crate::shader_span::ShaderDiagnostic;
use kiln_graph::desc::{
    Access, AccessDesc, BufferSize, ResourceDesc, ResourceKind, SampleKind, TextureDesc,
};
use kiln_graph::diagnostic::did_you_mean;
use kiln_graph::formats::format_name;

pub(super) fn check_resources(
    ctx: &PassContext,
    entry: &EntryPointInfo,
    used: &[&BindingInfo],
    presence_flags: &[String],
    out: &mut Vec<ShaderDiagnostic>,
) -> Vec<BoundResource> {
    let accesses = bound_accesses(ctx.pass);
    let mut group0: Vec<&BindingInfo> = used
        .iter()
        .copied()
        .filter(|b| b.group == RESOURCE_GROUP)
        .collect();
    group0.sort_by_key(|b| b.binding);
    group0.dedup_by_key(|b| b.binding);

    let mut bound = Vec::new();
    for b in &group0 {
        let Some(access) = accesses.get(b.binding as usize) else {
            let optional = presence_flags.contains(&format!("has_{}", b.name));
            if optional && matches!(b.kind, BindingKind::SampledTexture { .. }) {
                bound.push(BoundResource {
                    binding: b.binding,
                    name: b.name.clone(),
                    resource: None,
                    optional: true,
                    kind: b.kind.clone(),
                });
            } else {
                out.push(unbound(ctx, b, &accesses, optional));
            }
            continue;
        };
        check_name_order(ctx, b, access, &accesses, out);
        let use_ = entry.use_of(b.group, b.binding);
        if let Some(resource) = ctx.resource(&access.resource.value) {
            check_binding(ctx, b, access, resource, use_, out);
        }
        bound.push(BoundResource {
            binding: b.binding,
            name: b.name.clone(),
            resource: Some(access.resource.value.clone()),
            optional: access.optional,
            kind: b.kind.clone(),
        });
    }

    // Accesses the entry point never binds: a dependency the graph orders by, for nothing.
    for (i, access) in accesses.iter().enumerate() {
        if group0.iter().any(|b| b.binding as usize == i) {
            continue;
        }
        let writes = access.access.value.writes();
        let (code, what) = if writes {
            ("write-never-made", "writes")
        } else {
            ("unused-access", "reads")
        };
        out.push(
            ShaderDiagnostic::warning(
                code,
                access.resource.span,
                format!(
                    "pass `{}` {what} `{}` ({}), but entry point `{}` uses no `@group(0) @binding({i})`",
                    ctx.pass_name(),
                    access.resource.value,
                    access_text(access),
                    entry.name
                ),
            )
            .with_label(ctx.entry_place(entry), "the entry point")
            .with_hint("remove the access, or bind it in the shader"),
        );
    }
    bound
}

fn unbound(
    ctx: &PassContext,
    b: &BindingInfo,
    accesses: &[&AccessDesc],
    has_flag: bool,
) -> ShaderDiagnostic {
    let listed: Vec<String> = accesses
        .iter()
        .enumerate()
        .map(|(i, a)| format!("{i} `{}` ({})", a.resource.value, access_text(a)))
        .collect();
    let provides = if listed.is_empty() {
        "binds no resources".to_string()
    } else {
        format!("binds {}", listed.join(", "))
    };
    let graph_names = ctx.desc.resources.iter().map(|r| r.name.value.as_ref());
    let mut hint = match did_you_mean(&b.name, graph_names) {
        Some(close) => format!(
            "{close} (a resource of the graph): add it to the pass's reads or writes, in binding order"
        ),
        None => {
            "add the resource to the pass's reads or writes: binding N is its N-th resource access"
                .to_string()
        }
    };
    if !has_flag && matches!(b.kind, BindingKind::SampledTexture { .. }) {
        hint.push_str(&format!(
            "; or make the input optional with a `has_{}: u32` member in `params`",
            b.name
        ));
    }
    ShaderDiagnostic::error(
        "unbound-binding",
        ctx.binding_place(b),
        format!(
            "`@group(0) @binding({})` `{}` has no resource: pass `{}` {provides}",
            b.binding,
            b.name,
            ctx.pass_name()
        ),
    )
    .with_label(ctx.pass.name.span, "the pass")
    .with_hint(hint)
}

/// A binding named like another resource of the pass is almost certainly in the wrong
/// place: accesses bind by position, and the two were swapped.
fn check_name_order(
    ctx: &PassContext,
    b: &BindingInfo,
    access: &AccessDesc,
    accesses: &[&AccessDesc],
    out: &mut Vec<ShaderDiagnostic>,
) {
    if access.resource.value == b.name {
        return;
    }
    if let Some((i, other)) = accesses
        .iter()
        .enumerate()
        .find(|(_, a)| a.resource.value == b.name)
    {
        out.push(
            ShaderDiagnostic::error(
                "binding-order",
                ctx.binding_place(b),
                format!(
                    "`{}` is `@binding({})`, where pass `{}` binds `{}`; `{}` is its resource {i}",
                    b.name,
                    b.binding,
                    ctx.pass_name(),
                    access.resource.value,
                    b.name
                ),
            )
            .with_label(
                access.resource.span,
                format!("binding {} is this", b.binding),
            )
            .with_label(other.resource.span, format!("binding {i} is this"))
            .with_hint("binding N is the pass's N-th resource access: reorder one of them"),
        );
    }
}

fn check_binding(
    ctx: &PassContext,
    b: &BindingInfo,
    access: &AccessDesc,
    resource: &ResourceDesc,
    use_: Option<&BindingUse>,
    out: &mut Vec<ShaderDiagnostic>,
) {
    let name = &access.resource.value;
    let written_as = access_text(access);
    let mismatch = |code: &'static str, message: String| {
        ShaderDiagnostic::error(code, ctx.binding_place(b), message).with_label(
            access.resource.span,
            format!("pass `{}` declares `{name}: {written_as}`", ctx.pass_name()),
        )
    };
    let wrong_dimension = |t: &TextureDesc| {
        mismatch(
            "texture-dimension",
            format!(
                "`{name}` is {}, but the shader declares {}",
                shape(t),
                b.kind.describe()
            ),
        )
    };
    let wrong_kind = |wanted: &str| {
        mismatch(
            "binding-kind",
            format!(
                "binding {} `{}` is {}, but `{name}: {written_as}` binds {wanted}",
                b.binding,
                b.name,
                b.kind.describe()
            ),
        )
    };
    let writes = use_.is_some_and(|u| u.write);

    match (&resource.kind, access.access.value) {
        (ResourceKind::Texture(t), Access::Sampled(kind)) => {
            let BindingKind::SampledTexture {
                sample_type,
                dimension,
                multisampled,
            } = &b.kind
            else {
                out.push(wrong_kind("a sampled texture"));
                return;
            };
            let format = t.format.value;
            let wanted = match kind {
                SampleKind::Auto => match texel_kind(format) {
                    Some(TexelKind::Depth) => Some(SampleType::Depth),
                    Some(TexelKind::Float { .. }) => Some(SampleType::Float),
                    Some(TexelKind::Uint) => Some(SampleType::Uint),
                    Some(TexelKind::Sint) => Some(SampleType::Sint),
                    None => None,
                },
                SampleKind::Float | SampleKind::UnfilterableFloat => Some(SampleType::Float),
                SampleKind::Depth => Some(SampleType::Depth),
                SampleKind::Uint => Some(SampleType::Uint),
                SampleKind::Sint => Some(SampleType::Sint),
            };
            let multi = t.samples.value > 1;
            if let Some(wanted) = wanted
                && wanted != *sample_type
            {
                let declare = sampled_texture(wanted, *dimension, multi);
                let hint = if wanted == SampleType::Depth && *sample_type == SampleType::Float {
                    format!(
                        "declare it `{declare}`, or read the depth as a float with `Sampled(UnfilterableFloat)`"
                    )
                } else {
                    format!("declare it `{declare}`")
                };
                let d = mismatch(
                    "sample-type",
                    format!(
                        "`{}` is read as {} (`{name}` is `{}`, `{written_as}`), but the shader declares {}",
                        b.name,
                        wanted.describe(),
                        format_name(format),
                        b.kind.describe()
                    ),
                )
                .with_hint(hint);
                out.push(d);
            }
            if multi != *multisampled {
                let what = if multi {
                    "multisampled"
                } else {
                    "single-sampled"
                };
                out.push(
                    mismatch(
                        "texture-dimension",
                        format!(
                            "`{name}` is {what}, but the shader declares {}",
                            b.kind.describe()
                        ),
                    )
                    .with_hint(format!(
                        "declare it `{}`",
                        sampled_texture(*sample_type, *dimension, multi)
                    )),
                );
            }
            check_dimension(
                t,
                *dimension,
                |dims| {
                    wrong_dimension(t).with_hint(format!(
                        "declare it `{}`",
                        sampled_texture(*sample_type, dims, multi)
                    ))
                },
                out,
            );
        }
        (
            ResourceKind::Texture(t),
            Access::StorageRead | Access::StorageWrite | Access::StorageReadWrite,
        ) => {
            let BindingKind::StorageTexture {
                format,
                wgsl_format,
                access: declared,
                dimension,
            } = &b.kind
            else {
                out.push(wrong_kind("a storage texture"));
                return;
            };
            let wanted_access = match access.access.value {
                Access::StorageRead => StorageTextureAccess::Read,
                Access::StorageWrite => StorageTextureAccess::Write,
                _ => StorageTextureAccess::ReadWrite,
            };
            let graph_format = format_name(t.format.value);
            if format != graph_format {
                let hint = match wgsl_storage_name(t.format.value) {
                    Some(wgsl) => format!(
                        "declare it `{}`",
                        storage_texture(wgsl, wanted_access, *dimension)
                    ),
                    None => format!("`{graph_format}` cannot be a storage texture"),
                };
                out.push(
                    mismatch(
                        "storage-format",
                        format!(
                            "`{}` is declared `{wgsl_format}`, but `{name}` is `{graph_format}`",
                            b.name
                        ),
                    )
                    .with_label(t.format.span, format!("`{name}` is `{graph_format}` here"))
                    .with_hint(hint),
                );
            }
            let storage_name = wgsl_storage_name(t.format.value).unwrap_or(wgsl_format);
            if access.access.value == Access::StorageRead && writes {
                out.push(write_to_read_only(ctx, b, access));
            } else if *declared != wanted_access {
                out.push(
                    mismatch(
                        "storage-access",
                        format!(
                            "`{}` is declared `{}`, but `{written_as}` binds it `{}`",
                            b.name,
                            declared.wgsl(),
                            wanted_access.wgsl()
                        ),
                    )
                    .with_hint(format!(
                        "declare it `{}`, or change the pass's access",
                        storage_texture(storage_name, wanted_access, *dimension)
                    )),
                );
            } else if access.access.value.writes() && !writes {
                out.push(write_never_made(ctx, b, access));
            }
            check_dimension(
                t,
                *dimension,
                |dims| {
                    wrong_dimension(t).with_hint(format!(
                        "declare it `{}`",
                        storage_texture(storage_name, wanted_access, dims)
                    ))
                },
                out,
            );
        }
        (
            ResourceKind::Buffer(buffer),
            Access::StorageRead | Access::StorageWrite | Access::StorageReadWrite,
        ) => {
            let BindingKind::StorageBuffer {
                access: declared,
                min_size,
            } = &b.kind
            else {
                out.push(wrong_kind("a storage buffer"));
                return;
            };
            let read_only = access.access.value == Access::StorageRead;
            match (read_only, declared) {
                (true, BufferAccess::ReadWrite) if writes => {
                    out.push(write_to_read_only(ctx, b, access));
                }
                (true, BufferAccess::ReadWrite) => out.push(
                    mismatch(
                        "storage-access",
                        format!(
                            "`{}` is declared `read_write`, but `{written_as}` binds it read-only",
                            b.name
                        ),
                    )
                    .with_hint("declare it `var<storage, read>`"),
                ),
                (false, BufferAccess::Read) => out.push(write_never_made(ctx, b, access)),
                (false, BufferAccess::ReadWrite) if !writes => {
                    out.push(write_never_made(ctx, b, access));
                }
                _ => {}
            }
            check_buffer_size(ctx, b, access, buffer.size.value, *min_size, out);
        }
        (ResourceKind::Buffer(buffer), Access::Uniform) => {
            let BindingKind::UniformBuffer { min_size } = &b.kind else {
                out.push(wrong_kind("a uniform buffer"));
                return;
            };
            check_buffer_size(ctx, b, access, buffer.size.value, *min_size, out);
        }
        // Texture accesses on buffers and the like are the graph compiler's errors.
        _ => {}
    }
}

fn write_to_read_only(ctx: &PassContext, b: &BindingInfo, access: &AccessDesc) -> ShaderDiagnostic {
    ShaderDiagnostic::error(
        "write-to-read-only",
        ctx.binding_place(b),
        format!(
            "the shader writes `{}`, which pass `{}` declares read-only (`{}`)",
            b.name,
            ctx.pass_name(),
            access_text(access)
        ),
    )
    .with_label(access.resource.span, "declared read-only here")
    .with_hint("declare the access `StorageReadWrite` (or `StorageWrite` if the old contents are not read)")
}

fn write_never_made(ctx: &PassContext, b: &BindingInfo, access: &AccessDesc) -> ShaderDiagnostic {
    ShaderDiagnostic::warning(
        "write-never-made",
        ctx.binding_place(b),
        format!(
            "pass `{}` declares it writes `{}` (`{}`), but the shader never writes `{}`",
            ctx.pass_name(),
            access.resource.value,
            access_text(access),
            b.name
        ),
    )
    .with_label(access.resource.span, "the write is declared here")
    .with_hint("declare the access `StorageRead`, or write the resource")
}

/// Texture dimensions a resource can be viewed as.
fn dimensions(t: &TextureDesc) -> Vec<TextureDimension> {
    if t.slices.is_some() {
        return vec![TextureDimension::D3];
    }
    let layers = t.layers.value;
    if layers <= 1 {
        return vec![TextureDimension::D2, TextureDimension::D2Array];
    }
    let mut dims = vec![TextureDimension::D2Array];
    if layers == 6 {
        dims.push(TextureDimension::Cube);
    }
    if layers.is_multiple_of(6) {
        dims.push(TextureDimension::CubeArray);
    }
    dims
}

fn check_dimension(
    t: &TextureDesc,
    declared: TextureDimension,
    report: impl Fn(TextureDimension) -> ShaderDiagnostic,
    out: &mut Vec<ShaderDiagnostic>,
) {
    let dims = dimensions(t);
    if !dims.contains(&declared) {
        out.push(report(dims[0]));
    }
}

fn shape(t: &TextureDesc) -> String {
    match &t.slices {
        Some(s) => format!("3D ({} slices)", s.value),
        None if t.layers.value > 1 => format!("a 2D array of {} layers", t.layers.value),
        None => "2D".to_string(),
    }
}

fn check_buffer_size(
    ctx: &PassContext,
    b: &BindingInfo,
    access: &AccessDesc,
    size: BufferSize,
    min_size: u32,
    out: &mut Vec<ShaderDiagnostic>,
) {
    // Only a fixed size is known without a resolution.
    if let BufferSize::Bytes(bytes) = size
        && bytes < u64::from(min_size)
    {
        out.push(
            ShaderDiagnostic::error(
                "buffer-size",
                ctx.binding_place(b),
                format!(
                    "`{}` needs at least {min_size} bytes, but `{}` has {bytes}",
                    b.name, access.resource.value
                ),
            )
            .with_label(
                access.resource.span,
                format!("pass `{}` binds it here", ctx.pass_name()),
            ),
        );
    }
}
