//! Runs of fixed controllers and training of learners, seeded and reproducible.

use khepera_sim::{Arena, Pose, SimConfig};
use qlearn::rng::streams;
use qlearn::{
    Arbiter, Behaviour, Controller, Indicators, Learner, Memory, Observer, RandomAvoider,
    RewardConfig, SplitRng, Steady,
};
use serde::{Deserialize, Serialize};

use crate::error::LabError;
use crate::learners::{AnyLearner, LearnerKind};
use crate::observer::{OnLearn, Phase, StepView};
use crate::readings::Readings;
use crate::remedy::Reflex;
use crate::session::{Session, StepOutcome};

/// Everything that defines a run but the controller.
#[derive(Debug, Clone)]
pub struct RunConfig {
    /// The arena the run learns (or runs) in.
    pub arena: Arena,
    /// The arena of the frozen tests (`train`'s test, `compare`'s criterion tests and its
    /// references), when it is not `arena`: a learner tested where it never learned.
    pub test_arena: Option<Arena>,
    /// Simulator parameters.
    pub sim: SimConfig,
    /// The two-behaviour arbitration.
    pub arbiter: Arbiter,
    /// The reinforcement function.
    pub reward: RewardConfig,
    /// The run's seed: the start pose, the simulator's noise and the controller's random
    /// choices all derive from it.
    pub seed: u64,
    /// Keep every pose (for traces and recordings): 12 bytes a control step.
    pub record_trace: bool,
    /// Keep the indicators after each avoidance move ([`RunResult::curve`], the paper's
    /// learning curves): 16 bytes an avoidance move. Off, a run's memory does not grow with
    /// its length (the final indicators are kept either way).
    pub keep_curve: bool,
    /// The readings of the text the run's learner or controller follows.
    pub readings: Readings,
    /// The reflex the run's learners start from ([`crate::remedy`]; the reward rule and the
    /// forbidden sequences are in `reward`).
    pub reflexes: Reflex,
    /// Whether the reflex relieves the learner in the frozen tests too (the default); off, the
    /// tests are of the learner alone ([`Learner::act_alone`]) while it learned with the reflex.
    pub test_reflex: bool,
    /// The arenas of the learning, when it goes through several ([`crate::suite`] has the
    /// rule): empty for learning in `arena` alone. The tests then start afresh in
    /// [`RunConfig::tested_in`].
    pub train_arenas: Vec<Arena>,
    /// Avoidance moves of each learning episode when the learning goes through
    /// `train_arenas`: after each, the robot moves on to the next episode's arena.
    pub episode_moves: u32,
    /// The drift fixes of the run's reflexive learners ([`qlearn::Steady`]; none by default,
    /// and none acts without a reflex).
    pub steady: Steady,
}

impl RunConfig {
    /// A run in `arena` with default parameters and seed `seed`.
    pub fn new(arena: Arena, seed: u64) -> Self {
        Self {
            arena,
            test_arena: None,
            sim: SimConfig::default(),
            arbiter: Arbiter::default(),
            reward: RewardConfig::default(),
            seed,
            record_trace: false,
            keep_curve: true,
            readings: Readings::default(),
            reflexes: Reflex::None,
            test_reflex: true,
            train_arenas: Vec::new(),
            episode_moves: crate::suite::EPISODE_MOVES,
            steady: Steady::NONE,
        }
    }

    /// The arena of the frozen tests: [`RunConfig::test_arena`], or the learning arena.
    pub fn tested_in(&self) -> &Arena {
        self.test_arena.as_ref().unwrap_or(&self.arena)
    }

    /// The start pose of this run: one of the arena's start poses, drawn from the seed.
    pub fn start_pose(&self) -> Result<Pose, LabError> {
        draw_start(&self.arena, "arena", self.seed)
    }

    /// The start pose as the simulator holds it once the robot is placed (heading in
    /// (-π, π]): where a recording of the run starts.
    pub fn placed_start(&self) -> Result<Pose, LabError> {
        Ok(self.start_pose()?.wrapped())
    }

    /// A fresh `kind` learner for this run (seeded `seed`, exploration fading at `horizon`),
    /// following its readings and relieved by its reflex.
    pub fn build_learner(&self, kind: LearnerKind, seed: u64, horizon: u32) -> AnyLearner {
        self.reflexes.wrap_steady(
            kind.build_with(seed, horizon, &self.readings),
            &self.readings,
            self.steady,
            seed,
        )
    }

    fn session(&self) -> Result<Session, LabError> {
        Ok(Session::new(
            &self.arena,
            self.sim.clone(),
            self.arbiter,
            self.reward,
            self.start_pose()?,
            self.seed,
        )?)
    }
}

