//! What defines a run and what it gives: the run's settings ([`RunConfig`], [`TrainConfig`]),
//! the fixed controllers ([`ControllerKind`]) and the results ([`RunResult`], [`TrainResult`]).
//! The loops that make them are [`crate::runs`]'s.

use khepera_sim::{Arena, Pose, SimConfig};
use qlearn::rng::streams;
use qlearn::{
    Arbiter, Behaviour, Controller, Indicators, Memory, RandomAvoider, RewardConfig, SplitRng,
    Steady, StepOutcome,
};
use serde::{Deserialize, Serialize};

use crate::error::LabError;
use crate::learners::{AnyLearner, LearnerKind};
use crate::readings::Readings;
use crate::reflex::Reflex;
use crate::session::Session;

/// Avoidance moves of a learning episode by default ([`RunConfig::episode_moves`]): the
/// learned criterion's test interval.
pub const EPISODE_MOVES: u32 = 50;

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
    /// The reflex the run's learners start from ([`crate::reflex`]; the reward rule and the
    /// forbidden sequences are in `reward`).
    pub reflexes: Reflex,
    /// Whether the reflex relieves the learner in the frozen tests too (the default); off, the
    /// tests are of the learner alone ([`qlearn::Learner::act_alone`]) while it learned with
    /// the reflex.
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
            episode_moves: EPISODE_MOVES,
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

    /// The run's session: [`RunConfig::session_in`] its own arena, at its start pose, with its
    /// seed.
    pub fn session(&self) -> Result<Session, LabError> {
        Ok(self.session_in(&self.arena, self.start_pose()?, self.seed)?)
    }

    /// A session with this run's simulator parameters, arbitration and reinforcement function
    /// in `arena`, the robot placed at `start`, the simulator seeded `seed`.
    pub fn session_in(
        &self,
        arena: &Arena,
        start: Pose,
        seed: u64,
    ) -> Result<Session, khepera_sim::ArenaError> {
        Session::new(
            arena,
            self.sim.clone(),
            self.arbiter,
            self.reward,
            start,
            seed,
        )
    }
}

/// One of `arena`'s start poses, drawn from `seed`.
pub(crate) fn draw_start(arena: &Arena, field: &'static str, seed: u64) -> Result<Pose, LabError> {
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
    /// learner, chose ([`qlearn::Learner::reflex_acts`]); 0 in a test of the learner alone.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reflex_moves: Option<u32>,
}

impl RunResult {
    pub(crate) fn new(seed: u64, start: Pose, record: bool) -> Self {
        Self {
            seed,
            indicators: Indicators::new(),
            curve: Vec::new(),
            trace: if record { vec![start] } else { Vec::new() },
            reflex_moves: None,
        }
    }

    /// A run that counts the reflex's moves when `config` has a reflex.
    pub(crate) fn counting(config: &RunConfig, start: Pose) -> Self {
        let mut result = Self::new(config.seed, start, config.record_trace);
        result.reflex_moves = (config.reflexes != Reflex::None).then_some(0);
        result
    }

    /// The share of the avoidance moves the reflex chose, with a reflex.
    pub fn reflex_share(&self) -> Option<f32> {
        self.reflex_moves
            .map(|n| n as f32 / self.indicators.avoidance_moves.max(1) as f32)
    }

    /// Counts `outcome`, which left the robot at `pose`, in the run's curve and trace.
    pub(crate) fn record(&mut self, outcome: &StepOutcome, pose: Pose, config: &RunConfig) {
        if config.keep_curve && outcome.done.behaviour == Behaviour::Avoidance {
            self.curve.push(CurvePoint::from(&outcome.indicators));
        }
        if config.record_trace {
            self.trace.push(pose);
        }
        self.indicators = outcome.indicators;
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
