//! Dyna-Q's model of the world (section 3.4, figure 22): what each seen situation-action pair
//! led to, in a fixed-capacity list sorted by pair.

use core::fmt;
use core::marker::PhantomData;

use serde::de::{SeqAccess, Visitor};
use serde::ser::SerializeStruct;
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::coding::ENTRIES;
use crate::actions::ACTIONS;
use crate::reward::Reward;
use crate::rng::SplitRng;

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

/// [`Model::record`] met a pair it has no room for: the model is full and the pair is not
/// modelled (the model counts it in [`Model::unmodelled`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the world model is full ({capacity} pairs): a new pair is not modelled")]
pub struct ModelFull {
    /// The model's capacity, in pairs.
    pub capacity: usize,
}

/// Why a serialised [`Model`] is rejected.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum ModelError {
    /// More pairs than the model's capacity.
    #[error("it lists {listed} pairs, more than its capacity of {capacity}")]
    TooMany {
        /// Pairs listed.
        listed: usize,
        /// The model's capacity.
        capacity: usize,
    },
    /// A pair index that is no situation-action pair.
    #[error("entry {entry} is pair {pair}, not below 6,400 (256 situations × 25 actions)")]
    PairOutOfRange {
        /// Zero-based entry.
        entry: usize,
        /// Its pair index.
        pair: u16,
    },
    /// A reward code that is no reward.
    #[error("entry {entry} (pair {pair}) has reward code {code}, not 1, 2 or 3")]
    BadReward {
        /// Zero-based entry.
        entry: usize,
        /// Its pair index.
        pair: u16,
        /// Its code.
        code: u16,
    },
    /// Entries out of order, or a pair listed twice.
    #[error(
        "entry {entry} (pair {pair}) does not follow pair {previous}: the entries must be sorted \
         by pair, each pair once"
    )]
    NotSorted {
        /// Zero-based entry.
        entry: usize,
        /// Its pair index.
        pair: u16,
        /// The previous entry's pair index.
        previous: u16,
    },
}

/// A deterministic model of the seen pairs: for each, the reward and next situation of its
/// latest real occurrence ("the returned reward r is the same as in the real world"), and
/// uniform sampling among the pairs modelled.
///
/// It holds at most `PAIRS` (≤ 6,400) pairs, heapless-style: entry `k` is a `u16` key, pair
/// index `p = 25·situation + action` times 4 plus the reward's code (1 → -1, 2 → 0, 3 → +1),
/// and a `u8` next situation, the entries sorted by pair index, plus a `u16` length: 3 bytes
/// per pair. Lookup is a binary search; a new pair is inserted in its place, shifting the
/// entries after it; a uniform draw `k < len` takes entry `k`. Drawing the `k`-th seen pair in
/// pair order is what a model of all 6,400 pairs would do, so as long as every pair seen fits,
/// this model gives exactly the results of an unbounded one (the golden digests of
/// `tests/dyna_model.rs`, first taken with such a model, pin it).
///
/// Growth is fallible, never a panic: when the model is full a new pair is not modelled
/// ([`Model::record`] returns [`ModelFull`] and [`Model::unmodelled`] counts the move), while
/// the pairs it holds keep being updated.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(try_from = "UncheckedModel<PAIRS>")]
pub struct Model<const PAIRS: usize> {
    /// `keys[k] = 4·pair + reward code` for `k < len`, strictly increasing; 0 beyond.
    keys: [u16; PAIRS],
    /// `next[k]`: the situation code entry `k`'s pair last led to; 0 beyond `len`.
    next: [u8; PAIRS],
    /// Entries held.
    len: u16,
    /// Real moves whose pair was new while the model was full.
    unmodelled: u32,
}

impl<const PAIRS: usize> Default for Model<PAIRS> {
    fn default() -> Self {
        Self::new()
    }
}

/// The reward's 2-bit code in a key.
const fn code(reward: Reward) -> u16 {
    match reward {
        Reward::Negative => 1,
        Reward::Zero => 2,
        Reward::Positive => 3,
    }
}

