//! The comparison of every learner under one objective learning criterion (the paper's
//! figures 25, 45 and 46).
//!
//! The paper's criterion for "having learnt" is subjective (section 3.5): no more collisions,
//! judged by the experimenter, together with a minimum of positive rewards. Here it is replaced
//! by a test every [`CriterionConfig::every`] learning moves: a frozen clone of the learner
//! (exploration off, no learning) drives [`CriterionConfig::test_moves`] avoidance moves from
//! each of the arena's start poses, in fresh sessions seeded from the run's seed and the start
//! index, and the learner has learned at the first test whose pooled L- and L+ pass the
//! thresholds. A cell (one learner, one seed) stops at that test or at the budget of real moves.
//!
//! Every cell owns its simulators and its learner, seeded from its own seed, so the results do
//! not depend on the number of threads that ran them.

use khepera_sim::Pose;
use qlearn::{Behaviour, Controller, Experience, Indicators, Learner, Memory};
use serde::Serialize;

use crate::error::LabError;
use crate::experiment::{ControllerKind, CurvePoint, RunConfig};
use crate::learners::{AnyLearner, LearnerKind};
use crate::session::Session;
use crate::stats::MeanStd;

/// The objective learning criterion.
///
/// Defaults, decided from principles before any result was looked at:
///
/// - `every = 50` learning moves between tests: 1/100 of the default budget and half the
///   fastest learning time the paper reports (Q-KOHON, 100 moves), so that the resolution of
///   the moves-to-learn measure is finer than every difference the paper claims;
/// - `test_moves = 50` avoidance moves from each start pose (250 pooled moves in the 5-start
///   `a4` arena): enough encounters per start (typically 5-15) for the ratios to mean
///   something, and a 250-move pool makes a 0.02 threshold equal to 5 collisions;
/// - `max_collisions = 0.02`: "no more collisions", allowing the occasional one that the
///   Braitenberg benchmark also has (the paper's figure 14: even its benchmark collides);
/// - `min_positive = 0.05`: the paper's "minimum number of positive rewards" exists to reject
///   the behaviour "that consists in stopping far from any obstacle", whose L+ is 0; any small
///   positive floor does that, and 0.05 (one avoidance move in 20 rewarded) rejects it without
///   requiring the robot to be good at a reward it is not asked to maximise per move.
///
/// L+ and L- are over the pooled test moves (sums of R+ and R- over every start, divided by the
/// sum of the avoidance moves).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CriterionConfig {
    /// Real learning moves between two tests (E).
    pub every: u32,
    /// Avoidance moves of the test from each start pose (T).
    pub test_moves: u32,
    /// A test passes only if its pooled L- is at most this.
    pub max_collisions: f32,
    /// A test passes only if its pooled L+ is at least this.
    pub min_positive: f32,
}

impl Default for CriterionConfig {
    fn default() -> Self {
        Self {
            every: 50,
            test_moves: 50,
            max_collisions: 0.02,
            min_positive: 0.05,
        }
    }
}

impl CriterionConfig {
    /// Whether a test with these pooled indicators passes.
    pub fn passes(&self, test: &Pooled) -> bool {
        test.avoidance_moves > 0
            && test.l_minus() <= self.max_collisions
            && test.l_plus() >= self.min_positive
    }

    /// The index of the first passing test of a sequence, if any.
    pub fn first_pass<'a>(&self, tests: impl IntoIterator<Item = &'a Pooled>) -> Option<usize> {
        tests.into_iter().position(|t| self.passes(t))
    }

    /// Checks the settings.
    pub fn validate(&self) -> Result<(), LabError> {
        let bad = |field, reason: &str| {
            Err(LabError::Config {
                field,
                reason: reason.to_string(),
            })
        };
        if self.every == 0 {
            return bad("every", "must be at least 1");
        }
        if self.test_moves == 0 {
            return bad("test-moves", "must be at least 1");
        }
        if !(0.0..=1.0).contains(&self.max_collisions) {
            return bad("max-collisions", "must be within [0, 1]");
        }
        if !(0.0..=1.0).contains(&self.min_positive) {
            return bad("min-positive", "must be within [0, 1]");
        }
        Ok(())
    }
}

