//! Stage 2, resolve: names become ids. Unknown names are errors with a "did you mean".

use crate::desc::{Access, GraphDesc, Origin, ResourceKind};
use crate::diagnostic::{Diagnostic, Diagnostics, did_you_mean};
use crate::hash::FxHashMap;
use crate::kinds::{self, KindSchema};
use crate::source::Span;

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ResourceId(pub u32);

#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct PassIndex(pub u32);

impl ResourceId {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

impl PassIndex {
    pub fn index(self) -> usize {
        self.0 as usize
    }
}

/// A graph with every name resolved. Ids index `desc.resources` and `desc.passes`.
pub struct ResolvedGraph<'d> {
    pub desc: &'d GraphDesc,
    pub output: Option<ResourceId>,
    pub passes: Vec<ResolvedPass>,
    /// Effective origin of each resource: the output is always imported.
    pub origins: Vec<Origin>,
    /// Each resource name's id (the first declaration, when one is declared twice), for
    /// the later stages that look names up: `SameAs` targets.
    pub resource_ids: FxHashMap<&'d str, ResourceId>,
}

pub struct ResolvedPass {
    pub kind: Option<&'static KindSchema>,
    pub accesses: Vec<PassAccess>,
    pub after: Vec<PassIndex>,
    /// Slot name and the resource bound to it.
    pub slots: Vec<(String, ResourceId)>,
    /// Some access named a resource that is unknown or failed to parse (reported already),
    /// so `accesses` is not all the pass declared: checks that count them would only repeat
    /// that error.
    pub incomplete: bool,
}

#[derive(Clone, Copy, Debug)]
pub struct PassAccess {
    pub resource: ResourceId,
    pub access: Access,
    pub optional: bool,
    /// The resource name in the pass entry.
    pub name_span: Span,
    /// The access itself (`Color(Clear(...))`).
    pub span: Span,
}

impl<'d> ResolvedGraph<'d> {
    pub fn resource_name(&self, r: ResourceId) -> &'d str {
        &self.desc.resources[r.index()].name.value
    }

    /// The resource's name, shared with the plan.
    pub fn name_of(&self, r: ResourceId) -> crate::plan::Name {
        self.desc.resources[r.index()].name.value.clone()
    }

    pub fn pass_name(&self, p: PassIndex) -> &'d str {
        &self.desc.passes[p.index()].name.value
    }

    pub fn pass_count(&self) -> usize {
        self.passes.len()
    }

    pub fn resource_count(&self) -> usize {
        self.desc.resources.len()
    }

    pub fn is_texture(&self, r: ResourceId) -> bool {
        matches!(
            self.desc.resources[r.index()].kind,
            ResourceKind::Texture(_)
        )
    }
}

