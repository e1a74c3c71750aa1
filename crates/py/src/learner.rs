//! `Learner`: every learner of the paper behind one class, with the CLI's model files.

use std::path::PathBuf;

use khepera_lab::error::LabError;
use khepera_lab::learners::{AnyLearner, LearnerKind};
use khepera_lab::observer::OnLearn;
use khepera_lab::readings::Readings;
use khepera_lab::recipe::Recipe as LabRecipe;
use khepera_lab::reflex::Reflex;
use khepera_lab::rows::RunTables;
use khepera_lab::runs::train;
use khepera_lab::settings::{LearnerSettings, LearnerTrainSettings, LearnerTrainSetup, Trainee};
use khepera_sim::RobotModel;
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};
use qlearn::tabular::Table;
use qlearn::{Experience, Learner as _, Memory, Situation, Steady, WheelCommand};
use serde::Serialize;

use crate::convert;
use crate::envs::MAX_SPEED;
use crate::errors::{self, ModelError};
use crate::work::interruptible;

/// The learner named `name`, or a `ConfigError` listing the names.
pub fn kind(name: &str) -> PyResult<LearnerKind> {
    LearnerKind::from_name(name).ok_or_else(|| {
        errors::config(format!(
            "unknown learner {name:?} (learners: {})",
            LearnerKind::ALL.map(LearnerKind::name).join(", ")
        ))
    })
}

/// A learner's memory as Python shows it: `kind` (`table` or `connections`), its counts and
/// `figure` (% of non-null entries, or connections).
#[derive(Serialize)]
struct MemoryFigure {
    kind: &'static str,
    #[serde(skip_serializing_if = "Option::is_none")]
    non_null: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    entries: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    connections: Option<u32>,
    figure: f32,
}

pub(crate) fn memory_dict<'py>(py: Python<'py>, memory: Memory) -> PyResult<Bound<'py, PyDict>> {
    let (kind, non_null, entries, connections) = match memory {
        Memory::Table { non_null, entries } => ("table", Some(non_null), Some(entries), None),
        Memory::Connections(n) => ("connections", None, None, Some(n)),
    };
    let figure = MemoryFigure {
        kind,
        non_null,
        entries,
        connections,
        figure: memory.figure(),
    };
    Ok(pythonize::pythonize(py, &figure)?.cast_into::<PyDict>()?)
}

fn table_of(learner: &AnyLearner) -> Option<&Table> {
    match learner.without_reflexes() {
        AnyLearner::Qtable(l) => Some(l.table()),
        AnyLearner::Hamming1(l) | AnyLearner::Hamming2(l) => Some(l.table()),
        AnyLearner::Cluster(l) => Some(l.table()),
        AnyLearner::Dyna(l) => Some(l.table()),
        _ => None,
    }
}

fn matrix<const IN: usize, const OUT: usize>(w: &[[f32; IN]; OUT]) -> Array2<f32> {
    Array2::from_shape_fn((OUT, IN), |(o, i)| w[o][i])
}

/// How a learner built without a `horizon` was made, so that its first `train` can build it
/// again with that training's iterations as its horizon, as `run` and `khepera train` do.
#[derive(Clone, Copy)]
struct Build {
    kind: LearnerKind,
    readings: Readings,
    reflex: Reflex,
    steady: Steady,
}

impl Build {
    /// The learner, exploring over `horizon` moves.
    fn build(&self, seed: u64, horizon: u32) -> AnyLearner {
        self.reflex.wrap_steady(
            self.kind.build_with(seed, horizon, &self.readings),
            &self.readings,
            self.steady,
            seed,
        )
    }
}

