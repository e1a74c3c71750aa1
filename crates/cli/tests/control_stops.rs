//! `khepera control` stops the motors when its learner panics, and a signal waits for no more
//! than the piece of work under way. The robot is an independent stand-in: a child process (this
//! test binary run again, as [`stand_in`]) answering the serial protocol on a pseudo-terminal
//! with the fixed readings of `pty_peer::KHEPERA_DIALECT`, and logging every command line it
//! receives. The faults come from the debug builds' test hook `KHEPERA_TEST_LEARNER_FAULT`
//! (`crates/cli/src/commands/control/fault.rs`).
#![cfg(debug_assertions)]

use std::io::{BufRead, Read, Write};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{self, Receiver};
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use khepera_lab::learners::LearnerKind;
use khepera_robot::{STOP_BUDGET, open_pty};

mod common;

use common::pty_peer::{Lines, khepera_answer};
use common::{KHEPERA, spawn_piped};

/// Set in the stand-in child's environment.
const STAND_IN: &str = "KHEPERA_STAND_IN_ROBOT";

/// The stand-in robot: when run by [`StandIn::start`], prints `path DEVICE`, then `got LINE`
/// for every command line before answering it, until its stdin closes.
#[test]
#[ignore = "the stand-in robot's entry point, run as a child process by the tests of this file"]
fn stand_in() {
    if std::env::var_os(STAND_IN).is_none() {
        return;
    }
    let (mut served, _client, path) = open_pty().expect("a pseudo-terminal");
    let mut out = std::io::stdout();
    writeln!(out, "path {path}").unwrap();
    out.flush().unwrap();
    std::thread::spawn(|| {
        // The parent closes stdin when it is done with the stand-in.
        let _ = std::io::stdin().read_to_end(&mut Vec::new());
        std::process::exit(0);
    });
    let (mut lines, mut buf) = (Lines::default(), [0u8; 256]);
    loop {
        let Ok(n) = served.read(&mut buf) else {
            continue;
        };
        for text in lines.complete(&buf[..n]) {
            writeln!(out, "got {text}").unwrap();
            out.flush().unwrap();
            served.write_all(khepera_answer(&text).as_bytes()).unwrap();
        }
    }
}

/// The stand-in robot, running as a child process.
struct StandIn {
    child: Child,
    stdin: Option<ChildStdin>,
    path: String,
    /// Every command line, as the stand-in received them.
    commands: Receiver<String>,
    reader: Option<JoinHandle<()>>,
}

impl StandIn {
    fn start() -> Self {
        let (child, stdin, mut stdout) = spawn_piped(
            Command::new(std::env::current_exe().unwrap())
                .args(["--exact", "stand_in", "--ignored", "--nocapture"])
                .env(STAND_IN, "1"),
            "the stand-in starts",
        );
        let path = loop {
            let mut line = String::new();
            assert!(
                stdout.read_line(&mut line).unwrap() > 0,
                "the stand-in ended"
            );
            // The test harness prints its own lines too.
            if let Some(path) = line.trim().strip_prefix("path ") {
                break path.to_owned();
            }
        };
        let (send, commands) = mpsc::channel();
        let reader = std::thread::spawn(move || {
            for line in stdout.lines() {
                let Ok(line) = line else { break };
                if let Some(command) = line.strip_prefix("got ") {
                    let _ = send.send(command.to_owned());
                }
            }
        });
        Self {
            child,
            stdin,
            path,
            commands,
            reader: Some(reader),
        }
    }

    /// The next command the stand-in received, waiting at most 10 s.
    fn next(&self) -> Option<String> {
        self.commands.recv_timeout(Duration::from_secs(10)).ok()
    }

    /// Ends the stand-in; every command it received that was not yet taken.
    fn finish(mut self) -> Vec<String> {
        drop(self.stdin.take());
        let _ = self.child.wait();
        if let Some(r) = self.reader.take() {
            let _ = r.join();
        }
        self.commands.try_iter().collect()
    }
}

