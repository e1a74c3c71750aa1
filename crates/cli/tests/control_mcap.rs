//! Guards `khepera control --mcap`: a learning model driving `khepera serve --pty --lockstep`
//! over the serial protocol is recorded move by move (every topic, one message per scored
//! move, the learner's name, phase and Q values, robot time on the cycle grid) and the wheels
//! are still stopped (`D,0,0` last); a simulated robot's dead-reckoned path starts at the
//! simulator's start pose and stays on the path `khepera run` records; Ctrl-C leaves a
//! finished file; a file that cannot be written fails before the robot moves, with the file
//! named.

use std::path::Path;
use std::process::Output;

use khepera_record::read::{self, Recording};
use khepera_record::topics;
use serde_json::Value;

mod common;

use common::{Server, control_until_signal, khepera, words_then};

fn succeeded(out: &Output) -> Value {
    common::assert_success(out);
    common::json(out)
}

/// A Q table trained briefly in `a4`, saved to `dir/q.kmodel`.
/// The log times of the messages on `topic` of the recording `mcap`, in order.
fn stamps(mcap: &Path, topic: &str) -> Vec<u64> {
    let messages = read::messages(mcap, topic).unwrap();
    messages.iter().map(|(t, _)| *t).collect()
}

fn trained_model(dir: &Path) -> String {
    let model = dir.join("q.kmodel");
    common::train_qtable(&model, &["--iterations", "300", "--test-moves", "10"]);
    model.to_str().unwrap().to_owned()
}

#[test]
fn a_learning_model_on_a_serial_robot_is_recorded_move_by_move() {
    let dir = tempfile::tempdir().unwrap();
    let model = trained_model(dir.path());
    let mcap = dir.path().join("control.mcap");
    let server = Server::start();
    let out = common::control(
        &server.path,
        &words_then(
            "--cycles 50 --controller model --model",
            &[
                &model,
                "--learn",
                "--json",
                "--mcap",
                mcap.to_str().unwrap(),
            ],
        ),
    );
    let report = succeeded(&out);
    assert_eq!(report["ending"], "completed", "{report}");
    assert_eq!(report["motors_stopped"], true, "{report}");
    assert_eq!(report["mcap"], mcap.to_str().unwrap());
    assert!(report["record_us"]["max"].as_f64().is_some(), "{report}");
    let cycles = report["cycles"].as_u64().unwrap();
    assert_eq!(cycles, 50);
    // The stop is still the last speed command the robot got.
    server.finish_stopped();

    let rec = Recording::open(&mcap).unwrap();
    assert!(rec.complete, "the recording was finished");
    assert_eq!(rec.metadata["command"], "control");
    assert_eq!(rec.seed(), Some(1));
    assert!(
        rec.metadata["note"].contains("dead-reckoned"),
        "{:?}",
        rec.metadata
    );
    assert!(rec.metadata["note"].contains("not wall time"));
    let config: Value = serde_json::from_str(&rec.metadata["config"]).unwrap();
    assert_eq!(config["controller"], "model");
    assert_eq!(config["model"]["learner"], "qtable");
    assert_eq!(config["learn"], true);
    assert_eq!(config["period_ms"], 20.0);
    assert_eq!(config["pose"]["source"], "odometry");
    assert!(
        config["sim"].is_null(),
        "no simulator behind a serial robot"
    );
    assert_eq!(rec.arena.name, "unknown");
    assert!(rec.arena.walls.is_empty() && rec.arena.obstacles.is_empty());

    // Every topic; one message per scored move (the last cycle's move is never scored), the
    // pose once more for the start, the arena once.
    let moves = cycles - 1;
    for (topic, _) in topics::ALL {
        assert!(
            rec.counts.contains_key(topic),
            "no {topic}: {:?}",
            rec.counts
        );
    }
    assert_eq!(rec.counts[topics::STEP], moves);
    // A pose per move on /step; the robot placed at the start, every 5th move and the last.
    assert_eq!(rec.poses.len() as u64, cycles);
    let placed = 1 + moves / 5 + u64::from(!moves.is_multiple_of(5));
    assert_eq!(rec.counts[topics::POSE], placed);
    assert_eq!(rec.counts[topics::TF], placed);
    assert_eq!(rec.counts[topics::ARENA], 1);
    // The serial robot's odometry starts at the origin.
    let first = rec.poses[0];
    assert_eq!((first.x, first.y, first.heading), (0.0, 0.0, 0.0));

    // The last indicators are the run's, the last learner state its updates.
    let last = rec.indicators.unwrap();
    let i = &report["indicators"];
    assert_eq!(u64::from(last.steps), i["steps"].as_u64().unwrap());
    assert_eq!(u64::from(last.steps), moves);
    assert_eq!(
        u64::from(last.avoidance_moves),
        i["avoidance_moves"].as_u64().unwrap()
    );
    assert_eq!(last.distance_mm, i["distance_mm"].as_f64().unwrap() as f32);
    let learner = read::messages(&mcap, topics::before_step::LEARNER).unwrap();
    let (_, state) = learner.last().unwrap();
    assert_eq!(state["name"], "qtable");
    assert_eq!(state["phase"], "learning");
    assert_eq!(state["explore"], true);
    assert_eq!(state["updates"], report["learning_updates"]);
    assert!(learner.iter().all(|(_, s)| s["q_value"].is_number()));

    // Robot time: move k ends at k × 20 ms, the pose at the same stamps from 0.
    let times: Vec<u64> = learner.iter().map(|(t, _)| *t).collect();
    let expected: Vec<u64> = (1..=moves).map(|k| k * 20_000_000).collect();
    assert_eq!(times, expected);
    let steps = stamps(&mcap, topics::STEP);
    assert_eq!(steps, expected);
    let poses = stamps(&mcap, topics::POSE);
    assert_eq!(poses[0], 0);
    assert!(poses[1..].iter().all(|t| expected.contains(t)), "{poses:?}");
    assert_eq!(poses.last(), expected.last());
}

