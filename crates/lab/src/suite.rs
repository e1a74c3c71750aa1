//! Learning through many arenas, and testing over a suite of arenas it never learned in.
//!
//! **Learning through arenas** ([`RunConfig::train_arenas`]). The learning phase of a run
//! seeded `s` is cut into episodes of [`RunConfig::episode_moves`] avoidance moves. Episode
//! `e` (from 0) takes place in the arena `train_arenas[k]`, `k` the `e`-th draw of
//! `below(len)` from the stream [`qlearn::rng::streams::TRAIN_ARENA`] of `s`, from one of its
//! start poses (the next draw of the same stream), in a simulator seeded
//! [`episode_seed`]`(s, e)`. The learner, its exploration schedule, the indicators and the
//! reinforcement function go on from episode to episode: only the robot moves. The test after
//! learning starts afresh in [`RunConfig::tested_in`].
//!
//! **Testing over a suite** ([`test_suite`]). For every arena of the suite, every trained
//! learner (one per seed) is run frozen from each of the arena's start poses for
//! `test_moves` avoidance moves, in sessions seeded as a compare test's
//! ([`crate::compare::test_seed`]); the Braitenberg vehicle runs in the same sessions. Per
//! arena, the learners' L- is pooled over every start and seed and their net forward distance
//! is the mean per run; the bound holds in an arena when the learners' L- is at most the
//! vehicle's + [`BOUND_EXTRA_L_MINUS`] and their distance at least [`BOUND_MIN_TRAVEL`] of the
//! vehicle's. The suite's aggregate is the median and the worst arena of both, and the share
//! of arenas where the bound holds.

use std::ops::ControlFlow::Continue;

use khepera_sim::{Arena, Pose};
use qlearn::rng::streams;
use qlearn::{Braitenberg, Controller, Span, SplitRng};
use serde::Serialize;

use crate::drive::{drive, frozen_act};
use crate::error::LabError;
use crate::experiment::RunConfig;
use crate::learners::AnyLearner;
use crate::session::Session;

/// The bound's allowance over the vehicle's L- in the same sessions.
pub const BOUND_EXTRA_L_MINUS: f64 = 0.02;
/// The bound's share of the vehicle's net forward distance in the same sessions.
pub const BOUND_MIN_TRAVEL: f64 = 0.5;

/// The simulator seed of learning episode `episode` of a run seeded `seed`.
pub fn episode_seed(seed: u64, episode: u64) -> u64 {
    let mut z = seed ^ (0xE915_0000_0000_0000 | episode).wrapping_mul(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The plan of a run's learning episodes through [`RunConfig::train_arenas`], drawn as the
/// module's documentation says.
pub struct Episodes {
    rng: SplitRng,
    /// Episodes drawn so far.
    drawn: u64,
    /// Avoidance moves per episode.
    moves: u64,
}

/// One learning episode: where it takes place.
pub struct Episode<'a> {
    arena: &'a Arena,
    start: Pose,
    seed: u64,
}

impl Episode<'_> {
    /// A session of the episode, the first of the learning.
    pub fn session(&self, config: &RunConfig) -> Result<Session, LabError> {
        Ok(config.session_in(self.arena, self.start, self.seed)?)
    }

    /// Moves `session`'s robot into this episode.
    pub fn relocate(&self, config: &RunConfig, session: &mut Session) -> Result<(), LabError> {
        Ok(session.relocate(self.arena, config.sim.clone(), self.start, self.seed)?)
    }
}

impl Episodes {
    /// The episodes of the run `config`, none drawn yet.
    pub fn new(config: &RunConfig) -> Self {
        Self {
            rng: SplitRng::stream(config.seed, streams::TRAIN_ARENA),
            drawn: 0,
            moves: u64::from(config.episode_moves.max(1)),
        }
    }

    /// Whether the episode under way is over after `moves` avoidance moves of the learning.
    pub fn due(&self, moves: u32) -> bool {
        self.drawn > 0 && u64::from(moves) >= self.drawn * self.moves
    }

