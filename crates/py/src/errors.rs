//! The exception tree of `khepera_rl`, rooted at `KheperaError`: one class per Rust error kind.

use khepera_lab::LabError;
use khepera_sim::ArenaError as SimArenaError;
use pyo3::PyErr;
use pyo3::create_exception;
use pyo3::exceptions::PyException;

create_exception!(
    _core,
    KheperaError,
    PyException,
    "Base class of every error raised by khepera_rl."
);
create_exception!(
    _core,
    ArenaError,
    KheperaError,
    "An arena could not be loaded (unknown name, bad TOML, impossible geometry) or the robot not placed."
);
create_exception!(
    _core,
    ConfigError,
    KheperaError,
    "A setting or argument is out of its range (unknown learner or controller name, bad size...)."
);
create_exception!(
    _core,
    ModelError,
    KheperaError,
    "A model file is not a valid model (bad magic, version, checksum, unknown learner...)."
);
create_exception!(
    _core,
    InputError,
    KheperaError,
    "A sensor vector or command a learner cannot take (wrong length, NaN, outside [0, 1])."
);
create_exception!(
    _core,
    IoError,
    KheperaError,
    "Reading or writing a file failed."
);
create_exception!(_core, PlotError, KheperaError, "Drawing a picture failed.");

/// A `ConfigError` with `message`.
pub fn config(message: impl Into<String>) -> PyErr {
    ConfigError::new_err(message.into())
}

/// A `LabError` as the matching Python exception.
pub fn lab(error: LabError) -> PyErr {
    let message = error.to_string();
    match error {
        LabError::Arena(e) => arena(e),
        LabError::Config { .. } => ConfigError::new_err(message),
        LabError::Model { .. } => ModelError::new_err(message),
        LabError::Io { .. } | LabError::File(_) => IoError::new_err(message),
        LabError::Plot { .. } => PlotError::new_err(message),
    }
}

/// An `ArenaError` of the simulator as the matching Python exception.
pub fn arena(error: SimArenaError) -> PyErr {
    let message = error.to_string();
    match error {
        SimArenaError::File(_) => IoError::new_err(message),
        SimArenaError::Config(_) => ConfigError::new_err(message),
        _ => ArenaError::new_err(message),
    }
}

/// A `qlearn::InputError` as `InputError`.
pub fn input(error: qlearn::InputError) -> PyErr {
    InputError::new_err(error.to_string())
}
