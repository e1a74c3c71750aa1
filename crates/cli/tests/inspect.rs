//! Guards `khepera inspect` (a saved som, qtable and mlp model read back as text and JSON,
//! figure 42's SVG for Q-KOHON only, the model file's clear error on a corrupted file) and
//! `khepera train --record-q` (figure 43's per-neurone Q, one row per learning move).

use std::path::Path;

mod common;

use common::{khepera, stdout as ok, words};

fn trained(dir: &Path, learner: &str, iterations: &str) -> String {
    let path = dir.join(format!("{learner}.kmodel"));
    let path = path.to_str().expect("UTF-8 path").to_string();
    ok(&[
        "train",
        "--learner",
        learner,
        "--runs",
        "1",
        "--iterations",
        iterations,
        "--test-moves",
        "10",
        "--save",
        &path,
    ]);
    path
}

fn json(args: &[&str]) -> serde_json::Value {
    common::json(&common::succeeds(args))
}

/// `learner` trained for `iterations` moves and saved, then inspected: as text and as JSON.
fn inspected(learner: &str, iterations: &str) -> (String, serde_json::Value) {
    let dir = tempfile::tempdir().unwrap();
    let model = trained(dir.path(), learner, iterations);
    (
        ok(&["inspect", &model]),
        json(&["inspect", &model, "--json"]),
    )
}

#[test]
fn a_saved_som_shows_its_four_by_four_map() {
    let (text, j) = inspected("som", "40");
    assert!(
        text.contains("Q-KOHON") && text.contains("176 connections"),
        "{text}"
    );
    assert!(text.contains("learned from 40 moves"), "{text}");
    assert!(text.contains("N1 ") && text.contains("N16 "), "{text}");
    assert_eq!(j["learner"], "som");
    assert_eq!(j["iterations"], 40);
    assert_eq!(j["memory"]["connections"], 176);
    let neurons = j["details"]["neurons"].as_array().expect("neurons");
    assert_eq!(neurons.len(), 16);
    for n in neurons {
        assert_eq!(n["sensors"].as_array().unwrap().len(), 8);
        assert_eq!(n["command"].as_array().unwrap().len(), 2);
        assert!(n["q"].is_number());
    }
}

#[test]
fn a_saved_qtable_shows_its_table() {
    let (text, j) = inspected("qtable", "100");
    assert!(
        text.contains("non-null Q values") && text.contains("situations seen"),
        "{text}"
    );
    assert_eq!(j["learner"], "qtable");
    assert_eq!(j["memory"]["entries"], 6400);
    let details = &j["details"];
    assert_eq!(details["kind"], "table");
    let per_action = details["non_null_per_action"].as_array().unwrap();
    assert_eq!(per_action.len(), 25);
    let total: u64 = per_action.iter().map(|v| v.as_u64().unwrap()).sum();
    assert_eq!(serde_json::json!(total), j["memory"]["non_null"]);
    assert!(
        !details["situations"].as_array().unwrap().is_empty(),
        "100 moves saw no situation"
    );
}

#[test]
fn a_saved_mlp_shows_its_weight_matrices() {
    let (text, j) = inspected("mlp", "30");
    assert!(
        text.contains("hidden (tanh)") && text.contains("right-"),
        "{text}"
    );
    let layers = j["details"]["layers"].as_array().unwrap();
    let connections: usize = layers
        .iter()
        .flat_map(|l| l["weights"].as_array().unwrap())
        .map(|row| row.as_array().unwrap().len())
        .sum();
    assert_eq!(connections, 84);
}

