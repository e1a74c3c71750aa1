//! What the learners' unit tests share.

use qlearn::{Experience, Learner, Reward, Situation, WheelCommand};

/// The experience of `action` in `situation`, reinforced `reward`, that stays in `situation`.
pub fn experience(situation: Situation, action: WheelCommand, reward: Reward) -> Experience {
    Experience {
        situation,
        action,
        reward,
        next: situation,
    }
}

/// `moves` moves of `learner` in `situation` (exploring), each staying there, rewarded when
/// `good` accepts the action and punished otherwise.
pub fn reward_only(
    learner: &mut impl Learner,
    situation: Situation,
    moves: u32,
    good: impl Fn(WheelCommand) -> bool,
) {
    for _ in 0..moves {
        let a = learner.act(&situation, true);
        let r = if good(a) {
            Reward::Positive
        } else {
            Reward::Negative
        };
        learner.learn(&experience(situation, a, r));
    }
}
