//! Stage 8a, physical reuse: transient textures with identical descriptors and disjoint
//! lifetimes share one wgpu texture. Transient buffers share one arena, placed like the heap.

use super::extent::TextureExtent;
use super::lifetimes::Lifetime;
use serde::Serialize;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, HashMap};

#[derive(Clone, Copy, Debug)]
pub struct ReuseCandidate {
    pub extent: TextureExtent,
    pub life: Lifetime,
    /// Transient attachments are created with their own usage and never share with others.
    pub transient_attachment: bool,
    pub usages: u32,
}

#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PhysicalTexture {
    pub slot: u32,
    pub format: String,
    pub width: u32,
    pub height: u32,
    pub depth_or_layers: u32,
    pub mips: u32,
    pub samples: u32,
    pub usages: Vec<&'static str>,
    #[serde(skip)]
    pub usage_bits: u32,
    pub transient_attachment: bool,
    pub bytes: u64,
    pub resources: Vec<String>,
}

/// A slot per candidate (in input order) and the physical textures. Within a descriptor
/// class, taking candidates by first use and reusing any slot already free is optimal: it
/// needs exactly as many slots as the most candidates alive at once.
pub fn assign(candidates: &[ReuseCandidate]) -> (Vec<u32>, Vec<(TextureExtent, bool, u32)>) {
    let mut order: Vec<usize> = (0..candidates.len()).collect();
    order.sort_by_key(|&i| (candidates[i].life.first, i));
    let mut free_by_class: HashMap<(TextureExtent, bool), BinaryHeap<Reverse<(u32, u32)>>> = HashMap::new();
    let mut slots: Vec<(TextureExtent, bool, u32)> = Vec::new();
    let mut slot_of = vec![0u32; candidates.len()];
    for i in order {
        let c = candidates[i];
        let class = free_by_class.entry((c.extent, c.transient_attachment)).or_default();
        let slot = match class.peek() {
            Some(Reverse((last, slot))) if *last < c.life.first => {
                let slot = *slot;
                class.pop();
                slot
            }
            _ => {
                slots.push((c.extent, c.transient_attachment, 0));
                (slots.len() - 1) as u32
            }
        };
        slots[slot as usize].2 |= c.usages;
        class.push(Reverse((c.life.last, slot)));
        slot_of[i] = slot;
    }
    (slot_of, slots)
}
