//! Guards `khepera control --robot epuck:PATH` end to end: against the virtual e-puck
//! (`khepera serve --pty --robot-model epuck`), against a scripted e-puck peer that hangs up,
//! garbles or goes silent, and under SIGINT, SIGTERM and SIGHUP. Every ending leaves the
//! motors stopped: the peer's last speed command is `D,0,0`. And a model learned for one
//! robot refuses to drive the other unless asked.

use std::process::{Command, Output};

mod common;

use common::pty_peer::{
    Dialect, Fault, control_against, failed_with_the_stop, sensing_fails_after_30,
};
use common::{KHEPERA, Server, control_until_signal, json, words};

#[test]
fn braitenberg_drives_the_virtual_epuck_and_stops_it() {
    let server = Server::start_with(&["--robot-model", "epuck"]);
    let robot = format!("epuck:{}", server.path);
    let out = Command::new(KHEPERA)
        .args(["control", "--robot", &robot, "--period-ms", "20"])
        .args(["--cycles", "100", "--json"])
        .output()
        .unwrap();
    common::assert_success(&out);
    let report = json(&out);
    assert_eq!(report["ending"], "completed", "{report}");
    assert_eq!(report["motors_stopped"], true, "{report}");
    assert_eq!(report["link"]["failed_attempts"], 0, "{report}");
    // N, Q and D each cycle, the version check and the final stop.
    assert_eq!(report["link"]["completed"], 3 * 100 + 2, "{report}");
    assert!(report["indicators"]["avoidance_moves"].as_u64().unwrap() > 0);
    let summary = server.finish_stopped();
    assert!(
        summary.contains("101 speed commands, 101 control steps"),
        "{summary}"
    );
}

#[test]
fn an_epuck_recording_dead_reckons_with_the_epucks_wheels() {
    let server = Server::start_with(&["--robot-model", "epuck"]);
    let robot = format!("epuck:{}", server.path);
    let dir = tempfile::tempdir().unwrap();
    let mcap = dir.path().join("epuck.mcap");
    let out = Command::new(KHEPERA)
        .args(["control", "--robot", &robot, "--period-ms", "20"])
        .args(["--cycles", "20", "--json", "--mcap"])
        .arg(&mcap)
        .output()
        .unwrap();
    common::assert_success(&out);
    drop(server);
    // The recording's configuration names the geometry its odometry integrated with: the
    // e-puck's 52 mm wheel base and one motor step (2π · 20 mm / 1000) per count.
    let bytes = std::fs::read(&mcap).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    assert!(
        text.contains("\"wheel_base_mm\":52.0"),
        "no e-puck wheel base"
    );
    assert!(
        text.contains("\"mm_per_pulse\":0.1256"),
        "no e-puck encoder"
    );
    assert!(
        text.contains("52 mm wheel base, 0.1256"),
        "the note names another geometry"
    );
}

fn a_signal_stops_the_epuck(name: &str, status: i32) {
    let server = Server::start_with(&["--robot-model", "epuck"]);
    let out = control_until_signal(&format!("epuck:{}", server.path), &[], name);
    let stderr = common::exited(&out, status);
    assert!(
        stderr.contains("motors stopped (D,0,0 acknowledged)"),
        "{stderr}"
    );
    server.finish_stopped();
}

#[test]
fn sigint_stops_the_epuck() {
    a_signal_stops_the_epuck("INT", 130);
}

#[test]
fn sigterm_stops_the_epuck() {
    a_signal_stops_the_epuck("TERM", 143);
}

#[test]
fn sighup_stops_the_epuck() {
    a_signal_stops_the_epuck("HUP", 129);
}

/// The e-puck's answers.
const EPUCK_DIALECT: Dialect = Dialect {
    answer,
    garbled: b"n,\xff\xfe12,,7\r\n",
};

/// The scripted e-puck's answer to a command line.
fn answer(line: &str) -> String {
    match line.as_bytes().first() {
        Some(b'V') => "v,Version 1.2.2 August 2010 GCtronic\r\n".into(),
        Some(b'N') => "n,300,150,0,0,0,0,0,0\r\n".into(),
        Some(b'Q') => "q,0,0\r\n".into(),
        Some(b'D') => "d\r\n".into(),
        _ => "z,Command not found\r\n".into(),
    }
}

