//! Recording a seeded run: [`khepera_lab::experiment`]'s own loops with a [`RecordingObserver`]
//! observer attached, so a recorded run is the run the experiment functions make with the same
//! configuration, step for step, and returns the same result.

use std::io::{Seek, Write};

use khepera_lab::experiment::{RunConfig, RunResult, TrainConfig, TrainResult};
use khepera_lab::observer::StepView;
use khepera_lab::runs::{run_controller, run_learner};
use khepera_sim::Pose;
use qlearn::{Controller, Learner, Observer};

use crate::{Error, Phase, Recorder, ScoredMove};

/// An [`Observer`] that writes every step of an experiment loop to a [`Recorder`] through
/// the recording's one adapter ([`Recorder::record_move`]), the learner's state included.
pub struct RecordingObserver<'r, W: Write + Seek> {
    recorder: &'r mut Recorder<W>,
    name: &'r str,
}

impl<'r, W: Write + Seek> RecordingObserver<'r, W> {
    /// Records a run starting at `start` into `recorder` (the start first, at time 0), naming
    /// the learner or controller `name` on `/step.learner`. The start of a seeded run is
    /// [`RunConfig::placed_start`].
    pub fn new(recorder: &'r mut Recorder<W>, name: &'r str, start: &Pose) -> Result<Self, Error> {
        recorder.record_start(0, Some(start))?;
        Ok(Self::watching(recorder, name))
    }

    /// Records the seeded run `config` into `recorder`, from its start
    /// ([`RunConfig::placed_start`]), naming the learner or controller `name`.
    pub fn of_run(
        recorder: &'r mut Recorder<W>,
        name: &'r str,
        config: &RunConfig,
    ) -> Result<Self, Error> {
        Self::new(recorder, name, &config.placed_start()?)
    }

    /// Goes on recording into `recorder`, whose start is recorded already (an observer made
    /// again for each step, say).
    pub fn watching(recorder: &'r mut Recorder<W>, name: &'r str) -> Self {
        Self { recorder, name }
    }
}

impl<L: Learner + ?Sized, W: Write + Seek> Observer<StepView, L> for RecordingObserver<'_, W> {
    type Error = Error;

    fn step(&mut self, view: &StepView, learner: Option<&L>) -> Result<(), Error> {
        let outcome = &view.outcome;
        let scored = ScoredMove {
            end_ns: view.step * self.recorder.step_ns(),
            situation: &outcome.done.situation,
            command: outcome.done.command,
            behaviour: outcome.done.behaviour,
            reflex: view.reflex,
            reward: outcome.reward,
            pose: Some(&view.pose),
            indicators: &outcome.indicators,
            phase: phase(view.phase),
            updates: outcome.updates,
            explore: view.explore,
        };
        self.recorder.record_move(&scored, self.name, learner)
    }
}

/// The recorded phase of an experiment loop's phase.
fn phase(phase: khepera_lab::observer::Phase) -> Phase {
    match phase {
        khepera_lab::observer::Phase::Run => Phase::Run,
        khepera_lab::observer::Phase::Learning => Phase::Learning,
        khepera_lab::observer::Phase::Test => Phase::Test,
    }
}

/// [`khepera_lab::runs::run_controller`], recorded: `controller` (named `name` on
/// `/step.learner`) for `steps` control steps.
pub fn record_controller<W: Write + Seek>(
    config: &RunConfig,
    steps: u32,
    controller: &mut dyn Controller,
    name: &str,
    recorder: &mut Recorder<W>,
) -> Result<RunResult, Error> {
    run_controller(
        config,
        steps,
        controller,
        &mut RecordingObserver::of_run(recorder, name, config)?,
    )
}

/// [`khepera_lab::runs::run_learner`], recorded: a trained `learner` run greedily.
pub fn record_learner<L: Learner + ?Sized, W: Write + Seek>(
    config: &RunConfig,
    steps: u32,
    learner: &mut L,
    name: &str,
    recorder: &mut Recorder<W>,
) -> Result<RunResult, Error> {
    run_learner(
        config,
        steps,
        learner,
        &mut RecordingObserver::of_run(recorder, name, config)?,
    )
}

/// [`khepera_lab::runs::train`], recorded: the learning phase, then the test (the
/// indicators restart at the test, as in `train`; `/step.learner` tells the phase).
pub fn record_training<L: Learner + ?Sized, W: Write + Seek>(
    config: &RunConfig,
    learner: &mut L,
    train: &TrainConfig,
    name: &str,
    recorder: &mut Recorder<W>,
) -> Result<TrainResult, Error> {
    khepera_lab::runs::train(
        config,
        learner,
        train,
        &mut RecordingObserver::of_run(recorder, name, config)?,
    )
}