// A stage: out of line, so that a profile (callgrind) gives its cost apart.
#[inline(never)]
pub fn resolve<'d>(desc: &'d GraphDesc, diags: &mut Diagnostics) -> ResolvedGraph<'d> {
    let mut resource_ids: FxHashMap<&str, ResourceId> = FxHashMap::default();
    resource_ids.reserve(desc.resources.len());
    for (i, r) in desc.resources.iter().enumerate() {
        if let Some(first) = resource_ids.get(r.name.value.as_ref()) {
            diags.push(
                Diagnostic::error(
                    "duplicate",
                    r.name.span,
                    format!("resource `{}` is declared twice", r.name.value),
                )
                .with_label(
                    desc.resources[first.index()].name.span,
                    "first declared here",
                ),
            );
            continue;
        }
        resource_ids.insert(&r.name.value, ResourceId(i as u32));
    }
    let mut pass_ids: FxHashMap<&str, PassIndex> = FxHashMap::default();
    pass_ids.reserve(desc.passes.len());
    for (i, p) in desc.passes.iter().enumerate() {
        if let Some(first) = pass_ids.get(p.name.value.as_ref()) {
            diags.push(
                Diagnostic::error(
                    "duplicate",
                    p.name.span,
                    format!("pass `{}` is declared twice", p.name.value),
                )
                .with_label(desc.passes[first.index()].name.span, "first declared here"),
            );
            continue;
        }
        pass_ids.insert(&p.name.value, PassIndex(i as u32));
    }
    let names = Names {
        desc,
        resource_ids: &resource_ids,
        pass_ids: &pass_ids,
    };
    let output = resource_ids.get(desc.output.value.as_str()).copied();
    if output.is_none() && !desc.broken.contains(&desc.output.value) {
        diags.push(names.unknown_resource(&desc.output.value, desc.output.span));
    }
    let mut origins: Vec<Origin> = desc.resources.iter().map(|r| r.origin.value).collect();
    if let Some(out) = output {
        let r = &desc.resources[out.index()];
        match (&r.kind, r.origin.value) {
            (ResourceKind::Buffer(_), _) => diags.push(
                Diagnostic::error(
                    "output-kind",
                    desc.output.span,
                    format!("the output `{}` is a buffer", r.name.value),
                )
                .with_label(r.span, "declared here")
                .with_hint("the output is the texture the frame is presented in"),
            ),
            (_, Origin::History) => diags.push(
                Diagnostic::error(
                    "output-kind",
                    r.origin.span,
                    "the output cannot be a history resource",
                )
                .with_hint("write the frame to the output and keep a separate history texture"),
            ),
            _ => origins[out.index()] = Origin::Imported,
        }
    }

    // Each pass resolves on its own, so on large graphs the two halves of the list
    // resolve at once (`overlap.rs`); their diagnostics join in pass order.
    let half = desc.passes.len() / 2;
    let ((mut passes, first_diags), (second, second_diags)) = super::overlap::overlap(
        desc.passes.len(),
        || names.resolve_passes(0..half),
        || names.resolve_passes(half..desc.passes.len()),
    );
    passes.extend(second);
    diags.extend(first_diags);
    diags.extend(second_diags);
    // A resource declared in this file that no pass touches is likely a typo or leftover.
    // Resources a variant inherits from its base and leaves unused are expected.
    let mut used = vec![false; desc.resources.len()];
    for a in passes.iter().flat_map(|p| &p.accesses) {
        used[a.resource.index()] = true;
    }
    if let Some(out) = output {
        used[out.index()] = true;
    }
    for (i, r) in desc.resources.iter().enumerate() {
        if !used[i] && r.name.span.file == desc.file {
            diags.push(
                Diagnostic::warning(
                    "unused-resource",
                    r.name.span,
                    format!(
                        "resource `{}` is declared but no pass uses it",
                        r.name.value
                    ),
                )
                .with_hint("remove it, or add it to a pass's `reads` or `writes`"),
            );
        }
    }
    ResolvedGraph {
        desc,
        output,
        passes,
        origins,
        resource_ids,
    }
}

/// What resolving a pass needs: the name tables, built once for every pass.
struct Names<'a, 'd> {
    desc: &'d GraphDesc,
    resource_ids: &'a FxHashMap<&'d str, ResourceId>,
    pass_ids: &'a FxHashMap<&'d str, PassIndex>,
}

impl Names<'_, '_> {
    fn unknown_resource(&self, name: &str, span: Span) -> Diagnostic {
        let d = Diagnostic::error(
            "unknown-resource",
            span,
            format!("unknown resource `{name}`"),
        );
        match did_you_mean(
            name,
            self.desc.resources.iter().map(|r| r.name.value.as_ref()),
        ) {
            Some(h) => d.with_hint(h),
            None => d.with_hint("declare it under `resources`"),
        }
    }

