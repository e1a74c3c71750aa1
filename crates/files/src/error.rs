//! Why a file could not be read or written.

use std::path::PathBuf;

/// Why a file could not be read or written; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum FileError {
    /// The path exists but is not a regular file (a directory, a device, a FIFO, a socket).
    #[error("{}: is {kind}, not a regular file{hint}", path.display())]
    NotRegular {
        /// The path.
        path: PathBuf,
        /// What it is, e.g. `a directory`.
        kind: &'static str,
        /// Advice, empty or starting with `; `.
        hint: &'static str,
    },
    /// The file is larger than its kind's limit.
    #[error("{}: larger than the {} limit for {} ({} bytes): refusing to read it", path.display(), limit.human(), limit.what, limit.bytes)]
    TooLarge {
        /// The file.
        path: PathBuf,
        /// The limit it exceeds.
        limit: crate::Limit,
    },
    /// An output's directory does not exist or is not a directory.
    #[error("{}: cannot be written: {reason}", path.display())]
    NoDirectory {
        /// The output path.
        path: PathBuf,
        /// What is wrong with its directory.
        reason: String,
    },
    /// An output's name is not a file's name, or is too long.
    #[error("{}: cannot be written: {reason}", path.display())]
    Name {
        /// The output path.
        path: PathBuf,
        /// What is wrong with the name.
        reason: String,
    },
    /// The partial file of a streamed output exists: a run that was killed (or failed) left it.
    #[error("{}: exists, left by an earlier run that was killed or failed (it holds what that run wrote): rename or remove it, then run again", path.display())]
    PartialExists {
        /// The partial file.
        path: PathBuf,
    },
    /// An output directory is something else.
    #[error("{}: is {kind}, not a directory", path.display())]
    NotDirectory {
        /// The path.
        path: PathBuf,
        /// What it is.
        kind: &'static str,
    },
    /// Two of a command's files are the same file.
    #[error("{first} and {second} are the same file ({}): refusing to overwrite one with the other", path.display())]
    Same {
        /// The first role, e.g. `--save`.
        first: String,
        /// The second role, e.g. `--mcap`.
        second: String,
        /// The path, as given for the second.
        path: PathBuf,
    },
    /// A symbolic link whose target does not exist.
    #[error("{}: a symbolic link to a missing file: refusing to write through it", path.display())]
    DanglingLink {
        /// The link.
        path: PathBuf,
    },
    /// The operating system refused.
    #[error("{}: cannot {action}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What was tried, e.g. `read` or `create a file in the directory`.
        action: &'static str,
        /// The operating system's error.
        source: std::io::Error,
    },
}

impl FileError {
    pub(crate) fn io<'a>(
        path: &'a std::path::Path,
        action: &'static str,
    ) -> impl FnOnce(std::io::Error) -> Self + 'a {
        move |source| Self::Io {
            path: path.to_path_buf(),
            action,
            source,
        }
    }

    /// As [`FileError::io`], but an error of `kind` is `expected` of the path: the one failure
    /// the caller names apart (a missing link target, a partial file already there).
    pub(crate) fn io_unless<'a>(
        path: &'a std::path::Path,
        action: &'static str,
        kind: std::io::ErrorKind,
        expected: fn(PathBuf) -> Self,
    ) -> impl FnOnce(std::io::Error) -> Self + 'a {
        move |source| {
            if source.kind() == kind {
                expected(path.to_path_buf())
            } else {
                Self::io(path, action)(source)
            }
        }
    }
}
