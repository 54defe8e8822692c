//! Stage 3, validate: what each pass does to each resource must be possible for the
//! resource's format and size, the pass kind's schema and the limits profile. Ordering
//! problems (cycles, unordered writers, reads of nothing) are checked in `deps`.

use super::extent::ResourceSize;
use super::resolve::{PassAccess, ResolvedGraph};
use crate::desc::{Access, ParamLiteral, ParamType, SampleKind};
use crate::diagnostic::{Diagnostic, Diagnostics, did_you_mean, one_of};
use crate::kinds::{DepthNeed, KindCategory, KindSchema, ParamDefault, SlotAccess};
pub use crate::plan::outcome::ParamValue;
use wgpu_types::{
    Limits, TextureFormat, TextureFormatFeatureFlags, TextureSampleType, TextureUsages,
};

// A stage: out of line, so that a profile (callgrind) gives its cost apart.
#[inline(never)]
pub fn validate(
    g: &ResolvedGraph,
    sizes: &[Option<ResourceSize>],
    limits: &Limits,
    profile: &super::LimitsProfile,
    diags: &mut Diagnostics,
) -> Vec<Vec<(String, ParamValue)>> {
    let mut params = Vec::with_capacity(g.pass_count());
    super::texture_rules::check(g, sizes, profile, diags);
    for (i, pass) in g.passes.iter().enumerate() {
        let desc = &g.desc.passes[i];
        for a in &pass.accesses {
            check_access(g, a, sizes, profile, diags);
        }
        let Some(kind) = pass.kind else {
            params.push(Vec::new());
            continue;
        };
        check_kind_shape(g, i, kind, sizes, limits, diags);
        check_binding_limits(g, i, sizes, limits, diags);
        params.push(check_params(g, i, kind, diags));
        check_slots(g, i, kind, diags);
        if kind.needs_shader && desc.shader.is_none() {
            diags.push(
                Diagnostic::error(
                    "missing-field",
                    desc.kind.span,
                    format!("a `{}` pass needs a `shader`", kind.name),
                )
                .with_hint("add `shader: \"file.wgsl\"` (relative to `shaders/`)"),
            );
        }
        if !kind.needs_shader
            && let Some(s) = &desc.shader
        {
            diags.push(
                Diagnostic::error(
                    "unexpected-shader",
                    s.span,
                    format!("`{}` passes take no shader", kind.name),
                )
                .with_hint("only `compute` and `fullscreen` passes are defined by WGSL"),
            );
        }
    }
    params
}

fn format_of(
    sizes: &[Option<ResourceSize>],
    a: &PassAccess,
) -> Option<super::extent::TextureExtent> {
    match sizes[a.resource.index()] {
        Some(ResourceSize::Texture(t)) => Some(t),
        _ => None,
    }
}

