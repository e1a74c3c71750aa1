//! Run results as plain dicts of numpy arrays (columns), ready for `pandas.DataFrame`.

use khepera_lab::experiment::RunResult;
use khepera_lab::experiment::TrainResult;
use khepera_lab::rows::RunTables;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::columns::{dict, table};

/// The rows of the three tables: one summary row per run phase, one curve row per avoidance
/// move, one trace row per recorded pose ([`RunTables`]).
#[derive(Default)]
pub struct Collector(RunTables);

impl Collector {
    /// Adds one phase of a run.
    pub fn phase(
        &mut self,
        name: &str,
        phase: &'static str,
        r: &RunResult,
        updates: u64,
        memory: f32,
    ) {
        self.0.phase(name, phase, r, updates, memory);
    }

    /// Adds a training run: its learning and its test phase.
    pub fn train(&mut self, name: &str, r: &TrainResult) {
        self.0.train(name, r);
    }

    /// `{"summary": {...}, "curves": {...}, "traces": {...}}`, each a dict of equal-length
    /// numpy arrays.
    pub fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        dict(
            py,
            [
                ("summary", table(py, &self.0.runs)?.into_any()),
                ("curves", table(py, &self.0.curves)?.into_any()),
                ("traces", table(py, &self.0.traces)?.into_any()),
            ],
        )
    }
}
