//! What the `khepera control` tests share: the binary and a virtual robot to drive.
// Each test binary uses part of what is here.
#![allow(dead_code)]

use std::io::{BufRead, BufReader, Read};
use std::process::{Child, ChildStdin, ChildStdout, Command, Output, Stdio};

/// The `khepera` binary under test.
pub const KHEPERA: &str = env!("CARGO_BIN_EXE_khepera");

/// A running `khepera serve --pty --lockstep`, killed on drop if still alive.
pub struct Server {
    child: Child,
    stdin: Option<ChildStdin>,
    stdout: BufReader<ChildStdout>,
    /// The pseudo-terminal's device path.
    pub path: String,
}

impl Server {
    /// Starts the server (seed 3) and reads its device path.
    pub fn start() -> Self {
        let mut child = Command::new(KHEPERA)
            .args(["serve", "--pty", "--lockstep", "--seed", "3"])
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null())
            .spawn()
            .expect("khepera serve starts");
        let stdin = child.stdin.take();
        let mut stdout = BufReader::new(child.stdout.take().unwrap());
        let mut path = String::new();
        stdout
            .read_line(&mut path)
            .expect("the device path comes first");
        let path = path.trim().to_owned();
        assert!(path.starts_with("/dev/"), "{path:?}");
        Self {
            child,
            stdin,
            stdout,
            path,
        }
    }

    /// Closes stdin, waits for the server and returns its closing summary line.
    pub fn finish(mut self) -> String {
        drop(self.stdin.take());
        let mut rest = String::new();
        self.stdout.read_to_string(&mut rest).unwrap();
        assert!(self.child.wait().unwrap().success());
        rest
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Sends `child` the signal named `name` (`INT`, `TERM`, `HUP`) and collects its output.
pub fn signal(child: Child, name: &str) -> Output {
    let sent = Command::new("kill")
        .args([&format!("-{name}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(sent.success());
    child.wait_with_output().unwrap()
}
