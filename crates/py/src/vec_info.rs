//! The info dict of a vector step, in Gymnasium's vector layout: one array per key of the
//! single environment's info, each with its `_key` mask, built from the environments' rows
//! in one pass.

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyArray1};
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict};

use crate::step_info::StepInfo;

/// What one environment reports in a vector step's info: its pose and its [`StepInfo`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// x mm, y mm, heading rad.
    pub pose: [f64; 3],
    /// The indicators and, after a step, what the step did.
    pub info: StepInfo,
}

/// The columns of a vector info: the state keys (every environment that reports) and the step
/// keys (those whose report is a step's, not a reset's). An environment that does not report
/// has zeros and a false mask, as Gymnasium's `sync` vector env fills them.
pub struct InfoColumns {
    reported: Vec<bool>,
    pose: Vec<f64>,
    avoidance_moves: Vec<i64>,
    control_steps: Vec<i64>,
    l_plus: Vec<f64>,
    l_minus: Vec<f64>,
    g: Vec<f64>,
    distance_mm: Vec<f64>,
    stepped: Vec<bool>,
    forward_steps: Vec<i64>,
    forward_mm: Vec<f64>,
    avoidance: Vec<bool>,
    contact: Vec<bool>,
}

/// A dict's entries before the dict: one key and its value each.
pub type Entries<'py> = Vec<(&'static str, Bound<'py, PyAny>)>;

impl InfoColumns {
    /// Columns for `n` environments, none reporting yet.
    pub fn new(n: usize) -> Self {
        Self {
            reported: vec![false; n],
            pose: vec![0.0; n * 3],
            avoidance_moves: vec![0; n],
            control_steps: vec![0; n],
            l_plus: vec![0.0; n],
            l_minus: vec![0.0; n],
            g: vec![0.0; n],
            distance_mm: vec![0.0; n],
            stepped: vec![false; n],
            forward_steps: vec![0; n],
            forward_mm: vec![0.0; n],
            avoidance: vec![false; n],
            contact: vec![false; n],
        }
    }

    /// Environment `i` reports `row`.
    pub fn set(&mut self, i: usize, row: &Row) {
        let s = &row.info;
        self.reported[i] = true;
        self.pose[3 * i..3 * i + 3].copy_from_slice(&row.pose);
        self.avoidance_moves[i] = i64::from(s.avoidance_moves);
        self.control_steps[i] = i64::from(s.control_steps);
        self.l_plus[i] = f64::from(s.l_plus);
        self.l_minus[i] = f64::from(s.l_minus);
        self.g[i] = f64::from(s.g);
        self.distance_mm[i] = f64::from(s.distance_mm);
        if let Some(t) = &s.step {
            self.stepped[i] = true;
            self.forward_steps[i] = i64::from(t.forward_steps);
            self.forward_mm[i] = f64::from(t.forward_mm);
            self.avoidance[i] = t.avoidance;
            self.contact[i] = t.contact;
        }
    }

    /// The entries of the info dict: each key some environment reported, with its mask.
    pub fn entries<'py>(self, py: Python<'py>) -> PyResult<Entries<'py>> {
        let n = self.reported.len();
        let mut e: Entries<'py> = Vec::with_capacity(22);
        if self.reported.iter().any(|&r| r) {
            let mask = |py| PyArray1::from_slice(py, &self.reported).into_any();
            let pose = Array2::from_shape_vec((n, 3), self.pose)
                .map_err(|e| crate::errors::config(e.to_string()))?;
            e.push(("pose", pose.into_pyarray(py).into_any()));
            e.push(("_pose", mask(py)));
            e.push(("avoidance_moves", column(py, &self.avoidance_moves)));
            e.push(("_avoidance_moves", mask(py)));
            e.push(("control_steps", column(py, &self.control_steps)));
            e.push(("_control_steps", mask(py)));
            e.push(("l_plus", column(py, &self.l_plus)));
            e.push(("_l_plus", mask(py)));
            e.push(("l_minus", column(py, &self.l_minus)));
            e.push(("_l_minus", mask(py)));
            e.push(("g", column(py, &self.g)));
            e.push(("_g", mask(py)));
            e.push(("distance_mm", column(py, &self.distance_mm)));
            e.push(("_distance_mm", mask(py)));
        }
        if self.stepped.iter().any(|&s| s) {
            let mask = |py| PyArray1::from_slice(py, &self.stepped).into_any();
            e.push(("forward_steps", column(py, &self.forward_steps)));
            e.push(("_forward_steps", mask(py)));
            e.push(("forward_mm", column(py, &self.forward_mm)));
            e.push(("_forward_mm", mask(py)));
            e.push(("avoidance", column(py, &self.avoidance)));
            e.push(("_avoidance", mask(py)));
            e.push(("contact", column(py, &self.contact)));
            e.push(("_contact", mask(py)));
        }
        Ok(e)
    }

    /// The info dict.
    pub fn into_dict<'py>(self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.entries(py)?.into_py_dict(py)
    }
}

fn column<'py, T: numpy::Element>(py: Python<'py>, values: &[T]) -> Bound<'py, PyAny> {
    PyArray1::from_slice(py, values).into_any()
}