/// Where a learner's exploration fades to zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Horizon {
    /// At the learner's paper budget ([`LearnerKind::paper_budget`]), the schedule the paper
    /// ran it with (and `khepera train`'s default).
    Paper,
    /// At the comparison's budget, the same for every learner.
    Budget,
}

/// Everything about a comparison but the arena and the seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CompareConfig {
    /// The learning criterion.
    pub criterion: CriterionConfig,
    /// Maximum real learning moves per cell.
    pub budget: u32,
    /// The exploration schedule.
    pub horizon: Horizon,
    /// A phase gives up after this many control steps per requested avoidance move.
    pub max_steps_per_move: u32,
    /// Robot seconds per real move, for the learning time (the paper: 4000 moves in 1680 s,
    /// 100 in 40 s, so 0.4 s).
    pub seconds_per_move: f64,
    /// Keep each cell's learning curve and final learner (for the figures).
    pub keep_details: bool,
}

impl Default for CompareConfig {
    fn default() -> Self {
        Self {
            criterion: CriterionConfig::default(),
            budget: 5_000,
            horizon: Horizon::Paper,
            max_steps_per_move: 50,
            seconds_per_move: 0.4,
            keep_details: false,
        }
    }
}

/// Indicators pooled over the test runs from every start pose.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize)]
pub struct Pooled {
    /// Test runs pooled.
    pub runs: u32,
    /// Avoidance moves.
    pub avoidance_moves: u32,
    /// Control steps, both behaviours.
    pub steps: u64,
    /// Avoidance moves reinforced +1.
    pub positive: u32,
    /// Avoidance moves reinforced -1.
    pub negative: u32,
    /// Encounters.
    pub encounters: u32,
    /// Nearest approaches summed over encounters.
    pub nearest_sum: f32,
    /// Net forward travel summed over the runs, mm.
    pub distance_mm: f32,
}

impl Pooled {
    /// Adds one run's indicators.
    pub fn add(&mut self, i: &Indicators) {
        self.runs += 1;
        self.avoidance_moves += i.avoidance_moves;
        self.steps += u64::from(i.steps);
        self.positive += i.positive;
        self.negative += i.negative;
        self.encounters += i.encounters;
        self.nearest_sum += i.nearest_sum();
        self.distance_mm += i.distance_mm;
    }

    /// Pooled L+.
    pub fn l_plus(&self) -> f32 {
        ratio(self.positive as f32, self.avoidance_moves)
    }

    /// Pooled L-.
    pub fn l_minus(&self) -> f32 {
        ratio(self.negative as f32, self.avoidance_moves)
    }

    /// Pooled G: the mean nearest approach per encounter.
    pub fn g(&self) -> f32 {
        ratio(self.nearest_sum, self.encounters)
    }

    /// The mean distance covered per test run, mm.
    pub fn distance_per_run_mm(&self) -> f32 {
        ratio(self.distance_mm, self.runs)
    }
}

fn ratio(x: f32, n: u32) -> f32 {
    if n == 0 { 0.0 } else { x / n as f32 }
}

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

/// A fresh test session from start `index`.
fn test_session(
    base: &RunConfig,
    seed: u64,
    index: usize,
    start: Pose,
) -> Result<Session, LabError> {
    Ok(Session::new(
        &base.arena,
        base.sim.clone(),
        base.arbiter,
        base.reward,
        start,
        test_seed(seed, index),
    )?)
}

