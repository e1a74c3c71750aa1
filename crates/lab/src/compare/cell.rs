//! One (learner or reference, seed) cell of a comparison: learning with a test every few
//! moves until the criterion passes or the budget is spent.

use std::ops::ControlFlow::{Break, Continue};

use khepera_sim::Pose;
use qlearn::{Controller, Learner, Memory, Observer, Span};
use serde::Serialize;

use super::config::{CompareConfig, Horizon};
use super::criterion::Pooled;
use super::travel_class::TravelClass;
use crate::drive::{drive, frozen_act};
use crate::error::LabError;
use crate::experiment::{ControllerKind, CurvePoint, RunConfig};
use crate::learners::{AnyLearner, LearnerKind};
use crate::observer::StepView;
use crate::session::Session;

/// A row of the comparison: a learner, or a fixed reference controller.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(untagged)]
pub enum Subject {
    /// A learner.
    Learner(LearnerKind),
    /// A fixed controller (no learning), tested with the same protocol.
    Reference(ControllerKind),
}

impl Subject {
    /// The row's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Learner(k) => k.name(),
            Self::Reference(c) => c.name(),
        }
    }
}

/// One (subject, seed) cell.
#[derive(Debug, Clone, Serialize)]
pub struct Cell {
    /// The learner or controller.
    pub subject: Subject,
    /// The run's seed.
    pub seed: u64,
    /// Real learning moves at the first passing test; `None` if no test passed within the
    /// budget (and always `None` for a reference controller).
    pub moves_to_learn: Option<u32>,
    /// Real learning moves made (the budget, or fewer if learned or the step limit was hit).
    pub moves: u32,
    /// Learning updates (`learn()`'s return summed) when learned, or at the end.
    pub updates: u64,
    /// The learner's memory when learned, or at the end (`None` for a reference).
    pub memory: Option<Memory>,
    /// Tests run.
    pub tests: u32,
    /// The pooled indicators of the passing test, or of the last test if none passed (a full
    /// test, never cut short).
    pub after: Pooled,
    /// Whether `after` passes the criterion (for a reference: whether it would).
    pub passed: bool,
    /// The Braitenberg vehicle's mean net forward distance per run in this seed's test (the
    /// same sessions), mm: what the travel requirement is a share of.
    pub reference_mm: f32,
    /// The behaviour class of `after`'s distance curve (figure 47).
    pub class: TravelClass,
    /// Simulated control steps of the cell, learning and tests.
    pub steps: u64,
    /// The indicators after each learning move (kept only with
    /// [`CompareConfig::keep_details`]).
    #[serde(skip)]
    pub curve: Vec<CurvePoint>,
    /// The learner when learned, or at the end (kept only with
    /// [`CompareConfig::keep_details`]).
    #[serde(skip)]
    pub learner: Option<AnyLearner>,
}

impl Cell {
    /// The learning time in robot seconds, if learned.
    pub fn learning_time_s(&self, config: &CompareConfig) -> Option<f64> {
        self.moves_to_learn
            .map(|m| f64::from(m) * config.seconds_per_move)
    }
}

