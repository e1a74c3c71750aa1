//! Recording a seeded run by running it through [`Session`] with the recorder attached.
//!
//! These loops are step for step those of [`khepera_lab::experiment`] ([`run_controller`],
//! [`run_learner`], [`train`]): same session, same start pose, same seeded streams, same order
//! of calls. Runs are deterministic per seed, so a recorded run is bit-identical to the run the
//! experiment functions make with the same configuration, and returns the same result (the
//! tests check it). If the experiment loops change, these must change with them (or the loops
//! grow an observer hook, which would make this module a thin adapter).
//!
//! [`run_controller`]: khepera_lab::experiment::run_controller
//! [`run_learner`]: khepera_lab::experiment::run_learner
//! [`train`]: khepera_lab::experiment::train

use std::io::{Seek, Write};

use khepera_lab::experiment::{CurvePoint, RunConfig, RunResult, TrainConfig, TrainResult};
use khepera_lab::{LabError, Session, StepOutcome};
use qlearn::{Behaviour, Controller, Experience, Learner};

use crate::{Error, LearnerState, Phase, Recorder};

fn session(config: &RunConfig) -> Result<Session, Error> {
    Ok(Session::new(
        &config.arena,
        config.sim.clone(),
        config.arbiter,
        config.reward,
        config.start_pose()?,
        config.seed,
    )
    .map_err(LabError::from)?)
}

fn new_result(config: &RunConfig, session: &Session) -> RunResult {
    RunResult {
        seed: config.seed,
        indicators: *session.indicators(),
        curve: Vec::new(),
        trace: if config.record_trace {
            vec![session.pose()]
        } else {
            Vec::new()
        },
    }
}

fn push(result: &mut RunResult, outcome: &StepOutcome, session: &Session, record_trace: bool) {
    if outcome.behaviour == Behaviour::Avoidance {
        result.curve.push(CurvePoint::from(session.indicators()));
    }
    if record_trace {
        result.trace.push(outcome.pose);
    }
    result.indicators = *session.indicators();
}

/// Robot time at the end of control step `k` (1-based), s.
fn time_s<W: Write + Seek>(recorder: &Recorder<W>, k: u64) -> f64 {
    (k * recorder.step_ns()) as f64 / 1e9
}

/// [`khepera_lab::experiment::run_controller`], recorded: `controller` (named `name` on
/// `/learner`) for `steps` control steps.
pub fn record_controller<W: Write + Seek>(
    config: &RunConfig,
    steps: u32,
    controller: &mut dyn Controller,
    name: &str,
    recorder: &mut Recorder<W>,
) -> Result<RunResult, Error> {
    let mut session = session(config)?;
    let mut result = new_result(config, &session);
    recorder.record_start(0.0, &session.pose())?;
    let state = LearnerState::fixed(name);
    for k in 1..=u64::from(steps) {
        let outcome = session.step(&mut |s| controller.decide(s));
        recorder.record_step(time_s(recorder, k), &outcome, session.indicators(), &state)?;
        push(&mut result, &outcome, &session, config.record_trace);
    }
    Ok(result)
}

/// [`khepera_lab::experiment::run_learner`], recorded: a trained `learner` run greedily.
pub fn record_learner<L: Learner + ?Sized, W: Write + Seek>(
    config: &RunConfig,
    steps: u32,
    learner: &mut L,
    name: &str,
    recorder: &mut Recorder<W>,
) -> Result<RunResult, Error> {
    let mut session = session(config)?;
    let mut result = new_result(config, &session);
    recorder.record_start(0.0, &session.pose())?;
    for k in 1..=u64::from(steps) {
        let outcome = session.step(&mut |s| learner.act(s, false));
        let state = LearnerState {
            iterations: learner.iterations(),
            ..LearnerState::fixed(name)
        };
        recorder.record_step(time_s(recorder, k), &outcome, session.indicators(), &state)?;
        push(&mut result, &outcome, &session, config.record_trace);
    }
    Ok(result)
}

/// [`khepera_lab::experiment::train`], recorded: the learning phase, then the test (the
/// indicators restart at the test, as in `train`; `/learner` tells the phase).
pub fn record_training<L: Learner + ?Sized, W: Write + Seek>(
    config: &RunConfig,
    learner: &mut L,
    train: &TrainConfig,
    name: &str,
    recorder: &mut Recorder<W>,
) -> Result<TrainResult, Error> {
    let mut session = session(config)?;
    let record = config.record_trace;
    let mut learning = new_result(config, &session);
    recorder.record_start(0.0, &session.pose())?;
    let mut updates = 0u64;
    let mut k = 0u64;
    let limit = u64::from(train.iterations) * u64::from(train.max_steps_per_move) + 1_000;
    let mut steps = 0u64;
    while session.indicators().avoidance_moves < train.iterations && steps < limit {
        let outcome = session.step(&mut |s| learner.act(s, true));
        steps += 1;
        if outcome.behaviour == Behaviour::Avoidance {
            updates += u64::from(learner.learn(&Experience {
                situation: outcome.situation,
                action: outcome.command,
                reward: outcome.reward,
                next: outcome.next,
            }));
        }
        k += 1;
        let state = LearnerState {
            name,
            phase: Phase::Learning,
            iterations: learner.iterations(),
            updates,
            explore: true,
            q_value: None,
            winner: None,
        };
        recorder.record_step(time_s(recorder, k), &outcome, session.indicators(), &state)?;
        push(&mut learning, &outcome, &session, record);
    }
    let memory = learner.memory();
    session.reset_indicators();
    let mut test = new_result(config, &session);
    let limit = u64::from(train.test_moves) * u64::from(train.max_steps_per_move) + 1_000;
    let mut steps = 0u64;
    while session.indicators().avoidance_moves < train.test_moves && steps < limit {
        let outcome = session.step(&mut |s| learner.act(s, false));
        steps += 1;
        k += 1;
        let state = LearnerState {
            name,
            phase: Phase::Test,
            iterations: learner.iterations(),
            updates,
            explore: false,
            q_value: None,
            winner: None,
        };
        recorder.record_step(time_s(recorder, k), &outcome, session.indicators(), &state)?;
        push(&mut test, &outcome, &session, record);
    }
    Ok(TrainResult {
        learning,
        test,
        updates,
        memory,
    })
}