/// Runs the test protocol with `controller_for(start index)` as the avoidance module. With
/// `cut_short`, stops as soon as the criterion can no longer be met (the outcome is then
/// `None`); otherwise runs every start to the end.
fn run_test<'c>(
    base: &RunConfig,
    seed: u64,
    config: &CompareConfig,
    controller_for: &mut dyn FnMut(usize) -> Box<dyn Controller + 'c>,
    cut_short: bool,
    steps_done: &mut u64,
) -> Result<Option<Pooled>, LabError> {
    let c = &config.criterion;
    let starts = &base.arena.starts;
    let pooled_moves = c.test_moves as f32 * starts.len() as f32;
    let limit = u64::from(c.test_moves) * u64::from(config.max_steps_per_move) + 1_000;
    let mut pooled = Pooled::default();
    for (index, &start) in starts.iter().enumerate() {
        let mut session = test_session(base, seed, index, start)?;
        let mut controller = controller_for(index);
        let mut steps = 0u64;
        while session.indicators().avoidance_moves < c.test_moves && steps < limit {
            session.step(&mut |s| controller.decide(s));
            steps += 1;
            if cut_short {
                let i = session.indicators();
                let negative = (pooled.negative + i.negative) as f32;
                let done = (pooled.avoidance_moves + i.avoidance_moves) as f32;
                let unrewarded = done - (pooled.positive + i.positive) as f32;
                // Final L- >= negative / pooled_moves; final L+ <= 1 - unrewarded / pooled_moves
                // (fewer pooled moves, if a run hits its step limit, only raise L- further).
                if negative > c.max_collisions * pooled_moves
                    || 1.0 - unrewarded / pooled_moves < c.min_positive
                {
                    *steps_done += steps;
                    return Ok(None);
                }
            }
        }
        *steps_done += steps;
        pooled.add(session.indicators());
    }
    Ok(Some(pooled))
}

/// A frozen learner as a controller: greedy, no learning.
struct Frozen<'a>(&'a mut AnyLearner);

impl Controller for Frozen<'_> {
    fn decide(&mut self, situation: &qlearn::Situation) -> qlearn::WheelCommand {
        self.0.act(situation, false)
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
    let mut clones: Vec<AnyLearner> = base.arena.starts.iter().map(|_| learner.clone()).collect();
    let mut iter = clones.iter_mut();
    run_test(
        base,
        seed,
        config,
        &mut |_| Box::new(Frozen(iter.next().expect("one clone per start"))),
        cut_short,
        steps,
    )
}

