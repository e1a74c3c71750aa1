//! What the drift examples (`drift.rs`, `drift_arenas.rs`) share: the learning to B and 10 B
//! with its search for the first passing criterion test, the frozen tests of one copy and of
//! the Braitenberg vehicle, their means over seeds, and the command line's options.
// Each example uses part of what is here.
#![allow(dead_code)]

use khepera_lab::compare::{CompareConfig, CriterionConfig, Pooled, test_frozen, travel_reference};
use khepera_lab::experiment::{ControllerKind, RunConfig};
use khepera_lab::frozen_runs::{MAX_STEPS_PER_MOVE, controller_runs, frozen_learner_runs};
use khepera_lab::learners::{AnyLearner, LearnerKind};
use khepera_lab::session::Session;
use khepera_sim::Arena;
use qlearn::{Learner, Span};

/// Avoidance moves of the criterion's test and of the long runs.
pub const SHORT: u32 = 50;
pub const LONG: u32 = 300;
/// The criterion's test interval and budget for the first passing test.
const EVERY: u32 = 50;
const CRITERION_BUDGET: u32 = 5_000;

/// Pooled indicators of the criterion's test and of the 300-move runs in one arena.
#[derive(Clone, Copy, Default)]
pub struct Tests {
    pub short: Pooled,
    pub long: Pooled,
}

impl Tests {
    /// The pooled runs of `[SHORT, LONG]` moves.
    fn of(pooled: &[Pooled]) -> Self {
        Self {
            short: pooled[0],
            long: pooled[1],
        }
    }
}

