//! Runs of fixed controllers and training of learners, seeded and reproducible.

use qlearn::{Behaviour, Controller, Learner, Observer};

use crate::compare::test_seed;
use crate::drive::frozen_act;
use crate::error::LabError;
use crate::experiment::{RunConfig, RunResult, TrainConfig, TrainResult, draw_start};
use crate::learners::{AnyLearner, LearnerKind};
use crate::observer::{OnLearn, Phase, StepView};
use crate::session::{Session, StepOutcome};
use crate::suite::Episodes;

/// Runs `controller` for `steps` control steps, showing every step to `observer` (phase
/// [`Phase::Run`], no learner; `&mut ()` watches nothing).
pub fn run_controller<O: Observer<StepView, dyn Learner> + ?Sized>(
    config: &RunConfig,
    steps: u32,
    controller: &mut dyn Controller,
    observer: &mut O,
) -> Result<RunResult, O::Error>
where
    O::Error: From<LabError>,
{
    let mut session = config.session()?;
    let mut result = RunResult::new(config.seed, session.pose(), config.record_trace);
    for step in 1..=u64::from(steps) {
        let outcome = session.step(&mut |s| controller.decide(s));
        result.record(&outcome, session.indicators(), config);
        let view = StepView::run(step, outcome, *session.indicators());
        observer.step(&view, None)?;
    }
    observer.end()?;
    Ok(result)
}

/// Trains `learner` for `train.iterations` avoidance moves in the simulator, then tests it for
/// `train.test_moves` avoidance moves with exploration off and learning frozen, continuing
/// from where the learning left the robot; with a [`RunConfig::test_arena`], the test starts
/// afresh there instead, from one of its start poses drawn from the seed (in a session seeded
/// from the run's seed, like a compare test's). Every control step of both phases is shown to
/// `observer` (a progress bar, a recording), with the learner after the step's learning update.
pub fn train<L: Learner + ?Sized, O: Observer<StepView, L> + ?Sized>(
    config: &RunConfig,
    learner: &mut L,
    train: &TrainConfig,
    observer: &mut O,
) -> Result<TrainResult, O::Error>
where
    O::Error: From<LabError>,
{
    let mut episodes = Episodes::new(config);
    let mut session = match episodes.next(config)? {
        Some(first) => first.session(config)?,
        None => config.session()?,
    };
    let mut learning = RunResult::counting(config, session.pose());
    let mut updates = 0u64;
    let limit = u64::from(train.iterations) * u64::from(train.max_steps_per_move) + 1_000;
    let mut steps = 0u64;
    let mut reflex = 0u32;
    while session.indicators().avoidance_moves < train.iterations && steps < limit {
        if episodes.due(session.indicators().avoidance_moves)
            && let Some(next) = episodes.next(config)?
        {
            next.relocate(config, &mut session)?;
        }
        let before = reflex;
        let outcome = session.step(&mut |s| {
            reflex += u32::from(learner.reflex_acts(s));
            learner.act(s, true)
        });
        steps += 1;
        let learned = outcome.behaviour == Behaviour::Avoidance;
        if learned {
            updates += u64::from(learner.learn(&outcome.experience()));
        }
        learning.record(&outcome, session.indicators(), config);
        let view = StepView {
            phase: Phase::Learning,
            step: steps,
            outcome,
            indicators: *session.indicators(),
            updates,
            learned,
            explore: true,
            reflex: learning.reflex_moves.map(|_| reflex > before),
        };
        observer.step(&view, Some(&*learner))?;
    }
    let memory = learner.memory();
    if let Some(n) = &mut learning.reflex_moves {
        *n = reflex;
    }
    session.reset_indicators();
    if config.test_arena.is_some() || !config.train_arenas.is_empty() {
        let arena = config.tested_in();
        session = Session::new(
            arena,
            config.sim.clone(),
            config.arbiter,
            config.reward,
            draw_start(arena, "test-arena", config.seed)?,
            test_seed(config.seed, 0),
        )
        .map_err(LabError::from)?;
    }
    let mut test = RunResult::counting(config, session.pose());
    let limit = u64::from(train.test_moves) * u64::from(train.max_steps_per_move) + 1_000;
    let mut test_steps = 0u64;
    let mut reflex = 0u32;
    while session.indicators().avoidance_moves < train.test_moves && test_steps < limit {
        let before = reflex;
        let outcome = session.step(&mut |s| frozen_act(config, &mut *learner, s, &mut reflex));
        test_steps += 1;
        test.record(&outcome, session.indicators(), config);
        let view = StepView {
            phase: Phase::Test,
            step: steps + test_steps,
            outcome,
            indicators: *session.indicators(),
            updates,
            learned: false,
            explore: false,
            reflex: test.reflex_moves.map(|_| reflex > before),
        };
        observer.step(&view, Some(&*learner))?;
    }
    if let Some(n) = &mut test.reflex_moves {
        *n = reflex;
    }
    observer.end()?;
    Ok(TrainResult {
        learning,
        test,
        updates,
        memory,
    })
}

