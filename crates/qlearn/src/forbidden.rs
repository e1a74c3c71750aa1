//! Generic forbidden sequences of actions: the external module of the paper's section 8 (its
//! reference 22) that constrains the synthesised behaviour to forward avoidance.
//!
//! A sequence is a list of [`Manoeuvre`]s. It is checked on the robot's latest moves, the
//! forward behaviour's counting as forward moves (it is what drives the robot to an obstacle
//! in the shuttle): a move of the avoidance module that completes a forbidden sequence is
//! reinforced -1 by [`crate::Episode::score`], as a collision is. It is
//! executed all the same: section 8 adds the module "to the learning system", in its discussion
//! of the design of reinforcement functions, to constrain what is *learned*; a veto would hide
//! from the learner, and from the frozen test, what it has learned.

use crate::error::ForbiddenError;
use crate::manoeuvre::Manoeuvre;

/// One forbidden sequence of at most `LENGTH` manoeuvres.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sequence<const LENGTH: usize> {
    moves: [Manoeuvre; LENGTH],
    len: u8,
}

impl<const LENGTH: usize> Sequence<LENGTH> {
    /// The manoeuvres, oldest first.
    pub fn moves(&self) -> &[Manoeuvre] {
        self.moves.get(..usize::from(self.len)).unwrap_or(&[])
    }
}

/// Up to `SEQUENCES` forbidden sequences of up to `LENGTH` manoeuvres each, in a fixed size.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Forbidden<const SEQUENCES: usize, const LENGTH: usize> {
    sequences: [Sequence<LENGTH>; SEQUENCES],
    len: u8,
}

/// The forbidden sequences the step kernel holds: up to 8 of up to 4 manoeuvres.
pub type ForbiddenSequences = Forbidden<8, 4>;

impl<const SEQUENCES: usize, const LENGTH: usize> Default for Forbidden<SEQUENCES, LENGTH> {
    /// Nothing forbidden.
    fn default() -> Self {
        Self::none()
    }
}

impl<const SEQUENCES: usize, const LENGTH: usize> Forbidden<SEQUENCES, LENGTH> {
    /// Nothing forbidden.
    pub const fn none() -> Self {
        Self {
            sequences: [Sequence {
                moves: [Manoeuvre::Stop; LENGTH],
                len: 0,
            }; SEQUENCES],
            len: 0,
        }
    }

    /// The given sequences. Fails if there are more than `SEQUENCES`, or one is empty or longer
    /// than `LENGTH` (or than 255).
    pub fn new(sequences: &[&[Manoeuvre]]) -> Result<Self, ForbiddenError> {
        let mut forbidden = Self::none();
        for (index, moves) in sequences.iter().enumerate() {
            forbidden.push(index, moves)?;
        }
        Ok(forbidden)
    }

    /// Adds sequence number `index` (for the error message) of a list being built.
    pub fn push(&mut self, index: usize, moves: &[Manoeuvre]) -> Result<(), ForbiddenError> {
        let max = LENGTH.min(usize::from(u8::MAX));
        if moves.is_empty() {
            return Err(ForbiddenError::Empty { sequence: index });
        }
        if moves.len() > max {
            return Err(ForbiddenError::TooLong {
                sequence: index,
                len: moves.len(),
                max,
            });
        }
        let slot = usize::from(self.len);
        let Some(sequence) = self
            .sequences
            .get_mut(slot)
            .filter(|_| slot < usize::from(u8::MAX))
        else {
            return Err(ForbiddenError::TooMany {
                max: SEQUENCES.min(usize::from(u8::MAX)),
            });
        };
        sequence.moves[..moves.len()].copy_from_slice(moves);
        sequence.len = moves.len() as u8;
        self.len += 1;
        Ok(())
    }

    /// The section-8 shuttle: a forward move directly followed by a backward one, or the
    /// reverse, with or without a stop between them (the paper: "move forward to an obstacle,
    /// stop before [the collision threshold] and then move backward, and do it all again").
    pub fn shuttle() -> Self {
        use Manoeuvre::{Backward as B, Forward as F, Stop as S};
        // Four sequences of at most three moves: a capacity below that is a programming error
        // the tests catch.
        Self::new(&[&[F, B], &[B, F], &[F, S, B], &[B, S, F]]).unwrap_or_else(|_| Self::none())
    }

    /// Opposite turns in a row (turning left then right, or the reverse): dithering in front
    /// of an obstacle.
    pub fn opposite_turns() -> Self {
        use Manoeuvre::{TurnLeft as L, TurnRight as R};
        Self::new(&[&[L, R], &[R, L]]).unwrap_or_else(|_| Self::none())
    }