/// A learner of the avoidance behaviour (section 2-6 of the paper), by name: `Learner(name,
/// seed=0, horizon=None, **settings)`, the settings (`dyna_planning`, `cluster_forward`,
/// `cluster_motion`, `cluster_spread`, `reflexes`, `recipe`, `robot_model`) being
/// `khepera_lab::settings::LearnerSettings`.
///
/// `robot_model` (`"khepera1"` or `"epuck"`) is the robot it learns for: `train` runs that
/// robot's simulator, its Braitenberg reflex has that robot's weights, `save` writes a model
/// of that robot and `load` refuses another robot's. `recipe` (`"paper"` or `"forward"`, as
/// `run`'s) gives its reflex (the forward recipe's is `"braitenberg"`; `reflexes`, given,
/// replaces it) and the default `forbid` and `reward` of `train`.
///
/// `seed` seeds its weights and its exploration (and, by default, the simulator of `train`).
/// `horizon` is the number of learning moves over which its exploration fades to zero. Without
/// it, the first `train(iterations=N)` sets it to N, so that the learner learns exactly what
/// `run(name, seeds=[seed], iterations=N)` and `khepera train --iterations N` learn; a learner
/// that acts or learns before any `train`, or one loaded from a model file, keeps the paper's
/// budget (`paper_budget`) or the file's horizon. `copy` and `copy.deepcopy` keep a horizon
/// still open; a pickled learner is its model file, whose horizon is the paper's budget until
/// it has trained.
///
/// `train` releases the GIL: while it runs, using the learner from another thread raises
/// `BusyError`.
#[pyclass(name = "Learner", module = "khepera_rl._core")]
#[derive(Clone)]
pub struct PyLearner {
    pub(crate) inner: AnyLearner,
    /// The seed it was built with: of its exploration, and the default of `train`'s simulator.
    seed: u64,
    /// Set while the learner is as built without a `horizon` (it has not acted nor learned):
    /// its exploration's horizon is then still open.
    open_horizon: Option<Build>,
    /// The robot it learns for: of `train`'s simulator and of its model file.
    pub(crate) robot: RobotModel,
    /// The recipe of `train`'s remedies unless `train` is given another.
    recipe: LabRecipe,
}

impl PyLearner {
    /// `learner`, remembering `seed` as its own and `robot` as the robot it learns for.
    fn for_robot(inner: AnyLearner, seed: u64, robot: RobotModel) -> Self {
        Self {
            inner,
            seed,
            open_horizon: None,
            robot,
            recipe: LabRecipe::Paper,
        }
    }

    /// The learner of `slf` to read, or a `BusyError` while another thread trains it.
    pub(crate) fn read<'py>(slf: &Bound<'py, Self>) -> PyResult<PyRef<'py, Self>> {
        slf.try_borrow().map_err(|_| busy())
    }

    /// The learner of `slf` to change, or a `BusyError` while another thread uses it.
    fn write<'py>(slf: &Bound<'py, Self>) -> PyResult<PyRefMut<'py, Self>> {
        slf.try_borrow_mut().map_err(|_| busy())
    }
}

/// The error of a learner used while another thread trains it (`train` releases the GIL and
/// holds the learner until it returns).
fn busy() -> PyErr {
    errors::BusyError::new_err(
        "this Learner is in use by another thread (train() runs there with the GIL released): \
         wait for it to return before reading, copying, pickling or training it",
    )
}

/// The action of the tabular set (0-24) nearest to `command`, wheel by wheel: a learner whose
/// command is not one of the 25 (QCON, the competitive MLP, Q-KOHON) maps to the one the
/// `Discrete(25)` environment can execute.
fn action_of(command: qlearn::WheelCommand) -> i64 {
    qlearn::actions::nearest_index(command) as i64
}

/// One situation (8 readings) or a batch `(N, 8)`.
enum Situations {
    One(Situation),
    Batch(Vec<Situation>),
}

/// The commands proposed for one situation or a batch.
enum Acted {
    One(WheelCommand),
    Batch(Vec<WheelCommand>),
}

impl Situations {
    fn extract(value: &Bound<'_, PyAny>) -> PyResult<Self> {
        let rows: Option<Vec<Vec<f64>>> =
            if let Ok(a) = value.extract::<numpy::PyReadonlyArray2<'_, f32>>() {
                Some(
                    a.as_array()
                        .rows()
                        .into_iter()
                        .map(|r| r.iter().map(|&v| f64::from(v)).collect())
                        .collect(),
                )
            } else if let Ok(a) = value.extract::<numpy::PyReadonlyArray2<'_, f64>>() {
                Some(
                    a.as_array()
                        .rows()
                        .into_iter()
                        .map(|r| r.to_vec())
                        .collect(),
                )
            } else {
                value.extract::<Vec<Vec<f64>>>().ok()
            };
        match rows {
            None => Ok(Self::One(convert::situation(value)?)),
            Some(rows) => rows
                .iter()
                .map(|r| convert::checked_situation(r))
                .collect::<PyResult<Vec<_>>>()
                .map(Self::Batch),
        }
    }
}

