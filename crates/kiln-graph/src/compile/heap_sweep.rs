//! Heap placement in O(n log n), for inputs where many resources are alive at once and
//! best fit (`heap.rs`), which looks at every placed resource alive with each new one,
//! would be quadratic: 20,000 buffers alive together.
//!
//! A sweep over time: resources are placed in order of their first step (larger first
//! within a step); those whose last step has passed return their bytes to a free list,
//! merged with free neighbours; each new resource takes the smallest free block that
//! holds it, or the top of the heap. Resources alive at the same step are never freed
//! before one another is placed, so they never share bytes. When everything is alive at
//! once the result is a plain stack, which is optimal.

use super::heap::HeapItem;
use std::cmp::Reverse;
use std::collections::{BTreeMap, BTreeSet, BinaryHeap};

/// Offsets for each item (in input order) and the heap size they reach.
pub fn place(items: &[HeapItem]) -> (Vec<u64>, u64) {
    let mut order: Vec<usize> = (0..items.len()).collect();
    order.sort_by_key(|&i| (items[i].life.first, Reverse(items[i].bytes), i));
    let mut offsets = vec![0u64; items.len()];
    let mut free = FreeList::default();
    // Placed items by their last step, to free them once the sweep passes it.
    let mut active: BinaryHeap<Reverse<(u32, usize)>> = BinaryHeap::new();
    let mut heap = 0u64;
    for i in order {
        let item = items[i];
        while let Some(&Reverse((last, j))) = active.peek() {
            if last >= item.life.first {
                break;
            }
            active.pop();
            free.release(offsets[j], items[j].bytes);
        }
        offsets[i] = free.take(item.bytes);
        heap = heap.max(free.top);
        active.push(Reverse((item.life.last, i)));
    }
    (offsets, heap)
}

/// Free byte ranges below `top`, the end of the highest range in use.
#[derive(Default)]
struct FreeList {
    /// Free ranges by offset, to merge neighbours.
    by_offset: BTreeMap<u64, u64>,
    /// The same ranges by (size, offset), for best fit.
    by_size: BTreeSet<(u64, u64)>,
    top: u64,
}

impl FreeList {
    /// The offset of `bytes` bytes: the smallest free range that holds them, else the top.
    fn take(&mut self, bytes: u64) -> u64 {
        if let Some(&(size, offset)) = self.by_size.range((bytes, 0)..).next() {
            self.remove(offset, size);
            if size > bytes {
                self.insert(offset + bytes, size - bytes);
            }
            return offset;
        }
        // No free range ends at the top (`release` lowers the top instead), so the new
        // range starts there.
        let offset = self.top;
        self.top += bytes;
        offset
    }

    fn release(&mut self, mut offset: u64, mut bytes: u64) {
        if let Some((&before, &size)) = self.by_offset.range(..offset).next_back()
            && before + size == offset
        {
            self.remove(before, size);
            offset = before;
            bytes += size;
        }
        if let Some(&size) = self.by_offset.get(&(offset + bytes)) {
            self.remove(offset + bytes, size);
            bytes += size;
        }
        if offset + bytes == self.top {
            self.top = offset;
        } else {
            self.insert(offset, bytes);
        }
    }

    fn insert(&mut self, offset: u64, bytes: u64) {
        self.by_offset.insert(offset, bytes);
        self.by_size.insert((bytes, offset));
    }

    fn remove(&mut self, offset: u64, bytes: u64) {
        self.by_offset.remove(&offset);
        self.by_size.remove(&(bytes, offset));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compile::heap::lower_bound;
    use crate::compile::lifetimes::Lifetime;

    fn item(bytes: u64, first: u32, last: u32) -> HeapItem {
        HeapItem {
            bytes,
            life: Lifetime { first, last },
        }
    }

    fn assert_disjoint(items: &[HeapItem], offsets: &[u64]) {
        for a in 0..items.len() {
            for b in a + 1..items.len() {
                if items[a].life.overlaps(items[b].life) {
                    let (a0, a1) = (offsets[a], offsets[a] + items[a].bytes);
                    let (b0, b1) = (offsets[b], offsets[b] + items[b].bytes);
                    assert!(a1 <= b0 || b1 <= a0, "{a} and {b} overlap");
                }
            }
        }
    }

    #[test]
    fn everything_alive_at_once_is_a_stack_at_the_lower_bound() {
        let items: Vec<HeapItem> = (0..100).map(|i| item(64 * (1 + i % 5), 0, 10)).collect();
        let (offsets, heap) = place(&items);
        assert_disjoint(&items, &offsets);
        assert_eq!(heap, lower_bound(&items));
    }

    #[test]
    fn freed_bytes_are_reused_and_merged() {
        // Two 4s die at step 1; the 8 born at step 2 fits in their merged range.
        let items = [item(4, 0, 1), item(4, 0, 1), item(2, 0, 3), item(8, 2, 3)];
        let (offsets, heap) = place(&items);
        assert_disjoint(&items, &offsets);
        assert_eq!(heap, 10);
        assert_eq!(heap, lower_bound(&items));
    }

    #[test]
    fn random_lifetimes_never_overlap_in_bytes() {
        let mut rng = crate::synthetic::Rng::new(7);
        for _ in 0..50 {
            let items: Vec<HeapItem> = (0..60)
                .map(|_| {
                    let first = rng.below(40) as u32;
                    let last = first + rng.below(10) as u32;
                    item(1 + rng.below(100) as u64, first, last)
                })
                .collect();
            let (offsets, heap) = place(&items);
            assert_disjoint(&items, &offsets);
            let top = (0..items.len()).map(|i| offsets[i] + items[i].bytes).max();
            assert_eq!(Some(heap), top);
            assert!(heap >= lower_bound(&items));
        }
    }
}
