//! The blocked cells of a grid as bits, a row's cells in 64-bit words, for
//! scanning a row a word at a time (block-based jump point search: Harabor
//! and Grastien, "Improving Jump Point Search", ICAPS 2014).
//!
//! Coordinates are padded: column `X = ix + 1`, row `Y = iy + 1`, with a
//! one-cell blocked border all round, and each row filled up to a whole
//! number of words with blocked bits, so that a scan always stops on a
//! blocked bit inside its row and reads no bounds. Bit `X % 64` of word
//! `X / 64` of row `Y` is set when cell `(X, Y)` is blocked. A grid's
//! columns are rows of its transposed copy, so vertical scans run on the
//! same code.
//!
//! A scan moving along a row looks for the first cell that is blocked (the
//! scan ends before it) or that has a forced neighbour under the
//! no-corner-cutting rules: a side cell that is free while the side cell
//! one step back is blocked. With `a` a word of the side row, moving
//! toward larger `X` the forced cells are `!a & (a << 1)` (the bit below
//! carried in from the word before), toward smaller `X` `!a & (a >> 1)`;
//! `trailing_zeros` or `leading_zeros` finds the first.

/// The blocked bits of a padded grid, row by row.
#[derive(Debug, Clone, Default)]
pub(super) struct BitRows {
    /// Words per row.
    words: usize,
    /// `rows · words` words, row-major.
    bits: Vec<u64>,
}

/// Where a scan stopped: the first cell past its start that is blocked or
/// has a forced neighbour, and which.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct Stop {
    /// The padded column of the cell.
    pub(super) at: usize,
    /// Whether it is a free cell with a forced neighbour (else blocked).
    pub(super) forced: bool,
}

impl BitRows {
    /// The bits of a `width` x `height` grid whose cell `(ix, iy)` is
    /// blocked when `blocked(ix, iy)`, padded as the module says.
    pub(super) fn new(width: usize, height: usize, blocked: impl Fn(usize, usize) -> bool) -> Self {
        let words = (width + 2).div_ceil(64);
        let mut bits = vec![u64::MAX; (height + 2) * words];
        for iy in 0..height {
            let row = &mut bits[(iy + 1) * words..(iy + 2) * words];
            for ix in 0..width {
                if !blocked(ix, iy) {
                    let x = ix + 1;
                    row[x / 64] &= !(1 << (x % 64));
                }
            }
        }
        BitRows { words, bits }
    }

    /// Bytes of the bits.
    pub(super) fn bytes(&self) -> usize {
        self.bits.len() * std::mem::size_of::<u64>()
    }

    /// Whether padded cell `(x, y)` is blocked (every cell outside the
    /// padded grid's rows reads blocked only through the border).
    #[inline]
    pub(super) fn blocked(&self, x: usize, y: usize) -> bool {
        (self.bits[y * self.words + x / 64] >> (x % 64)) & 1 != 0
    }

    /// Row `y`'s words.
    #[inline]
    fn row(&self, y: usize) -> &[u64] {
        &self.bits[y * self.words..(y + 1) * self.words]
    }

    /// Scans row `y` (an inner row) toward larger columns from column `x`
    /// (exclusive; a free cell of it): the first cell that is blocked or
    /// has a forced neighbour in row `y - 1` or `y + 1`.
    #[inline]
    pub(super) fn scan_up(&self, y: usize, x: usize) -> Stop {
        let (row, above, below) = (self.row(y), self.row(y + 1), self.row(y - 1));
        let from = x + 1;
        let mut i = from / 64;
        let mut mask = u64::MAX << (from % 64);
        // The side rows' bit just before word i (its last word's top bit).
        let (mut carry_a, mut carry_b) = if i == 0 {
            (0, 0)
        } else {
            (above[i - 1] >> 63, below[i - 1] >> 63)
        };
        loop {
            // The border's last word is all blocked: the loop ends there.
            let (b, a, c) = (row[i], above[i], below[i]);
            let forced = (!a & ((a << 1) | carry_a)) | (!c & ((c << 1) | carry_b));
            let m = (b | forced) & mask;
            if m != 0 {
                let bit = m.trailing_zeros() as usize;
                return Stop {
                    at: i * 64 + bit,
                    forced: (b >> bit) & 1 == 0,
                };
            }
            carry_a = a >> 63;
            carry_b = c >> 63;
            mask = u64::MAX;
            i += 1;
        }
    }

    /// Scans row `y` toward smaller columns from column `x` (exclusive),
    /// as [`BitRows::scan_up`].
    #[inline]
    pub(super) fn scan_down(&self, y: usize, x: usize) -> Stop {
        let (row, above, below) = (self.row(y), self.row(y + 1), self.row(y - 1));
        let from = x - 1;
        let mut i = from / 64;
        let mut mask = u64::MAX >> (63 - from % 64);
        // The side rows' bit just after word i (the next word's bit 0).
        let last = self.words - 1;
        let (mut carry_a, mut carry_b) = if i == last {
            (0, 0)
        } else {
            (above[i + 1] << 63, below[i + 1] << 63)
        };
        loop {
            // Column 0 is the border: the loop ends in word 0.
            let (b, a, c) = (row[i], above[i], below[i]);
            let forced = (!a & ((a >> 1) | carry_a)) | (!c & ((c >> 1) | carry_b));
            let m = (b | forced) & mask;
            if m != 0 {
                let bit = 63 - m.leading_zeros() as usize;
                return Stop {
                    at: i * 64 + bit,
                    forced: (b >> bit) & 1 == 0,
                };
            }
            carry_a = a << 63;
            carry_b = c << 63;
            mask = u64::MAX;
            i -= 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scan cell by cell: what the words must agree with.
    fn slow_scan(rows: &BitRows, y: usize, x: usize, step: isize) -> Stop {
        let mut c = x;
        loop {
            let back = c;
            c = c.wrapping_add_signed(step);
            if rows.blocked(c, y) {
                return Stop {
                    at: c,
                    forced: false,
                };
            }
            let forced = [y - 1, y + 1]
                .iter()
                .any(|&s| !rows.blocked(c, s) && rows.blocked(back, s));
            if forced {
                return Stop { at: c, forced };
            }
        }
    }

    #[test]
    fn bit_rows_word_scans_match_cell_by_cell_scans() {
        // Rows long enough to cross words, random obstacles of several
        // densities (a small linear congruential generator).
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            (seed >> 33) as u32
        };
        for (width, density) in [(1, 0), (62, 5), (63, 30), (64, 2), (130, 10), (200, 1)] {
            let height = 5;
            let cells: Vec<bool> = (0..width * height)
                .map(|_| next() % 100 < density)
                .collect();
            let rows = BitRows::new(width, height, |ix, iy| cells[iy * width + ix]);
            for y in 1..=height {
                for x in 1..=width {
                    if rows.blocked(x, y) {
                        continue;
                    }
                    assert_eq!(rows.scan_up(y, x), slow_scan(&rows, y, x, 1), "{x} {y}");
                    assert_eq!(rows.scan_down(y, x), slow_scan(&rows, y, x, -1), "{x} {y}");
                }
            }
        }
    }
}