/// The reward of a 2-bit code, if it is one.
const fn reward(code: u16) -> Option<Reward> {
    match code {
        1 => Some(Reward::Negative),
        2 => Some(Reward::Zero),
        3 => Some(Reward::Positive),
        _ => None,
    }
}

/// The pair index of `(situation, action)`, the action taken modulo 25 (< 6,400).
fn pair_index(situation: u8, action: usize) -> u16 {
    // `action % ACTIONS` < 25, so the sum is < 256·25 and the cast is exact.
    u16::from(situation) * ACTIONS as u16 + (action % ACTIONS) as u16
}

impl<const PAIRS: usize> Model<PAIRS> {
    /// Fails the build of a model larger than the 6,400 pairs there are (so that its length
    /// fits a `u16`).
    const CAPACITY_IS_VALID: () = assert!(PAIRS <= ENTRIES, "a model holds at most 6,400 pairs");

    /// A model that has seen nothing.
    pub const fn new() -> Self {
        let () = Self::CAPACITY_IS_VALID;
        Self {
            keys: [0; PAIRS],
            next: [0; PAIRS],
            len: 0,
            unmodelled: 0,
        }
    }

    /// Situation-action pairs modelled so far (at most [`Self::capacity`]).
    pub fn seen(&self) -> u32 {
        u32::from(self.len)
    }

    /// The most pairs it can hold: `PAIRS`.
    pub const fn capacity(&self) -> usize {
        PAIRS
    }

    /// Whether it holds [`Self::capacity`] pairs, so that new pairs are no longer modelled.
    pub fn is_full(&self) -> bool {
        usize::from(self.len) >= PAIRS
    }

    /// Real moves whose pair could not be modelled because the model was full (a pair refused
    /// twice counts twice; saturating). 0 while every pair seen fits.
    pub fn unmodelled(&self) -> u32 {
        self.unmodelled
    }

    /// The keys held.
    fn held_keys(&self) -> &[u16] {
        self.keys.get(..usize::from(self.len)).unwrap_or(&[])
    }

    /// The next situations held.
    fn held_next(&self) -> &[u8] {
        self.next.get(..usize::from(self.len)).unwrap_or(&[])
    }

    /// Where `pair` is held (`Ok`) or would be inserted (`Err`).
    fn position(&self, pair: u16) -> Result<usize, usize> {
        self.held_keys().binary_search_by_key(&pair, |key| key >> 2)
    }

    /// Records a real move; a pair seen before is overwritten with the latest outcome. A new
    /// pair when the model is full is not modelled: [`ModelFull`], and the move is counted in
    /// [`Self::unmodelled`].
    pub fn record(
        &mut self,
        situation: u8,
        action: usize,
        reward: Reward,
        next: u8,
    ) -> Result<(), ModelFull> {
        let pair = pair_index(situation, action);
        let key = (pair << 2) | code(reward);
        let len = usize::from(self.len);
        match self.position(pair) {
            Ok(at) => {
                if let (Some(k), Some(n)) = (self.keys.get_mut(at), self.next.get_mut(at)) {
                    (*k, *n) = (key, next);
                }
                Ok(())
            }
            Err(at) if len < PAIRS => {
                // `at <= len < PAIRS`: the slices exist and hold the entries from `at` on plus
                // the first free slot, which the rotation brings to `at`.
                if let (Some(keys), Some(nexts)) =
                    (self.keys.get_mut(at..=len), self.next.get_mut(at..=len))
                {
                    keys.rotate_right(1);
                    nexts.rotate_right(1);
                    if let (Some(k), Some(n)) = (keys.first_mut(), nexts.first_mut()) {
                        (*k, *n) = (key, next);
                    }
                    self.len += 1;
                }
                Ok(())
            }
            Err(_) => {
                self.unmodelled = self.unmodelled.saturating_add(1);
                Err(ModelFull { capacity: PAIRS })
            }
        }
    }