/// A deterministic seed for the test session from start `index` of a run seeded `seed`.
pub fn test_seed(seed: u64, index: usize) -> u64 {
    let mut z = seed ^ (0x7E57_0000_0000_0000 | index as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A fresh test session from start `index` of the test arena.
fn test_session(
    base: &RunConfig,
    seed: u64,
    index: usize,
    start: Pose,
) -> Result<Session, LabError> {
    Ok(base.session_in(base.tested_in(), start, test_seed(seed, index))?)
}

/// Runs the test protocol with `controller_for(start index)` as the avoidance module. With
/// `cut_short`, stops as soon as the criterion can no longer be met (the outcome is then
/// `None`); otherwise runs every start to the end. `watch`, if any, sees the run from the first
/// start pose.
fn run_test<'c>(
    base: &RunConfig,
    seed: u64,
    config: &CompareConfig,
    controller_for: &mut dyn FnMut(usize) -> Box<dyn Controller + 'c>,
    cut_short: bool,
    steps_done: &mut u64,
    mut watch: Option<&mut CellObserver<'_>>,
) -> Result<Option<Pooled>, LabError> {
    let c = &config.criterion;
    let starts = &base.tested_in().starts;
    let pooled_moves = c.test_moves as f32 * starts.len() as f32;
    let span = Span::moves(c.test_moves, config.max_steps_per_move);
    let mut pooled = Pooled::default();
    for (index, &start) in starts.iter().enumerate() {
        let mut session = test_session(base, seed, index, start)?;
        let mut controller = controller_for(index);
        let mut watch = watch.as_deref_mut().filter(|_| index == 0);
        let mut steps = 0u64;
        let mut half_mm = None;
        let mut hopeless = false;
        drive(&mut session, span, &mut steps, |session, step| {
            let outcome = session.step(&mut |s| controller.decide(s));
            let i = &outcome.indicators;
            if half_mm.is_none() && i.avoidance_moves >= Pooled::half_moves(c.test_moves) {
                half_mm = Some(i.distance_mm);
            }
            if let Some(w) = watch.as_deref_mut() {
                w.step(&StepView::run(step, outcome, session.pose()), None)?;
            }
            if cut_short {
                let negative = (pooled.negative + i.negative) as f32;
                let done = (pooled.avoidance_moves + i.avoidance_moves) as f32;
                let unrewarded = done - (pooled.positive + i.positive) as f32;
                // Final L- >= negative / pooled_moves; final L+ <= 1 - unrewarded / pooled_moves
                // (fewer pooled moves, if a run hits its step limit, only raise L- further).
                if negative > c.max_collisions * pooled_moves
                    || 1.0 - unrewarded / pooled_moves < c.min_positive
                {
                    hopeless = true;
                    return Ok(Break(()));
                }
            }
            Ok::<_, LabError>(Continue(()))
        })?;
        *steps_done += steps;
        if hopeless {
            return Ok(None);
        }
        let i = session.indicators();
        pooled.add(i, half_mm.unwrap_or(i.distance_mm));
    }
    Ok(Some(pooled))
}

/// A frozen learner as a controller: greedy, no learning; relieved by its reflex (whose moves
/// it counts) unless the tests are of the learner alone.
struct Frozen<'a> {
    learner: &'a mut AnyLearner,
    base: &'a RunConfig,
    reflex: &'a std::cell::Cell<u32>,
}

impl Controller for Frozen<'_> {
    fn decide(&mut self, situation: &qlearn::Situation) -> qlearn::WheelCommand {
        let mut n = self.reflex.get();
        let command = frozen_act(self.base, self.learner, situation, &mut n);
        self.reflex.set(n);
        command
    }
}

fn test_learner(
    base: &RunConfig,
    seed: u64,
    config: &CompareConfig,
    learner: &AnyLearner,
    cut_short: bool,
    steps: &mut u64,
) -> Result<Option<Pooled>, LabError> {
    // One frozen clone per start, so that no start's test depends on another's.
    let mut clones: Vec<AnyLearner> = (base.tested_in().starts.iter())
        .map(|_| learner.clone())
        .collect();
    let mut iter = clones.iter_mut();
    let reflex = std::cell::Cell::new(0);
    let pooled = run_test(
        base,
        seed,
        config,
        &mut |_| {
            Box::new(Frozen {
                learner: iter.next().expect("one clone per start"),
                base,
                reflex: &reflex,
            })
        },
        cut_short,
        steps,
        None,
    )?;
    let counting = base.reflexes != crate::reflex::Reflex::None;
    Ok(pooled.map(|p| Pooled {
        reflex_moves: counting.then(|| reflex.get()),
        ..p
    }))
}

/// The Braitenberg vehicle's mean net forward distance per run in the test of seed `seed`:
/// the same arena, start poses, session seeds and test length as every cell's test of that
/// seed, so the travel requirement compares the two controllers on the same ground.
pub fn travel_reference(
    base: &RunConfig,
    seed: u64,
    config: &CompareConfig,
) -> Result<f32, LabError> {
    let (pooled, _) = test_controller(base, seed, config, &mut |index| {
        ControllerKind::Braitenberg.build_with(test_seed(seed, index), &base.readings)
    })?;
    Ok(pooled.distance_per_run_mm())
}

/// What watches one cell of a comparison (e.g. its recording); `&mut ()` watches nothing.
pub type CellObserver<'a> = dyn Observer<StepView, AnyLearner, Error = LabError> + Send + 'a;

/// Where the part of cell (`subject`, `seed`) an observer sees starts, as the simulator holds
/// it (see [`RunConfig::placed_start`]): the learning session's start pose for a learner, the
/// test arena's first start pose for a reference.
pub fn watched_start(base: &RunConfig, subject: Subject, seed: u64) -> Result<Pose, LabError> {
    match subject {
        Subject::Learner(_) => RunConfig {
            seed,
            ..base.clone()
        }
        .placed_start(),
        Subject::Reference(_) => base
            .tested_in()
            .starts
            .first()
            .map(|p| p.wrapped())
            .ok_or_else(|| LabError::Config {
                field: "test-arena",
                reason: format!("arena `{}` has no start pose", base.tested_in().name),
            }),
    }
}

