//! `compare`: `khepera_lab::compare::compare` (every learner under one objective learning
//! criterion, figures 25, 45 and 46) as plain dicts of numpy arrays.

use khepera_lab::compare::{
    CompareConfig, Comparison, CriterionConfig, Horizon, REFERENCES, compare as lab_compare,
    unwatched,
};
use khepera_lab::experiment::RunConfig;
use khepera_lab::learners::LearnerKind;
use khepera_lab::rows;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use serde::Serialize;

use crate::columns::{dict, table};
use crate::convert::{shortest_f64, within};
use crate::envs::resolve_arena;
use crate::errors;
use crate::learner;
use crate::work::interruptible;

/// `"all"`, a comma-separated string of names, or a sequence of names.
fn learners(value: &Bound<'_, PyAny>) -> PyResult<Vec<LearnerKind>> {
    let names: Vec<String> = if let Ok(s) = value.cast::<PyString>() {
        let s = s.to_str()?;
        if s.trim() == "all" {
            return Ok(LearnerKind::ALL.to_vec());
        }
        s.split(',')
            .map(str::trim)
            .filter(|n| !n.is_empty())
            .map(str::to_owned)
            .collect()
    } else {
        value
            .extract()
            .map_err(|_| errors::config("learners must be \"all\" or a list of learner names"))?
    };
    let mut kinds = Vec::new();
    for name in &names {
        let kind = learner::kind(name)?;
        if !kinds.contains(&kind) {
            kinds.push(kind);
        }
    }
    if kinds.is_empty() {
        return Err(errors::config("learners must name at least one learner"));
    }
    Ok(kinds)
}

/// `compare`'s settings as Python shows them: each `f32` as the shortest decimal that reads
/// back to it (`0.02`).
#[derive(Serialize)]
struct Settings<'a> {
    arena: &'a str,
    test_arena: &'a str,
    budget: u32,
    horizon: &'static str,
    every: u32,
    test_moves: u32,
    max_collisions: f64,
    min_positive: f64,
    min_travel: f64,
    max_steps_per_move: u32,
    seconds_per_move: f64,
    seeds: &'a [u64],
}

impl<'a> Settings<'a> {
    fn of(c: &'a Comparison) -> Self {
        let config = &c.config;
        let k = &config.criterion;
        Self {
            arena: &c.arena,
            test_arena: &c.test_arena,
            budget: config.budget,
            horizon: match config.horizon {
                Horizon::Paper => "paper",
                Horizon::Budget => "budget",
            },
            every: k.every,
            test_moves: k.test_moves,
            max_collisions: shortest_f64(k.max_collisions),
            min_positive: shortest_f64(k.min_positive),
            min_travel: shortest_f64(k.min_travel),
            max_steps_per_move: config.max_steps_per_move,
            seconds_per_move: config.seconds_per_move,
            seeds: &c.seeds,
        }
    }
}

/// `{"cells", "rows", "curves", "config", "total_steps"}`: the tables of [`rows::Cell`]
/// (with [`rows::CellDetail`]'s columns after the CSV's), [`rows::Subject`] and
/// [`rows::LearningCurve`].
fn to_dict<'py>(py: Python<'py>, c: &Comparison) -> PyResult<Bound<'py, PyDict>> {
    let cells = table(py, &rows::Cell::all(c))?;
    cells.update(table(py, &rows::CellDetail::all(c))?.as_mapping())?;
    let config = pythonize::pythonize(py, &Settings::of(c)).map_err(PyErr::from)?;
    dict(
        py,
        [
            ("cells", cells.into_any()),
            ("rows", table(py, &rows::Subject::all(c))?.into_any()),
            (
                "curves",
                table(py, &rows::LearningCurve::all(c))?.into_any(),
            ),
            ("config", config),
            ("total_steps", c.total_steps.into_pyobject(py)?.into_any()),
        ],
    )
}

