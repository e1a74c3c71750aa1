//! Guards `khepera control` against `khepera serve --pty --lockstep` end to end: the
//! Braitenberg vehicle and a trained model drive the virtual robot over the serial protocol,
//! avoid obstacles, and leave the wheels stopped (`D,0,0` last); Ctrl-C stops them too.

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::Duration;

mod common;

use common::{KHEPERA, Server, interrupt_after};

fn control(path: &str, extra: &[&str]) -> Output {
    let robot = format!("serial:{path}");
    Command::new(KHEPERA)
        .args(["control", "--robot", &robot, "--period-ms", "20", "--json"])
        .args(extra)
        .output()
        .expect("khepera control runs")
}

fn json(output: &Output) -> serde_json::Value {
    serde_json::from_slice(&output.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: stdout {:?}, stderr {:?}",
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        )
    })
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
        &["--controller", "braitenberg", "--duration-s", "3"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = json(&out);
    assert_avoided(&report, 150);
    let summary = server.finish();
    // 150 cycles plus the final stop; lockstep: one control step per D.
    assert!(
        summary.contains("151 speed commands, 151 control steps"),
        "{summary}"
    );
    assert!(
        summary.trim_end().ends_with("last speed command D,0,0"),
        "{summary}"
    );
}

#[test]
fn a_trained_model_drives_learns_and_is_saved() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("q.model");
    let learned = dir.path().join("q-online.model");
    let train = Command::new(KHEPERA)
        // The paper's budget (4000 learning moves): a few seconds of simulator time at most.
        .args([
            "train",
            "--learner",
            "qtable",
            "--runs",
            "1",
            "--test-moves",
            "20",
            "--seed",
            "3",
        ])
        .arg("--save")
        .arg(&model)
        .output()
        .unwrap();
    assert!(
        train.status.success(),
        "{}",
        String::from_utf8_lossy(&train.stderr)
    );

    let server = Server::start();
    let m = model.to_str().unwrap();
    let out = control(
        &server.path,
        &["--controller", "model", "--model", m, "--duration-s", "1"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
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
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let report = json(&out);
    assert!(report["learning_updates"].as_u64().unwrap() > 0, "{report}");
    assert!(Path::new(&learned).exists());
    let summary = server.finish();
    assert!(
        summary.trim_end().ends_with("last speed command D,0,0"),
        "{summary}"
    );

    // The saved model loads and runs.
    let out = Command::new(KHEPERA)
        .args([
            "control",
            "--robot",
            "sim",
            "--period-ms",
            "1",
            "--duration-s",
            "0.05",
            "--controller",
            "model",
        ])
        .arg("--model")
        .arg(&learned)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn ctrl_c_prints_the_statistics_and_stops_the_motors() {
    let server = Server::start();
    let robot = format!("serial:{}", server.path);
    let child = Command::new(KHEPERA)
        .args(["control", "--robot", &robot, "--period-ms", "20"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let out = interrupt_after(child, Duration::from_millis(700));
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stdout.contains("cycles, interrupted"), "{stdout}");
    assert!(stdout.contains("jitter"), "{stdout}");
    assert!(
        stderr.contains("interrupted by Ctrl-C") && stderr.contains("motors stopped"),
        "{stderr}"
    );
    let summary = server.finish();
    assert!(
        summary.trim_end().ends_with("last speed command D,0,0"),
        "{summary}"
    );
}