#[test]
fn a_simulated_robots_odometry_follows_the_simulated_path() {
    let dir = tempfile::tempdir().unwrap();
    let control = dir.path().join("control.mcap");
    let run = dir.path().join("run.mcap");
    let report = succeeded(&khepera(&words_then(
        "control --robot sim:a4 --seed 2 --period-ms 2 --cycles 100 --json --mcap",
        &[control.to_str().unwrap()],
    )));
    assert_eq!(report["cycles"], 100);
    // The same vehicle, seed and arena, recorded by `run`: the simulator's true poses.
    let out = khepera(&words_then(
        "run --runs 1 --seed 2 --steps 99 --mcap",
        &[run.to_str().unwrap()],
    ));
    common::assert_success(&out);
    let (estimated, truth) = (
        Recording::open(&control).unwrap(),
        Recording::open(&run).unwrap(),
    );
    assert_eq!(estimated.arena, truth.arena);
    let config: Value = serde_json::from_str(&estimated.metadata["config"]).unwrap();
    assert_eq!(config["pose"]["start_from"], "the simulator's start pose");
    assert_eq!(
        config["sim"]["control_step_s"].as_f64().unwrap() as f32,
        0.2
    );
    assert_eq!(estimated.poses.len(), 100);
    assert_eq!(truth.poses.len(), 100);
    // The same start pose, to the float precision of its two sources (the estimate's heading
    // and the simulator's differ in the last bit of an f32).
    let (e, t) = (estimated.poses[0], truth.poses[0]);
    assert!(
        e.x == t.x && e.y == t.y && (e.heading - t.heading).abs() < 1e-6,
        "the start pose: {e:?} vs {t:?}"
    );
    let learner = read::messages(&control, topics::before_step::LEARNER).unwrap();
    assert_eq!(learner[0].1["name"], "braitenberg");
    assert!(learner[0].1["q_value"].is_null());
    // The simulated counters follow the simulator's heading and its travel along it, so the
    // estimate stays on the true path (0.05 mm off at worst today); a real robot's drifts.
    let worst = estimated
        .poses
        .iter()
        .zip(&truth.poses)
        .map(|(e, t)| (e.x - t.x).hypot(e.y - t.y))
        .fold(0.0f32, f32::max);
    assert!(worst < 1.0, "odometry {worst} mm off the simulated path");
}

#[test]
fn an_unwritable_recording_fails_before_the_robot_moves() {
    let dir = tempfile::tempdir().unwrap();
    let missing = dir.path().join("no-such-dir").join("x.mcap");
    // A missing directory, and a device (/dev/full would open but fail to write): both are
    // refused when the outputs are checked, before the robot is connected.
    let mut paths = vec![missing.to_str().unwrap().to_owned()];
    if Path::new("/dev/full").exists() {
        paths.push("/dev/full".to_owned());
    }
    for path in paths {
        let server = Server::start();
        let out = common::control(&server.path, &["--duration-s", "1", "--mcap", &path]);
        let stderr = common::exited(&out, 1);
        assert!(
            stderr.contains(&format!("cannot write --mcap {path}")),
            "{stderr}"
        );
        assert!(out.stdout.is_empty(), "no run, no statistics");
        // The robot never moved.
        let summary = server.finish();
        assert!(
            summary.contains("0 speed commands, 0 control steps"),
            "{summary}"
        );
        assert!(summary.trim_end().ends_with("last speed command none"));
    }
}

/// Runs `control --mcap` on the simulator, sends it the signal `name` and checks that the
/// recording is finished, the report printed and the exit status 128 + the signal's number.
fn a_signal_finishes_the_recording(name: &str, status: i32, said: &str) {
    let dir = tempfile::tempdir().unwrap();
    let mcap = dir.path().join("interrupted.mcap");
    let out = control_until_signal("sim:a4", &["--mcap".as_ref(), mcap.as_os_str()], name);
    let stderr = common::exited(&out, status);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stderr.contains(&format!("interrupted by {said}")),
        "{stderr}"
    );
    assert!(stderr.contains("motors stopped"), "{stderr}");
    let cycles: u64 = stdout
        .split(" cycles, interrupted")
        .next()
        .and_then(|head| head.rsplit(' ').next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no cycle count in {stdout}"));
    assert!(
        stderr.contains(&format!("recording of {} moves", cycles - 1)),
        "{stderr}"
    );
    let rec = Recording::open(&mcap).unwrap();
    assert!(rec.complete, "finished after {name}");
    assert_eq!(rec.counts[topics::STEP], cycles - 1);
    assert_eq!(rec.poses.len() as u64, cycles);
}

#[test]
fn ctrl_c_finishes_the_recording() {
    a_signal_finishes_the_recording("INT", 130, "Ctrl-C (SIGINT)");
}

#[test]
fn sigterm_finishes_the_recording() {
    a_signal_finishes_the_recording("TERM", 143, "SIGTERM");
}

#[test]
fn sighup_finishes_the_recording() {
    a_signal_finishes_the_recording("HUP", 129, "SIGHUP (the terminal closed)");
}