impl PyLearner {
    /// The command proposed in `situation`, or in each of a batch, in order.
    fn acted(&mut self, situation: &Bound<'_, PyAny>, explore: bool) -> PyResult<Acted> {
        let situations = Situations::extract(situation)?;
        self.open_horizon = None;
        Ok(match situations {
            Situations::One(s) => Acted::One(self.inner.act(&s, explore)),
            Situations::Batch(batch) => {
                Acted::Batch(batch.iter().map(|s| self.inner.act(s, explore)).collect())
            }
        })
    }
}

#[pymethods]
impl PyLearner {
    #[new]
    #[pyo3(signature = (name, seed = 0, horizon = None, **settings))]
    fn new(
        py: Python<'_>,
        name: &str,
        #[pyo3(from_py_with = crate::convert::int)] seed: i128,
        #[pyo3(from_py_with = crate::convert::int_opt)] horizon: Option<i128>,
        settings: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let kind = kind(name)?;
        let seed = convert::seed("seed", seed)?;
        let given = horizon;
        let horizon = match horizon {
            Some(h) => convert::count("horizon", h, 1)?,
            None => kind.paper_budget(),
        };
        let settings: LearnerSettings = crate::settings::from_kwargs(py, "Learner", settings)?;
        let robot = settings.robot_model;
        let readings = settings.readings();
        let recipe = settings.recipe;
        let settings = settings.recipe();
        let build = Build {
            kind,
            readings,
            reflex: settings.remedies.reflexes,
            steady: settings.steady,
        };
        let mut learner = Self::for_robot(build.build(seed, horizon), seed, robot);
        learner.recipe = recipe;
        if given.is_none() {
            learner.open_horizon = Some(build);
        }
        Ok(learner)
    }

    /// The seed the learner was built with (0 for one loaded from a file): of its exploration,
    /// and of the simulator of `train` unless `train` is given another.
    #[getter]
    fn seed(slf: &Bound<'_, Self>) -> PyResult<u64> {
        Ok(Self::read(slf)?.seed)
    }

    /// The robot it learns for (`"khepera1"` or `"epuck"`).
    #[getter]
    fn robot_model(slf: &Bound<'_, Self>) -> PyResult<&'static str> {
        Ok(Self::read(slf)?.robot.name())
    }

    /// The learner's name (`qtable`, `hamming1`, ..., `som`).
    #[getter]
    fn name(slf: &Bound<'_, Self>) -> PyResult<&'static str> {
        Ok(Self::read(slf)?.inner.kind().name())
    }

    /// Real moves learned from so far.
    #[getter]
    fn iterations(slf: &Bound<'_, Self>) -> PyResult<u32> {
        Ok(Self::read(slf)?.inner.iterations())
    }

    /// The paper's learning budget of this learner, in real moves.
    #[getter]
    fn paper_budget(slf: &Bound<'_, Self>) -> PyResult<u32> {
        Ok(Self::read(slf)?.inner.kind().paper_budget())
    }

    /// How much the learner stores: a table's non-null entries or a network's connections.
    fn memory<'py>(slf: &Bound<'_, Self>, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        memory_dict(py, Self::read(slf)?.inner.memory())
    }

    /// The command proposed in `situation` (8 readings in [0, 1]): `(left, right)` speeds in
    /// Khepera units; with `explore`, exploration noise is added. For a batch (an `(N, 8)`
    /// array or a list of situations), an int16 array `(N, 2)`, one row per situation, in
    /// order.
    #[pyo3(signature = (situation, explore = false))]
    fn act<'py>(
        slf: &Bound<'_, Self>,
        py: Python<'py>,
        situation: &Bound<'py, PyAny>,
        explore: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        match Self::write(slf)?.acted(situation, explore)? {
            Acted::One(c) => Ok((c.left, c.right).into_pyobject(py)?.into_any()),
            Acted::Batch(commands) => {
                let out = Array2::from_shape_fn((commands.len(), 2), |(i, j)| {
                    [commands[i].left, commands[i].right][j]
                });
                Ok(out.into_pyarray(py).into_any())
            }
        }
    }

