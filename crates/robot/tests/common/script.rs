//! What a scripted serial peer does with each command line it receives, shared by the robot's
//! in-process link tests (`common::ScriptedPort`) and the CLI's pseudo-terminal peer
//! (`crates/cli/tests/common/pty_peer.rs`, which includes this file).

use std::time::Duration;

/// What the scripted peer does with one command.
#[allow(dead_code)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fault {
    Answer,
    Drop,
    Garble,
    /// Answer after this long.
    Late(Duration),
    /// Close the port instead of answering.
    Close,
    /// The answer without its line ending (lost on the line).
    Unended,
    /// The answer with 1 to 3 of its bytes (the line ending included) replaced by random
    /// printable ones, drawn from the command's index: line noise, the same on every run.
    Corrupt,
}

/// Splits the bytes a port receives into command lines: either line ending ends one, empty
/// lines are skipped.
#[derive(Default)]
pub struct Lines(Vec<u8>);

impl Lines {
    /// The command lines that `bytes` completes.
    pub fn complete(&mut self, bytes: &[u8]) -> Vec<String> {
        let mut lines = Vec::new();
        for &b in bytes {
            if b != b'\n' && b != b'\r' {
                self.0.push(b);
            } else if !self.0.is_empty() {
                lines.push(String::from_utf8_lossy(&self.0).into_owned());
                self.0.clear();
            }
        }
        lines
    }
}

/// SplitMix64: the noise of [`Fault::Corrupt`], a pure function of the command's index.
pub fn mix(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// `answer` (its line ending included) with 1-3 bytes replaced by printable ASCII, drawn
/// from `k`: [`Fault::Corrupt`] of the k-th command.
pub fn corrupt(answer: String, k: usize) -> Vec<u8> {
    let mut bytes = answer.into_bytes();
    let mut r = mix(k as u64);
    for _ in 0..1 + r % 3 {
        r = mix(r);
        let at = (r % bytes.len() as u64) as usize;
        bytes[at] = b'!' + ((r >> 32) % 94) as u8;
    }
    bytes
}
