//! Files of khepera-rl, read and written safely.
//!
//! - [`read_limited`]: the one reader of every input file (arenas, models, recordings): only a
//!   regular file, opened so that a FIFO cannot block, and never more than its kind's
//!   [`Limit`];
//! - [`check_output_file`] and [`check_output_dir`]: before any work, whether an output path
//!   can be written ([`check_file_name`]: whether it names a file, within the lengths the
//!   system allows); [`check_distinct`]: that no output is an input or another output;
//! - [`write_atomic`]: a whole file written to a temporary beside it and renamed over it, the
//!   existing file's mode kept, symbolic links followed, stale temporaries cleaned
//!   ([`write_all_atomic`]: several files, all written before any is renamed);
//! - [`PartialFile`]: a file streamed as the work goes on (a recording), into `NAME.partial`,
//!   renamed over `NAME` when complete ([`check_partial_output`] before the work).
//!
//! docs/LIMITS.md gives the limits and the rules for users.
#![warn(missing_docs)]

mod early_writeback;
mod error;
mod limit;
mod name;
mod output;
mod partial;
mod read;
mod same;
mod write;

pub use early_writeback::EarlyWriteback;
pub use error::FileError;
pub use limit::Limit;
pub use name::{NAME_MAX, PATH_MAX, check_file_name};
pub use output::{check_output_dir, check_output_file};
pub use partial::{PARTIAL_SUFFIX, PartialFile, check_partial_output, partial_path};
pub use read::read_limited;
pub use same::check_distinct;
pub use write::{write_all_atomic, write_atomic};

/// What kind of file system object `meta` is, in words, for errors.
pub(crate) fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    use std::fs::FileType;
    use std::os::unix::fs::FileTypeExt;
    /// Whether a file type is one kind of object.
    type Is = fn(&FileType) -> bool;
    const KINDS: [(Is, &str); 7] = [
        (FileType::is_dir, "a directory"),
        (FileTypeExt::is_fifo, "a FIFO (named pipe)"),
        (FileTypeExt::is_char_device, "a character device"),
        (FileTypeExt::is_block_device, "a block device"),
        (FileTypeExt::is_socket, "a socket"),
        (FileType::is_symlink, "a symbolic link"),
        (FileType::is_file, "a regular file"),
    ];
    let t = meta.file_type();
    KINDS
        .iter()
        .find(|(is, _)| is(&t))
        .map_or("not a regular file", |&(_, kind)| kind)
}