fn run(script: fn(usize, &str) -> Fault) -> (Output, Vec<String>) {
    control_against(
        EPUCK_DIALECT,
        script,
        |path| format!("epuck:{path}"),
        &words("--period-ms 20 --reply-timeout-ms 50 --duration-s 5"),
    )
}

#[test]
fn garbled_replies_fail_clearly_with_the_motors_stopped() {
    let (out, commands) = run(|k, line| sensing_fails_after_30(k, line, Fault::Garble));
    let stderr = failed_with_the_stop(&out, &commands);
    assert!(stderr.contains("command `N` failed 3 times"), "{stderr}");
    assert_eq!(json(&out)["ending"], "failed");
}

#[test]
fn silence_fails_clearly_with_the_motors_stopped() {
    let (out, commands) = run(|k, line| sensing_fails_after_30(k, line, Fault::Drop));
    let stderr = failed_with_the_stop(&out, &commands);
    assert!(stderr.contains("no reply within 50ms"), "{stderr}");
}

#[test]
fn a_hang_up_is_reported_without_a_panic() {
    let (out, commands) = run(|k, _| if k > 30 { Fault::Close } else { Fault::Answer });
    common::exited(&out, 1);
    assert_eq!(json(&out)["ending"], "failed");
    // Before the hang-up every speed command went out in steps/s.
    assert!(
        commands
            .iter()
            .filter(|c| c.starts_with("D,"))
            .all(|c| c
                .split(',')
                .skip(1)
                .all(|v| v.parse::<i32>().unwrap() % 50 == 0)),
        "{commands:?}"
    );
}

#[test]
fn a_model_learned_for_one_robot_refuses_the_other_unless_asked() {
    let dir = tempfile::tempdir().unwrap();
    let epuck = dir.path().join("epuck.kmodel");
    let khepera = dir.path().join("khepera.kmodel");
    for (model, robot) in [(&epuck, "epuck"), (&khepera, "khepera1")] {
        common::train_qtable(
            model,
            &[
                "--iterations",
                "200",
                "--test-moves",
                "20",
                "--robot-model",
                robot,
            ],
        );
    }
    let run = |model: &std::path::Path, extra: &[&str]| {
        let m = model.to_str().unwrap();
        Command::new(KHEPERA)
            .args(["run", "--controller", "model", "--model", m, "--runs", "1"])
            .args(["--steps", "50"])
            .args(extra)
            .output()
            .unwrap()
    };
    let refused = run(&epuck, &[]);
    let stderr = String::from_utf8_lossy(&refused.stderr);
    assert!(!refused.status.success());
    assert!(
        stderr.contains("learned for the epuck model and cannot drive the khepera1")
            && stderr.contains("--allow-other-robot"),
        "{stderr}"
    );
    let refused = run(&khepera, &["--robot-model", "epuck"]);
    assert!(!refused.status.success());
    common::assert_success(&run(&epuck, &["--robot-model", "epuck"]));
    common::assert_success(&run(&khepera, &[]));
    common::assert_success(&run(&epuck, &["--allow-other-robot"]));
}

#[test]
fn an_unknown_robot_model_is_refused_with_the_list_and_khepera1_is_the_default() {
    let out = common::khepera(&["run", "--robot-model", "khepera3", "--runs", "1"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success());
    assert!(
        stderr.contains("unknown robot model `khepera3` (known: khepera1, epuck)"),
        "{stderr}"
    );
    let args = ["run", "--runs", "2", "--steps", "200", "--json"];
    let default = common::khepera(&args);
    let named = common::khepera(&[&args[..], &["--robot-model", "khepera1"]].concat());
    common::assert_success(&default);
    assert_eq!(default.stdout, named.stdout);
    let epuck = common::khepera(&[&args[..], &["--robot-model", "epuck"]].concat());
    common::assert_success(&epuck);
    assert_ne!(default.stdout, epuck.stdout);
}
