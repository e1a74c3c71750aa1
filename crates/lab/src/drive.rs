//! What the experiment loops share around the step kernel.

use qlearn::{Learner, Situation, WheelCommand};

use crate::experiment::RunConfig;

/// A frozen learner's move in `situation` (exploration off): relieved by its reflex, counted
/// in `reflex`, unless the tests are of the learner alone ([`RunConfig::test_reflex`]).
pub fn frozen_act<L: Learner + ?Sized>(
    config: &RunConfig,
    learner: &mut L,
    situation: &Situation,
    reflex: &mut u32,
) -> WheelCommand {
    if config.test_reflex {
        *reflex += u32::from(learner.reflex_acts(situation));
        learner.act(situation, false)
    } else {
        learner.act_alone(situation, false)
    }
}
