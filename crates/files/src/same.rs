//! Whether two of a command's paths are the same file.

use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

use crate::FileError;

/// What a path designates: an existing file by device and inode (so hard links, symbolic
/// links and `./a` versus `a` are all seen through), a file still to be created by its
/// canonical directory and name.
#[derive(Debug, PartialEq, Eq)]
enum Identity {
    Existing { dev: u64, ino: u64 },
    New(PathBuf),
}

impl Identity {
    fn of(path: &Path) -> Self {
        if let Ok(meta) = std::fs::metadata(path) {
            return Self::Existing {
                dev: meta.dev(),
                ino: meta.ino(),
            };
        }
        let target = crate::output::resolve_link(path).unwrap_or_else(|_| path.to_path_buf());
        let dir = crate::output::directory_of(&target);
        let dir = std::fs::canonicalize(&dir)
            .or_else(|_| std::path::absolute(&dir))
            .unwrap_or(dir);
        Self::New(match target.file_name() {
            Some(name) => dir.join(name),
            None => dir,
        })
    }
}

/// Checks that no output of a command is one of its inputs or another of its outputs, before
/// any work: `inputs` and `outputs` are `(role, path)`, the role as the user wrote it (e.g.
/// `--save`, `the recording`). The error names both roles and the path.
pub fn check_distinct(
    inputs: &[(&str, &Path)],
    outputs: &[(&str, &Path)],
) -> Result<(), FileError> {
    let ids: Vec<_> = inputs
        .iter()
        .chain(outputs)
        .map(|(role, path)| (*role, *path, Identity::of(path)))
        .collect();
    for (k, (second, path, id)) in ids.iter().enumerate().skip(inputs.len()) {
        if let Some((first, ..)) = ids[..k].iter().find(|(.., other)| other == id) {
            return Err(FileError::Same {
                first: (*first).to_owned(),
                second: (*second).to_owned(),
                path: path.to_path_buf(),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_new_file_under_two_spellings_is_caught() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("x");
        let b = dir.path().join(".").join("x");
        let err = check_distinct(&[], &[("--save", &a), ("--mcap", &b)]).unwrap_err();
        assert!(
            err.to_string()
                .starts_with("--save and --mcap are the same file"),
            "{err}"
        );
    }

    #[test]
    fn a_hard_link_to_an_input_is_caught() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("rec.mcap");
        std::fs::write(&a, b"x").unwrap();
        let b = dir.path().join("other.svg");
        std::fs::hard_link(&a, &b).unwrap();
        let err = check_distinct(&[("the recording", &a)], &[("--svg", &b)]).unwrap_err();
        assert!(
            err.to_string().starts_with("the recording and --svg"),
            "{err}"
        );
    }

    #[test]
    fn distinct_files_pass_and_inputs_may_repeat() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a");
        std::fs::write(&a, b"x").unwrap();
        let b = dir.path().join("b");
        check_distinct(&[("one", &a), ("two", &a)], &[("--out", &b)]).unwrap();
    }
}
