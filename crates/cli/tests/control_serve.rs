//! Guards `khepera control` against `khepera serve --pty --lockstep` end to end: the
//! Braitenberg vehicle and a trained model drive the virtual robot over the serial protocol,
//! avoid obstacles, and leave the wheels stopped (`D,0,0` last); Ctrl-C stops them too.

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::Duration;

mod common;

use common::{KHEPERA, Server, control_until_signal, json, signal, words};

fn control(path: &str, extra: &[&str]) -> Output {
    common::control(path, &[&["--json"], extra].concat())
}

fn assert_avoided(report: &serde_json::Value, cycles: u64) {
    assert_eq!(report["ending"], "completed", "{report}");
    assert_eq!(report["cycles"], cycles, "{report}");
    assert_eq!(report["motors_stopped"], true);
    let i = &report["indicators"];
    assert_eq!(
        i["steps"],
        cycles - 1,
        "the last move is never scored: {report}"
    );
    assert!(i["avoidance_moves"].as_u64().unwrap() > 0, "{report}");
    assert!(i["l_minus"].as_f64().unwrap() < 0.2, "{report}");
    assert_eq!(report["link"]["failed_attempts"], 0, "{report}");
    // Three commands a cycle (N, H, D), the version check and the final stop.
    assert_eq!(report["link"]["completed"], 3 * cycles + 2, "{report}");
}

#[test]
fn braitenberg_drives_the_virtual_robot_and_stops_it() {
    let server = Server::start();
    let out = control(
        &server.path,
        &["--controller", "braitenberg", "--cycles", "150"],
    );
    common::assert_success(&out);
    let report = json(&out);
    assert_avoided(&report, 150);
    let summary = server.finish_stopped();
    // 150 cycles plus the final stop; lockstep: one control step per D.
    assert!(
        summary.contains("151 speed commands, 151 control steps"),
        "{summary}"
    );
}

/// A Q table trained in `dir` (`q.kmodel`), and where to save what it learns online.
fn trained(dir: &Path) -> (PathBuf, PathBuf) {
    let model = dir.join("q.kmodel");
    // The paper's budget (4000 learning moves): a few seconds of simulator time at most.
    common::train_qtable(&model, &["--test-moves", "20", "--seed", "3"]);
    (model, dir.join("q-online.kmodel"))
}

#[test]
fn a_trained_model_drives_learns_and_is_saved() {
    let dir = tempfile::tempdir().unwrap();
    let (model, learned) = trained(dir.path());

    let server = Server::start();
    let m = model.to_str().unwrap();
    let out = control(
        &server.path,
        &["--controller", "model", "--model", m, "--cycles", "50"],
    );
    common::assert_success(&out);
    assert_avoided(&json(&out), 50);

    let l = learned.to_str().unwrap();
    let args = [
        "--controller",
        "model",
        "--model",
        m,
        "--learn",
        "--save",
        l,
        "--duration-s",
        "1",
    ];
    let out = control(&server.path, &args);
    common::assert_success(&out);
    let report = json(&out);
    assert!(report["learning_updates"].as_u64().unwrap() > 0, "{report}");
    assert!(Path::new(&learned).exists());
    server.finish_stopped();

    // The saved model loads and runs.
    common::assert_success(&briefly_on_the_simulator(
        &["--controller", "model", "--model"],
        &learned,
    ));
}

/// Drives the virtual robot until the signal `name`; the statistics are printed, the motors
/// stopped (`D,0,0` last) and the exit status is 128 + the signal's number.
fn a_signal_prints_the_statistics_and_stops_the_motors(name: &str, status: i32, said: &str) {
    let server = Server::start();
    let out = control_until_signal(&format!("serial:{}", server.path), &[], name);
    let stderr = common::exited(&out, status);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("cycles, interrupted"), "{stdout}");
    assert!(stdout.contains("jitter"), "{stdout}");
    assert!(
        stderr.contains(&format!("interrupted by {said}"))
            && stderr.contains("motors stopped (D,0,0 acknowledged)"),
        "{stderr}"
    );
    server.finish_stopped();
}

#[test]
fn ctrl_c_prints_the_statistics_and_stops_the_motors() {
    a_signal_prints_the_statistics_and_stops_the_motors("INT", 130, "Ctrl-C (SIGINT)");
}

#[test]
fn sigterm_prints_the_statistics_and_stops_the_motors() {
    a_signal_prints_the_statistics_and_stops_the_motors("TERM", 143, "SIGTERM");
}

#[test]
fn sighup_prints_the_statistics_and_stops_the_motors() {
    a_signal_prints_the_statistics_and_stops_the_motors("HUP", 129, "SIGHUP (the terminal closed)");
}

#[test]
fn what_was_learned_is_saved_when_a_signal_ends_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let (model, learned) = trained(dir.path());
    let server = Server::start();
    let robot = format!("serial:{}", server.path);
    // No --duration-s: a signal is the only way this run ends.
    let child = Command::new(KHEPERA)
        .args(["control", "--robot", &robot, "--period-ms", "20"])
        .args(["--controller", "model", "--learn", "--json", "--model"])
        .arg(&model)
        .arg("--save")
        .arg(&learned)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(1000));
    let out = signal(child, "TERM");
    let stderr = common::exited(&out, 143);
    let report = json(&out);
    assert_eq!(report["ending"], "interrupted", "{report}");
    assert!(report["learning_updates"].as_u64().unwrap() > 0, "{report}");
    assert!(
        stderr.contains(&format!("learned model saved to {}", learned.display())),
        "{stderr}"
    );
    // The saved model loads and runs.
    common::assert_success(&briefly_on_the_simulator(
        &["--controller", "model", "--model"],
        &learned,
    ));
    drop(server);
}

/// `control` on the simulator for 50 ms of 1 ms cycles, with `args` and then `path`.
fn briefly_on_the_simulator(args: &[&str], path: &Path) -> Output {
    Command::new(KHEPERA)
        .args([
            "control",
            "--robot",
            "sim",
            "--period-ms",
            "1",
            "--duration-s",
            "0.05",
        ])
        .args(args)
        .arg(path)
        .output()
        .unwrap()
}

/// `control --learn --save SAVE` on the simulator: it must fail before loading the model.
fn learn_and_save(save: &Path) -> (Option<i32>, String) {
    let out = briefly_on_the_simulator(
        &words("--controller model --model unused.kmodel --learn --save"),
        save,
    );
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn a_save_path_that_cannot_be_written_fails_before_the_robot_moves() {
    let dir = tempfile::tempdir().unwrap();
    let (status, stderr) = learn_and_save(&dir.path().join("no-such-folder").join("q.kmodel"));
    assert_eq!(status, Some(1), "{stderr}");
    assert!(
        stderr.contains("does not exist") && stderr.contains("no-such-folder"),
        "{stderr}"
    );
    let (status, stderr) = learn_and_save(dir.path());
    assert_eq!(status, Some(1), "{stderr}");
    assert!(
        stderr.contains("is a directory, not a regular file"),
        "{stderr}"
    );
}
