//! Guards `khepera control` on a faulty serial link: a scripted peer on a pseudo-terminal
//! drops, garbles or delays replies, or closes the port mid-run. The controller must never
//! panic, must leave the motors stopped (`D,0,0` last when the link allows), and must report
//! what happened: its statistics, a clear message and a non-zero exit.

use std::process::{Command, Output};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

mod common;

use common::pty_peer::script::mix;
use common::pty_peer::{
    Fault, KHEPERA_DIALECT, control_against, failed_with_the_stop, last_speed, peer,
    sensing_fails_after_30,
};
use common::{KHEPERA, json};

fn run(script: fn(usize, &str) -> Fault, duration_s: &str) -> (Output, Vec<String>) {
    run_with(
        script,
        &["--period-ms", "20", "--reply-timeout-ms", "50"],
        duration_s,
    )
}

fn run_with(
    script: fn(usize, &str) -> Fault,
    timing: &[&str],
    duration_s: &str,
) -> (Output, Vec<String>) {
    let args = [timing, &["--duration-s", duration_s]].concat();
    control_against(
        KHEPERA_DIALECT,
        script,
        |path| format!("serial:{path}@38400"),
        &args,
    )
}

#[test]
fn dropped_sensor_replies_stop_the_robot_and_fail_clearly() {
    let (out, commands) = run(|k, line| sensing_fails_after_30(k, line, Fault::Drop), "5");
    let stderr = failed_with_the_stop(&out, &commands);
    assert!(stderr.contains("robot failed after 11 cycles"), "{stderr}");
    assert!(
        stderr.contains("command `N` failed 3 times") && stderr.contains("no reply within 50ms"),
        "{stderr}"
    );
    let r = json(&out);
    assert_eq!(r["ending"], "failed");
    assert_eq!(r["cycles"], 11);
    assert_eq!(r["indicators"]["steps"], 9);
}

#[test]
fn garbled_sensor_replies_stop_the_robot_and_fail_clearly() {
    let (out, commands) = run(
        |k, line| sensing_fails_after_30(k, line, Fault::Garble),
        "5",
    );
    let stderr = failed_with_the_stop(&out, &commands);
    assert!(stderr.contains("garbled reply"), "{stderr}");
    assert_eq!(
        json(&out)["error"].as_str().map(|e| e.contains("garbled")),
        Some(true)
    );
}

#[test]
fn a_port_closed_mid_run_is_reported_without_a_panic() {
    // A hang-up is seen at once (end of file or EIO), so a long reply timeout changes nothing
    // here but keeps a slow peer from being taken for the fault.
    let (out, commands) = run_with(
        |k, _| if k == 40 { Fault::Close } else { Fault::Answer },
        &["--period-ms", "20", "--reply-timeout-ms", "1000"],
        "5",
    );
    let stderr = common::exited(&out, 1);
    assert!(stderr.contains("the port was closed"), "{stderr}");
    assert!(
        stderr.contains("D,0,0 was not acknowledged, the motors may still run"),
        "{stderr}"
    );
    let r = json(&out);
    assert_eq!(r["ending"], "failed");
    assert_eq!(r["motors_stopped"], false);
    assert_eq!(commands.len(), 41);
}

#[test]
fn a_port_closed_mid_run_leaves_the_old_recording_and_model_as_they_were() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("learned.kmodel");
    common::train_qtable(&model, &["--iterations", "50"]);
    let (mcap, save) = (dir.path().join("old.mcap"), dir.path().join("old.kmodel"));
    std::fs::write(&mcap, b"an earlier recording").unwrap();
    std::fs::write(&save, b"an earlier model").unwrap();
    let (mcap_arg, save_arg, model_arg) = (
        mcap.to_str().unwrap(),
        save.to_str().unwrap(),
        model.to_str().unwrap(),
    );
    let (out, _) = run_with(
        |k, _| if k == 40 { Fault::Close } else { Fault::Answer },
        &[
            "--period-ms",
            "20",
            "--reply-timeout-ms",
            "1000",
            "--controller",
            "model",
            "--model",
            model_arg,
            "--learn",
            "--save",
            save_arg,
            "--mcap",
            mcap_arg,
        ],
        "5",
    );
    let stderr = common::exited(&out, 1);
    // The failed run replaced neither file; what it recorded and learned is beside them.
    assert_eq!(std::fs::read(&mcap).unwrap(), b"an earlier recording");
    assert_eq!(std::fs::read(&save).unwrap(), b"an earlier model");
    let (mcap_partial, save_partial) = (
        dir.path().join("old.mcap.partial"),
        dir.path().join("old.kmodel.partial"),
    );
    assert!(stderr.contains("old.kmodel.partial"), "{stderr}");
    let traced = Command::new(KHEPERA)
        .arg("trace")
        .arg(&mcap_partial)
        .arg("--svg")
        .arg(dir.path().join("path.svg"))
        .output()
        .unwrap();
    common::assert_success(&traced);
    let reloaded = Command::new(KHEPERA)
        .args(["inspect"])
        .arg(&save_partial)
        .output()
        .unwrap();
    common::assert_success(&reloaded);
}

