//! Stage 8b, heap placement: every transient gets a byte offset in one heap, so that two
//! resources whose lifetimes overlap never overlap in bytes.
//!
//! Finding the smallest heap is dynamic storage allocation, which is NP-hard. Placing the
//! largest resources first, each into the tightest gap left between the resources it is
//! alive with, is the heuristic behind AMD RPS's and TFLite's planners; a few orderings are
//! tried and the smallest heap kept. That looks at every pair of resources alive together,
//! so where there are too many pairs (thousands of resources alive at once) the sweep of
//! `heap_sweep.rs` places them instead, in O(n log n).

use super::lifetimes::Lifetime;
use std::cmp::Reverse;

/// Heap offsets and sizes are multiples of this.
pub const HEAP_ALIGNMENT: u64 = 64 * 1024;

#[derive(Clone, Copy, Debug)]
pub struct HeapItem {
    pub bytes: u64,
    pub life: Lifetime,
}

pub fn align_up(bytes: u64, alignment: u64) -> u64 {
    bytes.div_ceil(alignment).saturating_mul(alignment)
}

/// The most bytes alive at any step: no placement can use less.
pub fn lower_bound(items: &[HeapItem]) -> u64 {
    let steps = items
        .iter()
        .map(|i| i.life.last as usize + 2)
        .max()
        .unwrap_or(0);
    let mut delta = vec![0i128; steps];
    for i in items {
        delta[i.life.first as usize] += i128::from(i.bytes);
        delta[i.life.last as usize + 1] -= i128::from(i.bytes);
    }
    let mut live = 0i128;
    let mut peak = 0i128;
    for d in delta {
        live += d;
        peak = peak.max(live);
    }
    peak as u64
}

/// An order to place items in: larger keys first.
type SortKey = fn(&HeapItem) -> (u64, u64);

/// Best fit visits, for each item, every item alive with it. It runs while those visits
/// number at most `BEST_FIT_PAIRS_PER_ITEM` per item on average, or `BEST_FIT_FLOOR` in
/// all (every graph of a few hundred passes); past that the sweep of `heap_sweep` places
/// the items in O(n log n) instead. A budget that grows with the items keeps placement
/// linear in them: a fixed one let best fit take 40 ms on a 10,000-pass frame with 400
/// resources alive with each.
const BEST_FIT_PAIRS_PER_ITEM: u64 = 64;
const BEST_FIT_FLOOR: u64 = 1 << 20;

/// Up to this many items, placement tries several orders and the sweep, and keeps the
/// smallest heap.
const FEW_ITEMS: usize = 4096;

fn best_fit_budget(items: usize) -> u64 {
    BEST_FIT_FLOOR.max(BEST_FIT_PAIRS_PER_ITEM * items as u64)
}

/// Offsets for each item (in input order) and the heap size they reach.
pub fn place(items: &[HeapItem]) -> (Vec<u64>, u64) {
    if best_fit_work(items) > best_fit_budget(items.len()) {
        return super::heap_sweep::place(items);
    }
    let (offsets, heap) = best_fit(items);
    // Where best fit misses the lower bound the sweep sometimes does better, on graphs of
    // a few hundred passes. Past `FEW_ITEMS` it is not tried: on the large graphs measured
    // it never won, and trying it made placement cost grow faster than the items (it
    // runs once best fit starts to miss the bound, which large graphs do more often).
    if items.len() <= FEW_ITEMS && heap > lower_bound(items) {
        let sweep = super::heap_sweep::place(items);
        if sweep.1 < heap {
            return sweep;
        }
    }
    (offsets, heap)
}

