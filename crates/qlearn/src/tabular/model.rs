//! Dyna-Q's model of the world (section 3.4, figure 22): what each seen situation-action pair
//! led to.

use serde::{Deserialize, Serialize};
use serde_big_array::BigArray;

use super::coding::{ENTRIES, SITUATIONS};
use crate::actions::ACTIONS;
use crate::reward::Reward;
use crate::rng::SplitRng;

/// Situations per block of the sampling index.
const BLOCK: usize = 16;
/// Blocks of the sampling index.
const BLOCKS: usize = SITUATIONS / BLOCK;
/// Pairs whose 2-bit outcome shares a byte.
const PER_BYTE: usize = 4;

/// One modelled move: in `situation` action `action` received `reward` and led to `next`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Transition {
    /// Situation code.
    pub situation: u8,
    /// Action index.
    pub action: usize,
    /// The reward last received for the pair.
    pub reward: Reward,
    /// The situation code the pair last led to.
    pub next: u8,
}

/// A deterministic model of the seen pairs: for each, the reward and next situation of its
/// latest real occurrence ("the returned reward r is the same as in the real world"), and
/// uniform sampling among the pairs seen.
///
/// It is packed to stay close to the 32 KB budget of a learner: one byte per pair for the
/// next situation, two bits per pair for "unseen or the reward" (0 unseen, 1 → -1, 2 → 0,
/// 3 → +1), and seen counts per situation and per block of 16 situations, through which a
/// uniform draw among the seen pairs walks in at most 16 + 16 + 25 steps instead of keeping a
/// list of the seen pairs (12,800 more bytes).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Model {
    /// `next[25·i + a]`: the code pair `(i, a)` led to.
    #[serde(with = "BigArray")]
    next: [u8; ENTRIES],
    /// Two bits per pair, pair `p` in bits `2·(p % 4)` of byte `p / 4`.
    #[serde(with = "BigArray")]
    outcomes: [u8; ENTRIES / PER_BYTE],
    /// Seen actions of each situation (at most 25).
    #[serde(with = "BigArray")]
    per_situation: [u8; SITUATIONS],
    /// Seen pairs of each block of 16 situations (at most 400).
    per_block: [u16; BLOCKS],
    /// Seen pairs in all (at most 6,400).
    seen: u16,
}

impl Default for Model {
    fn default() -> Self {
        Self::new()
    }
}

impl Model {
    /// A model that has seen nothing.
    pub fn new() -> Self {
        Self {
            next: [0; ENTRIES],
            outcomes: [0; ENTRIES / PER_BYTE],
            per_situation: [0; SITUATIONS],
            per_block: [0; BLOCKS],
            seen: 0,
        }
    }

    /// Situation-action pairs seen so far.
    pub fn seen(&self) -> u32 {
        u32::from(self.seen)
    }

    /// Records a real move; a pair seen before is overwritten with the latest outcome.
    pub fn record(&mut self, situation: u8, action: usize, reward: Reward, next: u8) {
        let action = action % ACTIONS;
        let pair = usize::from(situation) * ACTIONS + action;
        if self.outcome(pair) == 0 {
            // Saturating only guards against a corrupted saved model: each pair counts once.
            let s = usize::from(situation);
            self.per_situation[s] = self.per_situation[s].saturating_add(1);
            self.per_block[s / BLOCK] = self.per_block[s / BLOCK].saturating_add(1);
            self.seen = self.seen.saturating_add(1);
        }
        let code = match reward {
            Reward::Negative => 1,
            Reward::Zero => 2,
            Reward::Positive => 3,
        };
        let shift = 2 * (pair % PER_BYTE);
        let byte = &mut self.outcomes[pair / PER_BYTE];
        *byte = (*byte & !(0b11 << shift)) | (code << shift);
        self.next[pair] = next;
    }

    /// What pair `(situation, action)` led to, if it was seen.
    pub fn get(&self, situation: u8, action: usize) -> Option<Transition> {
        let action = action % ACTIONS;
        let pair = usize::from(situation) * ACTIONS + action;
        let reward = match self.outcome(pair) {
            1 => Reward::Negative,
            2 => Reward::Zero,
            3 => Reward::Positive,
            _ => return None,
        };
        Some(Transition {
            situation,
            action,
            reward,
            next: self.next[pair],
        })
    }

