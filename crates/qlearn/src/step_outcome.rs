//! What one control step did, as the step kernel records it.

use crate::episode::Move;
use crate::indicators::Indicators;
use crate::learner::Experience;
use crate::reward::Reward;
use crate::situation::Situation;

/// What one control step did: the move, the signal to learn from, where it led, the
/// indicators with it counted and what a learner learned from it. [`crate::Episode`] makes
/// one per step ([`crate::Episode::outcome`], [`crate::Episode::learn`]); every loop's view of
/// a step holds it rather than copies of its fields.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutcome {
    /// The move: the behaviour that acted, the readings it acted on, the command executed.
    pub done: Move,
    /// The signal to learn from ([`crate::Episode::score`]'s: section 1.2's reinforcement
    /// under the reward rule and the forbidden sequences; computed for forward moves too, but
    /// only avoidance moves are learned from and count in L+ and L-; a forward move counts in
    /// the steps and the distance only).
    pub reward: Reward,
    /// The readings after the move.
    pub next: Situation,
    /// Net travel along the heading during the move, mm.
    pub forward_mm: f32,
    /// The episode's indicators with the move counted.
    pub indicators: Indicators,
    /// Whether a learner learned from the move (an avoidance move of a learning phase).
    pub learned: bool,
    /// Learning updates made so far in the episode, this move's included (hypothetical and
    /// generalised ones too).
    pub updates: u64,
}

impl StepOutcome {
    /// The move as a learning example: the readings it acted on, the command, the signal,
    /// the readings after.
    pub fn experience(&self) -> Experience {
        self.done.experience(self.reward, self.next)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_s_record_has_a_fixed_size() {
        // The move (behaviour, 8 readings, command), the signal, 8 readings, the travel, the
        // indicators (36 bytes), the flag and the update count, padded to 8.
        assert_eq!(core::mem::size_of::<StepOutcome>(), 128);
    }
}