    /// The next episode, or `None` when the learning is in `config.arena` alone.
    pub fn next<'a>(&mut self, config: &'a RunConfig) -> Result<Option<Episode<'a>>, LabError> {
        let arenas = &config.train_arenas;
        if arenas.is_empty() {
            return Ok(None);
        }
        let arena = &arenas[self.rng.below(arenas.len() as u32) as usize];
        if arena.starts.is_empty() {
            return Err(LabError::Config {
                field: "train-arenas",
                reason: format!("arena `{}` has no start pose", arena.name),
            });
        }
        let start = arena.starts[self.rng.below(arena.starts.len() as u32) as usize];
        let seed = episode_seed(config.seed, self.drawn);
        self.drawn += 1;
        Ok(Some(Episode { arena, start, seed }))
    }
}

/// The arenas a run seeded `seed` learns in, episode by episode, for `iterations` learning
/// moves (the names, in order; empty when it learns in `config.arena` alone).
pub fn episode_arenas(config: &RunConfig, seed: u64, iterations: u32) -> Vec<String> {
    let config = RunConfig {
        seed,
        ..config.clone()
    };
    let mut episodes = Episodes::new(&config);
    let count = u64::from(iterations).div_ceil(episodes.moves).max(1);
    (0..count)
        .map_while(|_| episodes.next(&config).ok().flatten())
        .map(|e| e.arena.name.clone())
        .collect()
}

/// The frozen runs of one subject in one arena, pooled over starts and seeds.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Pool {
    avoidance_moves: u64,
    positive: u64,
    negative: u64,
    distance_mm: f64,
    runs: u64,
    reflex_moves: Option<u64>,
}

impl Pool {
    fn add(&mut self, i: &qlearn::Indicators, reflex: Option<u32>) {
        self.avoidance_moves += u64::from(i.avoidance_moves);
        self.positive += u64::from(i.positive);
        self.negative += u64::from(i.negative);
        self.distance_mm += f64::from(i.distance_mm);
        self.runs += 1;
        if let Some(r) = reflex {
            *self.reflex_moves.get_or_insert(0) += u64::from(r);
        }
    }

    fn merge(&mut self, other: &Self) {
        self.avoidance_moves += other.avoidance_moves;
        self.positive += other.positive;
        self.negative += other.negative;
        self.distance_mm += other.distance_mm;
        self.runs += other.runs;
        if let Some(r) = other.reflex_moves {
            *self.reflex_moves.get_or_insert(0) += r;
        }
    }

    fn rate(&self, n: u64) -> f64 {
        n as f64 / self.avoidance_moves.max(1) as f64
    }

    fn distance_per_run(&self) -> f64 {
        self.distance_mm / self.runs.max(1) as f64
    }
}

/// The suite's verdict in one arena.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ArenaOutcome {
    /// The arena's name (a generated arena's spec).
    pub arena: String,
    /// The learners' L+, pooled over every start pose and seed.
    pub l_plus: f64,
    /// The learners' L-, pooled likewise.
    pub l_minus: f64,
    /// The learners' mean net forward distance per run, mm.
    pub distance_mm: f64,
    /// The Braitenberg vehicle's L- in the same sessions.
    pub vehicle_l_minus: f64,
    /// The vehicle's mean net forward distance per run in the same sessions, mm.
    pub vehicle_distance_mm: f64,
    /// `distance_mm / vehicle_distance_mm` (`None` when the vehicle did not move forward).
    pub travel: Option<f64>,
    /// With a reflex: the share of the learners' avoidance moves the reflex chose.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reflex_share: Option<f64>,
    /// Whether the bound holds here.
    pub holds: bool,
}

/// The frozen tests over a suite of arenas, and their aggregate.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SuiteReport {
    /// Avoidance moves of each frozen run, from each start pose.
    pub test_moves: u32,
    /// The bound's allowance over the vehicle's L-.
    pub bound_extra_l_minus: f64,
    /// The bound's share of the vehicle's distance.
    pub bound_min_travel: f64,
    /// Every arena, in the suite's order.
    pub arenas: Vec<ArenaOutcome>,
    /// The median of the arenas' L-.
    pub median_l_minus: f64,
    /// The largest L- of an arena, and the arena.
    pub worst_l_minus: (f64, String),
    /// The median of the arenas' travel (their distance over the vehicle's).
    pub median_travel: Option<f64>,
    /// The smallest travel of an arena, and the arena.
    pub worst_travel: Option<(f64, String)>,
    /// Arenas where the bound holds.
    pub holding: usize,
    /// `holding` over the arenas.
    pub share_holding: f64,
}