/// One of `arena`'s start poses, drawn from `seed`.
fn draw_start(arena: &Arena, field: &'static str, seed: u64) -> Result<Pose, LabError> {
    arena
        .draw_start(seed, None)
        .ok_or_else(|| LabError::Config {
            field,
            reason: format!("arena `{}` has no start pose", arena.name),
        })
}

/// The indicators after each avoidance move, for the paper's curves.
pub type CurvePoint = qlearn::Rates;

/// One phase of a run (a whole fixed-controller run, or a learning or a test phase).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunResult {
    /// The run's seed.
    pub seed: u64,
    /// The final indicators.
    pub indicators: Indicators,
    /// The indicators after each avoidance move (empty unless [`RunConfig::keep_curve`]).
    pub curve: Vec<CurvePoint>,
    /// Every pose, the start included, when the trace was recorded.
    pub trace: Vec<Pose>,
    /// With a reflex ([`RunConfig::reflexes`]): the avoidance moves the reflex, not the
    /// learner, chose ([`Learner::reflex_acts`]); 0 in a test of the learner alone.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reflex_moves: Option<u32>,
}

impl RunResult {
    fn new(seed: u64, start: Pose, record: bool) -> Self {
        Self {
            seed,
            indicators: Indicators::new(),
            curve: Vec::new(),
            trace: if record { vec![start] } else { Vec::new() },
            reflex_moves: None,
        }
    }

    /// A run that counts the reflex's moves when `config` has a reflex.
    fn counting(config: &RunConfig, start: Pose) -> Self {
        let mut result = Self::new(config.seed, start, config.record_trace);
        result.reflex_moves = (config.reflexes != Reflex::None).then_some(0);
        result
    }

    /// The share of the avoidance moves the reflex chose, with a reflex.
    pub fn reflex_share(&self) -> Option<f32> {
        self.reflex_moves
            .map(|n| n as f32 / self.indicators.avoidance_moves.max(1) as f32)
    }

    fn record(&mut self, outcome: &StepOutcome, indicators: &Indicators, config: &RunConfig) {
        if config.keep_curve && outcome.behaviour == Behaviour::Avoidance {
            self.curve.push(CurvePoint::from(indicators));
        }
        if config.record_trace {
            self.trace.push(outcome.pose);
        }
        self.indicators = *indicators;
    }
}

/// The fixed avoidance controllers.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum ControllerKind {
    /// The Braitenberg vehicle of figure 3.
    Braitenberg,
    /// A uniformly random choice among the 25 tabular actions.
    Random,
}

impl ControllerKind {
    /// The controller's name on the command line and in JSON.
    pub fn name(self) -> &'static str {
        match self {
            Self::Braitenberg => "braitenberg",
            Self::Random => "random",
        }
    }

    /// The controller, seeded from the run's seed, with the default readings.
    pub fn build(self, seed: u64) -> Box<dyn Controller + Send> {
        self.build_with(seed, &Readings::default())
    }

    /// The controller, seeded from the run's seed, following `readings`.
    pub fn build_with(self, seed: u64, readings: &Readings) -> Box<dyn Controller + Send> {
        match self {
            Self::Braitenberg => Box::new(readings.braitenberg()),
            Self::Random => Box::new(RandomAvoider::new(SplitRng::stream(
                seed,
                streams::EXPLORATION,
            ))),
        }
    }
}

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

/// How a learner is trained and then tested.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TrainConfig {
    /// Learning moves (avoidance moves learned from).
    pub iterations: u32,
    /// Avoidance moves of the test after learning, exploration off and learning frozen.
    pub test_moves: u32,
    /// Give up a phase after this many control steps per requested avoidance move (a learner
    /// that stops far from every obstacle would otherwise never finish).
    pub max_steps_per_move: u32,
}

impl Default for TrainConfig {
    fn default() -> Self {
        Self {
            iterations: 1_000,
            test_moves: 300,
            max_steps_per_move: 50,
        }
    }
}

/// A learner's training and its test.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TrainResult {
    /// The learning phase.
    pub learning: RunResult,
    /// The test after learning.
    pub test: RunResult,
    /// Learning updates made (hypothetical and generalised ones included).
    pub updates: u64,
    /// The learner's memory at the end of learning.
    pub memory: Memory,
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
    let mut episodes = crate::suite::Episodes::new(config);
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
            crate::compare::test_seed(config.seed, 0),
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

/// A frozen learner's move in `situation` (exploration off): relieved by its reflex, counted
/// in `reflex`, unless the tests are of the learner alone ([`RunConfig::test_reflex`]).
pub fn frozen_act<L: Learner + ?Sized>(
    config: &RunConfig,
    learner: &mut L,
    situation: &qlearn::Situation,
    reflex: &mut u32,
) -> qlearn::WheelCommand {
    if config.test_reflex {
        *reflex += u32::from(learner.reflex_acts(situation));
        learner.act(situation, false)
    } else {
        learner.act_alone(situation, false)
    }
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
