//! Stage 8a, physical reuse: transient textures with identical descriptors and disjoint
//! lifetimes share one wgpu texture. Transient buffers share one arena, placed like the heap.

use super::extent::TextureExtent;
use super::lifetimes::Lifetime;
use crate::hash::FxHashMap;
pub use crate::plan::outcome::PhysicalTexture;
use std::cmp::Reverse;
use std::collections::BinaryHeap;

#[derive(Clone, Copy, Debug)]
pub struct ReuseCandidate {
    pub extent: TextureExtent,
    pub life: Lifetime,
    /// Transient attachments are created with their own usage and never share with others.
    pub transient_attachment: bool,
    pub usages: u32,
}

/// Free slots of one descriptor class, soonest-free first: (last use, slot).
type FreeSlots = BinaryHeap<Reverse<(u32, u32)>>;

/// A slot per candidate (in input order) and the physical textures. Within a descriptor
/// class, taking candidates by first use and reusing any slot already free is optimal: it
/// needs exactly as many slots as the most candidates alive at once.
pub fn assign(candidates: &[ReuseCandidate]) -> (Vec<u32>, Vec<(TextureExtent, bool, u32)>) {
    let mut order: Vec<usize> = (0..candidates.len()).collect();
    order.sort_by_key(|&i| (candidates[i].life.first, i));
    let mut free_by_class: FxHashMap<(TextureExtent, bool), FreeSlots> = FxHashMap::default();
    let mut slots: Vec<(TextureExtent, bool, u32)> = Vec::new();
    let mut slot_of = vec![0u32; candidates.len()];
    for i in order {
        let c = candidates[i];
        let class = free_by_class
            .entry((c.extent, c.transient_attachment))
            .or_default();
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

#[cfg(test)]
mod tests {
    use super::*;
    use wgpu_types::TextureFormat;

    fn cand(format: TextureFormat, first: u32, last: u32) -> ReuseCandidate {
        let extent = TextureExtent {
            format,
            width: 64,
            height: 64,
            depth_or_layers: 1,
            is_3d: false,
            mips: 1,
            samples: 1,
        };
        ReuseCandidate {
            extent,
            life: Lifetime { first, last },
            transient_attachment: false,
            usages: 1,
        }
    }

    #[test]
    fn disjoint_same_descriptor_textures_share_a_slot() {
        let c = [
            cand(TextureFormat::R32Float, 0, 1),
            cand(TextureFormat::R32Float, 2, 3),
            cand(TextureFormat::R32Float, 1, 2),
        ];
        let (slot_of, slots) = assign(&c);
        assert_eq!(slots.len(), 2);
        assert_eq!(slot_of[0], slot_of[1]);
        assert_ne!(slot_of[0], slot_of[2]);
    }

    #[test]
    fn different_descriptors_never_share() {
        let c = [
            cand(TextureFormat::R32Float, 0, 0),
            cand(TextureFormat::Rgba8Unorm, 1, 1),
        ];
        let (_, slots) = assign(&c);
        assert_eq!(slots.len(), 2);
    }
}
