//! The info dict of a vector step, in Gymnasium's vector layout: one array per key of the
//! single environment's info, each with its `_key` mask, built from the environments' rows
//! in one pass.
//!
//! A mask that is all true (every environment reported the key, the case of nearly every
//! step) is one read-only array made with the environment, not a new array: [`AllTrue`].

use numpy::ndarray::ArrayView1;
use numpy::{Element, PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{IntoPyDict, PyDict, PyDictMethods, PyString};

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

/// The interned Python string of a key: made once, its hash kept, so a step's dict costs no
/// string.
macro_rules! key {
    ($py:expr, $text:literal) => {
        pyo3::intern!($py, $text).clone()
    };
}
pub(crate) use key;

/// A dict's entries before the dict: one key and its value each.
pub type Entries<'py> = Vec<(Bound<'py, PyString>, Bound<'py, PyAny>)>;

/// The mask of a key every environment reported: one bool array of trues per vector env,
/// made read-only so that no step's info can change the next one's (Gymnasium's consumers,
/// its wrappers and SB3, only read the masks).
pub struct AllTrue(Py<PyArray1<bool>>);

impl AllTrue {
    /// The mask for `n` environments.
    pub fn new(py: Python<'_>, n: usize) -> PyResult<Self> {
        let mask = PyArray1::from_slice(py, &vec![true; n]);
        mask.call_method1(pyo3::intern!(py, "setflags"), (false,))?;
        Ok(Self(mask.unbind()))
    }

    /// The mask.
    pub fn bind<'py>(&self, py: Python<'py>) -> Bound<'py, PyAny> {
        self.0.bind(py).clone().into_any()
    }

    /// `mask` as an array: this one if it is all true, else a new one.
    pub fn or_new<'py>(&self, py: Python<'py>, mask: &[bool]) -> Bound<'py, PyAny> {
        if mask.iter().all(|&m| m) {
            self.bind(py)
        } else {
            PyArray1::from_slice(py, mask).into_any()
        }
    }
}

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
    pub fn entries<'py>(self, py: Python<'py>, all: &AllTrue) -> PyResult<Entries<'py>> {
        let n = self.reported.len();
        let mut e: Entries<'py> = Vec::with_capacity(22);
        if self.reported.iter().any(|&r| r) {
            let mask = all.or_new(py, &self.reported);
            let mask = || mask.clone();
            e.push((key!(py, "pose"), matrix(py, &self.pose, [n, 3]).into_any()));
            e.push((key!(py, "_pose"), mask()));
            e.push((
                key!(py, "avoidance_moves"),
                column(py, &self.avoidance_moves),
            ));
            e.push((key!(py, "_avoidance_moves"), mask()));
            e.push((key!(py, "control_steps"), column(py, &self.control_steps)));
            e.push((key!(py, "_control_steps"), mask()));
            e.push((key!(py, "l_plus"), column(py, &self.l_plus)));
            e.push((key!(py, "_l_plus"), mask()));
            e.push((key!(py, "l_minus"), column(py, &self.l_minus)));
            e.push((key!(py, "_l_minus"), mask()));
            e.push((key!(py, "g"), column(py, &self.g)));
            e.push((key!(py, "_g"), mask()));
            e.push((key!(py, "distance_mm"), column(py, &self.distance_mm)));
            e.push((key!(py, "_distance_mm"), mask()));
        }
        if self.stepped.iter().any(|&s| s) {
            let mask = all.or_new(py, &self.stepped);
            let mask = || mask.clone();
            e.push((key!(py, "forward_steps"), column(py, &self.forward_steps)));
            e.push((key!(py, "_forward_steps"), mask()));
            e.push((key!(py, "forward_mm"), column(py, &self.forward_mm)));
            e.push((key!(py, "_forward_mm"), mask()));
            e.push((key!(py, "avoidance"), column(py, &self.avoidance)));
            e.push((key!(py, "_avoidance"), mask()));
            e.push((key!(py, "contact"), column(py, &self.contact)));
            e.push((key!(py, "_contact"), mask()));
        }
        Ok(e)
    }

    /// The info dict.
    pub fn into_dict<'py>(self, py: Python<'py>, all: &AllTrue) -> PyResult<Bound<'py, PyDict>> {
        self.entries(py, all)?.into_py_dict(py)
    }
}

