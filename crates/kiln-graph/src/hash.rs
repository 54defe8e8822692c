//! A fast, deterministic hasher for the compiler's name tables. Names come from the graph
//! file being compiled, not from an adversary across a network, so SipHash's protection
//! against hash flooding buys nothing here and costs a large share of resolve time.

use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};

/// FxHash: multiply-rotate over 8-byte words.
#[derive(Default, Clone, Copy)]
pub struct FxHasher(u64);

const SEED: u64 = 0x51_7c_c1_b7_27_22_0a_95;

impl Hasher for FxHasher {
    fn write(&mut self, bytes: &[u8]) {
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            self.add(u64::from_le_bytes(c.try_into().expect("8 bytes")));
        }
        for &b in chunks.remainder() {
            self.add(u64::from(b));
        }
    }

    fn write_u8(&mut self, i: u8) {
        self.add(u64::from(i));
    }

    fn write_u32(&mut self, i: u32) {
        self.add(u64::from(i));
    }

    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }

    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }

    fn finish(&self) -> u64 {
        // The multiply mixes each word into the high bits only: the low bits of the
        // product depend on the low bits of the input alone. Hash tables pick the bucket
        // from the low bits, so names that differ past their first bytes (`r10234_0`,
        // `r10235_0`) would share buckets and every lookup would walk their cluster:
        // resolving 100,000 such names cost 1.35 in the exponent. MurmurHash3's final
        // mix spreads every bit over all of them.
        let mut x = self.0;
        x ^= x >> 33;
        x = x.wrapping_mul(0xff51_afd7_ed55_8ccd);
        x ^= x >> 33;
        x = x.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
        x ^ (x >> 33)
    }
}

impl FxHasher {
    fn add(&mut self, word: u64) {
        self.0 = (self.0.rotate_left(5) ^ word).wrapping_mul(SEED);
    }
}

pub type FxHashMap<K, V> = HashMap<K, V, BuildHasherDefault<FxHasher>>;
pub type FxHashSet<K> = HashSet<K, BuildHasherDefault<FxHasher>>;

#[cfg(test)]
mod tests {
    use super::*;
    use std::hash::{BuildHasher, BuildHasherDefault};

    /// Names of one pattern, as generated graphs have them, must fill a table's buckets
    /// about as a random hash would (63% of them for as many names as buckets); the
    /// buckets come from the hash's low bits.
    #[test]
    fn names_that_differ_past_their_first_bytes_spread_over_buckets() {
        let build = BuildHasherDefault::<FxHasher>::default();
        let buckets = 1usize << 14;
        for pattern in [
            |i: usize| format!("r{i:05}_0"),
            |i: usize| format!("pass_{i}"),
        ] {
            let mut used = vec![false; buckets];
            for i in 0..buckets {
                used[build.hash_one(pattern(i).as_str()) as usize & (buckets - 1)] = true;
            }
            let filled = used.iter().filter(|u| **u).count() as f64 / buckets as f64;
            assert!(
                filled > 0.55,
                "{:?}: {filled:.3} of the buckets used",
                pattern(0)
            );
        }
    }
}
