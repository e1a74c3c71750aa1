//! Conversions between Python values and the Rust types of the learners.

use numpy::{PyReadonlyArray1, PyUntypedArrayMethods};
use pyo3::prelude::*;
use qlearn::{Reward, SENSORS, Situation, WheelCommand, actions, check_situation};

use crate::errors::{self, InputError};

/// A situation from a numpy array (float32 or float64) or any sequence of 8 numbers, checked:
/// 8 finite readings in [0, 1].
pub fn situation(value: &Bound<'_, PyAny>) -> PyResult<Situation> {
    let values: Vec<f32> = if let Ok(a) = value.extract::<PyReadonlyArray1<'_, f32>>() {
        a.as_array().iter().copied().collect()
    } else if let Ok(a) = value.extract::<PyReadonlyArray1<'_, f64>>() {
        if a.len() != SENSORS {
            return Err(wrong_length(a.len()));
        }
        a.as_array().iter().map(|&v| v as f32).collect()
    } else {
        let values: Vec<f64> = value.extract().map_err(|_| {
            InputError::new_err(format!(
                "a situation is a sequence of {SENSORS} sensor readings in [0, 1], not {}",
                type_name(value)
            ))
        })?;
        values.into_iter().map(|v| v as f32).collect()
    };
    // Widening to f64 and back is exact.
    checked_situation(&values.iter().map(|&v| f64::from(v)).collect::<Vec<_>>())
}

/// A situation from one row of readings, checked as [`situation`] checks it.
pub fn checked_situation(values: &[f64]) -> PyResult<Situation> {
    let situation: Situation = values
        .iter()
        .map(|&v| v as f32)
        .collect::<Vec<f32>>()
        .as_slice()
        .try_into()
        .map_err(|_| wrong_length(values.len()))?;
    check_situation(&situation).map_err(errors::input)?;
    Ok(situation)
}

fn wrong_length(n: usize) -> PyErr {
    InputError::new_err(format!(
        "a situation has {SENSORS} sensor readings, not {n}"
    ))
}

fn type_name(value: &Bound<'_, PyAny>) -> String {
    value
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "this value".to_owned())
}

/// A wheel command from an action index (0-24, the tabular action set) or a `(left, right)`
/// pair of speeds in Khepera units (each within ±`max`).
pub fn command(value: &Bound<'_, PyAny>, max: i16) -> PyResult<WheelCommand> {
    if let Ok(index) = value.extract::<i64>() {
        return action_index(i128::from(index));
    }
    let (left, right): (i64, i64) = value.extract().map_err(|_| {
        InputError::new_err(format!(
            "an action is an index from 0 to {} or a (left, right) pair of integer speeds, not {}",
            actions::ACTIONS - 1,
            type_name(value)
        ))
    })?;
    let max64 = i64::from(max);
    if !(-max64..=max64).contains(&left) || !(-max64..=max64).contains(&right) {
        return Err(InputError::new_err(format!(
            "wheel speeds must lie within ±{max} units, not ({left}, {right})"
        )));
    }
    Ok(WheelCommand::new(left as i16, right as i16))
}

/// The command of action `index` of the tabular action set.
pub fn action_index(index: impl Into<i128>) -> PyResult<WheelCommand> {
    let index = index.into();
    if !(0..actions::ACTIONS as i128).contains(&index) {
        return Err(InputError::new_err(format!(
            "action {index} is outside the action set (0 to {})",
            actions::ACTIONS - 1
        )));
    }
    Ok(actions::command(index as usize))
}

/// A reinforcement from -1, 0 or +1.
pub fn reward(value: f64) -> PyResult<Reward> {
    if value == -1.0 {
        Ok(Reward::Negative)
    } else if value == 0.0 {
        Ok(Reward::Zero)
    } else if value == 1.0 {
        Ok(Reward::Positive)
    } else {
        let v = value;
        Err(InputError::new_err(format!(
            "a reinforcement is -1, 0 or +1, not {v}"
        )))
    }
}

/// An integer setting within `[min, max]`, else `ConfigError` (a `ValueError`) naming it: a
/// negative seed is a bad value, not an `OverflowError`.
pub fn within<T: TryFrom<i128>>(
    name: &str,
    value: impl Into<i128>,
    min: i128,
    max: i128,
) -> PyResult<T> {
    let value = value.into();
    if value < min || value > max {
        return Err(errors::config(format!(
            "{name} must be an integer from {min} to {max}, not {value}"
        )));
    }
    T::try_from(value).map_err(|_| errors::config(format!("{name} is out of range: {value}")))
}

/// A seed: 0 to 2^64 - 1.
pub fn seed(name: &str, value: impl Into<i128>) -> PyResult<u64> {
    within(name, value, 0, i128::from(u64::MAX))
}

/// A count of moves or steps: `min` to 2^32 - 1.
pub fn count(name: &str, value: impl Into<i128>, min: i128) -> PyResult<u32> {
    within(name, value, min, i128::from(u32::MAX))
}

/// A float setting as Python shows the `f32` it is stored in: `0.02`, not the
/// `0.019999999552965164` a plain widening gives.
pub fn shortest_f64(value: f32) -> f64 {
    value.to_string().parse().unwrap_or(f64::from(value))
}

/// An arena or file argument: a built-in name, or a path as a `str` or any `os.PathLike` (a
/// `pathlib.Path`), as the text `khepera_sim::Arena::resolve` and the remedies' file readers
/// take.
pub struct Place(pub String);

impl Place {
    /// The argument `name` (a signature's default).
    pub fn named(name: &str) -> Self {
        Self(name.to_owned())
    }

    /// The text of the argument.
    pub fn as_str(&self) -> &str {
        &self.0
    }
}

impl<'a, 'py> FromPyObject<'a, 'py> for Place {
    type Error = PyErr;

    fn extract(obj: pyo3::Borrowed<'a, 'py, PyAny>) -> PyResult<Self> {
        if let Ok(text) = obj.extract::<String>() {
            return Ok(Self(text));
        }
        let not_a_place = || {
            errors::config(format!(
                "expected a name or a path (str or os.PathLike), not {}",
                type_name(&obj)
            ))
        };
        let path = obj
            .py()
            .import("os")?
            .call_method1("fspath", (obj,))
            .map_err(|_| not_a_place())?;
        path.extract::<String>()
            .map(Self)
            .map_err(|_| not_a_place())
    }
}

/// An integer argument of any size (a parameter's `from_py_with`): one beyond `i128` is a
/// `ConfigError` (no setting reaches that far), not the `OverflowError` a plain `i128`
/// argument raises. The setting's own range is checked after, by [`within`] and its kin.
pub fn int(obj: &Bound<'_, PyAny>) -> PyResult<i128> {
    match obj.extract::<i128>() {
        Ok(value) => Ok(value),
        Err(e) if e.is_instance_of::<pyo3::exceptions::PyOverflowError>(obj.py()) => {
            Err(errors::config(format!(
                "{} is out of range of every integer setting (at most 2^127 - 1 in magnitude)",
                obj.str().map(|s| s.to_string()).unwrap_or_default()
            )))
        }
        Err(e) => Err(e),
    }
}

/// An optional integer argument: `None`, or an integer as [`int`] takes it.
pub fn int_opt(obj: &Bound<'_, PyAny>) -> PyResult<Option<i128>> {
    if obj.is_none() {
        Ok(None)
    } else {
        int(obj).map(Some)
    }
}
