//! Files written as the work goes on (recordings): into `NAME.partial` beside `NAME`, renamed
//! over `NAME` once the work has completed, so that a command that fails, or is killed, never
//! replaces the file that was there.

use std::fs::{File, Permissions};
use std::path::{Path, PathBuf};

use crate::FileError;
use crate::output::{directory_of, existing_file, resolve_link};

/// What the partial file's name adds to the target's: `NAME.partial` beside `NAME`.
pub const PARTIAL_SUFFIX: &str = ".partial";

/// The partial file of an output at `path` (beside the target of a symbolic link).
pub fn partial_path(path: &Path) -> Result<PathBuf, FileError> {
    let target = resolve_link(path)?;
    let mut name = target.file_name().unwrap_or_default().to_os_string();
    name.push(PARTIAL_SUFFIX);
    Ok(directory_of(&target).join(name))
}

/// Checks, before any work, that a file can be streamed to `path` through its partial file:
/// `path` passes [`crate::check_output_file`], the partial file's name fits too, and no
/// partial file is there already (one left by a killed run holds its recording: it is never
/// replaced, [`FileError::PartialExists`]).
pub fn check_partial_output(path: &Path) -> Result<(), FileError> {
    crate::check_output_file(path)?;
    let partial = partial_path(path)?;
    crate::check_file_name(&partial).map_err(|e| match e {
        FileError::Name { reason, .. } => FileError::Name {
            path: path.to_path_buf(),
            reason: format!(
                "it is written as {} until it is complete, and {reason}",
                partial.display()
            ),
        },
        other => other,
    })?;
    match std::fs::symlink_metadata(&partial) {
        Ok(_) => Err(FileError::PartialExists { path: partial }),
        Err(_) => Ok(()),
    }
}

/// An output being written into its partial file `NAME.partial`; [`PartialFile::commit`]
/// renames it over `NAME` once it is complete. Dropped without a commit, the partial file stays
/// as it is, and `NAME` is untouched.
#[derive(Debug)]
pub struct PartialFile {
    /// The output as given.
    given: PathBuf,
    /// The file `given` designates (the target of a symbolic link).
    resolved: PathBuf,
    partial: PathBuf,
}

impl PartialFile {
    /// Creates the partial file of `path` (which must not exist: [`check_partial_output`]),
    /// with the mode of the file it will replace, if any; returns it open for writing.
    pub fn create(path: &Path) -> Result<(Self, File), FileError> {
        crate::check_file_name(path)?;
        let target = resolve_link(path)?;
        let mode: Option<Permissions> =
            existing_file(path, &target)?.map(|meta| meta.permissions());
        let partial = partial_path(path)?;
        crate::check_file_name(&partial)?;
        let file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&partial)
            .map_err(FileError::io_unless(
                &partial,
                "create",
                std::io::ErrorKind::AlreadyExists,
                |path| FileError::PartialExists { path },
            ))?;
        if let Some(mode) = mode {
            file.set_permissions(mode)
                .map_err(FileError::io(&partial, "set the mode of"))?;
        }
        let partial_file = Self {
            given: path.to_path_buf(),
            resolved: target,
            partial,
        };
        Ok((partial_file, file))
    }

    /// The partial file, being written.
    pub fn path(&self) -> &Path {
        &self.partial
    }

    /// The output it becomes, as given.
    pub fn target(&self) -> &Path {
        &self.given
    }

    /// Syncs the partial file (all its writers closed or flushed) and renames it over the
    /// output.
    pub fn commit(self) -> Result<(), FileError> {
        File::open(&self.partial)
            .and_then(|f| f.sync_all())
            .map_err(FileError::io(&self.partial, "sync"))?;
        std::fs::rename(&self.partial, &self.resolved).map_err(FileError::io(&self.given, "write"))
    }
}

#[cfg(test)]
mod tests {
    use std::io::Write;
    use std::os::unix::fs::PermissionsExt;

    use super::*;

    #[test]
    fn the_old_file_stays_until_the_commit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rec.mcap");
        std::fs::write(&path, b"old").unwrap();
        std::fs::set_permissions(&path, Permissions::from_mode(0o640)).unwrap();
        check_partial_output(&path).unwrap();
        let (partial, mut file) = PartialFile::create(&path).unwrap();
        assert_eq!(partial.path(), dir.path().join("rec.mcap.partial"));
        file.write_all(b"new").unwrap();
        drop(file);
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
        // A second writer, or a check, sees the partial file and refuses.
        let err = check_partial_output(&path).unwrap_err().to_string();
        assert!(err.contains("rec.mcap.partial: exists, left by"), "{err}");
        assert!(matches!(
            PartialFile::create(&path),
            Err(FileError::PartialExists { .. })
        ));
        partial.commit().unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn an_uncommitted_file_stays_partial() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("rec.mcap");
        let (partial, _file) = PartialFile::create(&path).unwrap();
        let at = partial.path().to_path_buf();
        drop(partial);
        assert!(at.exists());
        assert!(!path.exists());
    }

    #[test]
    fn the_partial_name_must_fit_too() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("x".repeat(250));
        crate::check_output_file(&path).unwrap();
        let err = check_partial_output(&path).unwrap_err().to_string();
        assert!(
            err.contains(".partial until it is complete, and its file name is 258 bytes"),
            "{err}"
        );
    }
}
