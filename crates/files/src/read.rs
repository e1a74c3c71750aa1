//! The one reader of input files: regular files only, bounded.

use std::fs::OpenOptions;
use std::io::Read;
use std::os::unix::fs::OpenOptionsExt;
use std::path::Path;

use crate::{FileError, Limit, kind_of};

/// Reads the whole of `path`, a regular file of at most `limit` bytes.
///
/// Anything else is refused before its content is read: a directory, a device (`/dev/zero`
/// would never end), a FIFO (opened non-blocking, so one without a writer cannot hang the
/// open) or a socket; and a file larger than the limit, by its size first and by what the
/// read yields (at most `limit + 1` bytes are taken) for a file that grows meanwhile.
pub fn read_limited(path: &Path, limit: Limit) -> Result<Vec<u8>, FileError> {
    let meta = std::fs::metadata(path).map_err(FileError::io(path, "read"))?;
    regular(path, &meta)?;
    let too_large = || FileError::TooLarge {
        path: path.to_path_buf(),
        limit,
    };
    if meta.len() > limit.bytes {
        return Err(too_large());
    }
    let file = OpenOptions::new()
        .read(true)
        .custom_flags(nix::fcntl::OFlag::O_NONBLOCK.bits())
        .open(path)
        .map_err(FileError::io(path, "open"))?;
    // The path may have been replaced between the check and the open: check what was opened.
    let meta = file.metadata().map_err(FileError::io(path, "read"))?;
    regular(path, &meta)?;
    let mut bytes = Vec::with_capacity(meta.len().min(limit.bytes) as usize);
    file.take(limit.bytes + 1)
        .read_to_end(&mut bytes)
        .map_err(FileError::io(path, "read"))?;
    if bytes.len() as u64 > limit.bytes {
        return Err(too_large());
    }
    Ok(bytes)
}

fn regular(path: &Path, meta: &std::fs::Metadata) -> Result<(), FileError> {
    if meta.is_file() {
        Ok(())
    } else {
        Err(FileError::NotRegular {
            path: path.to_path_buf(),
            kind: kind_of(meta),
            hint: "",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const SMALL: Limit = Limit {
        what: "a test file",
        bytes: 16,
    };

    #[test]
    fn reads_a_small_regular_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a");
        std::fs::write(&path, b"0123456789abcdef").unwrap();
        assert_eq!(read_limited(&path, SMALL).unwrap(), b"0123456789abcdef");
    }

    #[test]
    fn refuses_a_file_over_the_limit() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a");
        std::fs::write(&path, [0u8; 17]).unwrap();
        let err = read_limited(&path, SMALL).unwrap_err().to_string();
        assert!(
            err.contains("larger than the 16 bytes limit for a test file"),
            "{err}"
        );
    }

    #[test]
    fn refuses_dev_zero_without_reading_it() {
        let err = read_limited(Path::new("/dev/zero"), Limit::RECORDING)
            .unwrap_err()
            .to_string();
        assert_eq!(err, "/dev/zero: is a character device, not a regular file");
    }

    #[test]
    fn refuses_a_fifo_without_blocking() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("fifo");
        nix::unistd::mkfifo(&path, nix::sys::stat::Mode::S_IRWXU).unwrap();
        let err = read_limited(&path, SMALL).unwrap_err().to_string();
        assert!(
            err.ends_with("is a FIFO (named pipe), not a regular file"),
            "{err}"
        );
    }

    #[test]
    fn refuses_a_directory() {
        let dir = tempfile::tempdir().unwrap();
        let err = read_limited(dir.path(), SMALL).unwrap_err().to_string();
        assert!(err.ends_with("is a directory, not a regular file"), "{err}");
    }
}