/// Runs a trained `learner` greedily (exploration off, no learning) for `steps` control steps,
/// showing every step to `observer` (phase [`Phase::Run`]).
pub fn run_learner<L: Learner + ?Sized, O: Observer<StepView, L> + ?Sized>(
    config: &RunConfig,
    steps: u32,
    learner: &mut L,
    observer: &mut O,
) -> Result<RunResult, O::Error>
where
    O::Error: From<LabError>,
{
    let mut session = config.session()?;
    let mut result = RunResult::counting(config, session.pose());
    let mut reflex = 0u32;
    for step in 1..=u64::from(steps) {
        let before = reflex;
        let outcome = session.step(&mut |s| frozen_act(config, &mut *learner, s, &mut reflex));
        result.record(&outcome, session.indicators(), config);
        let mut view = StepView::run(step, outcome, *session.indicators());
        view.reflex = result.reflex_moves.map(|_| reflex > before);
        observer.step(&view, Some(&*learner))?;
    }
    if let Some(n) = &mut result.reflex_moves {
        *n = reflex;
    }
    observer.end()?;
    Ok(result)
}

/// Trains a fresh `kind` learner once per seed, in parallel over the machine's cores. The
/// results come back in seed order and do not depend on the number of threads: each run owns
/// its simulator and learner, seeded from its own seed.
pub fn train_many(
    base: &RunConfig,
    kind: LearnerKind,
    seeds: &[u64],
    train_config: &TrainConfig,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<(AnyLearner, TrainResult)>, LabError> {
    use rayon::prelude::*;
    seeds
        .par_iter()
        .map(|&seed| {
            let mut config = base.clone();
            config.seed = seed;
            let mut learner = config.build_learner(kind, seed, train_config.iterations);
            let mut ticks = OnLearn(|_: &AnyLearner, _: &StepOutcome| progress());
            let result = train(&config, &mut learner, train_config, &mut ticks)?;
            Ok((learner, result))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use khepera_sim::Arena;

    #[test]
    fn learning_goes_through_the_arenas_and_tests_in_the_test_arena() {
        let mut config = RunConfig::new(Arena::resolve("table").unwrap(), 3);
        config.train_arenas = ["gen:clutter:1", "gen:pillars:2"]
            .iter()
            .map(|n| Arena::resolve(n).unwrap())
            .collect();
        config.record_trace = true;
        let train = TrainConfig {
            iterations: 200,
            test_moves: 30,
            ..Default::default()
        };
        let mut learner = config.build_learner(LearnerKind::Qtable, 3, train.iterations);
        let r = super::train(&config, &mut learner, &train, &mut ()).unwrap();
        assert_eq!(r.learning.indicators.avoidance_moves, 200);
        // The test starts at one of the table's start poses.
        let first = r.test.trace[0];
        let table = Arena::resolve("table").unwrap();
        assert!(
            table
                .starts
                .iter()
                .any(|s| (s.x, s.y) == (first.x, first.y))
        );
        // The learning trace leaves the first arena: a jump to another start.
        let jumps = r
            .learning
            .trace
            .windows(2)
            .filter(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y) > 50.0);
        assert!(jumps.count() >= 1);
    }
}
