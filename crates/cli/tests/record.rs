//! Guards `--mcap` on `khepera run` and `khepera train` (the recording is the first seed's run,
//! made as it runs: same final indicators as the run prints, and the same results as without
//! it), `khepera trace` (an SVG from the recorded poses),
//! and a run killed mid-way (SIGKILL): it leaves the earlier file as it was, and its partial
//! file `NAME.partial` reads up to its last completed chunk, `trace` saying what is missing;
//! `khepera bench-record` (its report counts the recording it kept).

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

use khepera_record::read::{self, Recording};
use khepera_record::topics;
use serde_json::Value;

mod common;

use common::words_then;

use common::stdout as khepera;

fn assert_indicators(recording: &Recording, run: &Value) {
    let last = recording.indicators.expect("indicators recorded");
    let f = |k: &str| run[k].as_f64().unwrap() as f32;
    assert_eq!(last.l_plus, f("l_plus"));
    assert_eq!(last.l_minus, f("l_minus"));
    assert_eq!(last.g, f("g"));
    assert_eq!(last.distance_mm, f("distance_mm"));
    assert_eq!(
        u64::from(last.avoidance_moves),
        run["avoidance_moves"].as_u64().unwrap()
    );
    assert_eq!(u64::from(last.steps), run["steps"].as_u64().unwrap());
}

#[test]
fn run_mcap_records_the_first_seed_with_its_indicators() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let p = path.to_str().unwrap();
    let common = [
        "run", "--runs", "3", "--seed", "4", "--steps", "600", "--json",
    ];
    let out = khepera(&[&common[..], &["--mcap", p]].concat());
    let json: Value = serde_json::from_str(&out).unwrap();
    let plain: Value = serde_json::from_str(&khepera(&common)).unwrap();
    assert_eq!(json, plain, "recording changed the runs");
    let rec = Recording::open(&path).unwrap();
    assert!(rec.complete);
    assert_eq!(rec.seed(), Some(4));
    assert_eq!(rec.metadata["version"], env!("CARGO_PKG_VERSION"));
    assert_eq!(rec.metadata["command"], "run");
    let config: Value = serde_json::from_str(&rec.metadata["config"]).unwrap();
    assert_eq!(config["steps"], 600);
    assert_eq!(config["controller"], "braitenberg");
    assert_eq!(
        config["sim"]["control_step_s"].as_f64().unwrap() as f32,
        0.2
    );
    assert_eq!(rec.arena.name, "a4");
    assert_indicators(&rec, &json["runs"][0]);
    assert_eq!(rec.poses.len(), 601);
    assert_eq!(rec.counts[topics::STEP], 600);
}

#[test]
fn train_mcap_records_learning_and_test_of_the_first_seed() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("train.mcap");
    let p = path.to_str().unwrap();
    let out = khepera(&words_then(
        "train --learner qtable --iterations 80 --test-moves 40 --runs 2 --json --mcap",
        &[p],
    ));
    let json: Value = serde_json::from_str(&out).unwrap();
    let rec = Recording::open(&path).unwrap();
    assert_eq!(rec.seed(), Some(1));
    // The last indicators are the test's (they restart after learning, as in the run).
    assert_indicators(&rec, &json["runs"][0]);
    let learner = read::messages(&path, topics::before_step::LEARNER).unwrap();
    assert_eq!(learner.last().unwrap().1["phase"], "test");
    assert_eq!(learner.last().unwrap().1["iterations"], 80);
    assert_eq!(
        learner.last().unwrap().1["updates"],
        json["runs"][0]["updates"]
    );
}

#[test]
fn recording_changes_no_result_and_goes_with_record_q() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("som.mcap");
    let common = [
        "train",
        "--learner",
        "som",
        "--iterations",
        "60",
        "--test-moves",
        "30",
        "--runs",
        "3",
        "--json",
        "--record-q",
    ];
    let plain: Value = serde_json::from_str(&khepera(&common)).unwrap();
    let recorded: Value = serde_json::from_str(&khepera(
        &[&common[..], &["--mcap", path.to_str().unwrap()]].concat(),
    ))
    .unwrap();
    assert_eq!(plain, recorded, "recording changed the training");
    let learner = read::messages(&path, topics::before_step::LEARNER).unwrap();
    let (_, last) = learner.last().unwrap();
    assert_eq!(last["name"], "som");
    assert!(last["unit"].as_u64().unwrap() < 16, "{last}");
}

