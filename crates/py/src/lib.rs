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
mod step_info;
mod vec_info;
mod work;

use khepera_lab::experiment::{ControllerKind, RunConfig, TrainConfig};
use khepera_lab::learners::LearnerKind;
use khepera_lab::runs::{run_controller, run_learner, train_many};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use rayon::prelude::*;

use crate::envs::resolve_arena;
use crate::learner::PyLearner;
use crate::results::Collector;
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
/// package's `run` for the arguments.
#[pyfunction]
#[pyo3(signature = (controller, *, arena = crate::convert::Place::named("a4"), seeds = None, steps = 1000, iterations = None, test_moves = 300, max_steps_per_move = 50, record_trace = false, dyna_planning = "seen-pairs", cluster_forward = "one-fewer", cluster_motion = "wheel-signs", cluster_spread = "target", braitenberg_rounding = "nearest", wheel_noise = None, sensor_gain_noise = None, sensor_offset_noise = None, forbid = crate::convert::Place::named("none"), reward = "paper", reflexes = "none", recipe = "paper", robot_model = "khepera1"))]
#[allow(clippy::too_many_arguments)]
fn run<'py>(
    py: Python<'py>,
    controller: &Bound<'py, PyAny>,
    arena: crate::convert::Place,
    seeds: Option<Vec<i128>>,
    #[pyo3(from_py_with = crate::convert::int)] steps: i128,
    #[pyo3(from_py_with = crate::convert::int_opt)] iterations: Option<i128>,
    #[pyo3(from_py_with = crate::convert::int)] test_moves: i128,
    #[pyo3(from_py_with = crate::convert::int)] max_steps_per_move: i128,
    record_trace: bool,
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
    let forbid = forbid.as_str();
    let seeds = match seeds {
        Some(seeds) => seeds
            .into_iter()
            .map(|s| convert::seed("seeds", s))
            .collect::<PyResult<Vec<u64>>>()?,
        None => (0..5).collect(),
    };
    let steps = convert::count("steps", steps, 0)?;
    let iterations = iterations
        .map(|n| convert::count("iterations", n, 0))
        .transpose()?;
    let test_moves = convert::count("test_moves", test_moves, 0)?;
    let max_steps_per_move = convert::count("max_steps_per_move", max_steps_per_move, 1)?;
    if seeds.is_empty() {
        return Err(errors::config("seeds must name at least one run"));
    }
    let mut base = RunConfig::new(resolve_arena(arena)?, seeds[0]);
    base.record_trace = record_trace;
    readings::Settings {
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
    let at = |seed: u64| {
        let mut c = base.clone();
        c.seed = seed;
        c
    };
    let mut collector = Collector::default();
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
        return collector.into_dict(py);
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
        return collector.into_dict(py);
    }
    let kind = learner::kind(&name).map_err(|_| {
        errors::config(format!(
            "unknown controller {name:?} (braitenberg, random, or a learner: {})",
            learner_names().join(", ")
        ))
    })?;
    let train_config = TrainConfig {
        iterations: iterations.unwrap_or_else(|| kind.paper_budget()),
        test_moves,
        max_steps_per_move: max_steps_per_move.max(1),
    };
    let results = interruptible(py, |progress| {
        train_many(&base, kind, &seeds, &train_config, progress)
    })?
    .map_err(errors::lab)?;
    for (_, r) in &results {
        collector.train(kind.name(), r);
    }
    collector.into_dict(py)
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
    m.add_function(wrap_pyfunction!(envs::action_table, m)?)?;
    m.add_function(wrap_pyfunction!(action_index, m)?)?;
    m.add_function(wrap_pyfunction!(action_command, m)?)?;
    m.add("ACTIONS", qlearn::actions::ACTIONS)?;
    m.add("SENSORS", qlearn::SENSORS)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
