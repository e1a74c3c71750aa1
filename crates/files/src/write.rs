//! Whole files written atomically.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU32, Ordering};

use crate::FileError;
use crate::output::{directory_of, existing_file, resolve_link};

/// What a temporary's name holds between the target's name and the writer's process id:
/// `.NAME.tmp-PID` beside `NAME`.
pub(crate) const TEMPORARY_MARK: &str = ".tmp-";

/// Writes `bytes` to `path` so that `path` is never half-written: into a temporary file
/// beside the target, synced, then renamed over it.
///
/// - A symbolic link is followed: its target is replaced, the link stays (a link to a missing
///   file is refused).
/// - An existing target must be a regular file; its permission bits are kept (its owner and
///   any hard links to it are not: the rename puts a new file in its place).
/// - The temporary is `.NAME.tmp-PID-K` (`NAME` cut to its first 233 bytes, so that the
///   temporary's name fits [`crate::NAME_MAX`] whenever `NAME` does; `K` counts this
///   process's temporaries); a process killed while saving leaves it behind, and the next save
///   of `NAME` removes every `.NAME.tmp-PID-K` whose process is no longer alive.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), FileError> {
    write_all_atomic(&[(path, bytes)])
}

/// Writes each `(path, bytes)` as [`write_atomic`] does: every temporary is written and
/// synced first, and only then is each renamed over its target, so that a failed write (a
/// full disk) leaves every target as it was. A rename that fails after others succeeded
/// leaves those targets replaced (renames cannot be undone as one); each target is always
/// either its old or its new file, never a torn one.
pub fn write_all_atomic(files: &[(&Path, &[u8])]) -> Result<(), FileError> {
    let mut staged = Vec::with_capacity(files.len());
    for (path, bytes) in files {
        match stage(path, bytes) {
            Ok(s) => staged.push(s),
            Err(e) => {
                // Nothing half-written stays behind; the targets are untouched.
                for s in staged {
                    let _ = std::fs::remove_file(&s.tmp);
                }
                return Err(e);
            }
        }
    }
    let mut staged = staged.into_iter();
    while let Some(s) = staged.next() {
        if let Err(source) = std::fs::rename(&s.tmp, &s.target) {
            let path = s.path.clone();
            for s in std::iter::once(s).chain(staged) {
                let _ = std::fs::remove_file(&s.tmp);
            }
            return Err(FileError::Io {
                path,
                action: "write",
                source,
            });
        }
    }
    Ok(())
}

/// A whole file written and synced into its temporary, to be renamed over `target`.
struct Staged {
    tmp: PathBuf,
    target: PathBuf,
    /// The output as given, for errors.
    path: PathBuf,
}

/// Writes `bytes` into a new temporary beside `path`'s target, with the target's mode.
fn stage(path: &Path, bytes: &[u8]) -> Result<Staged, FileError> {
    static COUNT: AtomicU32 = AtomicU32::new(0);
    let target = resolve_link(path)?;
    let mode = existing_file(path, &target)?.map(|meta| meta.permissions());
    let dir = directory_of(&target);
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = temporary_stem(&name);
    remove_stale(&dir, name);
    let tmp = dir.join(format!(
        ".{name}{TEMPORARY_MARK}{}-{}",
        std::process::id(),
        COUNT.fetch_add(1, Ordering::Relaxed) % 100_000
    ));
    // A temporary with this name was left by an earlier, dead process that had this id.
    let _ = std::fs::remove_file(&tmp);
    let result = (|| {
        let mut file = std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&tmp)?;
        file.write_all(bytes)?;
        if let Some(mode) = mode {
            file.set_permissions(mode)?;
        }
        file.sync_all()
    })();
    match result {
        Ok(()) => Ok(Staged {
            tmp,
            target,
            path: path.to_path_buf(),
        }),
        Err(source) => {
            let _ = std::fs::remove_file(&tmp);
            Err(FileError::Io {
                path: path.to_path_buf(),
                action: "write",
                source,
            })
        }
    }
}

/// The part of the target's `name` a temporary holds: all of it, or its first bytes up to a
/// character boundary, so that `.NAME.tmp-PID-K` is at most [`crate::NAME_MAX`] bytes whatever
/// the process id (at most 10 digits).
fn temporary_stem(name: &str) -> &str {
    // The dot, the mark, the process id (10 digits at most), a dash and the count (5 digits).
    let room = crate::NAME_MAX - 1 - TEMPORARY_MARK.len() - 10 - 1 - 5;
    let mut end = name.len().min(room);
    while !name.is_char_boundary(end) {
        end -= 1;
    }
    &name[..end]
}