/// Learns `kind` from seed `seed` until the criterion passes or the budget is spent, showing
/// `observer` every step of the learning session (the robot's one continuous path; the tests
/// run in sessions of their own and are not shown).
pub fn learner_cell(
    base: &RunConfig,
    kind: LearnerKind,
    seed: u64,
    config: &CompareConfig,
    observer: &mut CellObserver<'_>,
) -> Result<Cell, LabError> {
    let learner = new_learner(base, kind, seed, config);
    learner_cell_from(base, learner, seed, config, observer)
}

/// [`learner_cell`] with the seed's [`travel_reference`] already measured (a comparison
/// measures it once per seed, in the Braitenberg vehicle's cell).
pub(crate) fn learner_cell_against(
    base: &RunConfig,
    kind: LearnerKind,
    seed: u64,
    config: &CompareConfig,
    reference_mm: f32,
    observer: &mut CellObserver<'_>,
) -> Result<Cell, LabError> {
    let learner = new_learner(base, kind, seed, config);
    learn_from(base, learner, seed, config, reference_mm, observer)
}

/// A fresh `kind` learner of seed `seed`, its exploration fading over the comparison's horizon.
fn new_learner(
    base: &RunConfig,
    kind: LearnerKind,
    seed: u64,
    config: &CompareConfig,
) -> AnyLearner {
    let horizon = match config.horizon {
        Horizon::Paper => kind.paper_budget(),
        Horizon::Budget => config.budget,
    };
    base.build_learner(kind, seed, horizon)
}

/// Learns `learner` (built by the caller, e.g. with a configuration of its own) from seed `seed`
/// until the criterion passes or the budget is spent: a cell of `learner`'s kind.
pub fn learner_cell_from(
    base: &RunConfig,
    learner: AnyLearner,
    seed: u64,
    config: &CompareConfig,
    observer: &mut CellObserver<'_>,
) -> Result<Cell, LabError> {
    let reference_mm = travel_reference(base, seed, config)?;
    learn_from(base, learner, seed, config, reference_mm, observer)
}

/// The cell of `learner` against the seed's `reference_mm`, `observer` ended after it.
fn learn_from(
    base: &RunConfig,
    learner: AnyLearner,
    seed: u64,
    config: &CompareConfig,
    reference_mm: f32,
    observer: &mut CellObserver<'_>,
) -> Result<Cell, LabError> {
    let cell = learning(base, learner, seed, config, reference_mm, observer)?;
    observer.end()?;
    Ok(cell)
}

/// [`learn_from`] but the observer's end.
fn learning(
    base: &RunConfig,
    mut learner: AnyLearner,
    seed: u64,
    config: &CompareConfig,
    reference_mm: f32,
    observer: &mut CellObserver<'_>,
) -> Result<Cell, LabError> {
    let kind = learner.kind();
    let mut run = base.clone();
    run.seed = seed;
    let mut session = run.session()?;
    let every = config.criterion.every;
    let limit = Span::moves(config.budget, config.max_steps_per_move);
    let mut learning_steps = 0u64;
    let mut test_steps = 0u64;
    let mut tests = 0u32;
    let mut curve = Vec::new();
    let relieved = base.reflexes != crate::reflex::Reflex::None;
    let (moves, pooled) = loop {
        let moves = session.indicators().avoidance_moves;
        let at_end = limit.over(moves, learning_steps);
        if moves > 0 && (moves % every == 0 || at_end) {
            tests += 1;
            // The last test is never cut short: its indicators are reported.
            if let Some(pooled) =
                test_learner(base, seed, config, &learner, !at_end, &mut test_steps)?
            {
                if config.criterion.passes(&pooled, reference_mm) {
                    break (moves, pooled);
                }
                if at_end {
                    return Ok(finish(
                        kind,
                        seed,
                        None,
                        moves,
                        session.updates(),
                        &learner,
                        tests,
                        (pooled, reference_mm),
                        false,
                        learning_steps + test_steps,
                        curve,
                        config,
                    ));
                }
            }
        }
        if at_end {
            // No learning move at all (a step limit hit before the first avoidance move).
            let pooled = test_learner(base, seed, config, &learner, false, &mut test_steps)?
                .unwrap_or_default();
            let passed = config.criterion.passes(&pooled, reference_mm);
            return Ok(finish(
                kind,
                seed,
                passed.then_some(moves),
                moves,
                session.updates(),
                &learner,
                tests + 1,
                (pooled, reference_mm),
                passed,
                learning_steps + test_steps,
                curve,
                config,
            ));
        }
        // Learn until the next avoidance move.
        let next = Span {
            moves: moves + 1,
            ..limit
        };
        drive(&mut session, next, &mut learning_steps, |session, step| {
            let mut chose = false;
            let outcome = session.learn(&mut learner, &mut |l, s| {
                chose = relieved && l.reflex_acts(s);
                l.act(s, true)
            });
            if outcome.learned && config.keep_details {
                curve.push(CurvePoint::from(&outcome.indicators));
            }
            let view = StepView::learning(step, outcome, session.pose(), relieved.then_some(chose));
            observer.step(&view, Some(&learner))?;
            Ok::<_, LabError>(Continue(()))
        })?;
    };
    Ok(finish(
        kind,
        seed,
        Some(moves),
        moves,
        session.updates(),
        &learner,
        tests,
        (pooled, reference_mm),
        true,
        learning_steps + test_steps,
        curve,
        config,
    ))
}

