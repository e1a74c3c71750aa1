//! The situations within a weighted Hamming distance of another (section 3.2, figure 15).

use serde::{Deserialize, Serialize};
use serde_big_array::BigArray;

use super::coding::SITUATIONS;
use crate::situation::SENSORS;

/// Every situation code within weighted Hamming distance `radius` of a situation, as the XOR
/// masks that lead to them: the members around code `i` are `i ^ mask` for each mask.
///
/// The weighted distance between two codes is the sum of the weights of the bits in which
/// they differ (the plain Hamming distance when every weight is 1). The masks are listed once,
/// at construction, in increasing order (mask 0, the situation itself, first), so a learning
/// step visits exactly its neighbourhood without scanning the 256 codes.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Neighbourhood {
    radius: u8,
    weights: [u8; SENSORS],
    /// The first `len` entries are the masks in range.
    #[serde(with = "BigArray")]
    masks: [u8; SITUATIONS],
    len: u16,
}

impl Neighbourhood {
    /// The neighbourhood of weighted radius `radius` under per-bit `weights` (bit `k` is
    /// sensor `k`, paper #k+1). A zero weight makes its sensor irrelevant to similarity.
    pub fn new(radius: u8, weights: [u8; SENSORS]) -> Self {
        let mut masks = [0; SITUATIONS];
        let mut len = 0;
        for mask in 0..=u8::MAX {
            if distance(mask, &weights) <= u16::from(radius) {
                // Always in range: there are 256 masks and 256 slots.
                if let Some(slot) = masks.get_mut(len) {
                    *slot = mask;
                    len += 1;
                }
            }
        }
        Self {
            radius,
            weights,
            masks,
            len: len as u16,
        }
    }

    /// The radius.
    pub fn radius(&self) -> u8 {
        self.radius
    }

    /// The per-bit weights.
    pub fn weights(&self) -> [u8; SENSORS] {
        self.weights
    }

    /// The XOR masks in range, mask 0 first.
    pub fn masks(&self) -> &[u8] {
        self.masks.get(..usize::from(self.len)).unwrap_or(&[])
    }

    /// How many situations the neighbourhood holds (the situation itself included).
    pub fn len(&self) -> usize {
        self.masks().len()
    }

    /// Whether the neighbourhood is empty (never, as built by [`Neighbourhood::new`]: a
    /// situation is at distance 0 from itself).
    pub fn is_empty(&self) -> bool {
        self.masks().is_empty()
    }

    /// The member codes around `code`.
    pub fn around(&self, code: u8) -> impl Iterator<Item = u8> + '_ {
        self.masks().iter().map(move |&m| code ^ m)
    }
}

/// The weighted Hamming length of XOR mask `mask`.
pub fn distance(mask: u8, weights: &[u8; SENSORS]) -> u16 {
    weights
        .iter()
        .enumerate()
        .filter(|&(k, _)| mask & (1 << k) != 0)
        .map(|(_, &w)| u16::from(w))
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plain_hamming_counts() {
        let one = Neighbourhood::new(1, [1; 8]);
        assert_eq!(one.len(), 1 + 8);
        let two = Neighbourhood::new(2, [1; 8]);
        assert_eq!(two.len(), 1 + 8 + 28);
        assert_eq!(Neighbourhood::new(0, [1; 8]).len(), 1);
        assert_eq!(Neighbourhood::new(8, [1; 8]).len(), 256);
        assert_eq!(one.masks()[0], 0);
    }

    #[test]
    fn figure_15_one_bit_neighbours() {
        let one = Neighbourhood::new(1, [1; 8]);
        let code = 0b0000_1100;
        let mut members: [u8; 9] = [0; 9];
        for (m, c) in members.iter_mut().zip(one.around(code)) {
            *m = c;
        }
        members.sort_unstable();
        assert_eq!(
            members,
            [
                0b0000_0100,
                0b0000_1000,
                0b0000_1100,
                0b0000_1101,
                0b0000_1110,
                0b0001_1100,
                0b0010_1100,
                0b0100_1100,
                0b1000_1100
            ]
        );
        for c in one.around(code) {
            assert!((c ^ code).count_ones() <= 1);
        }
    }

    #[test]
    fn weighted_distance() {
        // Back sensors count double: at radius 1 they cannot flip, at radius 2 one of them may
        // flip alone or two front bits together.
        let w = [1, 1, 1, 1, 1, 1, 2, 2];
        assert_eq!(distance(0b1100_0000, &w), 4);
        assert_eq!(distance(0b0100_0001, &w), 3);
        assert_eq!(Neighbourhood::new(1, w).len(), 1 + 6);
        assert_eq!(Neighbourhood::new(2, w).len(), 1 + 6 + 15 + 2);
        // A zero weight makes its bit free.
        let free = [0, 1, 1, 1, 1, 1, 1, 1];
        assert_eq!(Neighbourhood::new(0, free).len(), 2);
        assert_eq!(Neighbourhood::new(1, free).len(), 2 * (1 + 7));
    }
}
