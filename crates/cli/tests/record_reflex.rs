//! Guards the reflex's share in recordings: a model relieved by a reflex, run or trained with
//! `--mcap`, records on `/behaviour` whether the reflex chose each move, and those flags add up
//! to the JSON report's `reflex_share` for the same run (per phase for `train`); the finished
//! file's `khepera.reflex` record says the same, and `khepera trace` prints it. A recording
//! without a reflex has neither flags, nor that record, nor a share line.

use std::collections::BTreeMap;
use std::path::Path;

use khepera_record::read::Recording;
use serde_json::Value;

mod common;

use common::words_then;

fn stderr(args: &[&str]) -> String {
    String::from_utf8(common::succeeds(args).stderr).expect("UTF-8 output")
}

/// Checks that in `phase` of `rec` neither the reflex nor the learner made every avoidance
/// move; the recording's reflex summary.
fn reflex_and_learner<'a>(rec: &'a Recording, phase: &str) -> &'a BTreeMap<String, String> {
    let moves = rec.reflex[phase];
    assert!(
        moves.reflex > 0 && moves.reflex < moves.avoidance,
        "{phase}: {moves:?}"
    );
    rec.reflex_summary
        .as_ref()
        .expect("a reflex summary record")
}

/// The recording's reflex moves of `phase`, checked against `share` (a run report's
/// `reflex_share`) and `avoidance_moves`, and against the file's reflex summary record.
fn assert_phase(rec: &Recording, phase: &str, share: &Value, avoidance_moves: &Value) {
    let moves = rec.reflex[phase];
    assert_eq!(
        u64::from(moves.avoidance),
        avoidance_moves.as_u64().unwrap(),
        "{phase}"
    );
    assert_eq!(moves.share(), share.as_f64().unwrap() as f32, "{phase}");
    // Neither side of the arbitration alone: the flags tell the two apart.
    let summary = reflex_and_learner(rec, phase);
    let get = |k: &str| summary[&format!("{phase}.{k}")].clone();
    assert_eq!(get("reflex_moves"), moves.reflex.to_string());
    assert_eq!(get("avoidance_moves"), moves.avoidance.to_string());
    assert_eq!(get("reflex_share").parse::<f32>().unwrap(), moves.share());
}

fn trace(recording: &Path, dir: &Path) -> String {
    let svg = dir.join("trace.svg");
    stderr(&[
        "trace",
        recording.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ])
}

#[test]
fn a_relieved_model_records_the_moves_its_reflex_chose() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("model.json");
    common::train_qtable(&model, &["--iterations", "300", "--test-moves", "50"]);
    let m = model.to_str().unwrap();
    let path = dir.path().join("run.mcap");
    let p = path.to_str().unwrap();
    let args = [
        "run",
        "--controller",
        "model",
        "--model",
        m,
        "--reflexes",
        "braitenberg",
        "--runs",
        "2",
        "--seed",
        "5",
        "--steps",
        "500",
        "--json",
    ];
    let recorded: Value =
        serde_json::from_str(&common::stdout(&[&args[..], &["--mcap", p]].concat())).unwrap();
    let plain: Value = serde_json::from_str(&common::stdout(&args)).unwrap();
    assert_eq!(recorded, plain, "recording changed the runs");
    let run = &recorded["runs"][0];
    let rec = Recording::open(&path).unwrap();
    assert_eq!(rec.reflex.keys().collect::<Vec<_>>(), ["run"]);
    assert_phase(&rec, "run", &run["reflex_share"], &run["avoidance_moves"]);
    let moves = rec.reflex["run"];
    let line = format!(
        "run: the reflex chose {:.1} % of the avoidance moves ({} of {})",
        100.0 * moves.share(),
        moves.reflex,
        moves.avoidance
    );
    let err = trace(&path, dir.path());
    assert!(err.contains(&line), "{err}");

    // The same model without a reflex: no flag, no summary record, no share line.
    let bare = dir.path().join("bare.mcap");
    common::succeeds(&[
        "run",
        "--controller",
        "model",
        "--model",
        m,
        "--steps",
        "300",
        "--mcap",
        bare.to_str().unwrap(),
    ]);
    let rec = Recording::open(&bare).unwrap();
    assert!(rec.reflex.is_empty(), "{:?}", rec.reflex);
    assert_eq!(rec.reflex_summary, None);
    let err = trace(&bare, dir.path());
    assert!(!err.contains("reflex"), "{err}");
}

#[test]
fn a_relieved_training_records_the_reflex_share_of_each_phase() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("train.mcap");
    let out = common::stdout(&words_then(
        "train --learner qtable --runs 1 --iterations 300 --test-moves 100 --reflexes braitenberg --json --mcap",
        &[path.to_str().unwrap()],
    ));
    let json: Value = serde_json::from_str(&out).unwrap();
    let run = &json["runs"][0];
    let rec = Recording::open(&path).unwrap();
    assert_eq!(rec.reflex.keys().collect::<Vec<_>>(), ["learning", "test"]);
    assert_phase(
        &rec,
        "learning",
        &run["learning"]["reflex_share"],
        &run["learning"]["avoidance_moves"],
    );
    assert_phase(&rec, "test", &run["reflex_share"], &run["avoidance_moves"]);
    let err = trace(&path, dir.path());
    assert!(err.contains("learning: the reflex chose"), "{err}");
    assert!(err.contains("test: the reflex chose"), "{err}");
}

#[test]
fn a_relieved_compare_cell_records_its_learning_reflex_moves() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    common::succeeds(&words_then(
        "compare --runs 1 --budget 50 --learners qtable --reflexes braitenberg --out",
        &[out.to_str().unwrap(), "--mcap"],
    ));
    let rec = Recording::open(&out.join("mcap").join("qtable-seed1.mcap")).unwrap();
    assert_eq!(rec.reflex.keys().collect::<Vec<_>>(), ["learning"]);
    let moves = rec.reflex["learning"];
    let last = rec.indicators.expect("indicators recorded");
    assert_eq!(moves.avoidance, last.avoidance_moves);
    let summary = reflex_and_learner(&rec, "learning");
    assert_eq!(summary["learning.reflex_moves"], moves.reflex.to_string());
    // The fixed controllers' cells have no reflex to flag.
    let fixed = Recording::open(&out.join("mcap").join("braitenberg-seed1.mcap")).unwrap();
    assert!(fixed.reflex.is_empty(), "{:?}", fixed.reflex);
    assert_eq!(fixed.reflex_summary, None);
}