    /// Entry `k`, if it is held.
    fn entry(&self, k: usize) -> Option<Transition> {
        let key = *self.held_keys().get(k)?;
        let next = *self.held_next().get(k)?;
        let pair = usize::from(key >> 2);
        Some(Transition {
            situation: u8::try_from(pair / ACTIONS).ok()?,
            action: pair % ACTIONS,
            reward: reward(key & 0b11)?,
            next,
        })
    }

    /// What pair `(situation, action)` led to, if it is modelled.
    pub fn get(&self, situation: u8, action: usize) -> Option<Transition> {
        self.entry(self.position(pair_index(situation, action)).ok()?)
    }

    /// A modelled pair drawn uniformly (one draw from `rng`), or `None` (and no draw) if
    /// nothing is modelled.
    pub fn sample(&self, rng: &mut SplitRng) -> Option<Transition> {
        if self.len == 0 {
            return None;
        }
        self.entry(rng.below(u32::from(self.len)) as usize)
    }

    /// Every modelled pair, by pair index (`25·situation + action`).
    pub fn transitions(&self) -> impl Iterator<Item = Transition> + '_ {
        (0..usize::from(self.len)).filter_map(|k| self.entry(k))
    }
}

/// The serialised form: `entries`, the `(key, next)` of every pair held in order, then
/// `unmodelled`. Only the pairs held are written, so a file's size follows what was seen.
impl<const PAIRS: usize> Serialize for Model<PAIRS> {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        /// The held entries as a sequence of `(key, next)`.
        struct Entries<'a>(&'a [u16], &'a [u8]);

        impl Serialize for Entries<'_> {
            fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                serializer.collect_seq(self.0.iter().zip(self.1))
            }
        }

        let mut model = serializer.serialize_struct("Model", 2)?;
        model.serialize_field("entries", &Entries(self.held_keys(), self.held_next()))?;
        model.serialize_field("unmodelled", &self.unmodelled)?;
        model.end()
    }
}

/// A [`Model`] as read from its serialised form, not yet checked. [`Model`]'s own
/// `Deserialize` goes through it; [`UncheckedModel::check`] says why one is rejected, which
/// formats that drop serde's error messages (postcard) cannot.
#[derive(Debug, Clone, PartialEq, Eq, Deserialize)]
#[serde(rename = "Model", deny_unknown_fields)]
pub struct UncheckedModel<const PAIRS: usize> {
    entries: Listed<PAIRS>,
    unmodelled: u32,
}

impl<const PAIRS: usize> UncheckedModel<PAIRS> {
    /// The model, if its entries are sorted by pair, each pair once, each pair below 6,400
    /// with a valid reward code, and no more than `PAIRS` of them.
    pub fn check(self) -> Result<Model<PAIRS>, ModelError> {
        let Listed { keys, next, listed } = self.entries;
        let too_many = ModelError::TooMany {
            listed,
            capacity: PAIRS,
        };
        let len = u16::try_from(listed).map_err(|_| too_many)?;
        let held = keys.get(..listed).ok_or(too_many)?;
        let mut previous: Option<u16> = None;
        for (entry, &key) in held.iter().enumerate() {
            let pair = key >> 2;
            if usize::from(pair) >= ENTRIES {
                return Err(ModelError::PairOutOfRange { entry, pair });
            }
            let code = key & 0b11;
            if reward(code).is_none() {
                return Err(ModelError::BadReward { entry, pair, code });
            }
            if let Some(previous) = previous.filter(|&p| p >= pair) {
                return Err(ModelError::NotSorted {
                    entry,
                    pair,
                    previous,
                });
            }
            previous = Some(pair);
        }
        Ok(Model {
            keys,
            next,
            len,
            unmodelled: self.unmodelled,
        })
    }
}

impl<const PAIRS: usize> TryFrom<UncheckedModel<PAIRS>> for Model<PAIRS> {
    type Error = ModelError;

