//! `Learner`: every learner of the paper behind one class, with the CLI's model files.

use std::path::PathBuf;

use khepera_lab::experiment::{TrainConfig, train};
use khepera_lab::learners::{AnyLearner, LearnerKind};
use khepera_lab::{LabError, RunConfig};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyTuple};
use qlearn::tabular::Table;
use qlearn::{Experience, Learner as _, Memory, Situation};

use crate::convert;
use crate::envs::{MAX_SPEED, resolve_arena};
use crate::errors::{self, ModelError};
use crate::results::Collector;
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

pub(crate) fn memory_dict<'py>(py: Python<'py>, memory: Memory) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    match memory {
        Memory::Table { non_null, entries } => {
            d.set_item("kind", "table")?;
            d.set_item("non_null", non_null)?;
            d.set_item("entries", entries)?;
        }
        Memory::Connections(n) => {
            d.set_item("kind", "connections")?;
            d.set_item("connections", n)?;
        }
    }
    d.set_item("figure", memory.figure())?;
    Ok(d)
}

fn table_of(learner: &AnyLearner) -> Option<&Table> {
    match learner {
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

/// A learner of the avoidance behaviour (section 2-6 of the paper), by name.
#[pyclass(name = "Learner", module = "khepera_rl._core")]
#[derive(Clone)]
pub struct PyLearner {
    pub(crate) inner: AnyLearner,
}

#[pymethods]
impl PyLearner {
    #[new]
    #[pyo3(signature = (name, seed = 0, horizon = None))]
    fn new(name: &str, seed: u64, horizon: Option<u32>) -> PyResult<Self> {
        let kind = kind(name)?;
        Ok(Self {
            inner: kind.build(seed, horizon.unwrap_or_else(|| kind.paper_budget())),
        })
    }

    /// The learner's name (`qtable`, `hamming1`, ..., `som`).
    #[getter]
    fn name(&self) -> &'static str {
        self.inner.kind().name()
    }

    /// Real moves learned from so far.
    #[getter]
    fn iterations(&self) -> u32 {
        self.inner.iterations()
    }

    /// The paper's learning budget of this learner, in real moves.
    #[getter]
    fn paper_budget(&self) -> u32 {
        self.inner.kind().paper_budget()
    }

    /// How much the learner stores: a table's non-null entries or a network's connections.
    fn memory<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        memory_dict(py, self.inner.memory())
    }

    /// The command proposed in `situation` (8 readings in [0, 1]): `(left, right)` speeds in
    /// Khepera units; with `explore`, exploration noise is added.
    #[pyo3(signature = (situation, explore = false))]
    fn act(&mut self, situation: &Bound<'_, PyAny>, explore: bool) -> PyResult<(i16, i16)> {
        let s = convert::situation(situation)?;
        let c = self.inner.act(&s, explore);
        Ok((c.left, c.right))
    }

    /// What the learner holds for doing `action` (an index 0-24 or a `(left, right)` pair) in
    /// `situation`: `(q_value, unit)`, the Q value and where it is held (a table entry
    /// `25 * code + action`, QCON's network per action, Q-KOHON's neurone that the move would
    /// update); `None` for the competitive MLP, which holds no Q values. Changes nothing.
    fn assess(
        &self,
        situation: &Bound<'_, PyAny>,
        action: &Bound<'_, PyAny>,
    ) -> PyResult<Option<(f32, u32)>> {
        let s = convert::situation(situation)?;
        let command = convert::command(action, MAX_SPEED)?;
        Ok(self.inner.assess(&s, command).map(|a| (a.q_value, a.unit)))
    }

    /// Learns from one move: in `situation` the robot did `action` (an index 0-24 or a
    /// `(left, right)` pair), got `reward` (-1, 0, +1) and saw `next`. Returns the number of
    /// learning updates made.
    fn learn(
        &mut self,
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
        Ok(self.inner.learn(&experience))
    }

    /// Trains in the simulator for `iterations` avoidance moves (default: the paper's budget),
    /// then tests greedily for `test_moves`; the GIL is released and Ctrl-C stops it. Returns
    /// the results as `run` does (`summary` with a `learning` and a `test` row, `curves`).
    #[pyo3(signature = (arena = "a4", iterations = None, test_moves = 300, seed = 0, max_steps_per_move = 50, record_trace = false))]
    #[allow(clippy::too_many_arguments)]
    fn train<'py>(
        &mut self,
        py: Python<'py>,
        arena: &str,
        iterations: Option<u32>,
        test_moves: u32,
        seed: u64,
        max_steps_per_move: u32,
        record_trace: bool,
    ) -> PyResult<Bound<'py, PyDict>> {
        let mut config = RunConfig::new(resolve_arena(arena)?, seed);
        config.record_trace = record_trace;
        let train_config = TrainConfig {
            iterations: iterations.unwrap_or_else(|| self.inner.kind().paper_budget()),
            test_moves,
            max_steps_per_move: max_steps_per_move.max(1),
        };
        let learner = &mut self.inner;
        let result = interruptible(py, |progress| {
            train(&config, learner, &train_config, progress)
        })?
        .map_err(errors::lab)?;
        let mut c = Collector::default();
        c.train(self.name(), &result);
        c.into_dict(py)
    }

    /// Saves the learner to a model file (the CLI's format), atomically.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        self.inner.save(&path).map_err(errors::lab)
    }

    /// Loads a learner from a model file written by `save` or the CLI.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        AnyLearner::load(&path)
            .map(|inner| Self { inner })
            .map_err(errors::lab)
    }

    /// The bytes of the model file.
    fn to_bytes<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyBytes>> {
        let bytes = self
            .inner
            .to_bytes()
            .map_err(|e| ModelError::new_err(e.to_string()))?;
        Ok(PyBytes::new(py, &bytes))
    }

    /// A learner from the bytes of a model file.
    #[staticmethod]
    fn from_bytes(data: &[u8]) -> PyResult<Self> {
        AnyLearner::from_bytes(data)
            .map(|inner| Self { inner })
            .map_err(|source| {
                errors::lab(LabError::Model {
                    path: "<bytes>".into(),
                    source,
                })
            })
    }

    /// An independent copy.
    fn copy(&self) -> Self {
        self.clone()
    }

    fn __copy__(&self) -> Self {
        self.clone()
    }

    fn __deepcopy__(&self, _memo: &Bound<'_, PyAny>) -> Self {
        self.clone()
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let from_bytes = py.get_type::<Self>().getattr("from_bytes")?;
        let bytes = slf.borrow().to_bytes(py)?;
        PyTuple::new(py, [from_bytes, PyTuple::new(py, [bytes])?.into_any()])
    }

    fn __repr__(&self) -> String {
        format!(
            "Learner({:?}, iterations={})",
            self.name(),
            self.iterations()
        )
    }

    /// The Q table of a tabular learner (qtable, hamming1/2, cluster, dyna): float32 array of
    /// shape (256, 25), indexed by situation code (bit i: sensor i reads at least 0.2) and
    /// action index; `None` for the networks.
    fn q_table<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<f32>>> {
        table_of(&self.inner).map(|t| {
            let q = t.q_values();
            Array2::from_shape_fn((q.len(), q[0].len()), |(s, a)| q[s][a]).into_pyarray(py)
        })
    }

    /// The 25 Q values of `situation`, for the learners that have one per action (the tabular
    /// ones and QCON); `None` for the others.
    fn q_values<'py>(
        &self,
        py: Python<'py>,
        situation: &Bound<'_, PyAny>,
    ) -> PyResult<Option<Bound<'py, PyArray1<f32>>>> {
        let s: Situation = convert::situation(situation)?;
        if let Some(t) = table_of(&self.inner) {
            let code = t.situation_code(&s);
            return Ok(Some(PyArray1::from_slice(
                py,
                &t.q_values()[usize::from(code)],
            )));
        }
        if let AnyLearner::Qcon(l) = &self.inner {
            return Ok(Some(PyArray1::from_slice(py, &l.q_values(&s))));
        }
        Ok(None)
    }

    /// The learner's parameters as numpy arrays: `q` (256, 25) for the tables; `hidden` and
    /// `output` layer weights `[neurone, input]` for the perceptrons (stacked per action for
    /// QCON); `neurons` (16, 11: 8 sensors, left, right, Q) and `q` for Q-KOHON.
    fn weights<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        if let Some(q) = self.q_table(py) {
            d.set_item("q", q)?;
        }
        match &self.inner {
            AnyLearner::Mlp(l) => {
                d.set_item("hidden", matrix(l.hidden().weights()).into_pyarray(py))?;
                d.set_item("output", matrix(l.output().weights()).into_pyarray(py))?;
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
                d.set_item("hidden", hidden.into_pyarray(py))?;
                d.set_item("output", output.into_pyarray(py))?;
            }
            AnyLearner::Som(l) => {
                d.set_item("neurons", matrix(l.neurons()).into_pyarray(py))?;
                d.set_item("q", Array1::from(l.q_values().to_vec()).into_pyarray(py))?;
            }
            _ => {}
        }
        Ok(d)
    }
}
