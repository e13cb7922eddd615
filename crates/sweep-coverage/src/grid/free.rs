//! Which cells of a [`super::CoverageGrid`] are floor, one bit a cell.
//!
//! An eighth of the memory of a `bool` a cell: at building scale (20 M cells at 100
//! robots) the bits stay in cache where the bytes did not, and the first load of every
//! newly swept cell was the sweep's costliest (perf, 100 robots × 600 sectors).

use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// One bit a cell, set for floor; serialised as a sequence of booleans (as the grid's
/// `Vec<bool>` was).
#[derive(Debug, Clone, PartialEq, Default)]
pub(super) struct FreeBits {
    words: Vec<u64>,
    len: usize,
}

impl FreeBits {
    /// `len` cells, cell `i` floor where `is_free(i)`, asked in index order.
    pub(super) fn from_fn(len: usize, mut is_free: impl FnMut(usize) -> bool) -> Self {
        let mut words = vec![0u64; len.div_ceil(64)];
        for i in 0..len {
            if is_free(i) {
                words[i / 64] |= 1 << (i % 64);
            }
        }
        Self { words, len }
    }

    /// Whether cell `i` is floor (`false` past the end).
    #[inline]
    pub(super) fn get(&self, i: usize) -> bool {
        i < self.len && self.words[i / 64] >> (i % 64) & 1 == 1
    }

    /// The number of cells.
    pub(super) fn len(&self) -> usize {
        self.len
    }

    /// The number of floor cells.
    pub(super) fn count(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }
}

impl Serialize for FreeBits {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.collect_seq((0..self.len).map(|i| self.get(i)))
    }
}

impl<'de> Deserialize<'de> for FreeBits {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        let cells = Vec::<bool>::deserialize(deserializer)?;
        Ok(Self::from_fn(cells.len(), |i| cells[i]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bits_are_the_cells_and_round_trip_as_booleans() {
        let cells: Vec<bool> = (0..200)
            .map(|i| i % 3 == 0 || i == 127 || i == 128)
            .collect();
        let bits = FreeBits::from_fn(cells.len(), |i| cells[i]);
        assert_eq!(bits.len(), 200);
        assert!((0..200).all(|i| bits.get(i) == cells[i]));
        assert!(!bits.get(200) && !bits.get(255));
        assert_eq!(bits.count(), cells.iter().filter(|&&f| f).count());
        let json = serde_json::to_string(&bits).unwrap();
        assert_eq!(json, serde_json::to_string(&cells).unwrap());
        assert_eq!(serde_json::from_str::<FreeBits>(&json).unwrap(), bits);
    }
}
