//! The reinforcement function of the paper's section 1.2.

use serde::{Deserialize, Serialize};

use crate::forbidden::ForbiddenSequences;
use crate::reward_rule::RewardRule;
use crate::situation::{Situation, total};

/// A qualitative reinforcement signal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Reward {
    /// -1: a collision.
    Negative,
    /// 0: neither avoiding nor colliding.
    Zero,
    /// +1: avoiding.
    Positive,
}

impl Reward {
    /// The signal as the real number used by equation 1.
    pub const fn value(self) -> f32 {
        match self {
            Self::Negative => -1.0,
            Self::Zero => 0.0,
            Self::Positive => 1.0,
        }
    }

    /// The signal as a small integer (-1, 0, +1).
    pub const fn sign(self) -> i8 {
        match self {
            Self::Negative => -1,
            Self::Zero => 0,
            Self::Positive => 1,
        }
    }
}

/// The reinforcement function: the thresholds of section 1.2 ("determined after extensive
/// experiments") and the two biases of section 8 a learner may be given, a local reward rule
/// and forbidden sequences of actions. The defaults are the paper's function, unbiased.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RewardConfig {
    /// The robot is avoiding when the sum of the eight readings dropped by more than this since
    /// the last move. Paper: 0.10.
    pub avoid_margin: f32,
    /// A collision when the sum of the six front readings (paper #1-6) exceeds this.
    /// Paper: 2.90.
    pub front_collision: f32,
    /// A collision when the sum of the two back readings (paper #7-8) exceeds this.
    /// Paper: 1.95.
    pub back_collision: f32,
    /// Which moves are rewarded. Default: [`RewardRule::Paper`] (not written when it is, so
    /// that the paper's function serialises as it always has).
    #[serde(default, skip_serializing_if = "RewardRule::is_paper")]
    pub rule: RewardRule,
    /// Sequences of avoidance moves reinforced -1 (see [`crate::forbidden`]). Default: none.
    #[serde(skip)]
    pub forbidden: ForbiddenSequences,
}

impl Default for RewardConfig {
    fn default() -> Self {
        Self {
            avoid_margin: 0.10,
            front_collision: 2.90,
            back_collision: 1.95,
            rule: RewardRule::Paper,
            forbidden: ForbiddenSequences::none(),
        }
    }
}

impl RewardConfig {
    /// Whether `situation` counts as a collision.
    pub fn is_collision(&self, situation: &Situation) -> bool {
        let front: f32 = situation[..6].iter().sum();
        let back: f32 = situation[6..].iter().sum();
        front > self.front_collision || back > self.back_collision
    }

    /// The reinforcement for a move from `before` to `after`: -1 on a collision (which wins over
    /// avoiding), +1 when the reading sum dropped by more than the margin, 0 otherwise.
    pub fn reinforce(&self, before: &Situation, after: &Situation) -> Reward {
        if self.is_collision(after) {
            Reward::Negative
        } else if total(before) - total(after) > self.avoid_margin {
            Reward::Positive
        } else {
            Reward::Zero
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const R: RewardConfig = RewardConfig {
        avoid_margin: 0.10,
        front_collision: 2.90,
        back_collision: 1.95,
        rule: RewardRule::Paper,
        forbidden: ForbiddenSequences::none(),
    };

    fn front(sum: f32) -> Situation {
        [
            sum / 6.0,
            sum / 6.0,
            sum / 6.0,
            sum / 6.0,
            sum / 6.0,
            sum / 6.0,
            0.0,
            0.0,
        ]
    }

    fn back(sum: f32) -> Situation {
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, sum / 2.0, sum / 2.0]
    }

    #[test]
    fn defaults_are_the_papers() {
        assert_eq!(RewardConfig::default(), R);
    }

    #[test]
    fn front_collision_threshold_is_strict() {
        assert!(!R.is_collision(&[0.5, 0.5, 0.5, 0.5, 0.5, 0.4, 0.0, 0.0])); // 2.90 exactly
        assert!(R.is_collision(&front(2.95)));
        assert!(!R.is_collision(&front(2.85)));
    }

    #[test]
    fn back_collision_threshold_is_strict() {
        assert!(!R.is_collision(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.95])); // 1.95 exactly
        assert!(R.is_collision(&back(2.0)));
        assert!(!R.is_collision(&back(1.9)));
        // Back readings never add to the front sum and vice versa.
        assert!(!R.is_collision(&[0.45, 0.45, 0.45, 0.45, 0.45, 0.45, 0.9, 0.9]));
    }

    #[test]
    fn avoiding_needs_a_drop_above_the_margin() {
        let before = front(1.0);
        assert_eq!(R.reinforce(&before, &front(0.85)), Reward::Positive);
        assert_eq!(R.reinforce(&before, &front(0.95)), Reward::Zero);
        assert_eq!(R.reinforce(&before, &front(1.2)), Reward::Zero);
        // A drop of exactly 0.10 is not "greater than 0.10".
        let a = [0.5, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let b = [0.5, 0.375, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let c = [0.5, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        assert_eq!(R.reinforce(&a, &b), Reward::Positive);
        assert_eq!(
            R.reinforce(&a, &[0.5, 0.4375, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            Reward::Zero
        );
        assert!((a.iter().sum::<f32>() - c.iter().sum::<f32>() - 0.1).abs() < 1e-6);
    }

    #[test]
    fn collision_wins_over_avoiding() {
        // The sum drops by 0.5 but the front is still above 2.90.
        assert_eq!(R.reinforce(&front(3.5), &front(3.0)), Reward::Negative);
        assert_eq!(R.reinforce(&back(2.5), &back(1.99)), Reward::Negative);
    }

    #[test]
    fn reward_values() {
        assert_eq!(Reward::Negative.value(), -1.0);
        assert_eq!(Reward::Zero.value(), 0.0);
        assert_eq!(Reward::Positive.sign(), 1);
    }
}
