//! WebGPU refuses a pipeline that samples an unfilterable texture (`Sampled(UnfilterableFloat)`
//! or a 32-bit float format) with a filtering sampler. naga records which texture each
//! entry point samples with which sampler, so the check can name both.

use super::{BoundResource, PassContext, RESOURCE_GROUP, access_text, bound_accesses};
use crate::formats::{TexelKind, texel_kind};
use crate::reflect::EntryPointInfo;
use crate::samplers::{SAMPLER_GROUP, named_sampler};
use crate::shader_span::ShaderDiagnostic;
use kiln_graph::desc::{Access, ResourceKind, SampleKind};
use kiln_graph::formats::format_name;

pub(super) fn check_filtering(
    ctx: &PassContext,
    entry: &EntryPointInfo,
    resources: &[BoundResource],
    out: &mut Vec<ShaderDiagnostic>,
) {
    let shader = ctx.shader;
    let Some(index) = shader
        .module
        .entry_points
        .iter()
        .position(|e| e.name == entry.name)
    else {
        return;
    };
    let accesses = bound_accesses(ctx.pass);
    let binding_of = |global: usize| {
        shader
            .reflection
            .bindings
            .iter()
            .find(|b| b.global == global)
    };
    let mut pairs: Vec<_> = shader
        .info
        .get_entry_point(index)
        .sampling_set
        .iter()
        .filter_map(|key| {
            Some((
                binding_of(key.image.index())?,
                binding_of(key.sampler.index())?,
            ))
        })
        .collect();
    pairs.sort_by_key(|(image, sampler)| (image.binding, sampler.binding));
    for (image, sampler) in pairs {
        if image.group != RESOURCE_GROUP || sampler.group != SAMPLER_GROUP {
            continue;
        }
        let Some(named) = named_sampler(&sampler.name) else {
            continue;
        };
        if !named.filtering() || !resources.iter().any(|r| r.binding == image.binding) {
            continue;
        }
        let Some(access) = accesses.get(image.binding as usize) else {
            continue;
        };
        let Some(resource) = ctx.resource(&access.resource.value) else {
            continue;
        };
        let ResourceKind::Texture(t) = &resource.kind else {
            continue;
        };
        let unfilterable = match access.access.value {
            Access::Sampled(SampleKind::UnfilterableFloat) => true,
            Access::Sampled(SampleKind::Auto) => {
                texel_kind(t.format.value) == Some(TexelKind::Float { filterable: false })
            }
            _ => false,
        };
        if unfilterable {
            out.push(
                ShaderDiagnostic::error(
                    "filtering-sampler",
                    ctx.binding_place(image),
                    format!(
                        "`{}` is sampled with the filtering sampler `{}`, but `{}` (`{}`, `{}`) cannot be filtered",
                        image.name,
                        named.name,
                        access.resource.value,
                        format_name(t.format.value),
                        access_text(access)
                    ),
                )
                .with_label(ctx.binding_place(sampler), "the filtering sampler")
                .with_label(access.resource.span, format!("pass `{}` binds it here", ctx.pass_name()))
                .with_hint("sample it with `point_clamp`, or read texels with `textureLoad`"),
            );
        }
    }
}
