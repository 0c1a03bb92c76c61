//! A radix heap: a monotone priority queue of integer keys (Ahuja,
//! Mehlhorn, Orlin and Tarjan, "Faster Algorithms for the Shortest Path
//! Problem", JACM 1990).
//!
//! Every key pushed must be at least the last key popped, as A*'s f is
//! under a consistent heuristic. Bucket `b` holds the keys whose highest
//! bit differing from the last popped key is bit `b - 1` (bucket 0: equal
//! to it, last in, first out); a pop from an empty bucket 0 takes the
//! least key of the first non-empty bucket and spreads that bucket over
//! the lower ones. A key moves down at most 64 times, so a push and its
//! pop cost O(1) amortized plus O(log of the key range), and no compare
//! chain runs per push as in a heap.

/// A radix heap of (key, cell) entries; its storage is kept between
/// queries.
#[derive(Debug)]
pub(super) struct RadixHeap {
    /// The last key popped (0 after a clear).
    last: u64,
    buckets: [Vec<(u64, u32)>; 65],
}

impl Default for RadixHeap {
    fn default() -> Self {
        RadixHeap {
            last: 0,
            buckets: std::array::from_fn(|_| Vec::new()),
        }
    }
}

impl RadixHeap {
    /// Empties the heap, keeping its storage.
    pub(super) fn clear(&mut self) {
        for b in &mut self.buckets {
            b.clear();
        }
        self.last = 0;
    }

    /// Entries the storage holds room for.
    pub(super) fn capacity(&self) -> usize {
        self.buckets.iter().map(Vec::capacity).sum()
    }

    #[inline]
    fn bucket(&self, key: u64) -> usize {
        (64 - (key ^ self.last).leading_zeros()) as usize
    }

    /// Adds an entry; `key` is at least the last key popped.
    #[inline]
    pub(super) fn push(&mut self, key: u64, cell: u32) {
        debug_assert!(key >= self.last, "radix heap keys must not decrease");
        let b = self.bucket(key);
        self.buckets[b].push((key, cell));
    }

    /// Removes an entry of the least key (the newest among equal keys).
    #[inline]
    pub(super) fn pop(&mut self) -> Option<(u64, u32)> {
        if self.buckets[0].is_empty() {
            let i = self.buckets.iter().position(|b| !b.is_empty())?;
            let mut moved = std::mem::take(&mut self.buckets[i]);
            self.last = moved.iter().map(|e| e.0).min().unwrap_or(self.last);
            // Every entry lands in a lower bucket: bucket i stays empty.
            for &e in &moved {
                let b = self.bucket(e.0);
                self.buckets[b].push(e);
            }
            moved.clear();
            self.buckets[i] = moved;
        }
        self.buckets[0].pop()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radix_heap_pops_monotone_keys_in_order() {
        let mut h = RadixHeap::default();
        let mut seed = 3u64;
        let mut popped = Vec::new();
        let mut pushed = 0;
        for round in 0..2000u32 {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            // Push a few keys at or above the last pop, then pop one.
            let base = popped.last().map_or(0, |&(k, _)| k);
            for j in 0..(seed >> 61) {
                h.push(base + ((seed >> (j * 8)) & 0xFFFF), round);
                pushed += 1;
            }
            if let Some(e) = h.pop() {
                popped.push(e);
            }
        }
        while let Some(e) = h.pop() {
            popped.push(e);
        }
        assert_eq!(popped.len(), pushed);
        assert!(popped.windows(2).all(|w| w[0].0 <= w[1].0));
        h.clear();
        assert_eq!(h.pop(), None);
    }
}
