//! `khepera_rl._core`: the native module of the `khepera_rl` Python package. The public API is
//! the package's (`python/khepera_rl`); this module is private.
#![warn(missing_docs)]

mod columns;
mod compare;
mod convert;
mod env;
mod envs;
mod errors;
mod judge;
mod learner;
mod readings;
mod render;
mod results;
mod settings;
mod step_info;
mod vec_info;
mod work;

use khepera_lab::experiment::ControllerKind;
use khepera_lab::learners::LearnerKind;
use khepera_lab::rows::RunTables;
use khepera_lab::runs::{run_controller, run_learner, train_many};
use khepera_lab::settings::{RunSettings, RunSetup};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::envs::resolve_arena;
use crate::learner::PyLearner;
use crate::work::interruptible;

/// The learner names, in the paper's order.
#[pyfunction]
fn learner_names() -> Vec<&'static str> {
    LearnerKind::ALL.iter().map(|k| k.name()).collect()
}

/// The paper's learning budget of learner `name`, in real moves.
#[pyfunction]
fn paper_budget(name: &str) -> PyResult<u32> {
    Ok(learner::kind(name)?.paper_budget())
}

/// A one-line description of learner `name`.
#[pyfunction]
fn describe(name: &str) -> PyResult<&'static str> {
    Ok(learner::kind(name)?.description())
}

/// The built-in arena names.
#[pyfunction]
fn arena_names() -> Vec<&'static str> {
    khepera_sim::Arena::BUILTIN.to_vec()
}

/// The geometry of arena `name` (built-in name or TOML path): `name`, `walls` (n, 2) mm,
/// `obstacles` (list of dicts), `starts` (k, 3) x mm, y mm, heading rad.
#[pyfunction]
fn arena<'py>(py: Python<'py>, name: crate::convert::Place) -> PyResult<Bound<'py, PyDict>> {
    let name = name.as_str();
    use khepera_sim::Obstacle;
    use numpy::IntoPyArray;
    use numpy::ndarray::Array2;
    use pyo3::IntoPyObjectExt;
    let a = resolve_arena(name)?;
    let walls = Array2::from_shape_fn((a.walls.len(), 2), |(i, j)| a.walls[i][j]);
    let starts = Array2::from_shape_fn((a.starts.len(), 3), |(i, j)| {
        let p = a.starts[i];
        [p.x, p.y, p.heading][j]
    });
    let obstacles = pyo3::types::PyList::empty(py);
    for o in &a.obstacles {
        let entries = match o {
            Obstacle::Cylinder { center, radius } => vec![
                ("kind", "cylinder".into_bound_py_any(py)?),
                ("center", center.to_vec().into_bound_py_any(py)?),
                ("radius", radius.into_bound_py_any(py)?),
            ],
            Obstacle::Box {
                center,
                size,
                angle_deg,
            } => vec![
                ("kind", "box".into_bound_py_any(py)?),
                ("center", center.to_vec().into_bound_py_any(py)?),
                ("size", size.to_vec().into_bound_py_any(py)?),
                ("angle_deg", angle_deg.into_bound_py_any(py)?),
            ],
            Obstacle::Polygon { points } => {
                let p = Array2::from_shape_fn((points.len(), 2), |(i, j)| points[i][j]);
                vec![
                    ("kind", "polygon".into_bound_py_any(py)?),
                    ("points", p.into_pyarray(py).into_any()),
                ]
            }
        };
        obstacles.append(columns::dict(py, entries)?)?;
    }
    columns::dict(
        py,
        [
            ("name", a.name.as_str().into_bound_py_any(py)?),
            ("walls", walls.into_pyarray(py).into_any()),
            ("starts", starts.into_pyarray(py).into_any()),
            ("obstacles", obstacles.into_any()),
        ],
    )
}

/// The reinforcement of a move from `before` to `after` (section 1.2): -1, 0 or +1.
#[pyfunction]
fn reinforce(before: &Bound<'_, PyAny>, after: &Bound<'_, PyAny>) -> PyResult<i8> {
    let (b, a) = (convert::situation(before)?, convert::situation(after)?);
    Ok(qlearn::RewardConfig::default().reinforce(&b, &a).sign())
}

/// Checks a situation (8 finite readings in [0, 1]); raises `InputError` otherwise.
#[pyfunction]
fn check_situation(situation: &Bound<'_, PyAny>) -> PyResult<()> {
    convert::situation(situation).map(|_| ())
}

