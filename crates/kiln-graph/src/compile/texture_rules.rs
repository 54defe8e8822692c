//! The texture rules wgpu enforces when it creates a texture or begins a render pass,
//! checked at compile time so that a plan that compiles is one wgpu accepts. The rules are
//! read from wgpu-types' own format table (`guaranteed_format_features`), as wgpu-core
//! reads them in `create_texture` and in resolve-target validation, not from a list of
//! formats kept here; under `--limits adapter`, from the table of one device instead
//! ([`crate::device_profile`]):
//!
//! - a format that needs a device feature (`Rgba16Unorm`, `R64Uint`, `Depth32FloatStencil8`)
//!   is refused, as plans assume none (on an adapter: unless the device has it);
//! - a depth or stencil format is 2D only (`slices` makes a texture 3D);
//! - a multisampled texture needs a format whose features allow that sample count, and a
//!   pass that renders to it;
//! - every usage the passes give a texture is among the format's allowed usages;
//! - a resolve target's format supports `MULTISAMPLE_RESOLVE` (integer formats do not).
//!
//! Usages are the union over every declared pass, like the other checks before culling, so
//! a graph is held to them for every scene.

use super::LimitsProfile;
use super::extent::ResourceSize;
use super::resolve::ResolvedGraph;
use super::usage::usage_of;
use crate::desc::{Access, ResourceKind};
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::formats::format_name;
use wgpu_types::{TextureFormatFeatureFlags, TextureUsages};

pub fn check(
    g: &ResolvedGraph,
    sizes: &[Option<ResourceSize>],
    profile: &LimitsProfile,
    diags: &mut Diagnostics,
) {
    let mut usages = vec![TextureUsages::empty(); g.resource_count()];
    for pass in &g.passes {
        for a in &pass.accesses {
            usages[a.resource.index()] |=
                TextureUsages::from_bits_truncate(usage_of(a.access, true));
        }
    }
    for (r, res) in g.desc.resources.iter().enumerate() {
        let (ResourceKind::Texture(t), Some(ResourceSize::Texture(size))) = (&res.kind, sizes[r])
        else {
            continue;
        };
        let format = size.format;
        let fname = format_name(format);
        let name = &res.name.value;
        let features = profile.format_features(format);
        let needs = format.required_features();
        if !profile.features().contains(needs) {
            diags.push(
                Diagnostic::error(
                    "format-feature",
                    t.format.span,
                    match profile {
                        LimitsProfile::Adapter(a) => format!("`{name}` is `{fname}`, which needs the device feature {needs:?}, and {} lacks it", a.name),
                        _ => format!("`{name}` is `{fname}`, which needs the device feature {needs:?}; plans assume no optional features"),
                    },
                )
                .with_hint("use a format every device has, e.g. Rgba16Float instead of Rgba16Unorm, Depth32Float instead of Depth32FloatStencil8"),
            );
            // The rest of the table assumes the feature; one error is enough.
            continue;
        }
        if let Some(slices) = &t.slices
            && format.is_depth_stencil_format()
        {
            diags.push(
                Diagnostic::error(
                    "texture-dimension",
                    slices.span,
                    format!(
                        "`{name}` is `{fname}`, a depth format, and depth textures are 2D only"
                    ),
                )
                .with_hint("drop `slices`; use `layers` for several depth images"),
            );
        }
        if size.samples > 1 && !features.flags.sample_count_supported(size.samples) {
            let counts: Vec<String> = features
                .flags
                .supported_sample_counts()
                .iter()
                .map(u32::to_string)
                .collect();
            diags.push(
                Diagnostic::error(
                    "samples",
                    t.samples.span,
                    format!(
                        "`{name}` is `{fname}`, which cannot have {} samples (it supports {})",
                        size.samples,
                        counts.join(", ")
                    ),
                )
                .with_hint("multisample a renderable, non-32-bit-float format such as Rgba16Float"),
            );
        }
        let used = usages[r];
        if size.samples > 1 && !used.is_empty() && !used.contains(TextureUsages::RENDER_ATTACHMENT)
        {
            diags.push(
                Diagnostic::error(
                    "samples",
                    t.samples.span,
                    format!("multisampled `{name}` is never rendered to; wgpu creates multisampled textures only as render attachments"),
                )
                .with_hint("write it with `Color(...)` or `Depth(...)`, or make it single-sampled"),
            );
        }
        let missing = used - features.allowed_usages;
        // Storage and render-attachment misuse already has a message per access.
        let missing = missing - (TextureUsages::STORAGE_BINDING | TextureUsages::RENDER_ATTACHMENT);
        if !missing.is_empty() {
            diags.push(
                Diagnostic::error(
                    "format-usage",
                    res.name.span,
                    format!("`{name}` is `{fname}`, which does not allow the usage {missing:?} its passes need"),
                ),
            );
        }
    }
    for pass in &g.passes {
        for a in pass.accesses.iter().filter(|a| a.access == Access::Resolve) {
            let Some(ResourceSize::Texture(size)) = sizes[a.resource.index()] else {
                continue;
            };
            let flags = profile.format_features(size.format).flags;
            if !flags.contains(TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE) {
                let fname = format_name(size.format);
                diags.push(
                    Diagnostic::error(
                        "resolve",
                        a.span,
                        format!(
                            "`{}` is `{fname}`, which cannot be a resolve target",
                            g.resource_name(a.resource)
                        ),
                    )
                    .with_label(g.desc.resources[a.resource.index()].span, "declared here")
                    .with_hint("integer and 32-bit float formats cannot be resolved; resolve in a shader, or use a float format"),
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use wgpu_types::TextureFormat;

    fn features_of(format: TextureFormat) -> wgpu_types::TextureFormatFeatures {
        LimitsProfile::Default.format_features(format)
    }

    #[test]
    fn the_table_says_what_wgpu_refuses() {
        // Read from wgpu-types, not written here: these are the facts the rules rest on.
        assert!(
            !features_of(TextureFormat::Rgba32Float)
                .flags
                .sample_count_supported(4)
        );
        assert!(
            features_of(TextureFormat::Rgba16Float)
                .flags
                .sample_count_supported(4)
        );
        assert!(
            !features_of(TextureFormat::R8Uint)
                .flags
                .contains(TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE)
        );
        assert!(
            features_of(TextureFormat::Rgba8Unorm)
                .flags
                .contains(TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE)
        );
    }
}
