//! Errors of the pictures.

use std::path::PathBuf;

use khepera_lab::error::LabError;

/// Everything that can go wrong while drawing a picture.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Drawing the picture failed.
    #[error("{}: cannot draw: {reason}", path.display())]
    Draw {
        /// The picture file.
        path: PathBuf,
        /// What failed.
        reason: String,
    },
    /// The picture could not be written.
    #[error(transparent)]
    File(#[from] khepera_files::FileError),
    /// The run a picture shows, or the directory of the pictures, failed.
    #[error(transparent)]
    Lab(#[from] LabError),
}

impl PlotError {
    /// A function turning a drawing error on `path` into [`PlotError::Draw`].
    pub(crate) fn draw(path: &std::path::Path) -> impl Fn(&dyn std::fmt::Display) -> Self + '_ {
        move |e| Self::Draw {
            path: path.to_path_buf(),
            reason: e.to_string(),
        }
    }
}