#[test]
fn svg_draws_the_som_prototypes_and_refuses_a_table() {
    let dir = tempfile::tempdir().unwrap();
    let som = trained(dir.path(), "som", "30");
    let svg = dir.path().join("map.svg");
    ok(&["inspect", &som, "--svg", svg.to_str().unwrap()]);
    let text = std::fs::read_to_string(&svg).expect("the SVG is written");
    assert!(text.starts_with("<svg"), "not an SVG");
    let panels = (1..=16)
        .filter(|k| text.contains(&format!("\nN{k}\n</text>")))
        .count();
    assert_eq!(panels, 16, "one labelled panel per neurone");
    assert_eq!(text.matches("\nQ ").count(), 16, "one Q per panel");

    // The variant's map is drawn the same way.
    let qvec = trained(dir.path(), "som-qvec", "30");
    let qvec_svg = dir.path().join("qvec.svg");
    ok(&["inspect", &qvec, "--svg", qvec_svg.to_str().unwrap()]);
    let text = std::fs::read_to_string(&qvec_svg).expect("the SVG is written");
    assert_eq!(text.matches("\nQ ").count(), 16, "one Q per panel");

    let table = trained(dir.path(), "qtable", "30");
    let refused = dir.path().join("table.svg");
    let out = khepera(&["inspect", &table, "--svg", refused.to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("--svg") && err.contains("qtable"), "{err}");
    assert!(!refused.exists(), "no SVG for a table");
}

#[test]
fn a_corrupted_model_gives_the_model_files_error() {
    let dir = tempfile::tempdir().unwrap();
    let model = trained(dir.path(), "som", "20");
    let mut bytes = std::fs::read(&model).unwrap();
    let middle = bytes.len() / 2;
    bytes[middle] ^= 0xff;
    std::fs::write(&model, &bytes).unwrap();
    let out = khepera(&["inspect", &model]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("corrupted") && err.contains("som.kmodel"),
        "{err}"
    );
    assert!(out.stdout.is_empty(), "nothing printed for a broken file");
}

#[test]
fn record_q_gives_sixteen_q_per_learning_move_without_changing_the_runs() {
    let base = [
        "train",
        "--learner",
        "som",
        "--json",
        "--runs",
        "2",
        "--iterations",
        "30",
        "--test-moves",
        "10",
    ];
    let recorded = json(&[&base[..], &["--record-q"]].concat());
    let runs = recorded["runs"].as_array().expect("runs");
    assert_eq!(runs.len(), 2);
    for run in runs {
        let rows = run["neuron_q"].as_array().expect("neuron_q");
        assert_eq!(rows.len(), 30, "one row per learning move");
        assert!(
            rows.iter().all(|r| r.as_array().unwrap().len() == 16),
            "16 neurones per row"
        );
        let mean = run["mean_q"].as_array().expect("mean_q");
        assert_eq!(mean.len(), 30);
        let last: Vec<f64> = rows[29]
            .as_array()
            .unwrap()
            .iter()
            .map(|v| v.as_f64().unwrap())
            .collect();
        let expected = last.iter().sum::<f64>() / 16.0;
        assert!((mean[29].as_f64().unwrap() - expected).abs() < 1e-5);
        assert_eq!(
            run["final_q"], rows[29],
            "the last row is the saved map's Q"
        );
    }
    assert_eq!(recorded["q_non_negative"]["of"], 2);

    let plain = json(&base);
    assert!(
        plain["runs"][0].get("neuron_q").is_none(),
        "no history without --record-q"
    );
    assert_eq!(
        plain["summary"], recorded["summary"],
        "recording changes nothing"
    );
    assert!(
        plain["q_non_negative"]["share"].is_number(),
        "som always reports the share"
    );

    let out = khepera(&words(
        "train --learner qtable --record-q --runs 1 --iterations 10",
    ));
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--learner som"));
}

#[test]
fn a_saved_dyna_shows_its_world_model() {
    let dir = tempfile::tempdir().unwrap();
    let model = trained(dir.path(), "dyna", "60");
    let j = json(&["inspect", &model, "--json"]);
    let pairs = j["details"]["world_model"]["pairs"]
        .as_u64()
        .unwrap_or_else(|| panic!("no world model in {j}"));
    assert!(
        (1..=60).contains(&pairs),
        "60 moves see 1 to 60 pairs: {pairs}"
    );
    let text = ok(&["inspect", &model]);
    assert!(
        text.contains(&format!("world model (Dyna-Q): {pairs} situation-action pairs of at most 2048; 0 real moves not modelled")),
        "{text}"
    );
}