    fn try_from(unchecked: UncheckedModel<PAIRS>) -> Result<Self, ModelError> {
        unchecked.check()
    }
}

/// Up to `PAIRS` entries read from a sequence, and how many the sequence listed (entries past
/// `PAIRS` are read and dropped, so that [`UncheckedModel::check`] can name their number).
#[derive(Debug, Clone, PartialEq, Eq)]
struct Listed<const PAIRS: usize> {
    keys: [u16; PAIRS],
    next: [u8; PAIRS],
    listed: usize,
}

impl<'de, const PAIRS: usize> Deserialize<'de> for Listed<PAIRS> {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        /// Reads the sequence into fixed arrays.
        struct ListedVisitor<const PAIRS: usize>(PhantomData<[u8; PAIRS]>);

        impl<'de, const PAIRS: usize> Visitor<'de> for ListedVisitor<PAIRS> {
            type Value = Listed<PAIRS>;

            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "a sequence of at most {PAIRS} (key, next) pairs")
            }

            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Self::Value, A::Error> {
                let mut out = Listed {
                    keys: [0; PAIRS],
                    next: [0; PAIRS],
                    listed: 0,
                };
                while let Some((key, next)) = seq.next_element::<(u16, u8)>()? {
                    if let (Some(k), Some(n)) =
                        (out.keys.get_mut(out.listed), out.next.get_mut(out.listed))
                    {
                        (*k, *n) = (key, next);
                    }
                    out.listed = out.listed.saturating_add(1);
                }
                Ok(out)
            }
        }

        deserializer.deserialize_seq(ListedVisitor::<PAIRS>(PhantomData))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn size_is_pinned() {
        // 2 + 1 bytes per pair, the u16 length and the u32 count, aligned to 4.
        assert_eq!(size_of::<Model<2_048>>(), 6_152);
        assert_eq!(size_of::<Model<4>>(), 20);
    }

    #[test]
    fn records_and_overwrites() {
        let mut m = Model::<8>::new();
        assert_eq!(m.get(3, 4), None);
        assert_eq!(m.record(3, 4, Reward::Zero, 9), Ok(()));
        assert_eq!(m.record(3, 5, Reward::Negative, 255), Ok(()));
        assert_eq!(m.record(255, 24, Reward::Positive, 0), Ok(()));
        assert_eq!(m.seen(), 3);
        assert_eq!(m.record(3, 4, Reward::Positive, 10), Ok(()));
        assert_eq!(m.seen(), 3);
        let t = m.get(3, 4).expect("seen");
        assert_eq!((t.reward, t.next), (Reward::Positive, 10));
        let t = m.get(3, 5).expect("seen");
        assert_eq!((t.reward, t.next), (Reward::Negative, 255));
        let t = m.get(255, 24).expect("seen");
        assert_eq!((t.reward, t.next), (Reward::Positive, 0));
        assert_eq!(m.get(3, 6), None);
        assert_eq!(m.get(2, 4), None);
        assert_eq!(m.unmodelled(), 0);
    }

    #[test]
    fn entries_stay_sorted_by_pair() {
        let mut m = Model::<64>::new();
        let mut rng = SplitRng::from_seed(4);
        for _ in 0..200 {
            let s = rng.below(256) as u8;
            let a = rng.below(25) as usize;
            let _ = m.record(s, a, Reward::Zero, s);
        }
        assert!(m.is_full());
        let mut previous = None;
        for t in m.transitions() {
            let pair = 25 * usize::from(t.situation) + t.action;
            assert!(previous < Some(pair), "{previous:?} then {pair}");
            assert_eq!(m.get(t.situation, t.action), Some(t));
            previous = Some(pair);
        }
        assert_eq!(m.transitions().count(), 64);
    }

    #[test]
    fn a_full_model_refuses_new_pairs_and_updates_old_ones() {
        let mut m = Model::<2>::new();
        assert_eq!(m.record(9, 1, Reward::Zero, 1), Ok(()));
        assert_eq!(m.record(1, 1, Reward::Zero, 2), Ok(()));
        assert!(m.is_full());
        assert_eq!(
            m.record(5, 0, Reward::Positive, 3),
            Err(ModelFull { capacity: 2 })
        );
        assert_eq!(
            m.record(5, 0, Reward::Positive, 3).map_err(|e| e.capacity),
            Err(2)
        );
        assert_eq!((m.seen(), m.unmodelled()), (2, 2));
        assert_eq!(m.get(5, 0), None);
        assert_eq!(m.record(9, 1, Reward::Negative, 7), Ok(()));
        let t = m.get(9, 1).expect("held");
        assert_eq!((t.reward, t.next), (Reward::Negative, 7));
        let mut rng = SplitRng::from_seed(1);
        for _ in 0..100 {
            let t = m.sample(&mut rng).expect("two pairs");
            assert!(matches!((t.situation, t.action), (1, 1) | (9, 1)), "{t:?}");
        }
    }

    #[test]
    fn a_model_of_every_pair_holds_them_all() {
        let mut m = Model::<ENTRIES>::new();
        for s in (0..=255u8).rev() {
            for a in (0..ACTIONS).rev() {
                assert_eq!(m.record(s, a, Reward::Negative, s), Ok(()));
            }
        }
        assert_eq!(m.seen(), 6_400);
        assert!(m.is_full());
        assert_eq!(m.record(0, 0, Reward::Zero, 1), Ok(()));
        let mut rng = SplitRng::from_seed(8);
        for _ in 0..1_000 {
            let t = m.sample(&mut rng).expect("full");
            assert_eq!(t.next, t.situation);
        }
    }

    #[test]
    fn samples_are_uniform_over_seen_pairs() {
        let mut m = Model::<16>::new();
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
        for (k, &(s, a)) in pairs.iter().enumerate().rev() {
            assert_eq!(m.record(s, a, Reward::Zero, k as u8), Ok(()));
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

    /// An unchecked model of `keys` (with next situations 0).
    fn unchecked<const PAIRS: usize>(keys: &[u16]) -> UncheckedModel<PAIRS> {
        let mut entries = Listed {
            keys: [0; PAIRS],
            next: [0; PAIRS],
            listed: keys.len(),
        };
        for (slot, &key) in entries.keys.iter_mut().zip(keys) {
            *slot = key;
        }
        UncheckedModel {
            entries,
            unmodelled: 0,
        }
    }

    #[test]
    fn checking_names_what_is_wrong() {
        let ok = unchecked::<4>(&[5 << 2 | 1, 9 << 2 | 3])
            .check()
            .expect("valid");
        assert_eq!(ok.seen(), 2);
        assert_eq!(ok.get(0, 9).map(|t| t.reward), Some(Reward::Positive));
        let cases = [
            (
                unchecked::<4>(&[4, 8, 12, 16, 20]),
                ModelError::TooMany {
                    listed: 5,
                    capacity: 4,
                },
            ),
            (
                unchecked::<4>(&[5, 6_400 << 2 | 1]),
                ModelError::PairOutOfRange {
                    entry: 1,
                    pair: 6_400,
                },
            ),
            (
                unchecked::<4>(&[5, 5 << 2]),
                ModelError::BadReward {
                    entry: 1,
                    pair: 5,
                    code: 0,
                },
            ),
            (
                unchecked::<4>(&[9 << 2 | 1, 5 << 2 | 1]),
                ModelError::NotSorted {
                    entry: 1,
                    pair: 5,
                    previous: 9,
                },
            ),
            (
                unchecked::<4>(&[5 << 2 | 1, 5 << 2 | 2]),
                ModelError::NotSorted {
                    entry: 1,
                    pair: 5,
                    previous: 5,
                },
            ),
        ];
        for (model, error) in cases {
            assert_eq!(model.check(), Err(error));
        }
    }
}