#[test]
fn occasional_late_or_lost_replies_are_retried_and_counted() {
    let (out, commands) = run(
        |k, _| match k % 23 {
            7 => Fault::Drop,
            15 => Fault::Late(Duration::from_millis(80)),
            _ => Fault::Answer,
        },
        "1",
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let r = json(&out);
    assert_eq!(r["ending"], "completed");
    // --duration-s is wall-clock: the cycles run plus the deadlines the overruns skipped
    // fill the second's 50 slots of the 20 ms grid.
    let slots = r["cycles"].as_u64().unwrap() + r["skipped_deadlines"].as_u64().unwrap();
    assert_eq!(slots, 50, "{r}");
    assert!(r["link"]["failed_attempts"].as_u64().unwrap() >= 4, "{r}");
    assert!(r["overruns"].as_u64().unwrap() >= 1, "{r}");
    assert_eq!(last_speed(&commands), Some("D,0,0"));
}

#[test]
fn a_noisy_link_is_ridden_out_within_the_duration_and_its_quality_reported() {
    // 15 % of replies damaged (fixed by the command's index), a 100 ms period, 3 s.
    let started = std::time::Instant::now();
    let (out, commands) = run_with(
        |k, _| {
            if k > 0 && mix(k as u64 ^ 0xA5) % 100 < 15 {
                Fault::Corrupt
            } else {
                Fault::Answer
            }
        },
        &["--period-ms", "100", "--reply-timeout-ms", "300"],
        "3",
    );
    let elapsed = started.elapsed();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    let r = json(&out);
    assert_eq!(r["ending"], "completed", "{r}");
    assert_eq!(r["motors_stopped"], true, "{r}");
    assert_eq!(last_speed(&commands), Some("D,0,0"));
    let link = &r["link"];
    assert!(link["garbled"].as_u64().unwrap() > 0, "{r}");
    assert!(link["quality"].as_f64().unwrap() < 1.0, "{r}");
    // A damaged reply is known bad when it ends (or its line goes quiet), not after the
    // 300 ms reply timeout: no cycle comes near the period, none is skipped...
    assert!(r["latency_us"]["max"].as_f64().unwrap() < 100_000.0, "{r}");
    assert_eq!(r["skipped_deadlines"], 0, "{r}");
    // ... and the run is over at its wall-clock bound, start-up and stop included.
    assert!(elapsed < Duration::from_millis(4500), "{elapsed:?}");
}

#[test]
fn ctrl_c_with_a_silent_robot_stops_at_once_and_says_the_stop_was_not_acknowledged() {
    let stop = Arc::new(AtomicBool::new(false));
    // Answers the version and the first cycles, then nothing.
    let (path, handle) = peer(
        KHEPERA_DIALECT,
        |k, _| if k < 10 { Fault::Answer } else { Fault::Drop },
        Arc::clone(&stop),
    );
    let robot = format!("serial:{path}@38400");
    let child = Command::new(KHEPERA)
        .args(["control", "--robot", &robot, "--period-ms", "50"])
        .args(["--reply-timeout-ms", "5000", "--json"])
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    // By then the robot has been silent for several hundred milliseconds.
    std::thread::sleep(Duration::from_millis(800));
    let signalled = std::time::Instant::now();
    let out = common::signal(child, "INT");
    let took = signalled.elapsed();
    stop.store(true, Ordering::SeqCst);
    let commands = handle.join().unwrap();
    let stderr = common::exited(&out, 130);
    // Not the 15 s of three 5 s attempts: the wait ends at once, then D,0,0 is tried for
    // the stop budget (500 ms).
    assert!(took < Duration::from_millis(2500), "{took:?}");
    assert!(
        stderr.contains("interrupted by Ctrl-C (SIGINT)")
            && stderr.contains("D,0,0 was not acknowledged")
            && stderr.contains("tried for 500 ms"),
        "{stderr}"
    );
    let r = json(&out);
    assert_eq!(r["ending"], "interrupted");
    assert_eq!(r["signal"], "SIGINT");
    assert_eq!(r["motors_stopped"], false);
    assert_eq!(last_speed(&commands), Some("D,0,0"), "{commands:?}");
}
