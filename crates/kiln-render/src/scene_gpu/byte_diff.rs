//! Which parts of a GPU buffer an edit must write: the entries whose bytes changed, so an
//! edit uploads one light or one instance row rather than the whole list.

/// The byte ranges of whole `unit`-sized entries in which `new` differs from `old`, merged
/// when adjacent; a change of length makes the whole of `new` one range.
// A list of ranges, one of which may cover everything.
#[allow(clippy::single_range_in_vec_init)]
pub fn changed_ranges(old: &[u8], new: &[u8], unit: usize) -> Vec<std::ops::Range<usize>> {
    if old.len() != new.len() {
        return vec![0..new.len()];
    }
    let mut out: Vec<std::ops::Range<usize>> = Vec::new();
    for (i, (a, b)) in old.chunks(unit).zip(new.chunks(unit)).enumerate() {
        if a != b {
            let range = i * unit..(i * unit + b.len());
            match out.last_mut() {
                Some(last) if last.end == range.start => last.end = range.end,
                _ => out.push(range),
            }
        }
    }
    out
}

#[cfg(test)]
#[allow(clippy::single_range_in_vec_init)]
mod tests {
    use super::*;

    #[test]
    fn only_changed_entries_are_rewritten() {
        let old = [0u8; 64 * 4];
        let mut new = old;
        new[70] = 1;
        new[130] = 1;
        new[250] = 1;
        // Entries 1, 2 and 3 changed: one write.
        assert_eq!(changed_ranges(&old, &new, 64), [64..256]);
        let mut gap = old;
        gap[10] = 1;
        gap[200] = 1;
        assert_eq!(changed_ranges(&old, &gap, 64), [0..64, 192..256]);
        assert!(changed_ranges(&old, &old, 64).is_empty());
        assert_eq!(changed_ranges(&old, &new[..64], 64), [0..64]);
    }
}