/// A new (rows, columns) array holding `values`, row-major.
pub fn matrix<'py, T: Element + Copy>(
    py: Python<'py>,
    values: &[T],
    [rows, columns]: [usize; 2],
) -> Bound<'py, PyArray2<T>> {
    let view = numpy::ndarray::ArrayView2::from_shape((rows, columns), &values[..rows * columns])
        .expect("rows * columns values");
    PyArray2::from_array(py, &view)
}

fn column<'py, T: Element>(py: Python<'py>, values: &[T]) -> Bound<'py, PyAny> {
    PyArray1::from_slice(py, values).into_any()
}

/// The keys of a complete info in the order of [`InfoColumns::entries`], each mask the
/// all-true one and each value `None`: a step's info is a copy of it with the values set.
pub struct Template(Py<PyDict>);

impl Template {
    /// The template whose masks are `all`.
    pub fn new(py: Python<'_>, all: &AllTrue) -> PyResult<Self> {
        let d = PyDict::new(py);
        for (k, mask) in [
            (key!(py, "pose"), key!(py, "_pose")),
            (key!(py, "avoidance_moves"), key!(py, "_avoidance_moves")),
            (key!(py, "control_steps"), key!(py, "_control_steps")),
            (key!(py, "l_plus"), key!(py, "_l_plus")),
            (key!(py, "l_minus"), key!(py, "_l_minus")),
            (key!(py, "g"), key!(py, "_g")),
            (key!(py, "distance_mm"), key!(py, "_distance_mm")),
            (key!(py, "forward_steps"), key!(py, "_forward_steps")),
            (key!(py, "forward_mm"), key!(py, "_forward_mm")),
            (key!(py, "avoidance"), key!(py, "_avoidance")),
            (key!(py, "contact"), key!(py, "_contact")),
        ] {
            d.set_item(k, py.None())?;
            d.set_item(mask, all.bind(py))?;
        }
        Ok(Self(d.unbind()))
    }

    /// The info of `cols`, a complete step's (every environment stepped), in new arrays.
    pub fn fresh<'py>(&self, py: Python<'py>, cols: &InfoColumns) -> PyResult<Bound<'py, PyDict>> {
        let n = cols.reported.len();
        let d = self.0.bind(py).copy()?;
        d.set_item(key!(py, "pose"), matrix(py, &cols.pose, [n, 3]))?;
        d.set_item(
            key!(py, "avoidance_moves"),
            column(py, &cols.avoidance_moves),
        )?;
        d.set_item(key!(py, "control_steps"), column(py, &cols.control_steps))?;
        d.set_item(key!(py, "l_plus"), column(py, &cols.l_plus))?;
        d.set_item(key!(py, "l_minus"), column(py, &cols.l_minus))?;
        d.set_item(key!(py, "g"), column(py, &cols.g))?;
        d.set_item(key!(py, "distance_mm"), column(py, &cols.distance_mm))?;
        d.set_item(key!(py, "forward_steps"), column(py, &cols.forward_steps))?;
        d.set_item(key!(py, "forward_mm"), column(py, &cols.forward_mm))?;
        d.set_item(key!(py, "avoidance"), column(py, &cols.avoidance))?;
        d.set_item(key!(py, "contact"), column(py, &cols.contact))?;
        Ok(d)
    }
}

/// The arrays of a complete info kept from step to step, for `copy=False`: each step writes
/// the values into them, and the info is a copy of one dict of these arrays and the
/// all-true masks, so a step creates no array.
pub struct KeptInfo {
    pose: Py<PyArray2<f64>>,
    /// Rows: `l_plus`, `l_minus`, `g`, `distance_mm`, `forward_mm`.
    reals: Py<PyArray2<f64>>,
    /// Rows: `avoidance_moves`, `control_steps`, `forward_steps`.
    counts: Py<PyArray2<i64>>,
    /// Rows: `avoidance`, `contact`.
    flags: Py<PyArray2<bool>>,
    dict: Py<PyDict>,
}