    /// The sequences.
    pub fn sequences(&self) -> &[Sequence<LENGTH>] {
        self.sequences.get(..usize::from(self.len)).unwrap_or(&[])
    }

    /// Whether nothing is forbidden.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Whether the latest moves of `recent` complete a forbidden sequence.
    pub fn completed_by(&self, recent: &Recent<LENGTH>) -> bool {
        self.sequences().iter().any(|s| recent.ends_with(s.moves()))
    }
}

/// The robot's last `LENGTH` manoeuvres, oldest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Recent<const LENGTH: usize> {
    moves: [Manoeuvre; LENGTH],
    len: u8,
}

impl<const LENGTH: usize> Default for Recent<LENGTH> {
    fn default() -> Self {
        Self {
            moves: [Manoeuvre::Stop; LENGTH],
            len: 0,
        }
    }
}

impl<const LENGTH: usize> Recent<LENGTH> {
    /// Adds the latest move, forgetting the oldest when full.
    pub fn push(&mut self, manoeuvre: Manoeuvre) {
        if LENGTH == 0 {
            return;
        }
        if usize::from(self.len) == LENGTH {
            self.moves.rotate_left(1);
            self.moves[LENGTH - 1] = manoeuvre;
        } else {
            self.moves[usize::from(self.len)] = manoeuvre;
            self.len += 1;
        }
    }

    /// Forgets every move.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// The moves, oldest first.
    pub fn moves(&self) -> &[Manoeuvre] {
        self.moves.get(..usize::from(self.len)).unwrap_or(&[])
    }

    /// Whether the latest moves are `tail`.
    pub fn ends_with(&self, tail: &[Manoeuvre]) -> bool {
        !tail.is_empty() && self.moves().ends_with(tail)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use Manoeuvre::{Backward as B, Forward as F, Stop as S, TurnLeft as L, TurnRight as R};

    fn recent(moves: &[Manoeuvre]) -> Recent<4> {
        let mut r = Recent::default();
        for &m in moves {
            r.push(m);
        }
        r
    }

    #[test]
    fn size_is_pinned() {
        // 8 sequences of 4 one-byte manoeuvres and a length byte, and a count.
        assert_eq!(size_of::<ForbiddenSequences>(), 8 * 5 + 1);
        assert_eq!(size_of::<Recent<4>>(), 5);
    }

    #[test]
    fn the_shuttle_is_forbidden_both_ways() {
        let f = ForbiddenSequences::shuttle();
        assert_eq!(f.sequences().len(), 4);
        assert!(f.completed_by(&recent(&[L, F, B])));
        assert!(f.completed_by(&recent(&[B, F])));
        assert!(f.completed_by(&recent(&[F, S, B])));
        assert!(
            !f.completed_by(&recent(&[F, B, L])),
            "only the latest move counts"
        );
        assert!(!f.completed_by(&recent(&[F, L, B])));
        assert!(!f.completed_by(&recent(&[F, F])));
        assert!(!f.completed_by(&recent(&[])));
        assert!(!ForbiddenSequences::none().completed_by(&recent(&[F, B])));
    }

    #[test]
    fn opposite_turns() {
        let f = ForbiddenSequences::opposite_turns();
        assert!(f.completed_by(&recent(&[L, R])));
        assert!(f.completed_by(&recent(&[F, R, L])));
        assert!(!f.completed_by(&recent(&[L, L])));
        assert!(!f.completed_by(&recent(&[L, F, R])));
    }

    #[test]
    fn construction_fails_beyond_capacity() {
        assert_eq!(
            Forbidden::<2, 2>::new(&[&[F, B], &[B, F], &[L, R]]),
            Err(ForbiddenError::TooMany { max: 2 })
        );
        assert_eq!(
            Forbidden::<2, 2>::new(&[&[F, B, F]]),
            Err(ForbiddenError::TooLong {
                sequence: 0,
                len: 3,
                max: 2
            })
        );
        assert_eq!(
            Forbidden::<2, 2>::new(&[&[F, B], &[]]),
            Err(ForbiddenError::Empty { sequence: 1 })
        );
        assert!(Forbidden::<2, 2>::new(&[&[F, B], &[L]]).is_ok());
    }

    #[test]
    fn the_history_keeps_the_latest_moves() {
        let r = recent(&[F, B, L, R, S]);
        assert_eq!(r.moves(), &[B, L, R, S]);
        let mut r = r;
        r.clear();
        assert_eq!(r.moves(), &[]);
        let mut zero = Recent::<0>::default();
        zero.push(F);
        assert_eq!(zero.moves(), &[]);
    }
}
