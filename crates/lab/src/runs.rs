//! Runs of fixed controllers and training of learners, seeded and reproducible.

use std::ops::ControlFlow::Continue;

use qlearn::{Controller, Learner, Observer, Span, StepOutcome};

use crate::compare::test_seed;
use crate::drive::{drive, frozen_act};
use crate::error::LabError;
use crate::experiment::{RunConfig, RunResult, TrainConfig, TrainResult, draw_start};
use crate::learners::{AnyLearner, LearnerKind};
use crate::observer::{OnLearn, StepView};

use crate::suite::Episodes;

/// Runs `controller` for `steps` control steps, showing every step to `observer` (phase
/// [`Phase::Run`](crate::observer::Phase::Run), no learner; `&mut ()` watches nothing).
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
    drive::<O::Error>(
        &mut session,
        Span::steps(u64::from(steps)),
        &mut 0,
        |session, step| {
            let outcome = session.step(&mut |s| controller.decide(s));
            result.record(&outcome, session.pose(), config);
            observer.step(&StepView::run(step, outcome, session.pose()), None)?;
            Ok(Continue(()))
        },
    )?;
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
    let mut steps = 0u64;
    let mut reflex = 0u32;
    let span = Span::moves(train.iterations, train.max_steps_per_move);
    drive::<O::Error>(&mut session, span, &mut steps, |session, step| {
        if episodes.due(session.indicators().avoidance_moves)
            && let Some(next) = episodes.next(config)?
        {
            next.relocate(config, session)?;
        }
        let before = reflex;
        let outcome = session.learn(&mut *learner, &mut |l, s| {
            reflex += u32::from(l.reflex_acts(s));
            l.act(s, true)
        });
        learning.record(&outcome, session.pose(), config);
        let view = StepView::learning(
            step,
            outcome,
            session.pose(),
            learning.reflex_moves.map(|_| reflex > before),
        );
        observer.step(&view, Some(&*learner))?;
        Ok(Continue(()))
    })?;
    let updates = session.updates();
    let memory = learner.memory();
    if let Some(n) = &mut learning.reflex_moves {
        *n = reflex;
    }
    if config.test_arena.is_some() || !config.train_arenas.is_empty() {
        let arena = config.tested_in();
        let start = draw_start(arena, "test-arena", config.seed)?;
        session
            .relocate(arena, config.sim.clone(), start, test_seed(config.seed, 0))
            .map_err(LabError::from)?;
        session.new_phase();
    } else {
        session.reset_indicators();
    }
    let mut test = RunResult::counting(config, session.pose());
    let mut reflex = 0u32;
    let span = Span::moves(train.test_moves, train.max_steps_per_move);
    drive::<O::Error>(&mut session, span, &mut 0, |session, test_step| {
        let before = reflex;
        let outcome = session.step(&mut |s| frozen_act(config, &mut *learner, s, &mut reflex));
        test.record(&outcome, session.pose(), config);
        let view = StepView::test(
            steps + test_step,
            outcome,
            session.pose(),
            test.reflex_moves.map(|_| reflex > before),
        );
        observer.step(&view, Some(&*learner))?;
        Ok(Continue(()))
    })?;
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
/// showing every step to `observer` (phase [`Phase::Run`](crate::observer::Phase::Run)).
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
    drive::<O::Error>(
        &mut session,
        Span::steps(u64::from(steps)),
        &mut 0,
        |session, step| {
            let before = reflex;
            let outcome = session.step(&mut |s| frozen_act(config, &mut *learner, s, &mut reflex));
            result.record(&outcome, session.pose(), config);
            let mut view = StepView::run(step, outcome, session.pose());
            view.reflex = result.reflex_moves.map(|_| reflex > before);
            observer.step(&view, Some(&*learner))?;
            Ok(Continue(()))
        },
    )?;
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