impl KeptInfo {
    /// The arrays and the dict for `n` environments.
    pub fn new<'py>(py: Python<'py>, n: usize, all: &AllTrue) -> PyResult<Self> {
        let pose = PyArray2::<f64>::zeros(py, [n, 3], false);
        let reals = PyArray2::<f64>::zeros(py, [5, n], false);
        let counts = PyArray2::<i64>::zeros(py, [3, n], false);
        let flags = PyArray2::<bool>::zeros(py, [2, n], false);
        let mask = || all.bind(py);
        let row = |a: &Bound<'py, PyAny>, i: usize| a.get_item(i);
        let (r, c, f) = (reals.as_any(), counts.as_any(), flags.as_any());
        let entries: Entries<'py> = vec![
            (key!(py, "pose"), pose.clone().into_any()),
            (key!(py, "_pose"), mask()),
            (key!(py, "avoidance_moves"), row(c, 0)?),
            (key!(py, "_avoidance_moves"), mask()),
            (key!(py, "control_steps"), row(c, 1)?),
            (key!(py, "_control_steps"), mask()),
            (key!(py, "l_plus"), row(r, 0)?),
            (key!(py, "_l_plus"), mask()),
            (key!(py, "l_minus"), row(r, 1)?),
            (key!(py, "_l_minus"), mask()),
            (key!(py, "g"), row(r, 2)?),
            (key!(py, "_g"), mask()),
            (key!(py, "distance_mm"), row(r, 3)?),
            (key!(py, "_distance_mm"), mask()),
            (key!(py, "forward_steps"), row(c, 2)?),
            (key!(py, "_forward_steps"), mask()),
            (key!(py, "forward_mm"), row(r, 4)?),
            (key!(py, "_forward_mm"), mask()),
            (key!(py, "avoidance"), row(f, 0)?),
            (key!(py, "_avoidance"), mask()),
            (key!(py, "contact"), row(f, 1)?),
            (key!(py, "_contact"), mask()),
        ];
        Ok(Self {
            dict: entries.into_py_dict(py)?.unbind(),
            pose: pose.unbind(),
            reals: reals.unbind(),
            counts: counts.unbind(),
            flags: flags.unbind(),
        })
    }

    /// The info of `cols`, a complete step's (every environment stepped), in the kept
    /// arrays.
    pub fn write<'py>(&self, py: Python<'py>, cols: &InfoColumns) -> PyResult<Bound<'py, PyDict>> {
        let shape = |e: numpy::ndarray::ShapeError| crate::errors::config(e.to_string());
        self.pose
            .bind(py)
            .readwrite()
            .as_slice_mut()
            .map_err(|e| crate::errors::config(e.to_string()))?
            .copy_from_slice(&cols.pose);
        let mut reals = self.reals.bind(py).readwrite();
        let mut reals = reals.as_array_mut();
        for (i, column) in [
            &cols.l_plus,
            &cols.l_minus,
            &cols.g,
            &cols.distance_mm,
            &cols.forward_mm,
        ]
        .into_iter()
        .enumerate()
        {
            reals
                .row_mut(i)
                .assign(&ArrayView1::from_shape(column.len(), column).map_err(shape)?);
        }
        let mut counts = self.counts.bind(py).readwrite();
        let mut counts = counts.as_array_mut();
        for (i, column) in [
            &cols.avoidance_moves,
            &cols.control_steps,
            &cols.forward_steps,
        ]
        .into_iter()
        .enumerate()
        {
            counts
                .row_mut(i)
                .assign(&ArrayView1::from_shape(column.len(), column).map_err(shape)?);
        }
        let mut flags = self.flags.bind(py).readwrite();
        let mut flags = flags.as_array_mut();
        for (i, column) in [&cols.avoidance, &cols.contact].into_iter().enumerate() {
            flags
                .row_mut(i)
                .assign(&ArrayView1::from_shape(column.len(), column).map_err(shape)?);
        }
        self.dict.bind(py).copy()
    }
}
