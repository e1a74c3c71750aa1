//! Watching the experiment loops step by step: recordings, per-neurone Q curves, anything that
//! needs every control step without a second copy of the loops.

use khepera_sim::Pose;
use qlearn::Indicators;
use serde::Serialize;

use crate::error::LabError;
use crate::session::StepOutcome;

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

/// One control step as an experiment loop made it.
#[derive(Debug, Clone, Copy)]
pub struct StepView<'a> {
    /// The phase the step belongs to.
    pub phase: Phase,
    /// Control steps made so far in the whole run, this one included (1-based): the step ends
    /// at robot time `step · control_step_s`. It does not restart at the test.
    pub step: u64,
    /// What the step did.
    pub outcome: &'a StepOutcome,
    /// The running indicators after the step (they restart at the test).
    pub indicators: &'a Indicators,
    /// Learning updates made so far (hypothetical and generalised ones included).
    pub updates: u64,
    /// Whether the learner learned from this step (an avoidance move while learning).
    pub learned: bool,
    /// Whether the command was chosen with exploration on.
    pub explore: bool,
}

impl<'a> StepView<'a> {
    /// A step of a run without learning: a fixed controller's or a frozen model's
    /// ([`Phase::Run`], no update, no exploration).
    pub fn run(step: u64, outcome: &'a StepOutcome, indicators: &'a Indicators) -> Self {
        Self {
            phase: Phase::Run,
            step,
            outcome,
            indicators,
            updates: 0,
            learned: false,
            explore: false,
        }
    }
}

/// Something that watches every control step of [`crate::experiment`]'s loops.
///
/// `L` is the learner type the loop drives; a fixed-controller run passes no learner. The
/// learner is passed after the step's learning update, so what it reports (e.g.
/// [`qlearn::Learner::assess`]) already includes the step.
pub trait Observer<L: ?Sized> {
    /// What watching can fail with; the loops stop at the first error and return it.
    type Error: From<LabError>;

    /// Called once before the first step with the start pose.
    fn start(&mut self, pose: &Pose) -> Result<(), Self::Error> {
        let _ = pose;
        Ok(())
    }

    /// Called after every control step.
    fn step(&mut self, view: &StepView<'_>, learner: Option<&L>) -> Result<(), Self::Error>;

    /// Called once after the last step of a run that did not fail (an observer that owns a
    /// file completes it here).
    fn end(&mut self) -> Result<(), Self::Error> {
        Ok(())
    }
}

/// An observer lent to a run (so that its owner can read it afterwards).
impl<L: ?Sized, O: Observer<L> + ?Sized> Observer<L> for &mut O {
    type Error = O::Error;

    fn start(&mut self, pose: &Pose) -> Result<(), O::Error> {
        (**self).start(pose)
    }

    fn step(&mut self, view: &StepView<'_>, learner: Option<&L>) -> Result<(), O::Error> {
        (**self).step(view, learner)
    }

    fn end(&mut self) -> Result<(), O::Error> {
        (**self).end()
    }
}

/// Two observers watching the same run (a recording and a figure's curves, say), the first's
/// error type reporting both.
impl<L: ?Sized, A: Observer<L>, B: Observer<L>> Observer<L> for (A, B)
where
    A::Error: From<B::Error>,
{
    type Error = A::Error;

    fn start(&mut self, pose: &Pose) -> Result<(), A::Error> {
        self.0.start(pose)?;
        Ok(self.1.start(pose)?)
    }

    fn step(&mut self, view: &StepView<'_>, learner: Option<&L>) -> Result<(), A::Error> {
        self.0.step(view, learner)?;
        Ok(self.1.step(view, learner)?)
    }

    fn end(&mut self) -> Result<(), A::Error> {
        self.0.end()?;
        Ok(self.1.end()?)
    }
}

/// Watches nothing: the plain experiment functions.
#[derive(Debug, Clone, Copy, Default)]
pub struct Unobserved;

impl<L: ?Sized> Observer<L> for Unobserved {
    type Error = LabError;

    fn step(&mut self, _: &StepView<'_>, _: Option<&L>) -> Result<(), LabError> {
        Ok(())
    }
}

/// A closure as an observer of the learning moves only (`train --record-q`'s figure 43 and 44
/// curves): called with the learner after each learning update.
pub struct OnLearn<F>(pub F);

impl<L: ?Sized, F: FnMut(&L, &StepOutcome)> Observer<L> for OnLearn<F> {
    type Error = LabError;

    fn step(&mut self, view: &StepView<'_>, learner: Option<&L>) -> Result<(), LabError> {
        if let (true, Some(learner)) = (view.learned, learner) {
            (self.0)(learner, view.outcome);
        }
        Ok(())
    }
}