fn check_access(
    g: &ResolvedGraph,
    a: &PassAccess,
    sizes: &[Option<ResourceSize>],
    profile: &super::LimitsProfile,
    diags: &mut Diagnostics,
) {
    let Some(t) = format_of(sizes, a) else { return };
    let name = g.resource_name(a.resource);
    let decl = g.desc.resources[a.resource.index()].span;
    let format = t.format;
    // Copies need no format check; skip the feature table for them.
    if matches!(a.access, Access::CopySrc | Access::CopyDst) {
        return;
    }
    // A format whose device feature is missing is reported once, by the texture rules;
    // the table then describes the format with the feature, so nothing more follows from it.
    if !profile.features().contains(format.required_features()) {
        return;
    }
    let features = profile.format_features(format);
    let fname = crate::formats::format_name(format);
    let err =
        |code, msg: String| Diagnostic::error(code, a.span, msg).with_label(decl, "declared here");
    match a.access {
        Access::StorageRead | Access::StorageWrite | Access::StorageReadWrite => {
            if format.is_srgb() {
                let linear = crate::formats::format_name(format.remove_srgb_suffix());
                diags.push(err("format-usage", format!("`{name}` is `{fname}`: sRGB formats cannot be storage textures"))
                    .with_hint(format!("use `{linear}` and encode sRGB in the shader, or write it with a `fullscreen` pass")));
            } else if !features
                .allowed_usages
                .contains(TextureUsages::STORAGE_BINDING)
            {
                diags.push(err("format-usage", format!("`{name}` is `{fname}`, which cannot be a storage texture"))
                    .with_hint("portable storage formats include R32Float, Rgba8Unorm, Rgba16Float and Rgba32Float"));
            } else if a.access == Access::StorageReadWrite
                && !features
                    .flags
                    .contains(TextureFormatFeatureFlags::STORAGE_READ_WRITE)
            {
                diags.push(err("format-usage", format!("`{name}` is `{fname}`, which cannot be read and written in one storage binding"))
                    .with_hint("read-write storage needs R32Float, R32Uint or R32Sint; or ping-pong between two textures"));
            } else if t.samples > 1 {
                diags.push(err(
                    "format-usage",
                    format!("multisampled `{name}` cannot be a storage texture"),
                ));
            }
        }
        Access::Color(_) => {
            if format.is_depth_stencil_format() {
                diags.push(
                    err(
                        "format-usage",
                        format!(
                            "`{name}` is `{fname}`, a depth format, used as a color attachment"
                        ),
                    )
                    .with_hint("use `Depth(...)` for depth targets"),
                );
            } else if !features
                .allowed_usages
                .contains(TextureUsages::RENDER_ATTACHMENT)
            {
                diags.push(err("format-usage", format!("`{name}` is `{fname}`, which cannot be rendered to"))
                    .with_hint("use a renderable format such as Rgba16Float, or write it with `StorageWrite`"));
            }
        }
        Access::Depth(_) | Access::DepthReadOnly if !format.is_depth_stencil_format() => {
            diags.push(
                err(
                    "format-usage",
                    format!("`{name}` is `{fname}`, a color format, used as a depth attachment"),
                )
                .with_hint("depth targets use Depth32Float, Depth24Plus or Depth16Unorm"),
            );
        }
        Access::Sampled(kind) => {
            check_sample_kind(name, fname, format, kind, t.samples, err, diags)
        }
        Access::Resolve if t.samples != 1 => {
            diags.push(err(
                "format-usage",
                format!("resolve target `{name}` must have one sample"),
            ));
        }
        _ => {}
    }
}