pub fn mean(values: impl Iterator<Item = f32>) -> f64 {
    let v: Vec<f64> = values.map(f64::from).collect();
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

/// Mean L- and mean distance per run over seeds.
#[derive(Clone, Copy)]
pub struct Cell {
    pub l_minus: f64,
    pub distance: f64,
}

/// The mean over `tests` of the criterion's test (`long` false) or of the 300-move runs.
pub fn cell(tests: &[&Tests], long: bool) -> Cell {
    let pick = |t: &&Tests| if long { t.long } else { t.short };
    Cell {
        l_minus: mean(tests.iter().map(|t| pick(t).l_minus())),
        distance: mean(tests.iter().map(|t| pick(t).distance_per_run_mm())),
    }
}

/// The frozen tests of `learner` in each of `arenas`.
pub fn test_copy(
    base: &RunConfig,
    arenas: &[&Arena],
    seed: u64,
    learner: &AnyLearner,
) -> Vec<Tests> {
    arenas
        .iter()
        .map(|arena| {
            Tests::of(
                &frozen_learner_runs(base, arena, seed, &[SHORT, LONG], learner)
                    .expect("frozen runs"),
            )
        })
        .collect()
}

/// The Braitenberg vehicle's tests of `seed` in each of `arenas`.
pub fn vehicle(arenas: &[&Arena], seed: u64) -> Vec<Tests> {
    let base = RunConfig::new(arenas[0].clone(), seed);
    arenas
        .iter()
        .map(|arena| {
            Tests::of(
                &controller_runs(
                    &base,
                    arena,
                    seed,
                    &[SHORT, LONG],
                    ControllerKind::Braitenberg,
                )
                .expect("the vehicle's runs"),
            )
        })
        .collect()
}

/// Learns `kind` in `session` (the first episode's) to its paper budget B and on to 10 B,
/// testing the copy in the criterion's test every `EVERY` moves up to `CRITERION_BUDGET` until
/// one passes.
/// `before_step(session, moves)` may move the robot between episodes; `test(k, learner)` tests
/// the copy at B (`k` 0) and at 10 B (`k` 1), with its reflex and without.
pub fn learn_to_10b(
    config: &RunConfig,
    kind: LearnerKind,
    seed: u64,
    mut session: Session,
    mut before_step: impl FnMut(&mut Session, u32),
    mut test: impl FnMut(usize, &AnyLearner) -> (Vec<Tests>, Vec<Tests>),
) -> Learned {
    let budget = kind.paper_budget();
    let mut learner = config.build_learner(kind, seed, budget);
    let criterion = CompareConfig::default();
    let reference = travel_reference(config, seed, &criterion).expect("the vehicle's test");
    let mut first_pass = None;
    let mut tests: [Vec<Tests>; 2] = [Vec::new(), Vec::new()];
    let mut off: [Vec<Tests>; 2] = [Vec::new(), Vec::new()];
    let mut steps = 0u64;
    let limit = Span::moves(10 * budget, MAX_STEPS_PER_MOVE).max_steps;
    let mut moves = 0u32;
    let search_until = CRITERION_BUDGET.min(10 * budget);
    for (k, target) in [budget, 10 * budget].into_iter().enumerate() {
        while moves < target && steps < limit {
            before_step(&mut session, moves);
            let outcome = session.learn(&mut learner, &mut |l, s| l.act(s, true));
            steps += 1;
            if outcome.learned {
                moves += 1;
                let searching = first_pass.is_none() && moves <= search_until;
                if searching && moves.is_multiple_of(EVERY) {
                    let (pooled, _) =
                        test_frozen(config, seed, &criterion, &learner).expect("a criterion test");
                    if CriterionConfig::default().passes(&pooled, reference) {
                        first_pass = Some((moves, pooled.l_minus()));
                    }
                }
            }
        }
        (tests[k], off[k]) = test(k, &learner);
    }
    Learned {
        first_pass,
        tests,
        off,
    }
}

/// What [`learn_to_10b`] found.
pub struct Learned {
    /// L- of the first passing criterion test in `a4`, and its learning moves.
    pub first_pass: Option<(u32, f32)>,
    /// The tests of the copies at B and at 10 B, with the reflex and without.
    pub tests: [Vec<Tests>; 2],
    pub off: [Vec<Tests>; 2],
}

/// The first passes' cell: how many of `runs` passed, their mean learning moves and mean L-.
pub fn first_pass_cell(passed: &[(u32, f32)], runs: usize) -> String {
    format!(
        "{}/{} · {:.0} · {:.3}",
        passed.len(),
        runs,
        mean(passed.iter().map(|p| p.0 as f32)),
        mean(passed.iter().map(|p| p.1))
    )
}

/// Every (candidate, learner, seed) run, candidates outermost.
pub fn jobs(candidates: usize, learners: &[LearnerKind], seeds: &[u64]) -> Vec<Job> {
    let mut jobs = Vec::new();
    for c in 0..candidates {
        for &k in learners {
            for &s in seeds {
                jobs.push((c, k, s));
            }
        }
    }
    jobs
}

/// A run: candidate index, learner, seed.
pub type Job = (usize, LearnerKind, u64);

/// The outcomes of candidate `c`'s runs of `kind`, in seed order.
pub fn runs_of<'a, O>(jobs: &[Job], outcomes: &'a [O], c: usize, kind: LearnerKind) -> Vec<&'a O> {
    jobs.iter()
        .zip(outcomes)
        .filter(|((jc, jk, _), _)| *jc == c && *jk == kind)
        .map(|(_, o)| o)
        .collect()
}

/// The value after `name` on the command line.
pub fn arg(name: &str) -> Option<String> {
    let args: Vec<String> = std::env::args().collect();
    args.iter()
        .position(|a| a == name)
        .and_then(|k| args.get(k + 1).cloned())
}

/// `--seeds N`: the seeds 1..=N, default 30.
pub fn seeds() -> Vec<u64> {
    (1..=arg("--seeds").map_or(30, |s| s.parse().expect("--seeds N"))).collect()
}

/// `--candidates a,b,...` (`default` without it), each read by `parse`.
pub fn candidates<C>(default: &str, parse: impl Fn(&str) -> C) -> Vec<C> {
    arg("--candidates")
        .as_deref()
        .unwrap_or(default)
        .split(',')
        .map(parse)
        .collect()
}

/// `--learners a,b,...`: default all nine.
pub fn learners() -> Vec<LearnerKind> {
    match arg("--learners") {
        Some(list) => list
            .split(',')
            .map(|n| LearnerKind::from_name(n).expect("a learner"))
            .collect(),
        None => LearnerKind::ALL.to_vec(),
    }
}
