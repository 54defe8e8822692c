//! Stage 7, usages and transitions: the exact usage flags each resource needs, the state
//! changes before each pass with their hazards, the attachments' load and store operations,
//! and which textures can be transient attachments (never leaving tile memory).

use super::lifetimes::Lifetime;
use super::resolve::{PassIndex, ResolvedGraph, ResourceId};
use crate::desc::{Access, LoadOp, Origin};
pub use crate::plan::access::*;

pub fn usage_of(access: Access, is_texture: bool) -> u32 {
    match access {
        Access::Sampled(_) => TEXTURE_BINDING,
        Access::StorageRead | Access::StorageWrite | Access::StorageReadWrite => {
            if is_texture {
                STORAGE_BINDING
            } else {
                STORAGE
            }
        }
        Access::Color(_) | Access::Depth(_) | Access::DepthReadOnly | Access::Resolve => {
            RENDER_ATTACHMENT
        }
        Access::CopySrc => COPY_SRC,
        Access::CopyDst => COPY_DST,
        Access::Uniform => UNIFORM,
        Access::Vertex => VERTEX,
        Access::Index => INDEX,
        Access::Indirect => INDIRECT,
    }
}

pub fn state_of(access: Access) -> State {
    match access {
        Access::Sampled(_) => State::Sampled,
        Access::StorageRead => State::StorageRead,
        Access::StorageWrite => State::StorageWrite,
        Access::StorageReadWrite => State::StorageReadWrite,
        Access::Color(_) => State::ColorAttachment,
        Access::Depth(_) => State::DepthWrite,
        Access::DepthReadOnly => State::DepthRead,
        Access::Resolve => State::ResolveDst,
        Access::CopySrc => State::CopySrc,
        Access::CopyDst => State::CopyDst,
        Access::Uniform => State::Uniform,
        Access::Vertex => State::Vertex,
        Access::Index => State::Index,
        Access::Indirect => State::Indirect,
    }
}

pub struct UsageResult {
    /// Per resource: usage bits over all kept accesses.
    pub usages: Vec<u32>,
    /// Per schedule step.
    pub transitions: Vec<Vec<Transition>>,
    pub accesses: Vec<Vec<PlannedAccess>>,
    pub transient_attachment: Vec<bool>,
}