fn check_sample_kind(
    name: &str,
    fname: &str,
    format: TextureFormat,
    kind: SampleKind,
    samples: u32,
    err: impl Fn(&'static str, String) -> Diagnostic,
    diags: &mut Diagnostics,
) {
    let is_depth = format.is_depth_stencil_format();
    let native = format.sample_type(
        if is_depth {
            Some(wgpu_types::TextureAspect::DepthOnly)
        } else {
            None
        },
        None,
    );
    let ok = match (kind, native) {
        (SampleKind::Auto, native) => native.is_some(),
        (SampleKind::Float, Some(TextureSampleType::Float { filterable })) => filterable,
        (SampleKind::Float, _) => false,
        (
            SampleKind::UnfilterableFloat,
            Some(TextureSampleType::Float { .. } | TextureSampleType::Depth),
        ) => true,
        (SampleKind::Depth, Some(TextureSampleType::Depth)) => true,
        (SampleKind::Uint, Some(TextureSampleType::Uint)) => true,
        (SampleKind::Sint, Some(TextureSampleType::Sint)) => true,
        _ => false,
    };
    if !ok {
        let hint = match native {
            Some(TextureSampleType::Depth) => {
                "sample depth with `Sampled(Depth)` (comparison or textureLoad) or `Sampled(UnfilterableFloat)`"
            }
            Some(TextureSampleType::Float { filterable: false }) => {
                "this format is not filterable: use `Sampled(UnfilterableFloat)`"
            }
            Some(TextureSampleType::Float { .. }) => "use `Sampled` or `Sampled(Float)`",
            Some(TextureSampleType::Uint) => "integer formats are read with `Sampled(Uint)`",
            Some(TextureSampleType::Sint) => "integer formats are read with `Sampled(Sint)`",
            None => "this format cannot be sampled",
        };
        let what = match kind {
            SampleKind::Float => "filterable float",
            SampleKind::UnfilterableFloat => "unfilterable float",
            SampleKind::Depth => "depth",
            SampleKind::Uint => "uint",
            SampleKind::Sint => "sint",
            SampleKind::Auto => "auto",
        };
        diags.push(
            err(
                "sample-type",
                format!("`{name}` is `{fname}`, which cannot be sampled as {what}"),
            )
            .with_hint(hint),
        );
    }
    if samples > 1 && kind == SampleKind::Float {
        diags.push(err(
            "sample-type",
            format!("multisampled `{name}` cannot be filtered"),
        ));
    }
}

fn check_kind_shape(
    g: &ResolvedGraph,
    i: usize,
    kind: &KindSchema,
    sizes: &[Option<ResourceSize>],
    limits: &Limits,
    diags: &mut Diagnostics,
) {
    let pass = &g.passes[i];
    if pass.incomplete {
        // An access was dropped with its own error; counting the rest would report it again
        // as "has 0 color attachments".
        return;
    }
    let desc = &g.desc.passes[i];
    let n = pass
        .accesses
        .iter()
        .filter(|a| matches!(a.access, Access::Color(_)))
        .count() as u32;
    let is_depth = |a: &&PassAccess| matches!(a.access, Access::Depth(_) | Access::DepthReadOnly);
    let depth_count = pass.accesses.iter().filter(is_depth).count();
    let first_depth = pass.accesses.iter().find(is_depth);
    let kname = kind.name;
    if n < kind.attachments.color_min || n > kind.attachments.color_max {
        let want = if kind.attachments.color_min == kind.attachments.color_max {
            format!("{}", kind.attachments.color_min)
        } else {
            format!(
                "{} to {}",
                kind.attachments.color_min, kind.attachments.color_max
            )
        };
        let hint = if kind.compute {
            "compute passes write with `StorageWrite`"
        } else {
            "color attachments are `writes` with `Color(...)`"
        };
        diags.push(
            Diagnostic::error(
                "attachments",
                desc.kind.span,
                format!(
                    "a `{kname}` pass takes {want} color attachments, `{}` has {n}",
                    desc.name.value
                ),
            )
            .with_hint(hint),
        );
    }
    if n > limits.max_color_attachments {
        diags.push(Diagnostic::error(
            "limit",
            desc.name.span,
            format!(
                "pass `{}` has {n} color attachments, over the limit of {}",
                desc.name.value, limits.max_color_attachments
            ),
        ));
    }
    let depth_ok = match kind.attachments.depth {
        DepthNeed::None => depth_count == 0,
        DepthNeed::Optional => depth_count <= 1,
        DepthNeed::Write => {
            depth_count == 1 && first_depth.is_some_and(|a| matches!(a.access, Access::Depth(_)))
        }
        DepthNeed::Any => depth_count == 1,
    };
    if !depth_ok {
        let want = match kind.attachments.depth {
            DepthNeed::None => "no depth attachment",
            DepthNeed::Optional => "at most one depth attachment",
            DepthNeed::Write => "one written depth attachment `Depth(...)`",
            DepthNeed::Any => "one depth attachment, `Depth(...)` or `DepthReadOnly`",
        };
        diags.push(Diagnostic::error(
            "attachments",
            desc.kind.span,
            format!("a `{kname}` pass takes {want}"),
        ));
    }
    if kind.compute
        && let Some(a) = pass.accesses.iter().find(|a| a.access.is_attachment())
    {
        diags.push(
            Diagnostic::error("attachments", a.span, "compute passes have no attachments")
                .with_hint("use `StorageWrite`"),
        );
    }
    // Attachments of one pass share one size and sample count.
    let attachments: Vec<(&PassAccess, super::extent::TextureExtent)> = pass
        .accesses
        .iter()
        .filter(|a| a.access.is_attachment() && a.access != Access::Resolve)
        .filter_map(|a| format_of(sizes, a).map(|t| (a, t)))
        .collect();
    if let Some((first, t0)) = attachments.first() {
        for (a, t) in &attachments[1..] {
            if (t.width, t.height) != (t0.width, t0.height) {
                diags.push(
                    Diagnostic::error(
                        "attachment-size",
                        a.name_span,
                        format!(
                            "attachments of `{}` differ in size: `{}` is {}x{}, `{}` is {}x{}",
                            desc.name.value,
                            g.resource_name(a.resource),
                            t.width,
                            t.height,
                            g.resource_name(first.resource),
                            t0.width,
                            t0.height
                        ),
                    )
                    .with_label(first.name_span, "first attachment")
                    .with_hint("give them the same `size`, e.g. `SameAs(\"...\")`"),
                );
            } else if t.samples != t0.samples {
                diags.push(
                    Diagnostic::error(
                        "attachment-size",
                        a.name_span,
                        "attachments of one pass need the same sample count",
                    )
                    .with_label(first.name_span, "first attachment"),
                );
            }
        }
        // Bytes per sample, per the WebGPU algorithm: align each target, then add its cost.
        let mut total = 0u32;
        for (a, t) in attachments
            .iter()
            .filter(|(a, _)| matches!(a.access, Access::Color(_)))
        {
            if let (Some(cost), Some(align)) = (
                t.format.target_pixel_byte_cost(),
                t.format.target_component_alignment(),
            ) {
                total = total.div_ceil(align) * align + cost;
                if total > limits.max_color_attachment_bytes_per_sample {
                    diags.push(Diagnostic::error(
                        "limit",
                        a.name_span,
                        format!(
                            "color attachments of `{}` need {total} bytes per sample, over the limit of {}",
                            desc.name.value, limits.max_color_attachment_bytes_per_sample
                        ),
                    ).with_hint("use fewer or smaller targets, e.g. pack normals into Rg16Float"));
                    break;
                }
            }
        }
    }
    let resolves: Vec<&PassAccess> = pass
        .accesses
        .iter()
        .filter(|a| a.access == Access::Resolve)
        .collect();
    for r in resolves {
        let Some(rt) = format_of(sizes, r) else {
            continue;
        };
        let matching = attachments.iter().any(|(a, t)| {
            matches!(a.access, Access::Color(_))
                && t.samples > 1
                && t.format == rt.format
                && (t.width, t.height) == (rt.width, rt.height)
        });
        if !matching {
            diags.push(Diagnostic::error("resolve", r.span, "a resolve target needs a multisampled color attachment of the same format and size in the same pass"));
        }
    }
    if kind.name == "copy" {
        let src: Vec<_> = pass
            .accesses
            .iter()
            .filter(|a| a.access == Access::CopySrc)
            .collect();
        let dst: Vec<_> = pass
            .accesses
            .iter()
            .filter(|a| a.access == Access::CopyDst)
            .collect();
        if src.len() != 1 || dst.len() != 1 || pass.accesses.len() != 2 {
            diags.push(Diagnostic::error(
                "attachments",
                desc.kind.span,
                "a `copy` pass reads one resource with `CopySrc` and writes one with `CopyDst`",
            ));
        } else if sizes[src[0].resource.index()] != sizes[dst[0].resource.index()] {
            diags.push(
                Diagnostic::error(
                    "copy-size",
                    dst[0].name_span,
                    "copy source and destination differ in size or format",
                )
                .with_label(src[0].name_span, "source"),
            );
        }
    }
    if kind.name == "skinning" {
        // It writes the scene's posed vertex buffers, which are not graph resources: it
        // takes no accesses, and only `side_effect` keeps it.
        if let Some(a) = pass.accesses.first() {
            diags.push(
                Diagnostic::error(
                    "attachments",
                    a.span,
                    "a `skinning` pass poses the scene's own vertex buffers and takes no reads or writes",
                )
                .with_hint("order the passes that draw meshes with `after: [\"skinning\"]`"),
            );
        }
        if !desc.side_effect {
            diags.push(
                Diagnostic::error(
                    "side-effect",
                    desc.kind.span,
                    format!(
                        "skinning pass `{}` writes nothing the graph reads, so only `side_effect: true` keeps it",
                        desc.name.value
                    ),
                )
                .with_hint("add `side_effect: true`"),
            );
        }
    }
    if kind.name == "blit"
        && pass
            .accesses
            .iter()
            .filter(|a| matches!(a.access, Access::Sampled(_)))
            .count()
            != 1
    {
        diags.push(Diagnostic::error(
            "attachments",
            desc.kind.span,
            "a `blit` pass samples exactly one texture",
        ));
    }
}

fn check_params(
    g: &ResolvedGraph,
    i: usize,
    kind: &KindSchema,
    diags: &mut Diagnostics,
) -> Vec<(String, ParamValue)> {
    let desc = &g.desc.passes[i];
    let Some(schema) = kind.params else {
        return desc
            .params
            .iter()
            .filter_map(|p| generic_param(p, diags))
            .collect();
    };
    for p in &desc.params {
        if !schema.iter().any(|s| s.name == p.name.value) {
            let names: Vec<&str> = schema.iter().map(|s| s.name).collect();
            let valid = if names.is_empty() {
                format!("`{}` takes no parameters", kind.name)
            } else {
                format!("`{}` parameters: {}", kind.name, names.join(", "))
            };
            let d = Diagnostic::error(
                "unknown-param",
                p.name.span,
                format!("unknown parameter `{}`", p.name.value),
            );
            diags.push(match did_you_mean(&p.name.value, names.iter().copied()) {
                Some(h) => d.with_hint(format!("{h} ({valid})")),
                None => d.with_hint(valid),
            });
        }
    }
    let mut out = Vec::new();
    for s in schema {
        let given = desc.params.iter().find(|p| p.name.value == s.name);
        let value = match given {
            None => match s.default {
                ParamDefault::Bool(b) => ParamValue::Bool(b),
                ParamDefault::Number(x) => number_value(s.ty, x),
                ParamDefault::Name(n) => ParamValue::Enum(n.to_string()),
            },
            Some(p) => {
                let lit = &p.value.value;
                let span = p.value.span;
                let type_err = |want: &str| {
                    Diagnostic::error(
                        "param-type",
                        span,
                        format!("parameter `{}` of `{}` is {want}", s.name, kind.name),
                    )
                    .with_hint(format!(
                        "{} (default {})",
                        s.doc,
                        default_text(s.default)
                    ))
                };
                // A typed literal of the parameter's own type reads as its plain value.
                let plain = match lit {
                    ParamLiteral::Typed(ty, x)
                        if *ty == s.ty && (*ty == ParamType::F32 || x.fract() == 0.0) =>
                    {
                        if *ty == ParamType::F32 {
                            ParamLiteral::Float(*x)
                        } else {
                            ParamLiteral::Int(*x as i64)
                        }
                    }
                    other => other.clone(),
                };
                match (s.ty, &plain) {
                    (ParamType::Bool, ParamLiteral::Bool(b)) => ParamValue::Bool(*b),
                    (ParamType::Bool, _) => {
                        diags.push(type_err("a boolean"));
                        continue;
                    }
                    (ParamType::Enum, ParamLiteral::Name(n)) if s.choices.contains(&n.as_str()) => {
                        ParamValue::Enum(n.clone())
                    }
                    (ParamType::Enum, _) => {
                        diags.push(type_err(&format!("one of {}", one_of(s.choices))));
                        continue;
                    }
                    (ParamType::U32 | ParamType::I32, ParamLiteral::Int(x)) => {
                        let x = *x as f64;
                        if !in_range(s.ty, s.range, x, span, s.name, kind.name, diags) {
                            continue;
                        }
                        number_value(s.ty, x)
                    }
                    (ParamType::U32 | ParamType::I32, _) => {
                        diags.push(type_err("an integer"));
                        continue;
                    }
                    (ParamType::F32, ParamLiteral::Int(x)) => {
                        let x = *x as f64;
                        if !in_range(s.ty, s.range, x, span, s.name, kind.name, diags) {
                            continue;
                        }
                        ParamValue::F32(x as f32)
                    }
                    (ParamType::F32, ParamLiteral::Float(x)) => {
                        if !in_range(s.ty, s.range, *x, span, s.name, kind.name, diags) {
                            continue;
                        }
                        ParamValue::F32(*x as f32)
                    }
                    (ParamType::F32, _) => {
                        diags.push(type_err("a number"));
                        continue;
                    }
                    (_, _) => {
                        diags.push(type_err("a vector"));
                        continue;
                    }
                }
            }
        };
        out.push((s.name.to_string(), value));
    }
    if kind.name == "shadow_cascades" {
        check_cascades_match_layers(g, i, &out, diags);
    }
    out
}

fn check_cascades_match_layers(
    g: &ResolvedGraph,
    i: usize,
    params: &[(String, ParamValue)],
    diags: &mut Diagnostics,
) {
    let Some((_, ParamValue::U32(cascades))) = params.iter().find(|(n, _)| n == "cascades") else {
        return;
    };
    for a in g.passes[i]
        .accesses
        .iter()
        .filter(|a| matches!(a.access, Access::Depth(_)))
    {
        if let crate::desc::ResourceKind::Texture(t) = &g.desc.resources[a.resource.index()].kind
            && t.layers.value != *cascades
        {
            let span = g.desc.passes[i]
                .params
                .iter()
                .find(|p| p.name.value == "cascades")
                .map_or(a.name_span, |p| p.value.span);
            diags.push(
                Diagnostic::error(
                    "cascades",
                    span,
                    format!("{cascades} cascades need a depth texture with {cascades} layers; `{}` has {}", g.resource_name(a.resource), t.layers.value),
                )
                .with_label(t.layers.span, "layers declared here"),
            );
        }
    }
}

/// Whether `x` lies in the parameter's range; a schema without one still has its type's,
/// so that no value is clamped or made infinite when it is stored.
fn in_range(
    ty: ParamType,
    range: Option<(f64, f64)>,
    x: f64,
    span: crate::source::Span,
    name: &str,
    kind: &str,
    diags: &mut Diagnostics,
) -> bool {
    let range = range.or(match ty {
        ParamType::U32 => Some((0.0, f64::from(u32::MAX))),
        ParamType::I32 => Some((f64::from(i32::MIN), f64::from(i32::MAX))),
        ParamType::F32 => Some((-f64::from(f32::MAX), f64::from(f32::MAX))),
        _ => None,
    });
    match range {
        Some((lo, hi)) if x < lo || x > hi => {
            diags.push(
                Diagnostic::error(
                    "param-range",
                    span,
                    format!("parameter `{name}` of `{kind}` is {x}, outside its range {lo}..={hi}"),
                )
                .with_hint(format!("choose a value from {lo} to {hi}")),
            );
            false
        }
        _ => true,
    }
}

fn number_value(ty: ParamType, x: f64) -> ParamValue {
    match ty {
        ParamType::U32 => ParamValue::U32(x as u32),
        ParamType::I32 => ParamValue::I32(x as i32),
        _ => ParamValue::F32(x as f32),
    }
}

fn default_text(d: ParamDefault) -> String {
    match d {
        ParamDefault::Bool(b) => b.to_string(),
        ParamDefault::Number(x) => x.to_string(),
        ParamDefault::Name(n) => n.to_string(),
    }
}

/// Generic passes take the parameters their shader declares; the literal says the type.
fn generic_param(
    p: &crate::desc::ParamDesc,
    diags: &mut Diagnostics,
) -> Option<(String, ParamValue)> {
    let span = p.value.span;
    if let Some(v) = generic_literal_value(&p.value.value) {
        return Some((p.name.value.clone(), v));
    }
    match &p.value.value {
        ParamLiteral::Name(n) | ParamLiteral::Text(n) => {
            diags.push(Diagnostic::error("param-type", span, format!("parameter `{}` is the name `{n}`", p.name.value))
                .with_hint("generic passes take numbers, booleans and vectors; select options with a `U32` index"));
            None
        }
        _ => {
            diags.push(Diagnostic::error(
                "param-range",
                span,
                format!(
                    "parameter `{}` {}",
                    p.name.value,
                    does_not_fit(&p.value.value)
                ),
            ));
            None
        }
    }
}

/// The type and value a generic pass's parameter literal gives it: a non-negative integer is
/// u32, a negative one i32, a float f32, a 2- to 4-tuple a vector, and `U32(n)`, `I32(n)`,
/// `F32(x)` say the type outright. `None` for names, strings and numbers that do not fit.
/// Shaders are checked against the same rule (kiln-shader).
pub fn generic_literal_value(literal: &ParamLiteral) -> Option<ParamValue> {
    Some(match literal {
        ParamLiteral::Bool(b) => ParamValue::Bool(*b),
        ParamLiteral::Int(x) if *x >= 0 && *x <= i64::from(u32::MAX) => ParamValue::U32(*x as u32),
        ParamLiteral::Int(x) if *x < 0 && *x >= i64::from(i32::MIN) => ParamValue::I32(*x as i32),
        ParamLiteral::Float(x) => ParamValue::F32(as_f32(*x)?),
        ParamLiteral::Vector(v) if (2..=4).contains(&v.len()) => {
            ParamValue::Vec(v.iter().map(|x| as_f32(*x)).collect::<Option<_>>()?)
        }
        ParamLiteral::Typed(ParamType::U32, x)
            if x.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(x) =>
        {
            ParamValue::U32(*x as u32)
        }
        ParamLiteral::Typed(ParamType::I32, x)
            if x.fract() == 0.0 && (f64::from(i32::MIN)..=f64::from(i32::MAX)).contains(x) =>
        {
            ParamValue::I32(*x as i32)
        }
        ParamLiteral::Typed(ParamType::F32, x) => ParamValue::F32(as_f32(*x)?),
        _ => return None,
    })
}

/// `x` as an f32, if it is one: finite, and not so large that narrowing makes it infinite
/// (JSON has no infinity, and a shader may assume finite floats).
fn as_f32(x: f64) -> Option<f32> {
    let narrowed = x as f32;
    narrowed.is_finite().then_some(narrowed)
}

/// Why a literal that is a number does not fit its type, for `param-range`.
fn does_not_fit(literal: &ParamLiteral) -> String {
    let too_large_for_f32 = |x: &f64| as_f32(*x).is_none();
    match literal {
        ParamLiteral::Float(x) | ParamLiteral::Typed(ParamType::F32, x) if too_large_for_f32(x) => {
            format!("is {x:e}, which does not fit in an f32 (at most ±3.4028235e38)")
        }
        ParamLiteral::Vector(v) if v.iter().any(too_large_for_f32) => {
            let x = v
                .iter()
                .find(|x| too_large_for_f32(x))
                .expect("one is too large");
            format!("has the component {x:e}, which does not fit in an f32 (at most ±3.4028235e38)")
        }
        _ => "does not fit its type".into(),
    }
}

fn check_slots(g: &ResolvedGraph, i: usize, kind: &KindSchema, diags: &mut Diagnostics) {
    let pass = &g.passes[i];
    let desc = &g.desc.passes[i];
    if kind.category == KindCategory::Generic && !desc.slots.is_empty() {
        diags.push(
            Diagnostic::error(
                "unknown-slot",
                desc.slots[0].0.span,
                format!("`{}` passes have no slots", kind.name),
            )
            .with_hint("generic passes bind their resources by position (docs/shader-bindings.md)"),
        );
        return;
    }
    for (slot, res) in &desc.slots {
        let Some(schema) = kind.slots.iter().find(|s| s.name == slot.value) else {
            let names: Vec<&str> = kind.slots.iter().map(|s| s.name).collect();
            let d = Diagnostic::error(
                "unknown-slot",
                slot.span,
                format!("`{}` has no slot `{}`", kind.name, slot.value),
            );
            diags.push(match did_you_mean(&slot.value, names.iter().copied()) {
                Some(h) => d.with_hint(h),
                None => d.with_hint(format!("slots of `{}`: {}", kind.name, names.join(", "))),
            });
            continue;
        };
        let access = pass
            .accesses
            .iter()
            .find(|a| g.resource_name(a.resource) == res.value);
        let fits = matches!(
            (schema.access, access.map(|a| a.access)),
            (SlotAccess::SampledTexture, Some(Access::Sampled(_)))
                | (SlotAccess::StorageBuffer, Some(Access::StorageRead))
                | (SlotAccess::UniformBuffer, Some(Access::Uniform))
        );
        if !fits {
            let want = match schema.access {
                SlotAccess::SampledTexture => "`Sampled`",
                SlotAccess::StorageBuffer => "`StorageRead`",
                SlotAccess::UniformBuffer => "`Uniform`",
            };
            diags.push(
                Diagnostic::error(
                    "slot-access",
                    res.span,
                    format!(
                        "slot `{}` needs `{}` in `reads` as {want}",
                        slot.value, res.value
                    ),
                )
                .with_hint(format!(
                    "add `\"{}\": {want}` to the pass's `reads`",
                    res.value
                )),
            );
        }
    }
    for s in kind.slots.iter().filter(|s| s.required) {
        if !desc.slots.iter().any(|(n, _)| n.value == s.name) {
            diags.push(
                Diagnostic::error(
                    "missing-slot",
                    desc.kind.span,
                    format!("a `{}` pass needs its `{}` slot bound", kind.name, s.name),
                )
                .with_hint(format!("add `slots: {{\"{}\": \"resource\"}}`", s.name)),
            );
        }
    }
}

/// Per-stage binding counts and binding sizes against the limits profile.
fn check_binding_limits(
    g: &ResolvedGraph,
    i: usize,
    sizes: &[Option<ResourceSize>],
    limits: &Limits,
    diags: &mut Diagnostics,
) {
    let pass = &g.passes[i];
    let desc = &g.desc.passes[i];
    let is_storage = |a: &&PassAccess| {
        matches!(
            a.access,
            Access::StorageRead | Access::StorageWrite | Access::StorageReadWrite
        )
    };
    let count =
        |f: &dyn Fn(&&PassAccess) -> bool| pass.accesses.iter().filter(|a| f(a)).count() as u32;
    let checks: [(&str, u32, u32); 4] = [
        (
            "storage buffers",
            count(&|a| is_storage(a) && !g.is_texture(a.resource)),
            limits.max_storage_buffers_per_shader_stage,
        ),
        (
            "storage textures",
            count(&|a| is_storage(a) && g.is_texture(a.resource)),
            limits.max_storage_textures_per_shader_stage,
        ),
        (
            "sampled textures",
            count(&|a| matches!(a.access, Access::Sampled(_))),
            limits.max_sampled_textures_per_shader_stage,
        ),
        (
            "uniform buffers",
            count(&|a| a.access == Access::Uniform),
            limits.max_uniform_buffers_per_shader_stage,
        ),
    ];
    for (what, n, max) in checks {
        if n > max {
            diags.push(
                Diagnostic::error(
                    "limit",
                    desc.name.span,
                    format!(
                        "pass `{}` binds {n} {what}, over the limit of {max}",
                        desc.name.value
                    ),
                )
                .with_hint("split the pass, or choose a larger `--limits` profile"),
            );
        }
    }
    for a in &pass.accesses {
        let Some(ResourceSize::Buffer(bytes)) = sizes[a.resource.index()] else {
            continue;
        };
        let max = match a.access {
            Access::Uniform => limits.max_uniform_buffer_binding_size,
            Access::StorageRead | Access::StorageWrite | Access::StorageReadWrite => {
                limits.max_storage_buffer_binding_size
            }
            _ => continue,
        };
        if bytes > max {
            diags.push(
                Diagnostic::error(
                    "limit",
                    a.span,
                    format!(
                        "`{}` is {bytes} bytes, over the {max}-byte limit for one {} binding",
                        g.resource_name(a.resource),
                        a.access.name()
                    ),
                )
                .with_hint("bind a smaller buffer, or choose a larger `--limits` profile"),
            );
        }
    }
}