/// Every learner under one objective learning criterion, with Braitenberg and random as
/// references. See the package's `compare` for the arguments.
#[pyfunction]
#[pyo3(signature = (learners = None, *, arena = crate::convert::Place::named("a4"), test_arena = None, runs = 30, budget = 5000, seed = 1, every = 50, test_moves = 50, max_collisions = 0.02, min_positive = 0.05, min_travel = 0.5, horizon = "paper", max_steps_per_move = 50, seconds_per_move = 0.4, curves = true, dyna_planning = "seen-pairs", cluster_forward = "one-fewer", cluster_motion = "wheel-signs", cluster_spread = "target", braitenberg_rounding = "nearest", wheel_noise = None, sensor_gain_noise = None, sensor_offset_noise = None, forbid = crate::convert::Place::named("none"), reward = "paper", reflexes = "none", recipe = "paper", robot_model = "khepera1"))]
#[allow(clippy::too_many_arguments)]
pub fn compare<'py>(
    py: Python<'py>,
    learners: Option<&Bound<'py, PyAny>>,
    arena: crate::convert::Place,
    test_arena: Option<crate::convert::Place>,
    #[pyo3(from_py_with = crate::convert::int)] runs: i128,
    #[pyo3(from_py_with = crate::convert::int)] budget: i128,
    #[pyo3(from_py_with = crate::convert::int)] seed: i128,
    #[pyo3(from_py_with = crate::convert::int)] every: i128,
    #[pyo3(from_py_with = crate::convert::int)] test_moves: i128,
    max_collisions: f64,
    min_positive: f64,
    min_travel: f64,
    horizon: &str,
    #[pyo3(from_py_with = crate::convert::int)] max_steps_per_move: i128,
    seconds_per_move: f64,
    curves: bool,
    dyna_planning: &str,
    cluster_forward: &str,
    cluster_motion: &str,
    cluster_spread: &str,
    braitenberg_rounding: &str,
    wheel_noise: Option<f32>,
    sensor_gain_noise: Option<f32>,
    sensor_offset_noise: Option<f32>,
    forbid: crate::convert::Place,
    reward: &str,
    reflexes: &str,
    recipe: &str,
    robot_model: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let arena = arena.as_str();
    let test_arena = test_arena.as_ref().map(crate::convert::Place::as_str);
    let forbid = forbid.as_str();
    let kinds = match learners {
        None => LearnerKind::ALL.to_vec(),
        Some(v) => self::learners(v)?,
    };
    let big = i128::from(u32::MAX);
    let runs: u64 = within("runs", runs, 1, 10_000)?;
    let seed: u64 = within("seed", seed, 0, i128::from(u64::MAX) - i128::from(runs))?;
    let horizon = match horizon {
        "paper" => Horizon::Paper,
        "budget" => Horizon::Budget,
        other => {
            return Err(errors::config(format!(
                "horizon must be \"paper\" or \"budget\", not {other:?}"
            )));
        }
    };
    if !(seconds_per_move.is_finite() && seconds_per_move > 0.0) {
        return Err(errors::config(format!(
            "seconds_per_move must be a positive number, not {seconds_per_move}"
        )));
    }
    let config = CompareConfig {
        criterion: CriterionConfig {
            every: within("every", every, 1, big)?,
            test_moves: within("test_moves", test_moves, 1, big)?,
            max_collisions: max_collisions as f32,
            min_positive: min_positive as f32,
            min_travel: min_travel as f32,
        },
        budget: within("budget", budget, 1, big)?,
        horizon,
        max_steps_per_move: within("max_steps_per_move", max_steps_per_move, 1, big)?,
        seconds_per_move,
        keep_details: curves,
    };
    config.criterion.validate().map_err(errors::lab)?;
    let seeds: Vec<u64> = (0..runs).map(|k| seed + k).collect();
    let mut base = RunConfig::new(resolve_arena(arena)?, seeds[0]);
    base.test_arena = test_arena.map(resolve_arena).transpose()?;
    crate::readings::Settings {
        readings: [
            dyna_planning,
            cluster_forward,
            cluster_motion,
            cluster_spread,
        ],
        braitenberg_rounding,
        noise: [wheel_noise, sensor_gain_noise, sensor_offset_noise],
        remedies: [forbid, reward, reflexes],
        recipe,
        robot_model,
    }
    .apply(&mut base)?;
    let comparison = interruptible(py, |progress| {
        lab_compare(
            &base, &kinds, &seeds, &config, progress, progress, &unwatched,
        )
        .map(|mut c| {
            // The learners are kept only for their curves; drop them on the worker thread.
            for cell in &mut c.cells {
                cell.learner = None;
            }
            c
        })
    })?
    .map_err(errors::lab)?;
    debug_assert_eq!(
        comparison.rows.len(),
        kinds.len() + REFERENCES.len(),
        "one row per learner and reference"
    );
    to_dict(py, &comparison)
}
