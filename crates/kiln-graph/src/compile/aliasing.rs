//! Aliasing: where each transient lives. Heap placement puts every transient at an
//! offset in one heap whose size the lifetimes allow (with its lower bound and the naive
//! sum, for the memory figures); physical reuse gives textures of one descriptor one
//! texture and transient buffers one arena. A stage of its own between lifetimes and
//! the plan.

use super::ARENA_ALIGNMENT;
use super::extent::ResourceSize;
use super::heap::{self, HEAP_ALIGNMENT, HeapItem, align_up};
use super::lifetimes::Lifetime;
use super::physical::{self, PhysicalTexture, ReuseCandidate};
use super::resolve::{ResolvedGraph, ResourceId};
use super::usage::{self, UsageResult};
use crate::desc::Origin;

/// Where the transients live, and the memory figures.
pub struct Aliasing {
    /// The used transients, textures and buffers, in resource order.
    pub transients: Vec<ResourceId>,
    pub textures: Vec<ResourceId>,
    pub buffers: Vec<ResourceId>,
    /// Per transient texture: its physical texture.
    pub slot_of: Vec<u32>,
    pub physical_textures: Vec<PhysicalTexture>,
    /// Per transient buffer: its arena offset.
    pub arena_offsets: Vec<u64>,
    pub buffer_arena_bytes: u64,
    pub physical_bytes: u64,
}

/// Heap placement of every used transient, with the memory figures beside it. It needs
/// the lifetimes alone, so on large graphs it runs beside the usages (`overlap.rs`).
pub struct HeapPlacement {
    /// Per transient, in resource order: its heap offset.
    pub offsets: Vec<u64>,
    pub heap_bytes: u64,
    pub lower_bound_bytes: u64,
    pub naive_bytes: u64,
}

// Out of line, so that a profile (callgrind) gives its cost apart.
#[inline(never)]
pub fn place_in_heap(
    g: &ResolvedGraph,
    aligned: &[u64],
    lifetimes: &[Option<Lifetime>],
) -> HeapPlacement {
    let items = transient_items(g, aligned, lifetimes);
    let (offsets, heap_bytes) = heap::place(&items);
    HeapPlacement {
        offsets,
        heap_bytes,
        lower_bound_bytes: heap::lower_bound(&items),
        naive_bytes: items.iter().map(|i| i.bytes).sum(),
    }
}

// A stage: out of line, so that a profile (callgrind) gives its cost apart.
#[inline(never)]
pub fn alias(
    g: &ResolvedGraph,
    sizes: &[ResourceSize],
    lifetimes: &[Option<Lifetime>],
    usage: &UsageResult,
    used: &[ResourceId],
) -> Aliasing {
    let transients: Vec<ResourceId> = used
        .iter()
        .copied()
        .filter(|r| g.origins[r.index()] == Origin::Transient)
        .collect();
    // Physical reuse: textures by descriptor, buffers in one arena.
    let tex: Vec<ResourceId> = transients
        .iter()
        .copied()
        .filter(|r| g.is_texture(*r))
        .collect();
    let candidates: Vec<ReuseCandidate> = tex
        .iter()
        .map(|r| {
            let ResourceSize::Texture(extent) = sizes[r.index()] else {
                unreachable!("filtered to textures")
            };
            ReuseCandidate {
                extent,
                life: lifetimes[r.index()].expect("used"),
                transient_attachment: usage.transient_attachment[r.index()],
                usages: usage.usages[r.index()],
            }
        })
        .collect();
    let (slot_of, slots) = physical::assign(&candidates);
    let mut physical_textures: Vec<PhysicalTexture> = slots
        .iter()
        .enumerate()
        .map(|(i, (e, transient, bits))| PhysicalTexture {
            slot: i as u32,
            format: e.format,
            width: e.width,
            height: e.height,
            depth_or_layers: e.depth_or_layers,
            dimension: if e.is_3d {
                wgpu_types::TextureDimension::D3
            } else {
                wgpu_types::TextureDimension::D2
            },
            mips: e.mips,
            samples: e.samples,
            usages: usage::Usages(*bits),
            transient_attachment: *transient,
            bytes: align_up(e.bytes(), HEAP_ALIGNMENT),
            resources: Vec::new(),
        })
        .collect();
    for (k, r) in tex.iter().enumerate() {
        physical_textures[slot_of[k] as usize]
            .resources
            .push(g.name_of(*r));
    }
    let bufs: Vec<ResourceId> = transients
        .iter()
        .copied()
        .filter(|r| !g.is_texture(*r))
        .collect();
    let buf_items: Vec<HeapItem> = bufs
        .iter()
        .map(|r| HeapItem {
            bytes: align_up(sizes[r.index()].bytes(), ARENA_ALIGNMENT),
            life: lifetimes[r.index()].expect("used"),
        })
        .collect();
    let (arena_offsets, arena_bytes) = heap::place(&buf_items);
    let buffer_arena_bytes = align_up(arena_bytes, HEAP_ALIGNMENT);
    let physical_bytes =
        physical_textures.iter().map(|p| p.bytes).sum::<u64>() + buffer_arena_bytes;

    Aliasing {
        transients,
        textures: tex,
        buffers: bufs,
        slot_of,
        physical_textures,
        arena_offsets,
        buffer_arena_bytes,
        physical_bytes,
    }
}

/// Every used transient with its aligned size and lifetime, in resource order: what heap
/// placement and its lower bound work on.
pub fn transient_items(
    g: &ResolvedGraph,
    aligned: &[u64],
    lifetimes: &[Option<Lifetime>],
) -> Vec<HeapItem> {
    (0..g.resource_count())
        .filter(|&r| g.origins[r] == Origin::Transient)
        .filter_map(|r| {
            lifetimes[r].map(|life| HeapItem {
                bytes: aligned[r],
                life,
            })
        })
        .collect()
}