    /// The passes in `range`, with what was wrong in them.
    fn resolve_passes(&self, range: std::ops::Range<usize>) -> (Vec<ResolvedPass>, Diagnostics) {
        let (desc, resource_ids, pass_ids) = (self.desc, self.resource_ids, self.pass_ids);
        let broken = &desc.broken;
        let pass_names = || desc.passes.iter().map(|p| p.name.value.as_ref());
        let mut diags = Diagnostics::default();
        let mut passes = Vec::with_capacity(range.len());
        // Which pass last accessed each resource, and where: finds a resource listed twice
        // in one pass without a table per pass.
        let mut seen_by: Vec<(u32, Span)> =
            vec![(u32::MAX, desc.output.span); desc.resources.len()];
        for pi in range {
            let p = &desc.passes[pi];
            let kind = kinds::kind(&p.kind.value);
            if kind.is_none() {
                let d = Diagnostic::error(
                    "unknown-kind",
                    p.kind.span,
                    format!("unknown pass kind `{}`", p.kind.value),
                );
                let known = kinds::kind_names().collect::<Vec<_>>().join(", ");
                diags.push(match did_you_mean(&p.kind.value, kinds::kind_names()) {
                    Some(h) => d.with_hint(format!("{h} (known kinds: {known})")),
                    None => d.with_hint(format!("known kinds: {known}")),
                });
            }
            let mut accesses = Vec::with_capacity(p.reads.len() + p.writes.len());
            let mut incomplete = false;
            for a in p.reads.iter().chain(&p.writes) {
                let Some(&id) = resource_ids.get(a.resource.value.as_str()) else {
                    incomplete = true;
                    if !broken.contains(&a.resource.value) {
                        diags.push(self.unknown_resource(&a.resource.value, a.resource.span));
                    }
                    continue;
                };
                if seen_by[id.index()].0 == pi as u32 {
                    let first = &seen_by[id.index()].1;
                    diags.push(
                        Diagnostic::error(
                            "read-write-conflict",
                            a.resource.span,
                            format!("pass `{}` both reads and writes `{}`", p.name.value, a.resource.value),
                        )
                        .with_label(*first, "also accessed here")
                        .with_hint("use `StorageReadWrite` or `Color(Load)` to update in place, or write a new resource"),
                    );
                    continue;
                }
                seen_by[id.index()] = (pi as u32, a.resource.span);
                let is_texture =
                    matches!(desc.resources[id.index()].kind, ResourceKind::Texture(_));
                if let Some(texture_only) = a.access.value.texture_only()
                    && texture_only != is_texture
                {
                    let (what, other) = if is_texture {
                        ("texture", "buffer")
                    } else {
                        ("buffer", "texture")
                    };
                    diags.push(
                        Diagnostic::error(
                            "access-kind",
                            a.access.span,
                            format!(
                                "`{}` is a {what}, but `{}` is a {other} access",
                                a.resource.value,
                                a.access.value.name()
                            ),
                        )
                        .with_label(desc.resources[id.index()].span, "declared here"),
                    );
                    continue;
                }
                accesses.push(PassAccess {
                    resource: id,
                    access: a.access.value,
                    optional: a.optional,
                    name_span: a.resource.span,
                    span: a.access.span,
                });
            }
            let mut after = Vec::new();
            for a in &p.after {
                match pass_ids.get(a.value.as_str()) {
                    Some(&id) if id.index() == pi => diags.push(
                        Diagnostic::warning(
                            "after-self",
                            a.span,
                            format!("pass `{}` is `after` itself, which orders nothing", a.value),
                        )
                        .with_hint("remove it, or name the pass this one must follow"),
                    ),
                    Some(&id) => after.push(id),
                    None if broken.contains(&a.value) => {}
                    None => {
                        let d = Diagnostic::error(
                            "unknown-pass",
                            a.span,
                            format!("unknown pass `{}`", a.value),
                        );
                        diags.push(match did_you_mean(&a.value, pass_names()) {
                            Some(h) => d.with_hint(h),
                            None => d,
                        });
                    }
                }
            }
            let mut slots = Vec::new();
            for (slot, res) in &p.slots {
                match resource_ids.get(res.value.as_str()) {
                    Some(&id) => slots.push((slot.value.clone(), id)),
                    None if broken.contains(&res.value) => {}
                    None => diags.push(self.unknown_resource(&res.value, res.span)),
                }
            }
            passes.push(ResolvedPass {
                kind,
                accesses,
                after,
                slots,
                incomplete,
            });
        }
        (passes, diags)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::fixture;

    #[test]
    fn names_become_ids_and_the_output_is_imported() {
        let d = fixture::chain(&[("a", &[], &["x"]), ("b", &["x"], &["out"])]);
        let mut diags = Diagnostics::default();
        let g = resolve(&d, &mut diags);
        assert!(diags.items.is_empty());
        assert_eq!(g.passes[1].accesses[0].resource, ResourceId(0));
        assert_eq!(g.resource_name(g.output.unwrap()), "out");
        assert_eq!(g.origins[g.output.unwrap().index()], Origin::Imported);
    }

    #[test]
    fn duplicate_and_unknown_names_are_errors() {
        let d = fixture::desc(
            r#"Graph(name: "t", output: "out", resources: {"out": Texture(format: Rgba8Unorm)}, passes: [
                Pass(name: "a", kind: "compute", shader: "c.wgsl", after: ["b"], writes: {"out": StorageWrite}),
                Pass(name: "a", kind: "computer", shader: "c.wgsl", writes: {"outt": StorageWrite}),
            ])"#,
        );
        let mut diags = Diagnostics::default();
        resolve(&d, &mut diags);
        let mut codes: Vec<&str> = diags.items.iter().map(|d| d.code).collect();
        codes.sort();
        assert_eq!(
            codes,
            [
                "duplicate",
                "unknown-kind",
                "unknown-pass",
                "unknown-resource"
            ]
        );
    }
}