    /// `act` as an action of the `Discrete(25)` environment: the index (0-24) of the action
    /// nearest to the command, wheel by wheel (`khepera_rl.action_index`); for a batch, an
    /// int64 array `(N,)`. So `env.step(learner.act_index(obs))` drives the environment.
    #[pyo3(signature = (situation, explore = false))]
    fn act_index<'py>(
        slf: &Bound<'_, Self>,
        py: Python<'py>,
        situation: &Bound<'py, PyAny>,
        explore: bool,
    ) -> PyResult<Bound<'py, PyAny>> {
        match Self::write(slf)?.acted(situation, explore)? {
            Acted::One(c) => Ok(action_of(c).into_pyobject(py)?.into_any()),
            Acted::Batch(commands) => {
                let out: Vec<i64> = commands.into_iter().map(action_of).collect();
                Ok(out.into_pyarray(py).into_any())
            }
        }
    }

    /// What the learner holds for doing `action` (an index 0-24 or a `(left, right)` pair) in
    /// `situation`: `(q_value, unit)`, the Q value and where it is held (a table entry
    /// `25 * code + action`, QCON's network per action, Q-KOHON's neurone that the move would
    /// update); `None` for the competitive MLP, which holds no Q values. Changes nothing.
    fn assess(
        slf: &Bound<'_, Self>,
        situation: &Bound<'_, PyAny>,
        action: &Bound<'_, PyAny>,
    ) -> PyResult<Option<(f32, u32)>> {
        let s = convert::situation(situation)?;
        let command = convert::command(action, MAX_SPEED)?;
        Ok(Self::read(slf)?
            .inner
            .assess(&s, command)
            .map(|a| (a.q_value, a.unit)))
    }

    /// Learns from one move: in `situation` the robot did `action` (an index 0-24 or a
    /// `(left, right)` pair), got `reward` (-1, 0, +1) and saw `next`. Returns the number of
    /// learning updates made.
    fn learn(
        slf: &Bound<'_, Self>,
        situation: &Bound<'_, PyAny>,
        action: &Bound<'_, PyAny>,
        reward: f64,
        next: &Bound<'_, PyAny>,
    ) -> PyResult<u32> {
        let experience = Experience {
            situation: convert::situation(situation)?,
            action: convert::command(action, MAX_SPEED)?,
            reward: convert::reward(reward)?,
            next: convert::situation(next)?,
        };
        let mut this = Self::write(slf)?;
        this.open_horizon = None;
        Ok(this.inner.learn(&experience))
    }

    /// Trains in the simulator for `iterations` avoidance moves (default: the paper's budget),
    /// then tests greedily for `test_moves`; the GIL is released and Ctrl-C stops it. The
    /// simulator (start pose, noise) is seeded with `seed`, by default the learner's own. With
    /// `test_arena` (a name or a TOML file) the test starts afresh there, from one of its
    /// start poses, where the learner has never been; `judge(learner, arena=...)` gives the
    /// learned criterion's verdict on it (`min_travel=0` for the criterion of L- and L+ alone).
    /// A learner built without a `horizon` that has neither acted nor learned yet explores over
    /// these `iterations` (see the class). The simulator is the learner's robot's. `recipe`
    /// (by default the learner's) gives the forbidden sequences and the reward rule; `forbid`
    /// and `reward`, when given, replace the recipe's (the reflex is the constructor's).
    /// Returns a `RunResults`, as `run` does: the summary (a `learning` and a `test` row), with
    /// `curves`. `arena`, `test_arena` and `forbid` take a name or a path (`str` or
    /// `os.PathLike`). The settings are `khepera_lab::settings::LearnerTrainSettings`.
    #[pyo3(signature = (**settings))]
    fn train<'py>(
        slf: &Bound<'_, Self>,
        py: Python<'py>,
        settings: Option<&Bound<'py, PyDict>>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let settings: LearnerTrainSettings = crate::settings::from_kwargs(py, "train", settings)?;
        let mut this = Self::write(slf)?;
        let trainee = Trainee {
            kind: this.inner.kind(),
            seed: this.seed,
            robot: this.robot,
            recipe: this.recipe,
        };
        let LearnerTrainSetup {
            config,
            train: train_config,
        } = settings.resolve(trainee).map_err(errors::lab)?;
        // A learner built without a horizon explores over this training, as one trained by
        // `run` or `khepera train` for as many iterations does.
        if let Some(build) = this.open_horizon.take() {
            this.inner = build.build(this.seed, train_config.iterations.max(1));
        }
        let name = this.inner.kind().name();
        let learner = &mut this.inner;
        let result = interruptible(py, |progress| {
            let mut ticks = OnLearn(|_: &AnyLearner, _: &qlearn::StepOutcome| progress());
            train(&config, learner, &train_config, &mut ticks)
        })?
        .map_err(errors::lab)?;
        let mut c = RunTables::default();
        drop(this);
        c.train(name, &result);
        let tables = crate::results::into_dict(py, &c)?;
        py.import("khepera_rl.results")?
            .getattr("RunResults")?
            .call_method1("from_core", (tables,))
    }

    /// Saves the learner to a model file (the CLI's format) of its robot, atomically.
    fn save(slf: &Bound<'_, Self>, path: PathBuf) -> PyResult<()> {
        let this = Self::read(slf)?;
        this.inner.save_for(&path, this.robot).map_err(errors::lab)
    }

    /// Loads a learner for `robot_model` from a model file written by `save` or the CLI; a
    /// model learned for another robot raises `ModelError` unless `allow_other_robot`.
    #[staticmethod]
    #[pyo3(signature = (path, *, robot_model = "khepera1", allow_other_robot = false))]
    fn load(path: PathBuf, robot_model: &str, allow_other_robot: bool) -> PyResult<Self> {
        let robot = crate::readings::robot(robot_model)?;
        AnyLearner::load_for(&path, robot, allow_other_robot)
            .map(|inner| Self::for_robot(inner, 0, robot))
            .map_err(errors::lab)
    }

    /// The bytes of the model file (of the learner's robot).
    fn to_bytes<'py>(slf: &Bound<'_, Self>, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let this = Self::read(slf)?;
        let bytes = this
            .inner
            .to_bytes_for(this.robot)
            .map_err(|e| ModelError::new_err(e.to_string()))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// A learner from the bytes of a model file, with `seed` as its own, relieved by
    /// `reflexes` (`"none"` or `"braitenberg"`, as the constructor's: a model file does not
    /// hold the reflex). The learner learns for the robot the bytes were learned for.
    #[staticmethod]
    #[pyo3(signature = (data, seed = 0, reflexes = "none"))]
    fn from_bytes(data: &[u8], seed: i128, reflexes: &str) -> PyResult<Self> {
        let seed = convert::seed("seed", seed)?;
        let reflex = crate::readings::reflex(reflexes)?;
        let model = |source| {
            errors::lab(LabError::Model {
                path: "<bytes>".into(),
                source,
            })
        };
        let robot = AnyLearner::robot_of(data).map_err(model)?;
        let readings = Readings {
            robot,
            ..Readings::default()
        };
        AnyLearner::from_bytes(data)
            .map(|inner| Self::for_robot(reflex.wrap(inner, &readings), seed, robot))
            .map_err(model)
    }

    /// An independent copy.
    fn copy(slf: &Bound<'_, Self>) -> PyResult<Self> {
        Ok(Self::read(slf)?.clone())
    }

    fn __copy__(slf: &Bound<'_, Self>) -> PyResult<Self> {
        Ok(Self::read(slf)?.clone())
    }

    fn __deepcopy__(slf: &Bound<'_, Self>, _memo: &Bound<'_, PyAny>) -> PyResult<Self> {
        Ok(Self::read(slf)?.clone())
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from_bytes = py.get_type::<Self>().getattr("from_bytes")?;
        let bytes = Self::to_bytes(slf, py)?.into_any();
        let learner = Self::read(slf)?;
        let seed = learner.seed.into_pyobject(py)?.into_any();
        // The constructor's reflex is the only one a `Learner` can hold (the Braitenberg
        // vehicle rounded by default), and from_bytes rebuilds it.
        let reflexes = match learner.inner {
            AnyLearner::Reflexive(_) => Reflex::Braitenberg,
            _ => Reflex::None,
        };
        let reflexes = reflexes.name().into_pyobject(py)?.into_any();
        PyTuple::new(
            py,
            [
                from_bytes,
                PyTuple::new(py, [bytes, seed, reflexes])?.into_any(),
            ],
        )
    }

    fn __repr__(slf: &Bound<'_, Self>) -> PyResult<String> {
        let this = Self::read(slf)?;
        Ok(format!(
            "Learner({:?}, seed={}, iterations={})",
            this.inner.kind().name(),
            this.seed,
            this.inner.iterations()
        ))
    }

    /// The Q table of a tabular learner (qtable, hamming1/2, cluster, dyna): float32 array of
    /// shape (256, 25), indexed by situation code (bit i: sensor i reads at least 0.2) and
    /// action index; `None` for the networks.
    fn q_table<'py>(
        slf: &Bound<'_, Self>,
        py: Python<'py>,
    ) -> PyResult<Option<Bound<'py, PyArray2<f32>>>> {
        Ok(table_of(&Self::read(slf)?.inner).map(|t| {
            let q = t.q_values();
            Array2::from_shape_fn((q.len(), q[0].len()), |(s, a)| q[s][a]).into_pyarray(py)
        }))
    }

    /// The 25 Q values of `situation`, for the learners that have one per action (the tabular
    /// ones, QCON, and som-qvec's acting neurone); `None` for the others.
    fn q_values<'py>(
        slf: &Bound<'_, Self>,
        py: Python<'py>,
        situation: &Bound<'_, PyAny>,
    ) -> PyResult<Option<Bound<'py, PyArray1<f32>>>> {
        let s: Situation = convert::situation(situation)?;
        let this = Self::read(slf)?;
        if let Some(t) = table_of(&this.inner) {
            let code = t.situation_code(&s);
            return Ok(Some(PyArray1::from_slice(
                py,
                &t.q_values()[usize::from(code)],
            )));
        }
        if let AnyLearner::Qcon(l) = this.inner.without_reflexes() {
            return Ok(Some(PyArray1::from_slice(py, &l.q_values(&s))));
        }
        if let AnyLearner::SomQvec(l) = this.inner.without_reflexes() {
            return Ok(Some(PyArray1::from_slice(
                py,
                &l.action_values()[l.select(&s)],
            )));
        }
        Ok(None)
    }

    /// The learner's parameters as numpy arrays: `q` (256, 25) for the tables; `hidden` and
    /// `output` layer weights `[neurone, input]` for the perceptrons (stacked per action for
    /// QCON); `neurons` (16, 11: 8 sensors, left, right, Q) and `q` for Q-KOHON; `prototypes`
    /// (16, 8) and `q` (16, 25: a Q per neurone and action) for som-qvec.
    fn weights<'py>(slf: &Bound<'_, Self>, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let mut d: Vec<(&'static str, Bound<'py, PyAny>)> = Vec::new();
        if let Some(q) = Self::q_table(slf, py)? {
            d.push(("q", q.into_any()));
        }
        let this = Self::read(slf)?;
        match this.inner.without_reflexes() {
            AnyLearner::Mlp(l) => {
                d.push((
                    "hidden",
                    matrix(l.hidden().weights()).into_pyarray(py).into_any(),
                ));
                d.push((
                    "output",
                    matrix(l.output().weights()).into_pyarray(py).into_any(),
                ));
            }
            AnyLearner::Qcon(l) => {
                let nets = l.nets();
                let h0 = matrix(nets[0].hidden().weights());
                let o0 = matrix(nets[0].output().weights());
                let mut hidden = Array3::zeros((nets.len(), h0.nrows(), h0.ncols()));
                let mut output = Array3::zeros((nets.len(), o0.nrows(), o0.ncols()));
                for (i, net) in nets.iter().enumerate() {
                    hidden
                        .index_axis_mut(numpy::ndarray::Axis(0), i)
                        .assign(&matrix(net.hidden().weights()));
                    output
                        .index_axis_mut(numpy::ndarray::Axis(0), i)
                        .assign(&matrix(net.output().weights()));
                }
                d.push(("hidden", hidden.into_pyarray(py).into_any()));
                d.push(("output", output.into_pyarray(py).into_any()));
            }
            AnyLearner::Som(l) => {
                d.push(("neurons", matrix(l.neurons()).into_pyarray(py).into_any()));
                d.push((
                    "q",
                    Array1::from(l.q_values().to_vec())
                        .into_pyarray(py)
                        .into_any(),
                ));
            }
            AnyLearner::SomQvec(l) => {
                d.push((
                    "prototypes",
                    matrix(l.prototypes()).into_pyarray(py).into_any(),
                ));
                d.push(("q", matrix(l.action_values()).into_pyarray(py).into_any()));
            }
            _ => {}
        }
        crate::columns::dict(py, d)
    }
}
