//! Run results as plain dicts of numpy arrays (columns), ready for `pandas.DataFrame`.

use khepera_lab::rows::RunTables;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::columns::{dict, table};

/// `{"summary": {...}, "curves": {...}, "traces": {...}}`: the three tables of `tables` (one
/// summary row per run phase, one curve row per avoidance move, one trace row per recorded
/// pose), each a dict of equal-length numpy arrays.
pub fn into_dict<'py>(py: Python<'py>, tables: &RunTables) -> PyResult<Bound<'py, PyDict>> {
    dict(
        py,
        [
            ("summary", table(py, &tables.runs)?.into_any()),
            ("curves", table(py, &tables.curves)?.into_any()),
            ("traces", table(py, &tables.traces)?.into_any()),
        ],
    )
}