impl Drop for StandIn {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// A fresh Q table's model file in `dir`.
fn model(dir: &std::path::Path) -> std::path::PathBuf {
    let path = dir.join("fresh.kmodel");
    LearnerKind::Qtable.build(1, 1_000).save(&path).unwrap();
    path
}

/// `khepera control` learning with the model at `model` on the stand-in at `path`, with the
/// fault `fault` and the `extra` arguments.
fn control(path: &str, model: &std::path::Path, fault: &str, extra: &[&str]) -> Command {
    let mut command = Command::new(KHEPERA);
    command
        .args(["control", "--robot", &format!("serial:{path}@38400")])
        .args(["--controller", "model", "--learn", "--json"])
        .arg("--model")
        .arg(model)
        .args(extra)
        .env("KHEPERA_TEST_LEARNER_FAULT", fault)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    command
}

fn speeds(commands: &[String]) -> Vec<&str> {
    commands
        .iter()
        .filter(|c| c.starts_with('D'))
        .map(String::as_str)
        .collect()
}

#[test]
fn a_learner_that_panics_mid_run_leaves_the_motors_stopped() {
    let dir = tempfile::tempdir().unwrap();
    let model = model(dir.path());
    let robot = StandIn::start();
    let out = control(
        &robot.path,
        &model,
        "panic-at-learn:5",
        &["--period-ms", "20", "--cycles", "50"],
    )
    .output()
    .unwrap();
    let commands = robot.finish();
    let stderr = common::exited(&out, 1);
    assert!(
        stderr.contains("the control loop panicked: injected fault: learning update 5 panics"),
        "{stderr}"
    );
    assert!(
        stderr.contains("motors stopped (D,0,0 acknowledged); no model was saved"),
        "{stderr}"
    );
    // Cycles 1 to 5 each sent the learner's move; cycle 6 panicked in its learning update
    // (the 5th), before its command. Everything sent after is the stop: the guard's, as the
    // panic unwound, and the command's own, whose acknowledgement it reports.
    let speeds = speeds(&commands);
    assert!(speeds.len() >= 6, "{commands:?}");
    assert!(speeds[5..].iter().all(|&c| c == "D,0,0"), "{commands:?}");
    assert_eq!(commands.last().map(String::as_str), Some("D,0,0"));
}

#[test]
fn sigterm_during_a_slow_learning_update_stops_before_the_next_command() {
    let dir = tempfile::tempdir().unwrap();
    let model = model(dir.path());
    let robot = StandIn::start();
    // Each learning update takes 1 s, within the 1.5 s period.
    let period = Duration::from_millis(1_500);
    let child = control(
        &robot.path,
        &model,
        "slow-learn-ms:1000",
        &["--period-ms", "1500"],
    )
    .spawn()
    .unwrap();
    // The second cycle's sensing ends with `H`; its learning update (the first) follows.
    let mut before = Vec::new();
    let mut positions = 0;
    while positions < 2 {
        let command = robot.next().expect("the controller keeps sending");
        positions += usize::from(command == "H");
        before.push(command);
    }
    let signalled = Instant::now();
    let out = common::signal(child, "TERM");
    let took = signalled.elapsed();
    let after = robot.finish();
    let stderr = common::exited(&out, 143);
    assert!(stderr.contains("interrupted by SIGTERM"), "{stderr}");
    assert!(
        stderr.contains("motors stopped (D,0,0 acknowledged)"),
        "{stderr}"
    );
    // The update under way finishes; then the stop, not the cycle's own command.
    assert_eq!(speeds(&before).len(), 1, "cycle 1's command: {before:?}");
    assert!(!after.is_empty(), "the stop was sent");
    assert!(
        after.iter().all(|c| c == "D,0,0"),
        "{before:?} then {after:?}"
    );
    // Within the update under way (at most one period) and the stop's budget.
    assert!(
        took < period + STOP_BUDGET + Duration::from_millis(500),
        "{took:?}"
    );
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(report["ending"], "interrupted");
    assert_eq!(report["signal"], "SIGTERM");
}
