//! A file streamed to disk while it is written: its pages are handed to the kernel's writeback
//! as they fill, so that the sync which ends the work (a partial file's commit) waits only for
//! the last of them instead of the whole file.

use std::fs::File;
use std::io::{self, Write};

/// Start the writeback of what was written at the first flush after this many bytes have
/// gathered since the last start: a few syscalls over a recording, not one per batch.
const WRITEBACK_BYTES: u64 = 64 * 1024;

/// A [`File`] that starts the writeback of its written pages on [`Write::flush`] (Linux: the
/// `POSIX_FADV_DONTNEED` advice, which writes dirty pages back without waiting for them; an
/// advice, so its failure is ignored). Elsewhere it is the plain file.
#[derive(Debug)]
pub struct EarlyWriteback {
    file: File,
    /// Bytes written so far.
    written: u64,
    /// Where the range not yet handed to writeback starts.
    handed: u64,
}

impl EarlyWriteback {
    /// Wraps `file`, opened for writing at its start.
    pub fn new(file: File) -> Self {
        Self {
            file,
            written: 0,
            handed: 0,
        }
    }

    #[cfg(any(target_os = "linux", target_os = "android"))]
    fn hand_over(&mut self) {
        use std::os::fd::AsRawFd;

        use nix::fcntl::{PosixFadviseAdvice, posix_fadvise};

        let (Ok(offset), Ok(len)) = (
            i64::try_from(self.handed),
            i64::try_from(self.written - self.handed),
        ) else {
            return;
        };
        // An advice: a refusal leaves the pages to the final sync, as without it.
        let _ = posix_fadvise(
            self.file.as_raw_fd(),
            offset,
            len,
            PosixFadviseAdvice::POSIX_FADV_DONTNEED,
        );
        self.handed = self.written;
    }

    #[cfg(not(any(target_os = "linux", target_os = "android")))]
    fn hand_over(&mut self) {
        self.handed = self.written;
    }
}

impl Write for EarlyWriteback {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        let n = self.file.write(buf)?;
        self.written += n as u64;
        Ok(n)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.file.flush()?;
        if self.written - self.handed >= WRITEBACK_BYTES {
            self.hand_over();
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::io::Write;

    use super::*;

    /// Every byte reaches the file, in order, whatever the flushes.
    #[test]
    fn writes_and_flushes_keep_the_bytes() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.bin");
        let mut out = EarlyWriteback::new(File::create(&path).unwrap());
        let mut expected = Vec::new();
        for i in 0..2_000u32 {
            let chunk: Vec<u8> = (0..(i % 97 + 1)).map(|k| (i + k) as u8).collect();
            out.write_all(&chunk).unwrap();
            expected.extend_from_slice(&chunk);
            if i % 7 == 0 {
                out.flush().unwrap();
            }
        }
        out.flush().unwrap();
        assert!(out.handed > 0 && out.handed <= out.written);
        drop(out);
        assert_eq!(std::fs::read(&path).unwrap(), expected);
    }
}
