//! The Rust errors as the exceptions of `khepera_rl.errors`: one Python class per error kind,
//! defined in Python (so that they pickle) and raised from here.

use khepera_lab::error::LabError;
use khepera_sim::ArenaError as SimArenaError;
use pyo3::PyErr;

pyo3::import_exception!(khepera_rl.errors, KheperaError);
pyo3::import_exception!(khepera_rl.errors, ArenaError);
pyo3::import_exception!(khepera_rl.errors, ConfigError);
pyo3::import_exception!(khepera_rl.errors, ModelError);
pyo3::import_exception!(khepera_rl.errors, InputError);
pyo3::import_exception!(khepera_rl.errors, IoError);
pyo3::import_exception!(khepera_rl.errors, MissingFileError);
pyo3::import_exception!(khepera_rl.errors, BusyError);

/// A `ConfigError` with `message`.
pub fn config(message: impl Into<String>) -> PyErr {
    ConfigError::new_err(message.into())
}

/// An i/o error: `MissingFileError` (a `FileNotFoundError`) when the file is not there, else
/// `IoError` (an `OSError`).
fn io(source: &std::io::Error, message: String) -> PyErr {
    match source.kind() {
        std::io::ErrorKind::NotFound => MissingFileError::new_err(message),
        _ => IoError::new_err(message),
    }
}

/// A file error: a missing file is a `MissingFileError`, any other an `IoError`.
fn file(error: &khepera_files::FileError, message: String) -> PyErr {
    match error {
        khepera_files::FileError::Io { source, .. } => io(source, message),
        _ => IoError::new_err(message),
    }
}

/// A `LabError` as the matching Python exception.
pub fn lab(error: LabError) -> PyErr {
    let message = error.to_string();
    match error {
        LabError::Arena(e) => arena(e),
        LabError::Config { .. } | LabError::Forbid(_) => ConfigError::new_err(message),
        LabError::Model { .. } | LabError::OtherRobot { .. } => ModelError::new_err(message),
        LabError::Io { source, .. } => io(&source, message),
        LabError::File(e) => file(&e, message),
    }
}

/// An `ArenaError` of the simulator as the matching Python exception.
pub fn arena(error: SimArenaError) -> PyErr {
    let message = error.to_string();
    match error {
        SimArenaError::File(e) => file(&e, message),
        SimArenaError::Config(_) => ConfigError::new_err(message),
        _ => ArenaError::new_err(message),
    }
}

/// A `qlearn::InputError` as `InputError`.
pub fn input(error: qlearn::InputError) -> PyErr {
    InputError::new_err(error.to_string())
}