/// One learner's frozen tests over a suite (a comparison's row).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LearnerSuite {
    /// The learner.
    pub learner: crate::learners::LearnerKind,
    /// Its tests.
    #[serde(flatten)]
    pub suite: SuiteReport,
}

/// The vehicle of figure 3 as the test's reference, with `config`'s rounding.
fn vehicle(config: &RunConfig) -> Braitenberg {
    Braitenberg {
        rounding: config.readings.braitenberg_rounding,
        ..Braitenberg::default()
    }
}

/// One frozen run in `arena` from start `index`: [`Span::moves`]`(moves, max_steps_per_move)`.
fn frozen_run(
    config: &RunConfig,
    arena: &Arena,
    seed: u64,
    index: usize,
    moves: u32,
    max_steps_per_move: u32,
    avoid: &mut dyn FnMut(&qlearn::Situation) -> qlearn::WheelCommand,
) -> Result<qlearn::Indicators, LabError> {
    let mut session = config.session_in(
        arena,
        arena.starts[index],
        crate::compare::test_seed(seed, index),
    )?;
    drive(
        &mut session,
        Span::moves(moves, max_steps_per_move),
        &mut 0,
        |session, _| {
            session.step(avoid);
            Ok::<_, LabError>(Continue(()))
        },
    )?;
    Ok(*session.indicators())
}

/// Tests every learner of `learners` (trained with `config`, one per seed) frozen in every
/// arena of `suite`, beside the Braitenberg vehicle in the same sessions; see the module's
/// documentation for the protocol and the bound. In parallel over the arenas; the result does
/// not depend on the number of threads.
pub fn test_suite(
    config: &RunConfig,
    learners: &[(u64, &AnyLearner)],
    suite: &[Arena],
    test_moves: u32,
    max_steps_per_move: u32,
) -> Result<SuiteReport, LabError> {
    use rayon::prelude::*;
    let counting = config.reflexes != crate::reflex::Reflex::None;
    let outcomes = suite
        .par_iter()
        .map(|arena| {
            let (mut learned, mut reference) = (Pool::default(), Pool::default());
            for &(seed, learner) in learners {
                for index in 0..arena.starts.len() {
                    let run =
                        |avoid: &mut dyn FnMut(&qlearn::Situation) -> qlearn::WheelCommand| {
                            frozen_run(
                                config,
                                arena,
                                seed,
                                index,
                                test_moves,
                                max_steps_per_move,
                                avoid,
                            )
                        };
                    let mut frozen = learner.clone();
                    let mut reflex = 0u32;
                    let i = run(&mut |s| frozen_act(config, &mut frozen, s, &mut reflex))?;
                    let mut one = Pool::default();
                    one.add(&i, counting.then_some(reflex));
                    learned.merge(&one);
                    let mut avoider = vehicle(config);
                    let i = run(&mut |s| avoider.decide(s))?;
                    reference.add(&i, None);
                }
            }
            Ok(outcome(arena, &learned, &reference))
        })
        .collect::<Result<Vec<_>, LabError>>()?;
    Ok(aggregate(test_moves, outcomes))
}

fn outcome(arena: &Arena, learned: &Pool, reference: &Pool) -> ArenaOutcome {
    let l_minus = learned.rate(learned.negative);
    let vehicle_l_minus = reference.rate(reference.negative);
    let distance_mm = learned.distance_per_run();
    let vehicle_distance_mm = reference.distance_per_run();
    let travel = (vehicle_distance_mm > 0.0).then(|| distance_mm / vehicle_distance_mm);
    ArenaOutcome {
        arena: arena.name.clone(),
        l_plus: learned.rate(learned.positive),
        l_minus,
        distance_mm,
        vehicle_l_minus,
        vehicle_distance_mm,
        travel,
        reflex_share: learned.reflex_moves.map(|n| learned.rate(n)),
        holds: l_minus <= vehicle_l_minus + BOUND_EXTRA_L_MINUS
            && distance_mm >= BOUND_MIN_TRAVEL * vehicle_distance_mm,
    }
}

/// The median of `values` (the mean of the middle two for an even count).
fn median(mut values: Vec<f64>) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    let n = values.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(values[n / 2]),
        _ => Some(0.5 * (values[n / 2 - 1] + values[n / 2])),
    }
}

