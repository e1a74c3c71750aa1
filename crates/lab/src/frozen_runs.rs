//! Long frozen runs from every start pose of an arena: the criterion's test sessions (the same
//! session seeds and start poses as [`crate::compare::test_frozen`]'s), driven for more
//! avoidance moves and never cut short, so that a robot stuck against an obstacle counts with
//! every collision of the rest of its run.

use std::ops::ControlFlow::Continue;

use khepera_sim::Arena;
use qlearn::{Controller, Span};

use crate::compare::{Pooled, test_seed};
use crate::drive::drive;
use crate::error::LabError;
use crate::experiment::{ControllerKind, RunConfig};
use crate::learners::AnyLearner;

/// Control steps allowed per requested avoidance move (as the criterion's tests): only a run
/// that stopped far from every obstacle reaches it.
pub const MAX_STEPS_PER_MOVE: u32 = 50;

/// Drives `controller_for(start index)` from each start pose of `arena` in the sessions of the
/// criterion's tests of `seed` (its sensor noise and reinforcement function from `base`), for
/// the longest of `lengths` avoidance moves. Returns, for each length, the indicators pooled
/// over the starts as a test of that length would have left them (its own step limit, 50
/// steps per move + 1,000, included): the first 50 moves of a 300-move run are the criterion's
/// 50-move test.
pub fn frozen_runs<'c>(
    base: &RunConfig,
    arena: &Arena,
    seed: u64,
    lengths: &[u32],
    controller_for: &mut dyn FnMut(usize) -> Box<dyn Controller + 'c>,
) -> Result<Vec<Pooled>, LabError> {
    let limit = |moves: u32| Span::moves(moves, MAX_STEPS_PER_MOVE);
    let longest = lengths.iter().copied().max().unwrap_or(0);
    let mut pooled = vec![Pooled::default(); lengths.len()];
    for (index, &start) in arena.starts.iter().enumerate() {
        let mut session = base.session_in(arena, start, test_seed(seed, index))?;
        let mut controller = controller_for(index);
        let mut done: Vec<Option<qlearn::Indicators>> = vec![None; lengths.len()];
        drive(&mut session, limit(longest), &mut 0, |session, steps| {
            let i = session.step(&mut |s| controller.decide(s)).indicators;
            for (k, &moves) in lengths.iter().enumerate() {
                if done[k].is_none() && limit(moves).over(i.avoidance_moves, steps) {
                    done[k] = Some(i);
                }
            }
            Ok::<_, LabError>(Continue(()))
        })?;
        let last = *session.indicators();
        for (p, d) in pooled.iter_mut().zip(done) {
            p.add(&d.unwrap_or(last), 0.0);
        }
    }
    Ok(pooled)
}

/// [`frozen_runs`] of a frozen clone of `learner` from each start pose (exploration off, no
/// learning).
pub fn frozen_learner_runs(
    base: &RunConfig,
    arena: &Arena,
    seed: u64,
    lengths: &[u32],
    learner: &AnyLearner,
) -> Result<Vec<Pooled>, LabError> {
    frozen_runs(base, arena, seed, lengths, &mut |_| {
        Box::new(Frozen(learner.clone())) as Box<dyn Controller>
    })
}

/// [`frozen_runs`] of a fixed controller, seeded per start as a comparison's references are.
pub fn controller_runs(
    base: &RunConfig,
    arena: &Arena,
    seed: u64,
    lengths: &[u32],
    kind: ControllerKind,
) -> Result<Vec<Pooled>, LabError> {
    frozen_runs(base, arena, seed, lengths, &mut |index| {
        kind.build_with(test_seed(seed, index), &base.readings)
    })
}

/// A frozen learner as a controller.
struct Frozen(AnyLearner);

impl Controller for Frozen {
    fn decide(&mut self, situation: &qlearn::Situation) -> qlearn::WheelCommand {
        use qlearn::Learner;
        self.0.act(situation, false)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compare::{CompareConfig, test_frozen};
    use crate::learners::LearnerKind;

    #[test]
    fn the_first_fifty_moves_are_the_criterion_s_test() {
        let a4 = Arena::resolve("a4").unwrap();
        let base = RunConfig::new(a4.clone(), 2);
        let learner = base.build_learner(LearnerKind::Qtable, 2, 100);
        let runs = frozen_learner_runs(&base, &a4, 2, &[50, 120], &learner).unwrap();
        let (test, _) = test_frozen(&base, 2, &CompareConfig::default(), &learner).unwrap();
        assert_eq!(runs[0].negative, test.negative);
        assert_eq!(runs[0].positive, test.positive);
        assert_eq!(runs[0].avoidance_moves, test.avoidance_moves);
        assert_eq!(runs[0].distance_mm, test.distance_mm);
        assert!(runs[1].avoidance_moves > runs[0].avoidance_moves);
    }
}
