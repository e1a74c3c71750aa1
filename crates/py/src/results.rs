//! Run results as plain dicts of numpy arrays (columns), ready for `pandas.DataFrame`.

use crate::convert::{float_column, int_column, seed_column};
use khepera_lab::experiment::RunResult;
use khepera_lab::experiment::TrainResult;
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// Columns of the three tables: one summary row per run phase, one curve row per avoidance
/// move, one trace row per recorded pose.
#[derive(Default)]
pub struct Collector {
    s_name: Vec<String>,
    s_seed: Vec<u64>,
    s_phase: Vec<&'static str>,
    s_moves: Vec<u32>,
    s_steps: Vec<u32>,
    s_positive: Vec<u32>,
    s_negative: Vec<u32>,
    s_encounters: Vec<u32>,
    s_l_plus: Vec<f32>,
    s_l_minus: Vec<f32>,
    s_g: Vec<f32>,
    s_distance: Vec<f32>,
    s_updates: Vec<u64>,
    s_memory: Vec<f32>,
    c_name: Vec<String>,
    c_seed: Vec<u64>,
    c_phase: Vec<&'static str>,
    c_move: Vec<u32>,
    c_l_plus: Vec<f32>,
    c_l_minus: Vec<f32>,
    c_g: Vec<f32>,
    c_distance: Vec<f32>,
    t_name: Vec<String>,
    t_seed: Vec<u64>,
    t_phase: Vec<&'static str>,
    t_step: Vec<u32>,
    t_x: Vec<f32>,
    t_y: Vec<f32>,
    t_heading: Vec<f32>,
}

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
        let i = &r.indicators;
        self.s_name.push(name.to_owned());
        self.s_seed.push(r.seed);
        self.s_phase.push(phase);
        self.s_moves.push(i.avoidance_moves);
        self.s_steps.push(i.steps);
        self.s_positive.push(i.positive);
        self.s_negative.push(i.negative);
        self.s_encounters.push(i.encounters);
        self.s_l_plus.push(i.l_plus());
        self.s_l_minus.push(i.l_minus());
        self.s_g.push(i.g());
        self.s_distance.push(i.distance_mm);
        self.s_updates.push(updates);
        self.s_memory.push(memory);
        for (k, p) in r.curve.iter().enumerate() {
            self.c_name.push(name.to_owned());
            self.c_seed.push(r.seed);
            self.c_phase.push(phase);
            self.c_move.push(k as u32 + 1);
            self.c_l_plus.push(p.l_plus);
            self.c_l_minus.push(p.l_minus);
            self.c_g.push(p.g);
            self.c_distance.push(p.distance_mm);
        }
        for (k, p) in r.trace.iter().enumerate() {
            self.t_name.push(name.to_owned());
            self.t_seed.push(r.seed);
            self.t_phase.push(phase);
            self.t_step.push(k as u32);
            self.t_x.push(p.x);
            self.t_y.push(p.y);
            self.t_heading.push(p.heading);
        }
    }

    /// Adds a training run: its learning and its test phase.
    pub fn train(&mut self, name: &str, r: &TrainResult) {
        let memory = r.memory.figure();
        self.phase(name, "learning", &r.learning, r.updates, memory);
        self.phase(name, "test", &r.test, 0, memory);
    }

    /// `{"summary": {...}, "curves": {...}, "traces": {...}}`, each a dict of equal-length
    /// numpy arrays.
    pub fn into_dict(self, py: Python<'_>) -> PyResult<Bound<'_, PyDict>> {
        let strings = |v: Vec<String>| -> PyResult<Bound<'_, PyAny>> {
            py.import("numpy")?.getattr("array")?.call1((v, "U"))
        };
        let phases = |v: Vec<&'static str>| -> PyResult<Bound<'_, PyAny>> {
            py.import("numpy")?.getattr("array")?.call1((v, "U"))
        };
        let summary = PyDict::new(py);
        summary.set_item("name", strings(self.s_name)?)?;
        summary.set_item("seed", seed_column(py, self.s_seed))?;
        summary.set_item("phase", phases(self.s_phase)?)?;
        summary.set_item("avoidance_moves", int_column(py, &self.s_moves))?;
        summary.set_item("steps", int_column(py, &self.s_steps))?;
        summary.set_item("positive", int_column(py, &self.s_positive))?;
        summary.set_item("negative", int_column(py, &self.s_negative))?;
        summary.set_item("encounters", int_column(py, &self.s_encounters))?;
        summary.set_item("l_plus", float_column(py, &self.s_l_plus))?;
        summary.set_item("l_minus", float_column(py, &self.s_l_minus))?;
        summary.set_item("g", float_column(py, &self.s_g))?;
        summary.set_item("distance_mm", float_column(py, &self.s_distance))?;
        summary.set_item("updates", int_column(py, &self.s_updates))?;
        summary.set_item("memory", float_column(py, &self.s_memory))?;
        let curves = PyDict::new(py);
        curves.set_item("name", strings(self.c_name)?)?;
        curves.set_item("seed", seed_column(py, self.c_seed))?;
        curves.set_item("phase", phases(self.c_phase)?)?;
        curves.set_item("move", int_column(py, &self.c_move))?;
        curves.set_item("l_plus", float_column(py, &self.c_l_plus))?;
        curves.set_item("l_minus", float_column(py, &self.c_l_minus))?;
        curves.set_item("g", float_column(py, &self.c_g))?;
        curves.set_item("distance_mm", float_column(py, &self.c_distance))?;
        let traces = PyDict::new(py);
        traces.set_item("name", strings(self.t_name)?)?;
        traces.set_item("seed", seed_column(py, self.t_seed))?;
        traces.set_item("phase", phases(self.t_phase)?)?;
        traces.set_item("step", int_column(py, &self.t_step))?;
        traces.set_item("x", float_column(py, &self.t_x))?;
        traces.set_item("y", float_column(py, &self.t_y))?;
        traces.set_item("heading", float_column(py, &self.t_heading))?;
        let d = PyDict::new(py);
        d.set_item("summary", summary)?;
        d.set_item("curves", curves)?;
        d.set_item("traces", traces)?;
        Ok(d)
    }
}