// A stage: out of line, so that a profile (callgrind) gives its cost apart.
#[inline(never)]
pub fn derive(
    g: &ResolvedGraph,
    order: &[PassIndex],
    dropped: &[(PassIndex, ResourceId)],
    lifetimes: &[Option<Lifetime>],
) -> UsageResult {
    let nr = g.resource_count();
    let mut usages = vec![0u32; nr];
    let mut last: Vec<(State, bool)> = (0..nr)
        .map(|r| {
            (
                if g.origins[r] == Origin::Transient {
                    State::Undefined
                } else {
                    State::External
                },
                false,
            )
        })
        .collect();
    let mut transitions = Vec::with_capacity(order.len());
    // The accesses each step keeps, sorted by resource, in one flat list.
    let mut kept: Vec<crate::compile::resolve::PassAccess> = Vec::new();
    let mut kept_start: Vec<usize> = Vec::with_capacity(order.len() + 1);
    for &p in order {
        let begin = kept.len();
        kept_start.push(begin);
        kept.extend(
            g.passes[p.index()]
                .accesses
                .iter()
                .filter(|a| !super::cull::is_dropped(dropped, p, a.resource))
                .copied(),
        );
        kept[begin..].sort_by_key(|a| a.resource);
        let mut list = Vec::new();
        for a in &kept[begin..] {
            let r = a.resource.index();
            usages[r] |= usage_of(a.access, g.is_texture(a.resource));
            let (before, before_writes) = last[r];
            let after = state_of(a.access);
            let writes = a.access.writes();
            let hazard = match (before, before_writes, writes) {
                (State::Undefined | State::External, _, _) => None,
                (_, true, true) if a.access.reads_contents() => Some(Hazard::Raw),
                (_, true, true) => Some(Hazard::Waw),
                (_, true, false) => Some(Hazard::Raw),
                (_, false, true) => Some(Hazard::War),
                (_, false, false) => None,
            };
            let needed = hazard.is_some() || before != after;
            if needed {
                list.push(Transition {
                    resource: g.name_of(a.resource),
                    access: a.access,
                    before,
                    after,
                    hazard,
                });
            }
            last[r] = (after, writes);
        }
        transitions.push(list);
    }
    kept_start.push(kept.len());
    let step_accesses = |step: usize| &kept[kept_start[step]..kept_start[step + 1]];
    // Backwards: does anything after this step read what this step leaves in the resource?
    let mut read_later: Vec<bool> = (0..nr).map(|r| g.origins[r] != Origin::Transient).collect();
    let mut planned: Vec<Vec<PlannedAccess>> = vec![Vec::new(); order.len()];
    let mut transient_attachment: Vec<bool> = (0..nr)
        .map(|r| g.origins[r] == Origin::Transient && lifetimes[r].is_some())
        .collect();
    for step in (0..order.len()).rev() {
        let mut list = Vec::new();
        for a in step_accesses(step) {
            let r = a.resource.index();
            let (load, store) = match a.access {
                Access::Color(op) | Access::Depth(op) => {
                    let load = match op {
                        LoadOp::Clear(_) => Load::Clear,
                        LoadOp::Load => Load::Load,
                        LoadOp::DontCare => Load::DontCare,
                    };
                    (
                        Some(load),
                        Some(if read_later[r] {
                            Store::Store
                        } else {
                            Store::Discard
                        }),
                    )
                }
                Access::DepthReadOnly => (Some(Load::Load), Some(Store::ReadOnly)),
                Access::Resolve => (
                    None,
                    Some(if read_later[r] {
                        Store::Store
                    } else {
                        Store::Discard
                    }),
                ),
                _ => (None, None),
            };
            if load == Some(Load::Load) || store == Some(Store::Store) {
                transient_attachment[r] = false;
            }
            list.push(PlannedAccess {
                resource: g.name_of(a.resource),
                access: a.access,
                optional: a.optional,
                load,
                store,
            });
        }
        for a in step_accesses(step) {
            let r = a.resource.index();
            if a.access.writes() && !a.access.reads_contents() {
                read_later[r] = false;
            }
        }
        for a in step_accesses(step) {
            if a.access.reads_contents() {
                read_later[a.resource.index()] = true;
            }
        }
        planned[step] = list;
    }
    for (r, t) in transient_attachment.iter_mut().enumerate() {
        *t = *t && usages[r] == RENDER_ATTACHMENT;
    }
    UsageResult {
        usages,
        transitions,
        accesses: planned,
        transient_attachment,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::{fixture, resolve::resolve};
    use crate::diagnostic::Diagnostics;

    #[test]
    fn transitions_hazards_and_store_ops() {
        let d = fixture::desc(
            r#"Graph(name: "t", output: "out", resources: {
                "depth": Texture(format: Depth32Float), "hdr": Texture(format: Rgba16Float), "out": Texture(format: Rgba8Unorm)}, passes: [
                Pass(name: "pre", kind: "depth_prepass", writes: {"depth": Depth(Clear(0.0))}),
                Pass(name: "fwd", kind: "forward_pbr", reads: {"depth": DepthReadOnly}, writes: {"hdr": Color(Clear((0.0, 0.0, 0.0, 1.0)))}),
                Pass(name: "sky", kind: "sky", reads: {"depth": DepthReadOnly}, writes: {"hdr": Color(Load)}),
                Pass(name: "tm", kind: "fullscreen", shader: "t.wgsl", reads: {"hdr": Sampled}, writes: {"out": Color(DontCare)}),
            ])"#,
        );
        let mut diags = Diagnostics::default();
        let g = resolve(&d, &mut diags);
        let order: Vec<PassIndex> = (0..4).map(PassIndex).collect();
        let l = crate::compile::lifetimes::lifetimes(&g, &order, &[]);
        let u = derive(&g, &order, &[], &l);
        // Depth: written, then read-only twice: one RAW transition, none for the second read.
        assert_eq!(
            u.transitions[1]
                .iter()
                .find(|t| &*t.resource == "depth")
                .unwrap()
                .hazard,
            Some(Hazard::Raw)
        );
        assert!(u.transitions[2].iter().all(|t| &*t.resource != "depth"));
        // HDR: cleared, then loaded (RAW on the attachment), then sampled.
        assert_eq!(
            u.transitions[2]
                .iter()
                .find(|t| &*t.resource == "hdr")
                .unwrap()
                .hazard,
            Some(Hazard::Raw)
        );
        assert_eq!(
            u.accesses[1]
                .iter()
                .find(|a| &*a.resource == "hdr")
                .unwrap()
                .store,
            Some(Store::Store)
        );
        assert_eq!(u.usages[0], RENDER_ATTACHMENT);
        assert_eq!(u.usages[1], RENDER_ATTACHMENT | TEXTURE_BINDING);
        // Depth is only ever an attachment and never stored past the last reader.
        assert!(
            !u.transient_attachment[0],
            "depth is loaded by later passes, so it is stored"
        );
    }

    #[test]
    fn unread_attachments_are_discarded_and_transient() {
        let d = fixture::desc(
            r#"Graph(name: "t", output: "out", resources: {
                "depth": Texture(format: Depth32Float), "out": Texture(format: Rgba8Unorm)}, passes: [
                Pass(name: "draw", kind: "forward_pbr", writes: {"depth": Depth(Clear(0.0)), "out": Color(DontCare)}),
            ])"#,
        );
        let mut diags = Diagnostics::default();
        let g = resolve(&d, &mut diags);
        let order = [PassIndex(0)];
        let l = crate::compile::lifetimes::lifetimes(&g, &order, &[]);
        let u = derive(&g, &order, &[], &l);
        let depth = u.accesses[0]
            .iter()
            .find(|a| &*a.resource == "depth")
            .unwrap();
        assert_eq!(
            (depth.load, depth.store),
            (Some(Load::Clear), Some(Store::Discard))
        );
        assert!(u.transient_attachment[0]);
        let out = u.accesses[0]
            .iter()
            .find(|a| &*a.resource == "out")
            .unwrap();
        assert_eq!(out.store, Some(Store::Store), "the output is always stored");
    }
}
