//! `compare`: `khepera_lab::compare::compare` (every learner under one objective learning
//! criterion, figures 25, 45 and 46) as plain dicts of numpy arrays.

use khepera_lab::compare::{Comparison, Horizon, REFERENCES, compare as lab_compare, unwatched};
use khepera_lab::learners::LearnerKind;
use khepera_lab::rows;
use khepera_lab::settings::{CompareSettings, CompareSetup};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use serde::Serialize;

use crate::columns::{dict, table};
use crate::convert::shortest_f64;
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
/// references. See the package's `compare` for the arguments: `settings` are
/// `khepera_lab::settings::CompareSettings`.
#[pyfunction]
#[pyo3(signature = (learners = None, **settings))]
pub fn compare<'py>(
    py: Python<'py>,
    learners: Option<&Bound<'py, PyAny>>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let settings: CompareSettings = crate::settings::from_kwargs(py, "compare", settings)?;
    let kinds = match learners {
        None => LearnerKind::ALL.to_vec(),
        Some(v) => self::learners(v)?,
    };
    let CompareSetup {
        base,
        seeds,
        config,
        ..
    } = settings.resolve().map_err(errors::lab)?;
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
