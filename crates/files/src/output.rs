//! Output paths, checked before the work that fills them.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

use crate::{FileError, kind_of};

/// Checks, before any work, that a file can be written at `path` (by [`crate::write_atomic`]
/// or by a streaming writer such as the recorder):
///
/// - the path names a file within the system's lengths ([`crate::check_file_name`]);
/// - a symbolic link is followed: its target is checked (a link to a missing file is refused);
/// - an existing target must be a regular file (it will be replaced): a directory, a device,
///   a FIFO or a socket is refused;
/// - the target's directory must exist, be a directory, and let a file be created in it:
///   a uniquely named empty file, its name as long as the target's, is created there and
///   removed at once (so a file system with shorter names than [`crate::NAME_MAX`] is seen).
///
/// Nothing is left behind and an existing file is not touched.
pub fn check_output_file(path: &Path) -> Result<(), FileError> {
    crate::check_file_name(path)?;
    let target = resolve_link(path)?;
    crate::check_file_name(&target)?;
    existing_file(path, &target)?;
    let dir = directory_of(&target);
    let name_len = target.file_name().map_or(0, |n| n.len());
    match std::fs::metadata(&dir) {
        Ok(meta) if meta.is_dir() => probe(path, &dir, name_len),
        Ok(meta) => Err(FileError::NoDirectory {
            path: path.to_path_buf(),
            reason: format!("{} is {}, not a directory", dir.display(), kind_of(&meta)),
        }),
        Err(e) if missing(&e) => Err(FileError::NoDirectory {
            path: path.to_path_buf(),
            reason: format!("the directory {} does not exist", dir.display()),
        }),
        Err(source) => Err(FileError::Io {
            path: path.to_path_buf(),
            action: "inspect its directory",
            source,
        }),
    }
}

/// Checks, before any work, that `path` can serve as an output directory: an existing
/// directory in which files can be created, or a missing one whose nearest existing ancestor
/// is such a directory (it will be created).
pub fn check_output_dir(path: &Path) -> Result<(), FileError> {
    let mut at = path.to_path_buf();
    loop {
        match std::fs::metadata(&at) {
            Ok(meta) if meta.is_dir() => return probe(path, &at, 0),
            Ok(meta) => {
                return Err(FileError::NotDirectory {
                    path: at,
                    kind: kind_of(&meta),
                });
            }
            Err(e) if missing(&e) => {}
            Err(source) => {
                return Err(FileError::Io {
                    path: at,
                    action: "inspect",
                    source,
                });
            }
        }
        at = match at.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
    }
}

/// The metadata of `target` (the resolved `path`) if it exists, which must then be a regular
/// file: a directory, a device, a FIFO or a socket is refused.
pub(crate) fn existing_file(
    path: &Path,
    target: &Path,
) -> Result<Option<std::fs::Metadata>, FileError> {
    match std::fs::metadata(target) {
        Ok(meta) if meta.is_file() => Ok(Some(meta)),
        Ok(meta) => Err(FileError::NotRegular {
            path: path.to_path_buf(),
            kind: kind_of(&meta),
            hint: if meta.is_dir() {
                "; give the name of a file (inside it, if you like)"
            } else {
                "; outputs are written to regular files only"
            },
        }),
        Err(e) if missing(&e) => Ok(None),
        Err(source) => Err(FileError::Io {
            path: path.to_path_buf(),
            action: "inspect",
            source,
        }),
    }
}

/// Whether `e` says the path does not exist (or a component of it is not a directory).
fn missing(e: &std::io::Error) -> bool {
    matches!(
        e.kind(),
        std::io::ErrorKind::NotFound | std::io::ErrorKind::NotADirectory
    )
}

/// `path`, or the target of the symbolic link `path` (refused when missing).
pub(crate) fn resolve_link(path: &Path) -> Result<PathBuf, FileError> {
    match std::fs::symlink_metadata(path) {
        Ok(meta) if meta.file_type().is_symlink() => {
            std::fs::canonicalize(path).map_err(FileError::io_unless(
                path,
                "follow the link",
                std::io::ErrorKind::NotFound,
                |path| FileError::DanglingLink { path },
            ))
        }
        _ => Ok(path.to_path_buf()),
    }
}

/// The directory a file at `path` is created in.
pub(crate) fn directory_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Creates and removes a uniquely named file in `dir`, its name padded to `name_len` bytes:
/// the only sure test that files can be created there (permissions, read-only mounts, ACLs,
/// quotas on inodes, the file system's longest name).
fn probe(path: &Path, dir: &Path, name_len: usize) -> Result<(), FileError> {
    static COUNT: AtomicU32 = AtomicU32::new(0);
    let mut name = format!(
        ".khepera-probe-{}-{}",
        std::process::id(),
        COUNT.fetch_add(1, Ordering::Relaxed)
    );
    while name.len() < name_len {
        name.push('_');
    }
    let probe = dir.join(name);
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map_err(|source| match source.raw_os_error() {
            Some(nix::libc::ENAMETOOLONG) => FileError::Name {
                path: path.to_path_buf(),
                reason: format!(
                    "its file name is {name_len} bytes, longer than the file system of {} allows",
                    dir.display()
                ),
            },
            _ => FileError::Io {
                path: path.to_path_buf(),
                action: "create a file in its directory",
                source,
            },
        })?;
    std::fs::remove_file(&probe).map_err(FileError::io(&probe, "remove"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_new_file_in_an_existing_directory_is_fine_and_nothing_stays() {
        let dir = tempfile::tempdir().unwrap();
        check_output_file(&dir.path().join("m.kmodel")).unwrap();
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn a_missing_directory_is_named() {
        let dir = tempfile::tempdir().unwrap();
        let err = check_output_file(&dir.path().join("nodir/x")).unwrap_err();
        assert!(err.to_string().contains("nodir does not exist"), "{err}");
    }

    #[test]
    fn a_directory_is_not_a_file() {
        let dir = tempfile::tempdir().unwrap();
        let err = check_output_file(dir.path()).unwrap_err().to_string();
        assert!(
            err.contains(": is a directory, not a regular file"),
            "{err}"
        );
        let err = check_output_file(Path::new(".")).unwrap_err().to_string();
        assert!(err.contains("`.` names a directory"), "{err}");
    }

    #[test]
    fn a_device_is_refused() {
        let err = check_output_file(Path::new("/dev/full"))
            .unwrap_err()
            .to_string();
        assert!(err.contains("is a character device"), "{err}");
    }

    #[test]
    fn a_file_is_not_a_directory() {
        let file = tempfile::NamedTempFile::new().unwrap();
        let err = check_output_dir(file.path()).unwrap_err().to_string();
        assert!(err.ends_with("is a regular file, not a directory"), "{err}");
        let err = check_output_dir(&file.path().join("sub"))
            .unwrap_err()
            .to_string();
        assert!(err.ends_with("is a regular file, not a directory"), "{err}");
    }

    #[test]
    fn a_missing_directory_under_a_writable_one_is_fine() {
        let dir = tempfile::tempdir().unwrap();
        check_output_dir(&dir.path().join("a/b")).unwrap();
        assert!(!dir.path().join("a").exists());
    }
}