fn aggregate(test_moves: u32, arenas: Vec<ArenaOutcome>) -> SuiteReport {
    let worst_l_minus = arenas
        .iter()
        .max_by(|a, b| a.l_minus.total_cmp(&b.l_minus))
        .map_or((0.0, String::new()), |a| (a.l_minus, a.arena.clone()));
    let travels: Vec<(f64, &str)> = arenas
        .iter()
        .filter_map(|a| a.travel.map(|t| (t, a.arena.as_str())))
        .collect();
    let holding = arenas.iter().filter(|a| a.holds).count();
    SuiteReport {
        test_moves,
        bound_extra_l_minus: BOUND_EXTRA_L_MINUS,
        bound_min_travel: BOUND_MIN_TRAVEL,
        median_l_minus: median(arenas.iter().map(|a| a.l_minus).collect()).unwrap_or(0.0),
        worst_l_minus,
        median_travel: median(travels.iter().map(|t| t.0).collect()),
        worst_travel: travels
            .iter()
            .min_by(|a, b| a.0.total_cmp(&b.0))
            .map(|(t, name)| (*t, (*name).to_owned())),
        share_holding: holding as f64 / arenas.len().max(1) as f64,
        holding,
        arenas,
    }
}

/// Refuses a suite that shares an arena with the learning: a generated arena of the same
/// style and seed, or the same named arena or file (`training` and `suite` as written, lists
/// expanded).
pub fn check_disjoint(training: &[String], suite: &[String]) -> Result<(), LabError> {
    let shared = khepera_sim::arena_list::shared(training, suite);
    if shared.is_empty() {
        return Ok(());
    }
    Err(LabError::Config {
        field: "test-suite",
        reason: format!(
            "{} {} also among the learning arenas: a suite tests where the learner never \
             learned (use other seeds or arenas)",
            shared.join(", "),
            if shared.len() == 1 { "is" } else { "are" }
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learners::LearnerKind;
    use khepera_sim::arena_list::expand;

    #[test]
    fn the_episodes_arenas_are_drawn_from_the_seed() {
        let mut config = RunConfig::new(Arena::resolve("a4").unwrap(), 1);
        assert!(episode_arenas(&config, 1, 200).is_empty());
        config.train_arenas = expand("a4,gen:clutter:1..3")
            .unwrap()
            .iter()
            .map(|n| Arena::resolve(n).unwrap())
            .collect();
        let a = episode_arenas(&config, 1, 1_000);
        assert_eq!(a.len(), 20, "1000 moves in episodes of 50");
        assert_eq!(a, episode_arenas(&config, 1, 1_000));
        assert_ne!(a, episode_arenas(&config, 2, 1_000));
        let distinct: std::collections::BTreeSet<&String> = a.iter().collect();
        assert!(distinct.len() > 1, "{a:?}");
    }

    #[test]
    fn a_suite_reports_every_arena_the_same_from_run_to_run() {
        let config = RunConfig::new(Arena::resolve("a4").unwrap(), 1);
        let suite: Vec<Arena> = ["maze", "gen:rooms:1001"]
            .iter()
            .map(|n| Arena::resolve(n).unwrap())
            .collect();
        let learner = config.build_learner(LearnerKind::Qtable, 1, 10);
        let report = test_suite(&config, &[(1, &learner), (2, &learner)], &suite, 40, 50).unwrap();
        assert_eq!(report.arenas.len(), 2);
        assert_eq!(report.arenas[1].arena, "gen:rooms:1001");
        assert!(report.arenas.iter().all(|a| a.reflex_share.is_none()));
        assert_eq!(
            report.holding,
            report.arenas.iter().filter(|a| a.holds).count()
        );
        assert!(report.worst_l_minus.0 >= report.median_l_minus);
        assert_eq!(
            report,
            test_suite(&config, &[(1, &learner), (2, &learner)], &suite, 40, 50).unwrap()
        );
    }

    #[test]
    fn a_suite_sharing_the_learning_arenas_is_refused() {
        let train = expand("a4,gen:clutter:1..50").unwrap();
        let suite = expand("maze,gen:clutter:7:900x900,a4").unwrap();
        let e = check_disjoint(&train, &suite).unwrap_err().to_string();
        assert!(
            e.contains("gen:clutter:7:900x900, a4 are also among the learning arenas"),
            "{e}"
        );
        check_disjoint(&train, &expand("maze,table,gen:rooms:1001..1020").unwrap()).unwrap();
    }
}