    /// A seen pair drawn uniformly (one draw from `rng`), or `None` if nothing was seen.
    pub fn sample(&self, rng: &mut SplitRng) -> Option<Transition> {
        if self.seen == 0 {
            return None;
        }
        let mut k = rng.below(u32::from(self.seen));
        let mut block = 0;
        for &n in &self.per_block {
            if k < u32::from(n) {
                break;
            }
            k -= u32::from(n);
            block += 1;
        }
        let first = block * BLOCK;
        let counts = self.per_situation.get(first..first + BLOCK)?;
        let mut situation = first;
        for &n in counts {
            if k < u32::from(n) {
                break;
            }
            k -= u32::from(n);
            situation += 1;
        }
        let situation = u8::try_from(situation).ok()?;
        let base = usize::from(situation) * ACTIONS;
        let action = (0..ACTIONS)
            .filter(|&a| self.outcome(base + a) != 0)
            .nth(k as usize)?;
        self.get(situation, action)
    }

    /// The 2-bit outcome of pair `pair` (< 6,400).
    fn outcome(&self, pair: usize) -> u8 {
        // `get`: the sampling walk's pair index is in range, but not provably so to the
        // compiler, and the hot path must not carry a panic.
        self.outcomes
            .get(pair / PER_BYTE)
            .map_or(0, |byte| (byte >> (2 * (pair % PER_BYTE))) & 0b11)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_is_pinned() {
        // 6,400 next codes + 1,600 outcome bytes + 256 + 2·16 counts + 2: 8,290.
        assert_eq!(size_of::<Model>(), 8_290);
    }

    #[test]
    fn records_and_overwrites() {
        let mut m = Model::new();
        assert_eq!(m.get(3, 4), None);
        m.record(3, 4, Reward::Zero, 9);
        m.record(3, 5, Reward::Negative, 255);
        m.record(255, 24, Reward::Positive, 0);
        assert_eq!(m.seen(), 3);
        m.record(3, 4, Reward::Positive, 10);
        assert_eq!(m.seen(), 3);
        let t = m.get(3, 4).expect("seen");
        assert_eq!((t.reward, t.next), (Reward::Positive, 10));
        let t = m.get(3, 5).expect("seen");
        assert_eq!((t.reward, t.next), (Reward::Negative, 255));
        let t = m.get(255, 24).expect("seen");
        assert_eq!((t.reward, t.next), (Reward::Positive, 0));
        assert_eq!(m.get(3, 6), None);
        assert_eq!(m.get(2, 4), None);
    }

    #[test]
    fn samples_are_uniform_over_seen_pairs() {
        let mut m = Model::new();
        let mut rng = SplitRng::from_seed(2);
        assert_eq!(m.sample(&mut rng), None);
        let pairs = [
            (0u8, 0usize),
            (0, 24),
            (15, 3),
            (16, 3),
            (200, 12),
            (255, 24),
        ];
        for (k, &(s, a)) in pairs.iter().enumerate() {
            m.record(s, a, Reward::Zero, k as u8);
        }
        let mut hits = [0u32; 6];
        for _ in 0..6_000 {
            let t = m.sample(&mut rng).expect("pairs were seen");
            let k = pairs
                .iter()
                .position(|&(s, a)| (s, a) == (t.situation, t.action))
                .expect("only seen pairs are drawn");
            assert_eq!(t.next, k as u8);
            hits[k] += 1;
        }
        assert!(hits.iter().all(|&n| n > 850 && n < 1_150), "{hits:?}");
    }

    #[test]
    fn a_full_model_samples_every_pair() {
        let mut m = Model::new();
        for s in 0..=255u8 {
            for a in 0..ACTIONS {
                m.record(s, a, Reward::Negative, s);
            }
        }
        assert_eq!(m.seen(), 6_400);
        let mut rng = SplitRng::from_seed(8);
        for _ in 0..1_000 {
            let t = m.sample(&mut rng).expect("full");
            assert_eq!(t.next, t.situation);
        }
    }
}
