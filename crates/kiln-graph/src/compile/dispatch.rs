//! `dispatch:` of compute passes: which resource sizes the dispatch, or how many workgroups
//! it is, checked against the pass and the limits here so that no plan asks the device for
//! more workgroups than it allows.

use super::extent::ResourceSize;
use super::resolve::ResolvedGraph;
use crate::desc::DispatchDesc;
use crate::diagnostic::{Diagnostic, Diagnostics};
use crate::plan::PlannedDispatch;
use wgpu_types::Limits;

/// Each pass's dispatch, by declaration index; `None` where the pass gives none (or it
/// was refused, with a diagnostic).
// A stage: out of line, so that a profile (callgrind) gives its cost apart.
#[inline(never)]
pub fn resolve(
    g: &ResolvedGraph,
    sizes: &[Option<ResourceSize>],
    limits: &Limits,
    diags: &mut Diagnostics,
) -> Vec<Option<PlannedDispatch>> {
    let most = limits.max_compute_workgroups_per_dimension;
    g.desc
        .passes
        .iter()
        .enumerate()
        .map(|(i, pass)| {
            let d = pass.dispatch.as_ref()?;
            if pass.kind.value != "compute" {
                diags.push(
                    Diagnostic::error(
                        "dispatch-kind",
                        d.span,
                        format!(
                            "`dispatch` sizes compute passes; `{}` is a `{}` pass",
                            pass.name.value, pass.kind.value
                        ),
                    )
                    .with_hint("remove it"),
                );
                return None;
            }
            let extent_of = |name: &crate::source::Spanned<String>,
                             diags: &mut Diagnostics|
             -> Option<[u32; 3]> {
                let access = g.passes[i]
                    .accesses
                    .iter()
                    .find(|a| g.resource_name(a.resource) == name.value);
                let Some(access) = access else {
                    let named: Vec<&str> = g.passes[i]
                        .accesses
                        .iter()
                        .map(|a| g.resource_name(a.resource))
                        .collect();
                    diags.push(
                        Diagnostic::error(
                            "dispatch-resource",
                            name.span,
                            format!(
                                "the dispatch follows `{}`, which pass `{}` does not access",
                                name.value, pass.name.value
                            ),
                        )
                        .with_hint(format!("it accesses: {}", named.join(", "))),
                    );
                    return None;
                };
                match sizes[access.resource.index()]? {
                    ResourceSize::Texture(t) => Some([t.width, t.height, t.depth_or_layers]),
                    ResourceSize::Buffer(bytes) => {
                        Some([u32::try_from(bytes / 4).unwrap_or(u32::MAX), 1, 1])
                    }
                }
            };
            let planned = match &d.value {
                DispatchDesc::PerTexel(name) => {
                    PlannedDispatch::Invocations(extent_of(name, diags)?)
                }
                DispatchDesc::PerTile(name, tile) => {
                    if *tile == 0 {
                        diags.push(Diagnostic::error(
                            "dispatch-range",
                            d.span,
                            "a tile is at least 1 texel wide",
                        ));
                        return None;
                    }
                    let e = extent_of(name, diags)?;
                    PlannedDispatch::Workgroups([e[0].div_ceil(*tile), e[1].div_ceil(*tile), e[2]])
                }
                DispatchDesc::Fixed(counts) => PlannedDispatch::Workgroups(*counts),
            };
            if let PlannedDispatch::Workgroups(w) = planned
                && let Some(axis) = (0..3).find(|&a| w[a] == 0 || w[a] > most)
            {
                {
                    diags.push(
                        Diagnostic::error(
                            "dispatch-range",
                            d.span,
                            format!(
                                "{} workgroups along {}: a dispatch has 1 to {most} (`{}` limits)",
                                w[axis],
                                ["x", "y", "z"][axis],
                                "max_compute_workgroups_per_dimension"
                            ),
                        )
                        .with_hint("larger tiles, or a smaller resource"),
                    );
                    return None;
                }
            }
            Some(planned)
        })
        .collect()
}
