//! A whole comparison: every cell in parallel, then the rows.

use serde::{Deserialize, Serialize};

use super::cell::{Cell, CellObserver, Subject, learner_cell_against, reference_cell_against};
use super::criterion::CriterionConfig;
use super::summary::{Row, SpeedUp};
use crate::error::LabError;
use crate::experiment::{ControllerKind, RunConfig};
use crate::learners::LearnerKind;

/// Where a learner's exploration fades to zero.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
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

/// A whole comparison.
#[derive(Debug, Clone, Serialize)]
pub struct Comparison {
    /// The settings.
    pub config: CompareConfig,
    /// The learning arena's name.
    pub arena: String,
    /// The name of the arena of the frozen tests and the references (the learning arena's,
    /// unless the comparison tests elsewhere).
    pub test_arena: String,
    /// The seeds.
    pub seeds: Vec<u64>,
    /// One row per learner, then the references (Braitenberg, random).
    pub rows: Vec<Row>,
    /// Each learner's speed-up over `qtable` (empty if `qtable` was not run); serialised as a
    /// list of `{learner, speedup}`.
    #[serde(serialize_with = "speedup_list")]
    pub speedups: Vec<(LearnerKind, SpeedUp)>,
    /// Every cell, subject-major and seed order.
    pub cells: Vec<Cell>,
    /// Simulated control steps, every cell.
    pub total_steps: u64,
}

/// `speedups` as a list of `{learner, speedup}` objects.
fn speedup_list<S: serde::Serializer>(
    speedups: &[(LearnerKind, SpeedUp)],
    serializer: S,
) -> Result<S::Ok, S::Error> {
    #[derive(Serialize)]
    struct Entry {
        learner: LearnerKind,
        speedup: SpeedUp,
    }
    serializer.collect_seq(
        speedups
            .iter()
            .map(|&(learner, speedup)| Entry { learner, speedup }),
    )
}

/// The reference controllers of every comparison.
pub const REFERENCES: [ControllerKind; 2] = [ControllerKind::Braitenberg, ControllerKind::Random];

/// Makes the observer of one (subject, seed) cell, e.g. its recording; `None` leaves the cell
/// unwatched. Called on the worker thread that runs the cell, just before it starts.
pub type CellWatch<'a> =
    dyn Fn(Subject, u64) -> Result<Option<Box<CellObserver<'static>>>, LabError> + Sync + 'a;

/// The [`CellWatch`] of a comparison nobody watches.
pub fn unwatched(_: Subject, _: u64) -> Result<Option<Box<CellObserver<'static>>>, LabError> {
    Ok(None)
}

/// Runs every (learner, seed) cell and the reference rows, in parallel over the machine's
/// cores, each cell shown to the observer `watch` makes for it ([`unwatched`] makes none): a
/// learner's learning session, a reference's test from the first start pose. Watching does not
/// change any result. `progress` is told each finished cell. `checkpoint` is called before each
/// cell starts: a caller that wants to cancel (the Python binding on Ctrl-C) unwinds from it,
/// and since rayon finishes the jobs it has queued before it re-raises a panic, this is what
/// lets the queued cells stop at once instead of all running first. The result does not depend
/// on the number of threads.
pub fn compare(
    base: &RunConfig,
    learners: &[LearnerKind],
    seeds: &[u64],
    config: &CompareConfig,
    progress: &(dyn Fn() + Sync),
    checkpoint: &(dyn Fn() + Sync),
    watch: &CellWatch<'_>,
) -> Result<Comparison, LabError> {
    use rayon::prelude::*;
    config.criterion.validate()?;
    if config.budget == 0 {
        return Err(LabError::Config {
            field: "budget",
            reason: "must be at least 1".to_string(),
        });
    }
    for (field, arena) in [("arena", &base.arena), ("test-arena", base.tested_in())] {
        if arena.starts.is_empty() {
            return Err(LabError::Config {
                field,
                reason: format!("arena `{}` has no start pose", arena.name),
            });
        }
    }
    let subjects: Vec<Subject> = learners
        .iter()
        .map(|&k| Subject::Learner(k))
        .chain(REFERENCES.iter().map(|&c| Subject::Reference(c)))
        .collect();
    let run_cell = |subject: Subject, seed: u64, reference_mm: Option<f32>| {
        checkpoint();
        let mut observer = watch(subject, seed)?;
        let observer: &mut CellObserver<'_> = match observer.as_deref_mut() {
            Some(o) => o,
            None => &mut (),
        };
        let cell = match (subject, reference_mm) {
            (Subject::Learner(kind), Some(r)) => {
                learner_cell_against(base, kind, seed, config, r, observer)
            }
            (Subject::Learner(_), None) => unreachable!("a learner cell runs after its reference"),
            (Subject::Reference(kind), r) => {
                reference_cell_against(base, kind, seed, config, r, observer)
            }
        };
        progress();
        cell
    };
    // The Braitenberg vehicle's cell of each seed measures the travel reference of every cell
    // of that seed: those run first, once.
    let vehicle = Subject::Reference(ControllerKind::Braitenberg);
    let vehicle_cells: Vec<Cell> = seeds
        .par_iter()
        .map(|&seed| run_cell(vehicle, seed, None))
        .collect::<Result<_, _>>()?;
    let reference_of = |seed: u64| {
        vehicle_cells
            .iter()
            .find(|c| c.seed == seed)
            .map(|c| c.reference_mm)
    };
    let jobs: Vec<(Subject, u64)> = subjects
        .iter()
        .filter(|&&s| s != vehicle)
        .flat_map(|&s| seeds.iter().map(move |&seed| (s, seed)))
        .collect();
    // The slow cells (learners that never learn) first, so that the pool stays busy at the end:
    // the order of execution does not change the results, which are collected in job order.
    let mut others: Vec<Cell> = jobs
        .par_iter()
        .map(|&(subject, seed)| run_cell(subject, seed, reference_of(seed)))
        .collect::<Result<_, _>>()?;
    // Every cell, subject-major in `subjects`' order (the learners, the vehicle, random),
    // seeds in order.
    let random = others.split_off(learners.len() * seeds.len());
    let mut cells = others;
    cells.extend(vehicle_cells);
    cells.extend(random);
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
        test_arena: base.tested_in().name.clone(),
        seeds: seeds.to_vec(),
        rows,
        speedups,
        cells,
        total_steps,
    })
}
