//! Errors of the experiment layer: [`LabError`], and the errors of a forbidden-sequence file
//! ([`ForbidFileError`]) it may hold.

use std::path::PathBuf;

/// Everything that can go wrong in an experiment or a model file.
#[derive(Debug, thiserror::Error)]
pub enum LabError {
    /// The arena could not be loaded or the robot not placed.
    #[error(transparent)]
    Arena(#[from] khepera_sim::ArenaError),
    /// A setting is out of its range.
    #[error("invalid setting `{field}`: {reason}")]
    Config {
        /// The setting's name, as the user wrote it.
        field: &'static str,
        /// What is wrong with it.
        reason: String,
    },
    /// A model file is not a valid model.
    #[error("{}: {source}", path.display())]
    Model {
        /// The file.
        path: PathBuf,
        /// What is wrong with it.
        source: crate::model_file::ModelFileError,
    },
    /// A model file was learned for another robot than the one it is asked to drive.
    #[error(
        "{}: this model was learned for the {learned} model and cannot drive the {robot} \
         (their sensors and wheels differ; pass --allow-other-robot to use it anyway)",
        path.display()
    )]
    OtherRobot {
        /// The file.
        path: PathBuf,
        /// The robot it was learned for.
        learned: khepera_sim::RobotModel,
        /// The robot it was asked to drive.
        robot: khepera_sim::RobotModel,
    },
    /// A file could not be read or written (not a regular file, over its size limit, ...).
    #[error(transparent)]
    File(#[from] khepera_files::FileError),
    /// A forbidden-sequence file is not valid.
    #[error(transparent)]
    Forbid(#[from] ForbidFileError),
    /// Reading or writing a file failed.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
}

/// A forbidden-sequence file that cannot be used.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{file}:{line}: {field}: {reason}")]
pub struct ForbidFileError {
    /// The file.
    pub file: String,
    /// The 1-based line of the problem.
    pub line: usize,
    /// The offending field, e.g. `sequence[2].moves[1]` (`file` when the whole file is wrong).
    pub field: String,
    /// What is wrong with it.
    pub reason: String,
}
