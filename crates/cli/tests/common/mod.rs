//! What the `khepera` tests share: the binary, running it, reading its JSON, and a virtual
//! robot to drive.
// Each test binary uses part of what is here.
#![allow(dead_code)]

pub mod pty_peer;

use std::ffi::OsStr;
use std::io::{BufRead, BufReader, Read};
use std::process::{Child, ChildStdin, ChildStdout, Command, Output, Stdio};

/// The `khepera` binary under test.
pub const KHEPERA: &str = env!("CARGO_BIN_EXE_khepera");

/// The words of a command line: the tests' argument lists, written as one would type them.
pub fn words(line: &str) -> Vec<&str> {
    line.split_whitespace().collect()
}

/// The words of the command line `line`, then `rest` (paths and the like).
pub fn words_then<'a>(line: &'a str, rest: &[&'a str]) -> Vec<&'a str> {
    words(line)
        .into_iter()
        .chain(rest.iter().copied())
        .collect()
}

/// Runs `khepera args` to the end.
pub fn khepera(args: &[&str]) -> Output {
    Command::new(KHEPERA)
        .args(args)
        .output()
        .expect("khepera runs")
}

/// Checks that `out` exited with `code`, showing its stderr otherwise; its stderr.
pub fn exited(out: &Output, code: i32) -> String {
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(code), "{stderr}");
    stderr
}

/// Checks that `out` is a success, showing its stderr otherwise.
pub fn assert_success(out: &Output) {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Trains a Q table (one run, the paper's budget unless `extra` says otherwise) and saves it
/// to `model`.
pub fn train_qtable(model: &std::path::Path, extra: &[&str]) {
    let out = Command::new(KHEPERA)
        .args(["train", "--learner", "qtable", "--runs", "1"])
        .args(extra)
        .arg("--save")
        .arg(model)
        .output()
        .expect("khepera runs");
    assert_success(&out);
}

/// Runs `khepera control` on the serial robot at `path` with a 20 ms period, and `extra`.
pub fn control(path: &str, extra: &[&str]) -> Output {
    let robot = format!("serial:{path}");
    Command::new(KHEPERA)
        .args(["control", "--robot", &robot, "--period-ms", "20"])
        .args(extra)
        .output()
        .expect("khepera control runs")
}

/// Runs `khepera args`, which must succeed; its output.
pub fn succeeds(args: &[&str]) -> Output {
    let out = khepera(args);
    assert!(
        out.status.success(),
        "khepera {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out
}

/// Runs `khepera args`, which must succeed; its stdout.
pub fn stdout(args: &[&str]) -> String {
    String::from_utf8(succeeds(args).stdout).expect("UTF-8 output")
}

/// Runs `khepera args`, which must fail; its stderr.
pub fn fails(args: &[&str]) -> String {
    let out = khepera(args);
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(
        !out.status.success(),
        "khepera {args:?} succeeded: {stderr}"
    );
    stderr
}

/// The one JSON object `out` printed (a panic naming both streams otherwise).
pub fn json(out: &Output) -> serde_json::Value {
    serde_json::from_slice(&out.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: stdout {:?}, stderr {:?}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        )
    })
}

/// A running `khepera serve --pty --lockstep`, killed on drop if still alive.
pub struct Server {
    child: Child,
    stdin: Option<ChildStdin>,
    stdout: BufReader<ChildStdout>,
    /// The pseudo-terminal's device path.
    pub path: String,
}

/// Spawns `command` with its stdin and stdout piped and its stderr discarded (`what` says
/// what failed otherwise): the child, its stdin and its stdout, buffered.
pub fn spawn_piped(
    command: &mut Command,
    what: &str,
) -> (Child, Option<ChildStdin>, BufReader<ChildStdout>) {
    let mut child = command
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect(what);
    let stdin = child.stdin.take();
    let stdout = BufReader::new(child.stdout.take().unwrap());
    (child, stdin, stdout)
}

impl Server {
    /// Starts the server (seed 3) and reads its device path.
    pub fn start() -> Self {
        Self::start_with(&[])
    }

    /// Starts the server (seed 3) with `extra` arguments and reads its device path.
    pub fn start_with(extra: &[&str]) -> Self {
        let (child, stdin, mut stdout) = spawn_piped(
            Command::new(KHEPERA)
                .args(["serve", "--pty", "--lockstep", "--seed", "3"])
                .args(extra),
            "khepera serve starts",
        );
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

    /// [`finish`](Self::finish), checking that the robot's last speed command was the stop.
    pub fn finish_stopped(self) -> String {
        let summary = self.finish();
        assert!(
            summary.trim_end().ends_with("last speed command D,0,0"),
            "{summary}"
        );
        summary
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Runs `khepera control --robot ROBOT --period-ms 20 EXTRA` for 700 ms, then sends it the
/// signal named `name` and collects its output.
pub fn control_until_signal(robot: &str, extra: &[&OsStr], name: &str) -> Output {
    let child = Command::new(KHEPERA)
        .args(["control", "--robot", robot, "--period-ms", "20"])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(std::time::Duration::from_millis(700));
    signal(child, name)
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