#[allow(clippy::too_many_arguments)]
fn finish(
    kind: LearnerKind,
    seed: u64,
    moves_to_learn: Option<u32>,
    moves: u32,
    updates: u64,
    learner: &AnyLearner,
    tests: u32,
    (after, reference_mm): (Pooled, f32),
    passed: bool,
    steps: u64,
    curve: Vec<CurvePoint>,
    config: &CompareConfig,
) -> Cell {
    Cell {
        subject: Subject::Learner(kind),
        seed,
        moves_to_learn,
        moves,
        updates,
        memory: Some(learner.memory()),
        tests,
        after,
        passed,
        reference_mm,
        class: TravelClass::of(&after, reference_mm),
        steps,
        curve,
        learner: config.keep_details.then(|| learner.clone()),
    }
}

/// Tests a fixed controller with the same protocol (no learning), showing `observer` every
/// step of the test from the first start pose.
pub fn reference_cell(
    base: &RunConfig,
    kind: ControllerKind,
    seed: u64,
    config: &CompareConfig,
    observer: &mut CellObserver<'_>,
) -> Result<Cell, LabError> {
    reference_cell_against(base, kind, seed, config, None, observer)
}

/// [`reference_cell`], with the seed's [`travel_reference`] when it is already measured (the
/// Braitenberg vehicle's cell measures it itself).
pub(crate) fn reference_cell_against(
    base: &RunConfig,
    kind: ControllerKind,
    seed: u64,
    config: &CompareConfig,
    reference_mm: Option<f32>,
    observer: &mut CellObserver<'_>,
) -> Result<Cell, LabError> {
    let mut steps = 0u64;
    let pooled = run_test(
        base,
        seed,
        config,
        &mut |index| -> Box<dyn Controller> {
            kind.build_with(test_seed(seed, index), &base.readings)
        },
        false,
        &mut steps,
        Some(&mut *observer),
    )?
    .unwrap_or_default();
    observer.end()?;
    let reference_mm = match (kind, reference_mm) {
        (ControllerKind::Braitenberg, _) => pooled.distance_per_run_mm(),
        (ControllerKind::Random, Some(r)) => r,
        (ControllerKind::Random, None) => travel_reference(base, seed, config)?,
    };
    Ok(Cell {
        subject: Subject::Reference(kind),
        seed,
        moves_to_learn: None,
        moves: 0,
        updates: 0,
        memory: None,
        tests: 1,
        after: pooled,
        passed: config.criterion.passes(&pooled, reference_mm),
        reference_mm,
        class: TravelClass::of(&pooled, reference_mm),
        steps,
        curve: Vec::new(),
        learner: None,
    })
}

/// The criterion's frozen test for any avoidance controller: `controller_for(start index)`
/// drives [`CriterionConfig::test_moves`](super::CriterionConfig) avoidance moves from each
/// start pose, in the sessions (seeds, start poses, step limits) of a [`Cell`]'s tests. Returns
/// the pooled indicators and the control steps simulated; the test is never cut short.
pub fn test_controller<'c>(
    base: &RunConfig,
    seed: u64,
    config: &CompareConfig,
    controller_for: &mut dyn FnMut(usize) -> Box<dyn Controller + 'c>,
) -> Result<(Pooled, u64), LabError> {
    let mut steps = 0u64;
    let pooled =
        run_test(base, seed, config, controller_for, false, &mut steps, None)?.unwrap_or_default();
    Ok((pooled, steps))
}

/// [`test_controller`] with a frozen clone of `learner` from each start pose, as a learner's
/// cell tests it.
pub fn test_frozen(
    base: &RunConfig,
    seed: u64,
    config: &CompareConfig,
    learner: &AnyLearner,
) -> Result<(Pooled, u64), LabError> {
    let mut steps = 0u64;
    let pooled = test_learner(base, seed, config, learner, false, &mut steps)?.unwrap_or_default();
    Ok((pooled, steps))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn test_seeds_differ_by_start_and_run() {
        assert_ne!(test_seed(1, 0), test_seed(1, 1));
        assert_ne!(test_seed(1, 0), test_seed(2, 0));
        assert_eq!(test_seed(7, 3), test_seed(7, 3));
    }
}
