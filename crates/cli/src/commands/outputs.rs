//! A command's files checked before its work starts: every output can be written, and no
//! output is an input or another output (the rules are [`khepera_files`]'s, in
//! docs/LIMITS.md).

use std::path::Path;

use anyhow::Context;

/// Checks that the file `path` given to `flag` can be written.
pub fn file(flag: &str, path: &Path) -> anyhow::Result<()> {
    checked(flag, path, khepera_files::check_output_file)
}

/// Checks that `path`, given to `flag`, names a file within the system's lengths (before
/// names are derived from it, e.g. `stem-run2.kmodel`).
pub fn name(flag: &str, path: &Path) -> anyhow::Result<()> {
    checked(flag, path, khepera_files::check_file_name)
}

/// Checks that the recording `path` given to `flag` can be streamed: written as
/// `NAME.partial`, renamed over `NAME` at the end.
pub fn recording(flag: &str, path: &Path) -> anyhow::Result<()> {
    checked(flag, path, khepera_files::check_partial_output)
}

/// Checks that the directory `path` given to `flag` can be written into (or created).
pub fn dir(flag: &str, path: &Path) -> anyhow::Result<()> {
    checked(flag, path, khepera_files::check_output_dir)
}

/// `check` of `path`, its error saying which `flag` it was given to.
fn checked(
    flag: &str,
    path: &Path,
    check: fn(&Path) -> Result<(), khepera_files::FileError>,
) -> anyhow::Result<()> {
    check(path).with_context(|| format!("cannot write {flag} {}", path.display()))
}

/// Checks that no output (`flag`, path) is an input or another output.
pub fn distinct(inputs: &[(&str, &Path)], outputs: &[(&str, &Path)]) -> anyhow::Result<()> {
    Ok(khepera_files::check_distinct(inputs, outputs)?)
}

/// A command's input and output files, each output checked as it is added; then
/// [`Files::distinct`].
#[derive(Debug, Default)]
pub struct Files<'a> {
    inputs: Vec<(&'a str, &'a Path)>,
    outputs: Vec<(&'a str, &'a Path)>,
}

impl<'a> Files<'a> {
    /// The input `path` of `flag`, if given.
    pub fn input(&mut self, flag: &'a str, path: Option<&'a Path>) {
        self.inputs.extend(path.map(|p| (flag, p)));
    }

    /// `--arena`'s value, an input when it names a file rather than a built-in arena.
    pub fn arena(&mut self, arena: &'a str) {
        self.arena_of("--arena", arena);
    }

    /// An arena flag's value (`--arena`, `--test-arena`), an input when it names a file.
    pub fn arena_of(&mut self, flag: &'a str, arena: &'a str) {
        let path = Path::new(arena);
        self.input(flag, path.is_file().then_some(path));
    }

    /// The output file `path` of `flag`, if given, checked ([`file()`]).
    pub fn output(&mut self, flag: &'a str, path: Option<&'a Path>) -> anyhow::Result<()> {
        self.checked_output(flag, path, file)
    }

    /// The recording `path` of `flag`, if given, checked ([`recording()`]).
    pub fn recording(&mut self, flag: &'a str, path: Option<&'a Path>) -> anyhow::Result<()> {
        self.checked_output(flag, path, recording)
    }

    /// The output `path` of `flag`, if given, checked by `check`.
    fn checked_output(
        &mut self,
        flag: &'a str,
        path: Option<&'a Path>,
        check: fn(&str, &Path) -> anyhow::Result<()>,
    ) -> anyhow::Result<()> {
        if let Some(path) = path {
            check(flag, path)?;
            self.outputs.push((flag, path));
        }
        Ok(())
    }

    /// An output written into a directory the command may create (`compare --out`), its
    /// directory checked already: checked as a file when the directory exists, by its name
    /// alone otherwise; and against the other files.
    pub fn output_in_dir(&mut self, flag: &'a str, path: &'a Path) -> anyhow::Result<()> {
        match path.parent().is_some_and(Path::is_dir) {
            true => file(flag, path)?,
            false => name(flag, path)?,
        }
        self.outputs.push((flag, path));
        Ok(())
    }

    /// Checks that no output is an input or another output ([`distinct()`]).
    pub fn distinct(&self) -> anyhow::Result<()> {
        distinct(&self.inputs, &self.outputs)
    }
}
