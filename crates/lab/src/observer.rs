//! What the experiment loops show an [`Observer`] of each control step: recordings,
//! per-neurone Q curves, progress bars, anything that needs every step without a second copy
//! of the loops.

use khepera_sim::Pose;
use qlearn::{Observer, StepOutcome};
use serde::Serialize;

use crate::error::LabError;

/// Which part of a run a step belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Phase {
    /// A fixed controller or a frozen model.
    Run,
    /// Learning (exploration on, learning from avoidance moves).
    Learning,
    /// The test after learning (exploration off, learning frozen).
    Test,
}

/// One control step as an experiment loop made it: what [`crate::runs`]'s loops show
/// their observer (an `impl Observer<StepView, L>`, `L` the learner type the loop drives; a
/// fixed-controller run passes no learner).
#[derive(Debug, Clone, Copy)]
pub struct StepView {
    /// The phase the step belongs to.
    pub phase: Phase,
    /// Control steps made so far in the whole run, this one included (1-based): the step ends
    /// at robot time `step · control_step_s`. It does not restart at the test.
    pub step: u64,
    /// What the step did (its indicators restart at the test; its updates do not).
    pub outcome: StepOutcome,
    /// The robot's pose after the step.
    pub pose: Pose,
    /// Whether the command was chosen with exploration on.
    pub explore: bool,
    /// With a reflex relieving the learner ([`crate::experiment::RunConfig::reflexes`]):
    /// whether the reflex, not the learner, chose this step's move
    /// ([`qlearn::Learner::reflex_acts`], counted as the run's `reflex_moves` count it; false
    /// for a forward move and in a test of the learner alone). None without a reflex.
    pub reflex: Option<bool>,
}

impl StepView {
    /// A step of a run without learning: a fixed controller's or a frozen model's
    /// ([`Phase::Run`], no update, no exploration).
    pub fn run(step: u64, outcome: StepOutcome, pose: Pose) -> Self {
        Self::of(Phase::Run, step, outcome, pose, None)
    }

    /// A learning step ([`Phase::Learning`], exploration on).
    pub fn learning(step: u64, outcome: StepOutcome, pose: Pose, reflex: Option<bool>) -> Self {
        Self::of(Phase::Learning, step, outcome, pose, reflex)
    }

    /// A step of the test after learning ([`Phase::Test`], the learner frozen, no
    /// exploration).
    pub fn test(step: u64, outcome: StepOutcome, pose: Pose, reflex: Option<bool>) -> Self {
        Self::of(Phase::Test, step, outcome, pose, reflex)
    }

    /// A step of `phase`: only learning explores.
    fn of(phase: Phase, step: u64, outcome: StepOutcome, pose: Pose, reflex: Option<bool>) -> Self {
        Self {
            phase,
            step,
            outcome,
            pose,
            explore: phase == Phase::Learning,
            reflex,
        }
    }
}

/// Watches nothing: the plain experiment runs.
impl<L: ?Sized> Observer<StepView, L> for () {
    type Error = LabError;

    fn step(&mut self, _: &StepView, _: Option<&L>) -> Result<(), LabError> {
        Ok(())
    }
}

/// A closure as an observer of the learning moves only (a progress bar; `train --record-q`'s
/// figure 43 and 44 curves): called with the learner after each learning update.
pub struct OnLearn<F>(pub F);

impl<L: ?Sized, F: FnMut(&L, &StepOutcome)> Observer<StepView, L> for OnLearn<F> {
    type Error = LabError;

    fn step(&mut self, view: &StepView, learner: Option<&L>) -> Result<(), LabError> {
        if let (true, Some(learner)) = (view.outcome.learned, learner) {
            (self.0)(learner, &view.outcome);
        }
        Ok(())
    }
}