/// Learns `kind` from seed `seed` until the criterion passes or the budget is spent.
pub fn learner_cell(
    base: &RunConfig,
    kind: LearnerKind,
    seed: u64,
    config: &CompareConfig,
) -> Result<Cell, LabError> {
    let mut run = base.clone();
    run.seed = seed;
    let horizon = match config.horizon {
        Horizon::Paper => kind.paper_budget(),
        Horizon::Budget => config.budget,
    };
    let mut learner = kind.build(seed, horizon);
    let mut session = Session::new(
        &run.arena,
        run.sim.clone(),
        run.arbiter,
        run.reward,
        run.start_pose()?,
        seed,
    )?;
    let every = config.criterion.every;
    let limit = u64::from(config.budget) * u64::from(config.max_steps_per_move) + 1_000;
    let mut learning_steps = 0u64;
    let mut test_steps = 0u64;
    let mut updates = 0u64;
    let mut tests = 0u32;
    let mut curve = Vec::new();
    let (moves, pooled) = loop {
        let moves = session.indicators().avoidance_moves;
        let at_end = moves >= config.budget || learning_steps >= limit;
        if moves > 0 && (moves % every == 0 || at_end) {
            tests += 1;
            // The last test is never cut short: its indicators are reported.
            if let Some(pooled) =
                test_learner(base, seed, config, &learner, !at_end, &mut test_steps)?
            {
                if config.criterion.passes(&pooled) {
                    break (moves, pooled);
                }
                if at_end {
                    return Ok(finish(
                        kind,
                        seed,
                        None,
                        moves,
                        updates,
                        &learner,
                        tests,
                        pooled,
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
            let passed = config.criterion.passes(&pooled);
            return Ok(finish(
                kind,
                seed,
                passed.then_some(moves),
                moves,
                updates,
                &learner,
                tests + 1,
                pooled,
                passed,
                learning_steps + test_steps,
                curve,
                config,
            ));
        }
        // Learn until the next avoidance move.
        loop {
            let outcome = session.step(&mut |s| learner.act(s, true));
            learning_steps += 1;
            if outcome.behaviour == Behaviour::Avoidance {
                updates += u64::from(learner.learn(&Experience {
                    situation: outcome.situation,
                    action: outcome.command,
                    reward: outcome.reward,
                    next: outcome.next,
                }));
                if config.keep_details {
                    curve.push(CurvePoint::from(session.indicators()));
                }
                break;
            }
            if learning_steps >= limit {
                break;
            }
        }
    };
    Ok(finish(
        kind,
        seed,
        Some(moves),
        moves,
        updates,
        &learner,
        tests,
        pooled,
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
    after: Pooled,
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
        steps,
        curve,
        learner: config.keep_details.then(|| learner.clone()),
    }
}

/// Tests a fixed controller with the same protocol (no learning).
pub fn reference_cell(
    base: &RunConfig,
    kind: ControllerKind,
    seed: u64,
    config: &CompareConfig,
) -> Result<Cell, LabError> {
    let mut steps = 0u64;
    let pooled = run_test(
        base,
        seed,
        config,
        &mut |index| -> Box<dyn Controller> { kind.build(test_seed(seed, index)) },
        false,
        &mut steps,
    )?
    .unwrap_or_default();
    Ok(Cell {
        subject: Subject::Reference(kind),
        seed,
        moves_to_learn: None,
        moves: 0,
        updates: 0,
        memory: None,
        tests: 1,
        after: pooled,
        passed: config.criterion.passes(&pooled),
        steps,
        curve: Vec::new(),
        learner: None,
    })
}

/// The `p`-quantile (0 ≤ p ≤ 1) of `values` with never-learned (`None`) counted as +infinity,
/// by linear interpolation between order statistics (Hyndman and Fan's type 7, the default of
/// R and numpy). `None` when the quantile is infinite ("never") or `values` is empty.
pub fn quantile(values: &[Option<f64>], p: f64) -> Option<f64> {
    if values.is_empty() {
        return None;
    }
    let mut sorted: Vec<f64> = values.iter().map(|v| v.unwrap_or(f64::INFINITY)).collect();
    sorted.sort_by(f64::total_cmp);
    let h = (sorted.len() - 1) as f64 * p.clamp(0.0, 1.0);
    let lo = h.floor() as usize;
    let hi = h.ceil() as usize;
    let frac = h - lo as f64;
    let (a, b) = (sorted[lo], sorted[hi]);
    let q = if frac == 0.0 || a == b {
        a
    } else {
        a + frac * (b - a)
    };
    q.is_finite().then_some(q)
}

/// Median and quartiles of the moves to learn, never-learned counted as +infinity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Quartiles {
    /// First quartile; `None` = never.
    pub q1: Option<f64>,
    /// Median; `None` = never.
    pub median: Option<f64>,
    /// Third quartile; `None` = never.
    pub q3: Option<f64>,
}

impl Quartiles {
    /// The quartiles of `values`.
    pub fn of(values: &[Option<f64>]) -> Self {
        Self {
            q1: quantile(values, 0.25),
            median: quantile(values, 0.5),
            q3: quantile(values, 0.75),
        }
    }
}

/// The share (0 to 1) of `values` that never learned.
pub fn share_never(values: &[Option<f64>]) -> f64 {
    if values.is_empty() {
        0.0
    } else {
        values.iter().filter(|v| v.is_none()).count() as f64 / values.len() as f64
    }
}

/// The after-learning indicators over seeds.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct After {
    /// Pooled L+.
    pub l_plus: MeanStd,
    /// Pooled L-.
    pub l_minus: MeanStd,
    /// Pooled G.
    pub g: MeanStd,
    /// Distance covered per test run (T avoidance moves), mm.
    pub distance_mm: MeanStd,
}

/// One row of the comparison table, over seeds.
#[derive(Debug, Clone, Serialize)]
pub struct Row {
    /// The learner or controller.
    pub subject: Subject,
    /// Seeds run.
    pub runs: usize,
    /// Real moves to learn.
    pub moves_to_learn: Quartiles,
    /// The share of seeds that never learned (for a reference: that fail the criterion).
    pub never: f64,
    /// Median learning updates of the seeds that learned (`None` if none did).
    pub updates: Option<f64>,
    /// Median memory figure (non-null % or connections) of the seeds that learned, or of every
    /// seed if none did (`None` for a reference).
    pub memory: Option<f64>,
    /// Whether `memory` is a table percentage (else connections).
    pub memory_is_table: bool,
    /// Median learning time, robot seconds (`None` = never).
    pub learning_time_s: Option<f64>,
    /// After learning (the passing test, or the last one), over every seed.
    pub after: After,
}

impl Row {
    /// The row of `cells` (all of one subject).
    pub fn of(subject: Subject, cells: &[&Cell], config: &CompareConfig) -> Self {
        let moves: Vec<Option<f64>> = cells
            .iter()
            .map(|c| c.moves_to_learn.map(f64::from))
            .collect();
        let learned: Vec<&&Cell> = cells
            .iter()
            .filter(|c| c.moves_to_learn.is_some())
            .collect();
        let median = |v: Vec<f64>| quantile(&v.into_iter().map(Some).collect::<Vec<_>>(), 0.5);
        let updates = if learned.is_empty() {
            None
        } else {
            median(learned.iter().map(|c| c.updates as f64).collect())
        };
        let memory_of = |cs: &mut dyn Iterator<Item = &Cell>| {
            median(
                cs.filter_map(|c| c.memory)
                    .map(|m| f64::from(m.figure()))
                    .collect(),
            )
        };
        let memory = if learned.is_empty() {
            memory_of(&mut cells.iter().copied())
        } else {
            memory_of(&mut learned.iter().map(|c| **c))
        };
        let memory_is_table = cells
            .iter()
            .find_map(|c| c.memory)
            .is_some_and(|m| matches!(m, Memory::Table { .. }));
        let take =
            |f: fn(&Pooled) -> f32| MeanStd::of(cells.iter().map(|c| f64::from(f(&c.after))));
        let quartiles = Quartiles::of(&moves);
        let never = match subject {
            Subject::Learner(_) => share_never(&moves),
            Subject::Reference(_) => {
                cells.iter().filter(|c| !c.passed).count() as f64 / cells.len().max(1) as f64
            }
        };
        Self {
            subject,
            runs: cells.len(),
            moves_to_learn: quartiles,
            never,
            updates,
            memory,
            memory_is_table,
            learning_time_s: quartiles.median.map(|m| m * config.seconds_per_move),
            after: After {
                l_plus: take(Pooled::l_plus),
                l_minus: take(Pooled::l_minus),
                g: take(Pooled::g),
                distance_mm: take(Pooled::distance_per_run_mm),
            },
        }
    }
}

/// A learner's speed-up over look-up-table Q-learning: median moves of `qtable` over the
/// learner's median moves (figure 46).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(tag = "kind", content = "value", rename_all = "snake_case")]
pub enum SpeedUp {
    /// Both medians are finite.
    Factor(f64),
    /// `qtable`'s median is "never": the factor is at least budget / the learner's median.
    AtLeast(f64),
    /// The learner's median is "never": the factor is at most `qtable`'s median / budget.
    AtMost(f64),
    /// Both are "never".
    Unknown,
}

impl SpeedUp {
    /// The speed-up of a learner of median `learner` over a `qtable` median, within `budget`.
    pub fn of(qtable: Option<f64>, learner: Option<f64>, budget: u32) -> Self {
        let budget = f64::from(budget);
        match (qtable, learner) {
            (Some(q), Some(l)) => Self::Factor(q / l.max(1.0)),
            (None, Some(l)) => Self::AtLeast(budget / l.max(1.0)),
            (Some(q), None) => Self::AtMost(q / budget),
            (None, None) => Self::Unknown,
        }
    }
}

impl std::fmt::Display for SpeedUp {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match *self {
            Self::Factor(x) => write!(f, "{x:.2}x"),
            Self::AtLeast(x) => write!(f, ">= {x:.2}x"),
            Self::AtMost(x) => write!(f, "<= {x:.2}x"),
            Self::Unknown => write!(f, "n/a (both never)"),
        }
    }
}

/// A whole comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The settings.
    pub config: CompareConfig,
    /// The arena's name.
    pub arena: String,
    /// The seeds.
    pub seeds: Vec<u64>,
    /// One row per learner, then the references (Braitenberg, random).
    pub rows: Vec<Row>,
    /// Each learner's speed-up over `qtable` (empty if `qtable` was not run).
    pub speedups: Vec<(LearnerKind, SpeedUp)>,
    /// Every cell, subject-major and seed order.
    pub cells: Vec<Cell>,
    /// Simulated control steps, every cell.
    pub total_steps: u64,
}

/// The reference controllers of every comparison.
pub const REFERENCES: [ControllerKind; 2] = [ControllerKind::Braitenberg, ControllerKind::Random];

/// Runs every (learner, seed) cell and the reference rows, in parallel over the machine's
/// cores. `progress` is told each finished cell. `checkpoint` is called before each cell
/// starts: a caller that wants to cancel (the Python binding on Ctrl-C) unwinds from it, and
/// since rayon finishes the jobs it has queued before it re-raises a panic, this is what lets
/// the queued cells stop at once instead of all running first. The result does not depend on
/// the number of threads.
pub fn compare(
    base: &RunConfig,
    learners: &[LearnerKind],
    seeds: &[u64],
    config: &CompareConfig,
    progress: &(dyn Fn() + Sync),
    checkpoint: &(dyn Fn() + Sync),
) -> Result<Comparison, LabError> {
    use rayon::prelude::*;
    config.criterion.validate()?;
    if config.budget == 0 {
        return Err(LabError::Config {
            field: "budget",
            reason: "must be at least 1".to_string(),
        });
    }
    if base.arena.starts.is_empty() {
        return Err(LabError::Config {
            field: "arena",
            reason: format!("arena `{}` has no start pose", base.arena.name),
        });
    }
    let subjects: Vec<Subject> = learners
        .iter()
        .map(|&k| Subject::Learner(k))
        .chain(REFERENCES.iter().map(|&c| Subject::Reference(c)))
        .collect();
    let jobs: Vec<(Subject, u64)> = subjects
        .iter()
        .flat_map(|&s| seeds.iter().map(move |&seed| (s, seed)))
        .collect();
    // The slow cells (learners that never learn) first, so that the pool stays busy at the end:
    // the order of execution does not change the results, which are collected in job order.
    let cells: Vec<Cell> = jobs
        .par_iter()
        .map(|&(subject, seed)| {
            checkpoint();
            let cell = match subject {
                Subject::Learner(kind) => learner_cell(base, kind, seed, config),
                Subject::Reference(kind) => reference_cell(base, kind, seed, config),
            };
            progress();
            cell
        })
        .collect::<Result<_, _>>()?;
    let rows: Vec<Row> = subjects
        .iter()
        .map(|&s| {
            let of: Vec<&Cell> = cells.iter().filter(|c| c.subject == s).collect();
            Row::of(s, &of, config)
        })
        .collect();
    let qtable = rows
        .iter()
        .find(|r| r.subject == Subject::Learner(LearnerKind::Qtable))
        .map(|r| r.moves_to_learn.median);
    let speedups = match qtable {
        Some(q) => rows
            .iter()
            .filter_map(|r| match r.subject {
                Subject::Learner(k) => {
                    Some((k, SpeedUp::of(q, r.moves_to_learn.median, config.budget)))
                }
                Subject::Reference(_) => None,
            })
            .collect(),
        None => Vec::new(),
    };
    let total_steps = cells.iter().map(|c| c.steps).sum();
    Ok(Comparison {
        config: *config,
        arena: base.arena.name.clone(),
        seeds: seeds.to_vec(),
        rows,
        speedups,
        cells,
        total_steps,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pooled(moves: u32, positive: u32, negative: u32) -> Pooled {
        Pooled {
            runs: 5,
            avoidance_moves: moves,
            positive,
            negative,
            ..Pooled::default()
        }
    }

    #[test]
    fn the_first_passing_test_is_found() {
        let c = CriterionConfig::default();
        let tests = [
            pooled(250, 100, 30), // L- 0.12: collides
            pooled(250, 0, 0),    // L+ 0: the do-nothing policy
            pooled(250, 12, 6),   // L- 0.024 > 0.02
            pooled(250, 13, 5),   // L- 0.02, L+ 0.052: passes
            pooled(250, 200, 0),  // passes too, but later
        ];
        assert_eq!(c.first_pass(&tests), Some(3));
        assert!(!c.passes(&pooled(250, 12, 0)), "L+ 0.048 < 0.05");
        assert!(c.passes(&pooled(250, 13, 0)));
        assert!(
            !c.passes(&Pooled::default()),
            "a test without avoidance moves never passes"
        );
    }

    #[test]
    fn a_learner_that_never_passes_is_never_learned() {
        let c = CriterionConfig::default();
        let tests = [pooled(250, 100, 30), pooled(250, 0, 0), pooled(250, 90, 6)];
        assert_eq!(c.first_pass(&tests), None);
        let strict = CriterionConfig {
            max_collisions: 0.0,
            ..c
        };
        assert_eq!(
            strict.first_pass(&[pooled(250, 90, 1), pooled(250, 90, 0)]),
            Some(1)
        );
    }

    #[test]
    fn quartiles_count_never_as_infinity() {
        let v = |xs: &[Option<f64>]| xs.to_vec();
        let all = v(&[
            Some(100.0),
            Some(200.0),
            Some(300.0),
            Some(400.0),
            Some(500.0),
        ]);
        assert_eq!(
            Quartiles::of(&all),
            Quartiles {
                q1: Some(200.0),
                median: Some(300.0),
                q3: Some(400.0)
            }
        );
        // Two of five never: the median is still finite, the third quartile is not.
        let some = v(&[Some(100.0), None, Some(300.0), None, Some(200.0)]);
        assert_eq!(
            Quartiles::of(&some),
            Quartiles {
                q1: Some(200.0),
                median: Some(300.0),
                q3: None
            }
        );
        assert!((share_never(&some) - 0.4).abs() < 1e-12);
        // Half never with an even count: the median interpolates towards infinity, so "never".
        let half = v(&[Some(100.0), None, Some(300.0), None]);
        assert_eq!(quantile(&half, 0.5), None);
        assert_eq!(quantile(&half, 0.25), Some(250.0)); // 100 + 0.75 x (300 - 100)
        assert_eq!(Quartiles::of(&[None, None]).median, None);
        assert_eq!(share_never(&[None, None]), 1.0);
        assert_eq!(quantile(&[], 0.5), None);
        assert_eq!(share_never(&[]), 0.0);
        assert_eq!(quantile(&v(&[Some(100.0), Some(200.0)]), 0.5), Some(150.0));
    }

    #[test]
    fn speed_ups_bound_what_never_hides() {
        assert_eq!(
            SpeedUp::of(Some(4000.0), Some(100.0), 5000),
            SpeedUp::Factor(40.0)
        );
        assert_eq!(SpeedUp::of(None, Some(100.0), 5000), SpeedUp::AtLeast(50.0));
        assert_eq!(SpeedUp::of(Some(1000.0), None, 5000), SpeedUp::AtMost(0.2));
        assert_eq!(SpeedUp::of(None, None, 5000), SpeedUp::Unknown);
    }

    #[test]
    fn test_seeds_differ_by_start_and_run() {
        assert_ne!(test_seed(1, 0), test_seed(1, 1));
        assert_ne!(test_seed(1, 0), test_seed(2, 0));
        assert_eq!(test_seed(7, 3), test_seed(7, 3));
    }
}
