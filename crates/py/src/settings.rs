//! Keyword arguments into `khepera_lab::settings`' types: the settings are declared there once,
//! for the command line and for Python alike, and deserialised here with `pythonize`.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::errors;

/// The settings `T` the keyword arguments `kwargs` of `function` give, every other field its
/// default. An unknown keyword is a `TypeError` naming it, as Python's own; a value of the
/// wrong kind a `ConfigError` naming its keyword. (The ranges are `T`'s `validate`'s.)
pub fn from_kwargs<T>(
    py: Python<'_>,
    function: &str,
    kwargs: Option<&Bound<'_, PyDict>>,
) -> PyResult<T>
where
    T: DeserializeOwned + Serialize + Default,
{
    let Some(kwargs) = kwargs else {
        return Ok(T::default());
    };
    // The keywords are the fields of the default, flattened pieces included.
    let known = defaults::<T>(py)?;
    let plain = PyDict::new(py);
    for (key, value) in kwargs.iter() {
        let name = key.cast::<PyString>()?.to_str()?.to_owned();
        if !known.contains(&key)? {
            return Err(PyTypeError::new_err(format!(
                "{function}() got an unexpected keyword argument '{name}'"
            )));
        }
        let value = plain_value(py, &value)?;
        // Alone, so that a value of the wrong kind is named by its keyword.
        let alone = PyDict::new(py);
        alone.set_item(&key, &value)?;
        pythonize::depythonize::<T>(&alone).map_err(|e| {
            let given = value.repr().map(|r| r.to_string()).unwrap_or_default();
            errors::config(format!("invalid setting `{name}` = {given}: {e}"))
        })?;
        plain.set_item(&key, value)?;
    }
    pythonize::depythonize::<T>(&plain).map_err(|e| errors::config(e.to_string()))
}

/// The defaults of `T`, keyword by keyword.
pub fn defaults<'py, T: Serialize + Default>(py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
    Ok(pythonize::pythonize(py, &T::default())
        .map_err(|e| errors::config(e.to_string()))?
        .cast_into::<PyDict>()?)
}

/// `value` as the plain Python value serde reads: a path (`os.PathLike`) as its text, a
/// numpy scalar or array as the Python value or list it holds, a tuple or range as a list.
fn plain_value<'py>(py: Python<'py>, value: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
    if value.is_instance_of::<PyString>() || value.is_none() {
        return Ok(value.clone());
    }
    let os = py.import("os")?;
    if value.is_instance(&os.getattr("PathLike")?)? {
        return os.call_method1("fspath", (value,));
    }
    let numpy = py.import("numpy")?;
    if value.is_instance(&numpy.getattr("generic")?)?
        || value.is_instance(&numpy.getattr("ndarray")?)?
    {
        return value.call_method0("tolist");
    }
    let builtins = py.import("builtins")?;
    if value.is_instance(&builtins.getattr("tuple")?)?
        || value.is_instance(&builtins.getattr("range")?)?
    {
        let items = value
            .try_iter()?
            .map(|item| plain_value(py, &item?))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(pyo3::types::PyList::new(py, items)?.into_any());
    }
    if let Ok(list) = value.cast::<pyo3::types::PyList>() {
        let items = list
            .iter()
            .map(|item| plain_value(py, &item))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(pyo3::types::PyList::new(py, items)?.into_any());
    }
    Ok(value.clone())
}