#[test]
fn trace_draws_the_recorded_path() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("run.mcap");
    let svg = dir.path().join("trace.svg");
    khepera(&words_then(
        "run --runs 1 --steps 300 --arena cluttered --mcap",
        &[path.to_str().unwrap()],
    ));
    khepera(&[
        "trace",
        path.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg"), "not an SVG");
    assert!(text.contains("cluttered"), "no title");
    // One body circle and one centre dot per recorded pose, at least.
    assert!(
        text.matches("<circle").count() >= 2 * 301,
        "too few circles"
    );
    // Not a recording: a clear error.
    let bad = Command::new(env!("CARGO_BIN_EXE_khepera"))
        .args([
            "trace",
            svg.to_str().unwrap(),
            "--svg",
            dir.path().join("x.svg").to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(!bad.status.success());
    assert!(String::from_utf8_lossy(&bad.stderr).contains("cannot read the recording"));
}

fn size(path: &Path) -> u64 {
    std::fs::metadata(path).map(|m| m.len()).unwrap_or(0)
}

#[cfg(unix)]
#[test]
fn a_killed_run_leaves_a_readable_file() {
    use std::io::Read;
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("killed.mcap");
    // A recording of an earlier run is there: the killed run never replaces it.
    std::fs::write(&path, b"an earlier recording").unwrap();
    let partial = dir.path().join("killed.mcap.partial");
    /// Kills the child however the test ends.
    struct Killed(std::process::Child);
    impl Drop for Killed {
        fn drop(&mut self) {
            let _ = self.0.kill();
            let _ = self.0.wait();
        }
    }
    let mut child = Killed(
        Command::new(env!("CARGO_BIN_EXE_khepera"))
            .args([
                "run",
                "--runs",
                "1",
                "--steps",
                "5000000",
                "--mcap",
                path.to_str().unwrap(),
            ])
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap(),
    );
    let start = Instant::now();
    while size(&partial) < 400 * 1024 {
        assert!(
            start.elapsed() < Duration::from_secs(120),
            "the recording does not grow"
        );
        assert!(
            child.0.try_wait().unwrap().is_none(),
            "khepera ended before it was killed"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
    child.0.kill().unwrap(); // SIGKILL: no destructor, no summary, no rename.
    child.0.wait().unwrap();
    let mut said = String::new();
    child
        .0
        .stderr
        .take()
        .unwrap()
        .read_to_string(&mut said)
        .unwrap();
    // The start said where the recording goes until it completes.
    assert!(
        said.contains(&format!("recording into {}", partial.display())),
        "{said}"
    );
    assert_eq!(std::fs::read(&path).unwrap(), b"an earlier recording");
    let bytes = std::fs::read(&partial).unwrap();
    // The mcap crate's streaming reader, without end magic, reads the completed chunks.
    let mut messages = 0u64;
    let stopped = read::for_each_message(&bytes, |_, _, _| {
        messages += 1;
        Ok(())
    })
    .unwrap();
    assert!(messages > 1_000, "only {messages} messages read back");
    let rec = Recording::from_bytes(&bytes).unwrap();
    assert!(!rec.complete, "a killed run has no summary");
    assert!(rec.poses.len() > 100, "only {} poses", rec.poses.len());
    assert_eq!(rec.counts[topics::ARENA], 1);
    assert_eq!(rec.seed(), Some(1));
    // Steps come back in order, one control step apart.
    let times: Vec<u64> = read::messages(&partial, topics::STEP)
        .unwrap()
        .iter()
        .map(|(t, _)| *t)
        .collect();
    assert!(times.windows(2).all(|w| w[1] - w[0] == 200_000_000));
    let _ = stopped; // a torn end (or a clean cut between records)
    // `khepera trace` draws what was completed, and says that the summary is missing and how
    // many steps the recording holds.
    let svg = dir.path().join("killed.svg");
    let out = common::succeeds(&[
        "trace",
        partial.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert!(size(&svg) > 0);
    let note = String::from_utf8_lossy(&out.stderr);
    assert!(
        note.contains("the recording lacks its summary (its writer was killed mid-run"),
        "{note}"
    );
    assert!(
        note.contains(&format!("{} control steps", rec.steps())),
        "{note}"
    );
    // The next run to the same name refuses to replace the killed run's recording.
    let err = common::fails(&["run", "--steps", "10", "--mcap", path.to_str().unwrap()]);
    assert!(
        err.contains("killed.mcap.partial: exists, left by an earlier run"),
        "{err}"
    );
    assert_eq!(std::fs::read(&path).unwrap(), b"an earlier recording");
}

#[test]
fn bench_record_reports_the_recording_it_kept() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bench.mcap");
    let out = khepera(&words_then(
        "bench-record --steps 300 --repeats 2 --keep",
        &[path.to_str().unwrap()],
    ));
    for part in [
        "plain run",
        "recorded run",
        "writer thread",
        "recorded / plain",
        "target",
    ] {
        assert!(out.contains(part), "no `{part}` in:\n{out}");
    }
    let rec = Recording::open(&path).unwrap();
    assert!(rec.complete);
    assert_eq!(rec.poses.len(), 301);
    assert_eq!(rec.metadata["command"], "bench-record");
    let messages: u64 = rec.counts.values().sum();
    let bytes = std::fs::metadata(&path).unwrap().len();
    assert!(
        out.contains(&format!("{messages} messages")) && out.contains(&format!("{bytes} bytes")),
        "the report does not count the kept file ({messages} messages, {bytes} bytes):\n{out}"
    );
}