/// Runs a controller or trains a learner over `seeds`, in parallel, without the GIL. See the
/// package's `run` for the arguments: `settings` are `khepera_lab::settings::RunSettings`.
#[pyfunction]
#[pyo3(signature = (controller, **settings))]
fn run<'py>(
    py: Python<'py>,
    controller: &Bound<'py, PyAny>,
    settings: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let settings: RunSettings = settings::from_kwargs(py, "run", settings)?;
    let RunSetup { base, seeds, .. } = settings.resolve().map_err(errors::lab)?;
    let steps = settings.steps;
    let at = |seed: u64| {
        let mut c = base.clone();
        c.seed = seed;
        c
    };
    let mut collector = RunTables::default();
    if let Ok(learner) = controller.cast::<PyLearner>() {
        let learner = PyLearner::read(learner)?;
        // A learner drives only the robot it learned for, as `khepera run --model` does.
        if learner.robot != base.readings.robot {
            return Err(errors::ModelError::new_err(format!(
                "the learner learns for the {} model and cannot drive the {} (their sensors and \
                 wheels differ); pass robot_model=\"{}\" to run it on its own robot",
                learner.robot.name(),
                base.readings.robot.name(),
                learner.robot.name()
            )));
        }
        let learner = base.reflexes.wrap(learner.inner.clone(), &base.readings);
        let name = learner.kind().name();
        let results = interruptible(py, |progress| {
            seeds
                .par_iter()
                .map(|&seed| {
                    progress();
                    run_learner(&at(seed), steps, &mut learner.clone(), &mut ())
                })
                .collect::<Result<Vec<_>, _>>()
        })?
        .map_err(errors::lab)?;
        let memory = qlearn::Learner::memory(&learner).figure();
        for r in &results {
            collector.phase(name, "run", r, 0, memory);
        }
        return results::into_dict(py, &collector);
    }
    let name: String = controller.extract().map_err(|_| {
        errors::config("controller must be a name (braitenberg, random or a learner) or a Learner")
    })?;
    let fixed = match name.as_str() {
        "braitenberg" => Some(ControllerKind::Braitenberg),
        "random" => Some(ControllerKind::Random),
        _ => None,
    };
    if let Some(kind) = fixed {
        let results = interruptible(py, |progress| {
            seeds
                .par_iter()
                .map(|&seed| {
                    progress();
                    run_controller(
                        &at(seed),
                        steps,
                        &mut *kind.build_with(seed, &base.readings),
                        &mut (),
                    )
                })
                .collect::<Result<Vec<_>, _>>()
        })?
        .map_err(errors::lab)?;
        for r in &results {
            collector.phase(kind.name(), "run", r, 0, f32::NAN);
        }
        return results::into_dict(py, &collector);
    }
    let kind = learner::kind(&name).map_err(|_| {
        errors::config(format!(
            "unknown controller {name:?} (braitenberg, random, or a learner: {})",
            learner_names().join(", ")
        ))
    })?;
    let train_config = settings
        .train
        .resolve(kind)
        .map_err(|e| errors::lab(e.into()))?;
    let results = interruptible(py, |progress| {
        train_many(&base, kind, &seeds, &train_config, progress)
    })?
    .map_err(errors::lab)?;
    for (_, r) in &results {
        collector.train(kind.name(), r);
    }
    results::into_dict(py, &collector)
}

/// The defaults of the keyword settings of `function` (`"run"`, `"train"` for
/// `Learner.train`, `"compare"` or `"judge"`), as the keywords name them.
#[pyfunction]
fn settings_defaults<'py>(py: Python<'py>, function: &str) -> PyResult<Bound<'py, PyDict>> {
    use khepera_lab::settings::{CompareSettings, JudgeSettings, LearnerTrainSettings};
    match function {
        "run" => settings::defaults::<RunSettings>(py),
        "train" => settings::defaults::<LearnerTrainSettings>(py),
        "compare" => settings::defaults::<CompareSettings>(py),
        "judge" => settings::defaults::<JudgeSettings>(py),
        other => Err(errors::config(format!(
            "no settings for {other:?} (run, train, compare or judge)"
        ))),
    }
}

/// The index (0-24) of the action `(left, right)` of the tabular set (speeds -10, -5, 0, 5,
/// 10), or with `nearest`, of the action nearest to any `(left, right)` command, wheel by wheel.
#[pyfunction]
#[pyo3(signature = (left, right, *, nearest = false))]
fn action_index(left: i128, right: i128, nearest: bool) -> PyResult<usize> {
    let wheel = |name: &str, v: i128| {
        convert::within::<i16>(name, v, i128::from(i16::MIN), i128::from(i16::MAX))
    };
    let command = qlearn::WheelCommand::new(wheel("left", left)?, wheel("right", right)?);
    if nearest {
        return Ok(qlearn::actions::nearest_index(command));
    }
    qlearn::actions::index(command).ok_or_else(|| {
        errors::InputError::new_err(format!(
            "({left}, {right}) is not an action of the tabular set: each wheel's speed must be \
             one of {:?} (nearest=True maps any command to its nearest action)",
            qlearn::actions::SPEEDS
        ))
    })
}

/// The `(left, right)` wheel speeds of action `index` (0-24): the inverse of `action_index`.
#[pyfunction]
fn action_command(index: i128) -> PyResult<(i16, i16)> {
    let c = convert::action_index(index)?;
    Ok((c.left, c.right))
}

/// The native module.
#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<envs::EnvCore>()?;
    m.add_class::<envs::VecEnvCore>()?;
    m.add_class::<PyLearner>()?;
    m.add_function(wrap_pyfunction!(learner_names, m)?)?;
    m.add_function(wrap_pyfunction!(paper_budget, m)?)?;
    m.add_function(wrap_pyfunction!(describe, m)?)?;
    m.add_function(wrap_pyfunction!(arena_names, m)?)?;
    m.add_function(wrap_pyfunction!(arena, m)?)?;
    m.add_function(wrap_pyfunction!(reinforce, m)?)?;
    m.add_function(wrap_pyfunction!(check_situation, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(compare::compare, m)?)?;
    m.add_function(wrap_pyfunction!(judge::judge, m)?)?;
    m.add_function(wrap_pyfunction!(settings_defaults, m)?)?;
    m.add_function(wrap_pyfunction!(envs::action_table, m)?)?;
    m.add_function(wrap_pyfunction!(action_index, m)?)?;
    m.add_function(wrap_pyfunction!(action_command, m)?)?;
    m.add("ACTIONS", qlearn::actions::ACTIONS)?;
    m.add("SENSORS", qlearn::SENSORS)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
