//! `compare`: `khepera_lab::compare::compare` (every learner under one objective learning
//! criterion, figures 25, 45 and 46) as plain dicts of numpy arrays.

use khepera_lab::MeanStd;
use khepera_lab::compare::{
    Cell, Comparison, Horizon, REFERENCES, SpeedUp, Subject, TravelClass, compare as lab_compare,
    unwatched,
};
use khepera_lab::learners::LearnerKind;
use khepera_lab::settings::{CompareSettings, CompareSetup};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyString};
use qlearn::Memory;

use crate::convert::{float_column, int_column, seed_column, shortest_f64};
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

fn strings<'py>(py: Python<'py>, v: Vec<&'static str>) -> PyResult<Bound<'py, PyAny>> {
    py.import("numpy")?.getattr("array")?.call1((v, "U"))
}

fn never(v: Option<f64>) -> f64 {
    v.unwrap_or(f64::INFINITY)
}

/// `{"cells", "rows", "curves", "config", ...}`.
fn to_dict<'py>(py: Python<'py>, c: &Comparison) -> PyResult<Bound<'py, PyDict>> {
    let config = &c.config;
    let kind_of = |s: Subject| match s {
        Subject::Learner(_) => "learner",
        Subject::Reference(_) => "reference",
    };

    // One row per (subject, seed).
    let cell_f32 =
        |f: fn(&Cell) -> f32| float_column(py, &c.cells.iter().map(f).collect::<Vec<f32>>());
    let cells = PyDict::new(py);
    // The names of `khepera compare --csv`'s columns, and a few more.
    cells.set_item(
        "subject",
        strings(py, c.cells.iter().map(|x| x.subject.name()).collect())?,
    )?;
    cells.set_item(
        "kind",
        strings(py, c.cells.iter().map(|x| kind_of(x.subject)).collect())?,
    )?;
    let seeds: Vec<u64> = c.cells.iter().map(|x| x.seed).collect();
    cells.set_item("seed", seed_column(py, seeds))?;
    let moves_to_learn: Vec<f64> = c
        .cells
        .iter()
        .map(|x| x.moves_to_learn.map_or(f64::NAN, f64::from))
        .collect();
    cells.set_item("moves_to_learn", moves_to_learn.into_pyarray(py))?;
    let learned: Vec<bool> = c.cells.iter().map(|x| x.moves_to_learn.is_some()).collect();
    cells.set_item("learned", learned.into_pyarray(py))?;
    let learning_time: Vec<f64> = c
        .cells
        .iter()
        .map(|x| x.learning_time_s(config).unwrap_or(f64::NAN))
        .collect();
    cells.set_item("learning_time_s", learning_time.into_pyarray(py))?;
    let moves: Vec<u32> = c.cells.iter().map(|x| x.moves).collect();
    cells.set_item("moves", int_column(py, &moves))?;
    let updates: Vec<u64> = c.cells.iter().map(|x| x.updates).collect();
    cells.set_item("updates", int_column(py, &updates))?;
    let memory_kind: Vec<&'static str> = c
        .cells
        .iter()
        .map(|x| match x.memory {
            Some(Memory::Table { .. }) => "table_percent",
            Some(Memory::Connections(_)) => "connections",
            None => "",
        })
        .collect();
    cells.set_item("memory_kind", strings(py, memory_kind)?)?;
    let memory: Vec<f32> = c
        .cells
        .iter()
        .map(|x| x.memory.map_or(f32::NAN, |m| m.figure()))
        .collect();
    cells.set_item("memory", float_column(py, &memory))?;
    let memory_is_table: Vec<bool> = c
        .cells
        .iter()
        .map(|x| matches!(x.memory, Some(Memory::Table { .. })))
        .collect();
    cells.set_item("memory_is_table", memory_is_table.into_pyarray(py))?;
    let tests: Vec<u32> = c.cells.iter().map(|x| x.tests).collect();
    cells.set_item("tests", int_column(py, &tests))?;
    let passed: Vec<bool> = c.cells.iter().map(|x| x.passed).collect();
    cells.set_item("passed", passed.into_pyarray(py))?;
    cells.set_item("l_plus", cell_f32(|x| x.after.l_plus()))?;
    cells.set_item("l_minus", cell_f32(|x| x.after.l_minus()))?;
    cells.set_item("g", cell_f32(|x| x.after.g()))?;
    cells.set_item(
        "distance_mm_per_run",
        cell_f32(|x| x.after.distance_per_run_mm()),
    )?;
    cells.set_item("reference_mm_per_run", cell_f32(|x| x.reference_mm))?;
    cells.set_item(
        "class",
        strings(py, c.cells.iter().map(|x| x.class.name()).collect())?,
    )?;
    let test_moves: Vec<u32> = c.cells.iter().map(|x| x.after.avoidance_moves).collect();
    cells.set_item("test_moves", int_column(py, &test_moves))?;
    let steps: Vec<u64> = c.cells.iter().map(|x| x.steps).collect();
    cells.set_item("steps", int_column(py, &steps))?;

    // One row per subject.
    let rows = PyDict::new(py);
    let r = &c.rows;
    rows.set_item(
        "learner",
        strings(py, r.iter().map(|x| x.subject.name()).collect())?,
    )?;
    rows.set_item(
        "kind",
        strings(py, r.iter().map(|x| kind_of(x.subject)).collect())?,
    )?;
    let runs: Vec<u32> = r.iter().map(|x| x.runs as u32).collect();
    rows.set_item("runs", int_column(py, &runs))?;
    let col = |f: &dyn Fn(&khepera_lab::compare::Row) -> f64| r.iter().map(f).collect::<Vec<f64>>();
    rows.set_item(
        "median",
        col(&|x| never(x.moves_to_learn.median)).into_pyarray(py),
    )?;
    rows.set_item("q1", col(&|x| never(x.moves_to_learn.q1)).into_pyarray(py))?;
    rows.set_item("q3", col(&|x| never(x.moves_to_learn.q3)).into_pyarray(py))?;
    rows.set_item("share_never", col(&|x| x.never).into_pyarray(py))?;
    rows.set_item(
        "learning_time_s",
        col(&|x| never(x.learning_time_s)).into_pyarray(py),
    )?;
    rows.set_item(
        "updates",
        col(&|x| x.updates.unwrap_or(f64::NAN)).into_pyarray(py),
    )?;
    rows.set_item(
        "memory",
        col(&|x| x.memory.unwrap_or(f64::NAN)).into_pyarray(py),
    )?;
    let memory_is_table: Vec<bool> = r.iter().map(|x| x.memory_is_table).collect();
    rows.set_item("memory_is_table", memory_is_table.into_pyarray(py))?;
    let stat = |name: &str, f: fn(&khepera_lab::compare::After) -> MeanStd| -> PyResult<()> {
        rows.set_item(
            format!("{name}_mean"),
            col(&|x| f(&x.after).mean).into_pyarray(py),
        )?;
        rows.set_item(
            format!("{name}_std"),
            col(&|x| f(&x.after).std).into_pyarray(py),
        )
    };
    stat("l_plus", |a| a.l_plus)?;
    stat("l_minus", |a| a.l_minus)?;
    stat("g", |a| a.g)?;
    stat("distance_mm", |a| a.distance_mm)?;
    stat("reference_mm", |a| a.reference_mm)?;
    for class in TravelClass::ALL {
        let counts: Vec<u32> = r.iter().map(|x| x.classes.get(class)).collect();
        rows.set_item(format!("class_{}", class.name()), int_column(py, &counts))?;
    }
    let speedup_of = |x: &khepera_lab::compare::Row| match x.subject {
        Subject::Learner(k) => c.speedups.iter().find(|(l, _)| *l == k).map(|(_, s)| *s),
        Subject::Reference(_) => None,
    };
    let (speed_up, speed_up_kind): (Vec<f64>, Vec<&'static str>) = r
        .iter()
        .map(|x| match speedup_of(x) {
            Some(SpeedUp::Factor(v)) => (v, "factor"),
            Some(SpeedUp::AtLeast(v)) => (v, "at_least"),
            Some(SpeedUp::AtMost(v)) => (v, "at_most"),
            Some(SpeedUp::Unknown) => (f64::NAN, "unknown"),
            None => (f64::NAN, ""),
        })
        .unzip();
    rows.set_item("speed_up", speed_up.into_pyarray(py))?;
    rows.set_item("speed_up_kind", strings(py, speed_up_kind)?)?;

    // Learning curves: per learner and move, over the seeds still learning at that move.
    let curves = PyDict::new(py);
    let mut c_name = Vec::new();
    let mut c_move = Vec::new();
    let mut c_n = Vec::new();
    let mut c_stats: [Vec<f64>; 8] = Default::default();
    for row in r {
        let Subject::Learner(_) = row.subject else {
            continue;
        };
        let of: Vec<&Cell> = c
            .cells
            .iter()
            .filter(|x| x.subject == row.subject)
            .collect();
        let longest = of.iter().map(|x| x.curve.len()).max().unwrap_or(0);
        for m in 0..longest {
            let points: Vec<_> = of.iter().filter_map(|x| x.curve.get(m)).collect();
            c_name.push(row.subject.name());
            c_move.push(m as u32 + 1);
            c_n.push(points.len() as u32);
            let fields: [fn(&khepera_lab::experiment::CurvePoint) -> f32; 4] =
                [|p| p.l_plus, |p| p.l_minus, |p| p.g, |p| p.distance_mm];
            for (k, f) in fields.iter().enumerate() {
                let s = MeanStd::of(points.iter().map(|p| f64::from(f(p))));
                c_stats[2 * k].push(s.mean);
                c_stats[2 * k + 1].push(s.std);
            }
        }
    }
    curves.set_item("learner", strings(py, c_name)?)?;
    curves.set_item("move", int_column(py, &c_move))?;
    curves.set_item("n", int_column(py, &c_n))?;
    let names = [
        "l_plus_mean",
        "l_plus_std",
        "l_minus_mean",
        "l_minus_std",
        "g_mean",
        "g_std",
        "distance_mm_mean",
        "distance_mm_std",
    ];
    for (name, v) in names.iter().zip(c_stats) {
        curves.set_item(*name, v.into_pyarray(py))?;
    }

    let settings = PyDict::new(py);
    settings.set_item("arena", &c.arena)?;
    settings.set_item("test_arena", &c.test_arena)?;
    settings.set_item("budget", config.budget)?;
    settings.set_item(
        "horizon",
        match config.horizon {
            Horizon::Paper => "paper",
            Horizon::Budget => "budget",
        },
    )?;
    settings.set_item("every", config.criterion.every)?;
    settings.set_item("test_moves", config.criterion.test_moves)?;
    settings.set_item(
        "max_collisions",
        shortest_f64(config.criterion.max_collisions),
    )?;
    settings.set_item("min_positive", shortest_f64(config.criterion.min_positive))?;
    settings.set_item("min_travel", shortest_f64(config.criterion.min_travel))?;
    settings.set_item("max_steps_per_move", config.max_steps_per_move)?;
    settings.set_item("seconds_per_move", config.seconds_per_move)?;
    settings.set_item("seeds", PyList::new(py, &c.seeds)?)?;

    let d = PyDict::new(py);
    d.set_item("cells", cells)?;
    d.set_item("rows", rows)?;
    d.set_item("curves", curves)?;
    d.set_item("config", settings)?;
    d.set_item("total_steps", c.total_steps)?;
    Ok(d)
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
