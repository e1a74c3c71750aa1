//! The one loop around the step kernel: every phase of every experiment (a run, learning,
//! a test, a criterion test, a suite's or a long frozen run) is [`drive`]n, step by step,
//! until its [`Span`] is over. What a step does (learn or not, which avoidance module) is the
//! caller's [`Session::step`] or [`Session::learn`]; the kernel learns from the avoidance moves
//! only and counts the updates ([`qlearn::Episode::learn`]).

use std::ops::ControlFlow;

use qlearn::{Learner, Situation, Span, WheelCommand};

use crate::experiment::RunConfig;
use crate::session::Session;

/// Drives `session` until `span` is over: `step(session, n)` makes the phase's `n`-th control
/// step (1-based; `steps`, the phase's count, already includes it) and says whether to go on.
/// The phase is over once its avoidance moves (the session's indicators') reach `span.moves`
/// or `steps` reaches `span.max_steps`, or when `step` breaks.
pub fn drive<E>(
    session: &mut Session,
    span: Span,
    steps: &mut u64,
    mut step: impl FnMut(&mut Session, u64) -> Result<ControlFlow<()>, E>,
) -> Result<(), E> {
    while !span.over(session.indicators().avoidance_moves, *steps) {
        *steps += 1;
        if step(session, *steps)?.is_break() {
            break;
        }
    }
    Ok(())
}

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