/// How many (item, item alive with it) pairs best fit visits in one order: for each item,
/// those alive at its first step and those starting later within its life. The same
/// count bounds the size of its time index.
fn best_fit_work(items: &[HeapItem]) -> u64 {
    let steps = items
        .iter()
        .map(|i| i.life.last as usize + 2)
        .max()
        .unwrap_or(0);
    // Alive at each step, and started up to each step, from prefix sums.
    let mut alive = vec![0i64; steps + 1];
    let mut started = vec![0u64; steps + 1];
    for i in items {
        alive[i.life.first as usize] += 1;
        alive[i.life.last as usize + 1] -= 1;
        started[i.life.first as usize + 1] += 1;
    }
    for t in 1..=steps {
        alive[t] += alive[t - 1];
        started[t] += started[t - 1];
    }
    items
        .iter()
        .map(|i| {
            let (f, l) = (i.life.first as usize, i.life.last as usize);
            alive[f] as u64
                + (started[l + 1] - started[f + 1])
                + u64::from(i.life.last - i.life.first)
        })
        .fold(0u64, u64::saturating_add)
}

/// Best fit in a few orders, the smallest heap kept.
fn best_fit(items: &[HeapItem]) -> (Vec<u64>, u64) {
    // Trying several orders costs a few passes over the items; past a few thousand items
    // one order is kept so compile time stays linear in practice.
    let orders: &[SortKey] = if items.len() <= FEW_ITEMS {
        &[
            |i| (i.bytes, u64::from(i.life.last - i.life.first)),
            |i| {
                (
                    i.bytes
                        .saturating_mul(u64::from(i.life.last - i.life.first) + 1),
                    i.bytes,
                )
            },
            |i| (u64::from(i.life.last - i.life.first), i.bytes),
        ]
    } else {
        &[|i| (i.bytes, u64::from(i.life.last - i.life.first))]
    };
    let index = TimeIndex::new(items);
    let bound = lower_bound(items);
    let mut best: Option<(Vec<u64>, u64)> = None;
    for key in orders {
        // A placement at the lower bound is optimal; no other order can beat it.
        if best.as_ref().is_some_and(|b| b.1 == bound) {
            break;
        }
        // Larger keys first, then earlier first steps, then input order: every key is
        // distinct, so an unstable sort gives the one order.
        let mut idx: Vec<usize> = (0..items.len()).collect();
        idx.sort_unstable_by_key(|&a| (Reverse(key(&items[a])), items[a].life.first, a));
        let placed = place_in_order(items, &idx, &index);
        if best.as_ref().is_none_or(|b| placed.1 < b.1) {
            best = Some(placed);
        }
    }
    best.unwrap_or_default()
}

/// Which items are alive at each step and which start there, as flat lists (one
/// allocation each, shared by every placement order).
struct TimeIndex {
    live_start: Vec<u32>,
    live: Vec<u32>,
    begin_start: Vec<u32>,
    begins: Vec<u32>,
}

impl TimeIndex {
    fn new(items: &[HeapItem]) -> Self {
        let steps = items
            .iter()
            .map(|i| i.life.last as usize + 1)
            .max()
            .unwrap_or(0);
        let mut live_count = vec![0u32; steps + 1];
        let mut begin_count = vec![0u32; steps + 1];
        for i in items {
            begin_count[i.life.first as usize + 1] += 1;
            for t in i.life.first..=i.life.last {
                live_count[t as usize + 1] += 1;
            }
        }
        for t in 0..steps {
            live_count[t + 1] += live_count[t];
            begin_count[t + 1] += begin_count[t];
        }
        let mut live = vec![0u32; live_count[steps] as usize];
        let mut begins = vec![0u32; begin_count[steps] as usize];
        let (mut live_fill, mut begin_fill) = (live_count.clone(), begin_count.clone());
        for (k, i) in items.iter().enumerate() {
            let f = i.life.first as usize;
            begins[begin_fill[f] as usize] = k as u32;
            begin_fill[f] += 1;
            for t in i.life.first..=i.life.last {
                live[live_fill[t as usize] as usize] = k as u32;
                live_fill[t as usize] += 1;
            }
        }
        TimeIndex {
            live_start: live_count,
            live,
            begin_start: begin_count,
            begins,
        }
    }

    fn live_at(&self, t: u32) -> &[u32] {
        &self.live[self.live_start[t as usize] as usize..self.live_start[t as usize + 1] as usize]
    }