/// Removes the temporaries `.NAME.tmp-PID-K` (or `.NAME.tmp-PID`) in `dir` whose process is gone. Best effort: a
/// directory that cannot be listed leaves them.
fn remove_stale(dir: &Path, name: &str) {
    let prefix = format!(".{name}{TEMPORARY_MARK}");
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let file_name = entry.file_name();
        let Some(pid) = file_name
            .to_str()
            .and_then(|n| n.strip_prefix(&prefix))
            .and_then(|p| p.split('-').next()?.parse::<i32>().ok())
        else {
            continue;
        };
        let gone = nix::sys::signal::kill(nix::unistd::Pid::from_raw(pid), None)
            == Err(nix::errno::Errno::ESRCH);
        if pid > 0 && gone {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

#[cfg(test)]
mod tests {
    use std::os::unix::fs::PermissionsExt;

    use super::*;

    #[test]
    fn replaces_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.kmodel");
        write_atomic(&path, b"one").unwrap();
        write_atomic(&path, b"two").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"two");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
        let missing = dir.path().join("no/such/dir/m.kmodel");
        assert!(matches!(
            write_atomic(&missing, b"x"),
            Err(FileError::Io { .. })
        ));
    }

    #[test]
    fn keeps_the_mode_of_the_file_it_replaces() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.kmodel");
        std::fs::write(&path, b"old").unwrap();
        std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o640)).unwrap();
        write_atomic(&path, b"new").unwrap();
        let mode = std::fs::metadata(&path).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode, 0o640);
    }

    #[test]
    fn writes_through_a_symbolic_link() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("real.kmodel");
        std::fs::write(&target, b"old").unwrap();
        let link = dir.path().join("link.kmodel");
        std::os::unix::fs::symlink(&target, &link).unwrap();
        write_atomic(&link, b"new").unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read(&target).unwrap(), b"new");
        let dangling = dir.path().join("dangling");
        std::os::unix::fs::symlink(dir.path().join("missing"), &dangling).unwrap();
        assert!(matches!(
            write_atomic(&dangling, b"x"),
            Err(FileError::DanglingLink { .. })
        ));
    }

    #[test]
    fn refuses_special_files() {
        let err = write_atomic(Path::new("/dev/null"), b"x")
            .unwrap_err()
            .to_string();
        assert!(err.contains("is a character device"), "{err}");
        let dir = tempfile::tempdir().unwrap();
        let err = write_atomic(dir.path(), b"x").unwrap_err().to_string();
        assert!(err.contains("is a directory"), "{err}");
    }

    #[test]
    fn all_or_none_of_several_files_are_written() {
        let dir = tempfile::tempdir().unwrap();
        let long = |k: u32| {
            dir.path()
                .join(format!("{}-run{k}.kmodel", "m".repeat(243)))
        };
        let (a, b) = (long(1), long(2));
        std::fs::write(&a, b"old a").unwrap();
        let missing = dir.path().join("no/such/dir/c");
        let err = write_all_atomic(&[(&a, b"new a"), (&b, b"new b"), (&missing, b"c")]);
        assert!(matches!(err, Err(FileError::Io { .. })), "{err:?}");
        assert_eq!(std::fs::read(&a).unwrap(), b"old a");
        assert!(!b.exists());
        assert_eq!(
            std::fs::read_dir(dir.path()).unwrap().count(),
            1,
            "temporaries left"
        );
        // Two names alike in their first 233 bytes get temporaries of their own.
        write_all_atomic(&[(&a, b"new a"), (&b, b"new b")]).unwrap();
        assert_eq!(std::fs::read(&a).unwrap(), b"new a");
        assert_eq!(std::fs::read(&b).unwrap(), b"new b");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 2);
    }

    #[test]
    fn a_name_of_the_longest_length_is_written() {
        let dir = tempfile::tempdir().unwrap();
        let name = format!("{}.kmodel", "é".repeat(124));
        assert_eq!(name.len(), 255);
        let path = dir.path().join(&name);
        crate::check_output_file(&path).unwrap();
        write_atomic(&path, b"whole").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"whole");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1);
    }

    #[test]
    fn removes_the_stale_temporary_of_a_dead_process_only() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("m.kmodel");
        // A process that has exited: its id is free (until reused, which the check sees).
        let mut child = std::process::Command::new("true").spawn().unwrap();
        let dead = child.id();
        child.wait().unwrap();
        let stale = dir.path().join(format!(".m.kmodel.tmp-{dead}"));
        std::fs::write(&stale, b"half").unwrap();
        // This test's own process is alive: a temporary in its name is not another's stale one.
        let alive = dir.path().join(".other.tmp-1");
        std::fs::write(&alive, b"x").unwrap();
        write_atomic(&path, b"whole").unwrap();
        assert!(!stale.exists(), "the dead writer's temporary stays");
        assert!(alive.exists());
        assert_eq!(std::fs::read(&path).unwrap(), b"whole");
    }
}