    fn beginning_in(&self, from: u32, to: u32) -> &[u32] {
        &self.begins
            [self.begin_start[from as usize] as usize..self.begin_start[to as usize + 1] as usize]
    }
}

fn place_in_order(items: &[HeapItem], order: &[usize], index: &TimeIndex) -> (Vec<u64>, u64) {
    // A placed item overlaps item X in time if it is alive at X's first step, or starts
    // later within X's lifetime. The two sets are disjoint, so no item is seen twice.
    let mut placed = vec![false; items.len()];
    let mut offsets = vec![0u64; items.len()];
    let mut heap = 0u64;
    // (start, end) of each placed neighbour.
    let mut neighbours: Vec<(u64, u64)> = Vec::new();
    for &i in order {
        let item = items[i];
        neighbours.clear();
        let later = if item.life.first < item.life.last {
            index.beginning_in(item.life.first + 1, item.life.last)
        } else {
            &[]
        };
        for &j in index.live_at(item.life.first).iter().chain(later) {
            let j = j as usize;
            if placed[j] {
                neighbours.push((offsets[j], offsets[j] + items[j].bytes));
            }
        }
        // By start alone: of two neighbours that start together the first sets the cursor
        // past the start of the second, so their order changes no gap.
        neighbours.sort_unstable_by_key(|n| n.0);
        // Best fit: the smallest gap between neighbours that holds the item.
        let mut best: Option<(u64, u64)> = None; // (gap size, offset)
        let mut cursor = 0u64;
        for &(start, end) in &neighbours {
            if start > cursor {
                let gap = start - cursor;
                if gap >= item.bytes && best.is_none_or(|(g, _)| gap < g) {
                    best = Some((gap, cursor));
                }
            }
            cursor = cursor.max(end);
        }
        let offset = best.map_or(cursor, |(_, o)| o);
        offsets[i] = offset;
        placed[i] = true;
        heap = heap.max(offset + item.bytes);
    }
    (offsets, heap)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn item(bytes: u64, first: u32, last: u32) -> HeapItem {
        HeapItem {
            bytes,
            life: Lifetime { first, last },
        }
    }

    #[test]
    fn twenty_thousand_items_alive_at_once_are_stacked_at_the_lower_bound() {
        // Best fit would visit 2 × 10⁸ pairs here; the sweep takes milliseconds.
        let items: Vec<HeapItem> = (0..20_000u32)
            .map(|i| item(256 * u64::from(1 + i % 7), i, 20_000 + i))
            .collect();
        assert!(best_fit_work(&items) > best_fit_budget(items.len()));
        let (offsets, heap) = place(&items);
        assert_eq!(heap, lower_bound(&items));
        // All of them are alive at step 20,000: no two may share a byte.
        let mut ranges: Vec<(u64, u64)> = (0..items.len())
            .map(|i| (offsets[i], offsets[i] + items[i].bytes))
            .collect();
        ranges.sort_unstable();
        assert!(ranges.windows(2).all(|w| w[0].1 <= w[1].0));
    }

    #[test]
    fn disjoint_lifetimes_share_bytes() {
        let items = [item(4, 0, 1), item(4, 2, 3), item(2, 0, 3)];
        let (offsets, heap) = place(&items);
        assert_eq!(heap, 6);
        assert_eq!(lower_bound(&items), 6);
        assert_eq!(offsets[0], offsets[1]);
    }

    #[test]
    fn overlapping_items_never_share_bytes() {
        let items = [item(3, 0, 2), item(5, 1, 3), item(2, 2, 2), item(7, 3, 4)];
        let (offsets, heap) = place(&items);
        for a in 0..items.len() {
            for b in a + 1..items.len() {
                if items[a].life.overlaps(items[b].life) {
                    let (a0, a1) = (offsets[a], offsets[a] + items[a].bytes);
                    let (b0, b1) = (offsets[b], offsets[b] + items[b].bytes);
                    assert!(a1 <= b0 || b1 <= a0, "{a} and {b} overlap");
                }
            }
        }
        assert!(heap >= lower_bound(&items));
    }
}
