//! Guards `khepera compare`: a small-budget comparison covers every learner and both
//! references, writes its CSV and figures, and its JSON is byte-identical whatever the number
//! of threads.

use std::process::Command;

mod common;

fn compare(threads: &str, extra: &[&str]) -> Vec<u8> {
    let out = Command::new(common::KHEPERA)
        .args(["compare", "--runs", "2", "--budget", "200", "--json"])
        .args(extra)
        .env("RAYON_NUM_THREADS", threads)
        .output()
        .expect("khepera runs");
    common::assert_success(&out);
    out.stdout
}

#[test]
fn json_has_every_learner_and_does_not_depend_on_the_threads() {
    let one = compare("1", &[]);
    let two = compare("2", &[]);
    assert!(one == two, "the JSON differs between 1 and 2 threads");
    let json: serde_json::Value = serde_json::from_slice(&one).expect("valid JSON");
    let rows: Vec<&str> = json["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .map(|r| r["subject"].as_str().unwrap())
        .collect();
    assert_eq!(
        rows,
        [
            "qtable",
            "hamming1",
            "hamming2",
            "cluster",
            "dyna",
            "qcon",
            "mlp",
            "som",
            "som-qvec",
            "braitenberg",
            "random"
        ]
    );
    assert_eq!(json["cells"].as_array().expect("cells").len(), 11 * 2);
    assert_eq!(json["speedups"].as_array().expect("speed-ups").len(), 9);
    for cell in json["cells"].as_array().unwrap() {
        let moves = cell["moves"].as_u64().unwrap();
        assert!(moves <= 200, "a cell learned beyond the budget: {cell}");
        if let Some(m) = cell["moves_to_learn"].as_u64() {
            assert!(
                m % 50 == 0 || m == moves,
                "learned between two tests: {cell}"
            );
        }
    }
    assert!(json["total_steps"].as_u64().unwrap() > 0);
}

#[test]
fn the_travel_requirement_only_delays_learning() {
    let travel: serde_json::Value =
        serde_json::from_slice(&compare("2", &["--learners", "qtable,hamming1,mlp"])).unwrap();
    let old: serde_json::Value = serde_json::from_slice(&compare(
        "2",
        &["--learners", "qtable,hamming1,mlp", "--min-travel", "0"],
    ))
    .unwrap();
    assert_eq!(travel["config"]["criterion"]["min_travel"], 0.5);
    assert_eq!(old["config"]["criterion"]["min_travel"], 0.0);
    let cells = |j: &serde_json::Value| j["cells"].as_array().unwrap().clone();
    for (new, old) in cells(&travel).iter().zip(cells(&old)) {
        assert_eq!(new["subject"], old["subject"]);
        assert_eq!(
            new["reference_mm"], old["reference_mm"],
            "the same reference"
        );
        let reference = new["reference_mm"].as_f64().unwrap();
        assert!(reference > 0.0, "the vehicle travels in a4: {new}");
        // The first test passing with travel also passes without it.
        let learned = |c: &serde_json::Value| c["moves_to_learn"].as_u64().unwrap_or(u64::MAX);
        assert!(learned(&old) <= learned(new), "{old}\n{new}");
        if new["moves_to_learn"].is_u64() {
            let after = &new["after"];
            let per_run = after["distance_mm"].as_f64().unwrap() / after["runs"].as_f64().unwrap();
            assert!(per_run >= 0.5 * reference - 1e-3, "{new}");
        }
        let class = new["class"].as_str().unwrap();
        assert!(["forward", "backward", "small", "changes"].contains(&class));
    }
    for row in travel["rows"].as_array().unwrap() {
        let k = &row["classes"];
        let seeds: u64 = ["forward", "backward", "small", "changes"]
            .iter()
            .map(|c| k[*c].as_u64().unwrap())
            .sum();
        assert_eq!(seeds, 2, "every seed has one class: {row}");
    }
}

#[test]
fn csv_and_figures_are_written() {
    let dir = tempfile::tempdir().expect("temp dir");
    let csv = dir.path().join("cells.csv");
    let out = dir.path().join("figures");
    compare(
        "2",
        &[
            "--learners",
            "qtable,som",
            "--csv",
            csv.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ],
    );
    let text = std::fs::read_to_string(&csv).expect("CSV written");
    assert_eq!(
        text.lines().count(),
        1 + 4 * 2,
        "a header and one row per (subject, seed):\n{text}"
    );
    assert!(text.lines().nth(1).unwrap().starts_with("qtable,1,"));
    for name in [
        "l_plus.svg",
        "l_minus.svg",
        "g.svg",
        "learning_time.svg",
        "distance_som.svg",
        "trace_qtable.svg",
    ] {
        let svg = std::fs::read_to_string(out.join(name)).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(
            svg.starts_with("<svg") || svg.contains("<svg"),
            "{name} is not an SVG"
        );
    }
}

#[test]
fn bad_settings_are_refused() {
    for args in [
        &["--learners", "nope"][..],
        &["--max-collisions", "2"],
        &["--min-travel", "1.5"],
        &["--min-travel", "-0.1"],
        &["--learners", ","],
        &["--dyna-planning", "nope"],
        &["--wheel-noise", "1.5"],
        &["--sensor-offset-noise", "-0.1"],
    ] {
        let out = Command::new(common::KHEPERA)
            .args(["compare", "--runs", "1", "--budget", "50"])
            .args(args)
            .output()
            .expect("khepera runs");
        assert!(!out.status.success(), "{args:?} was accepted");
    }
}

#[test]
fn mcap_records_every_cell_without_changing_the_results() {
    let dir = tempfile::tempdir().expect("temp dir");
    let out = dir.path().join("out");
    let figures_only = dir.path().join("figures");
    let common = ["--learners", "qtable,som"];
    let plain = compare(
        "2",
        &[&common[..], &["--out", figures_only.to_str().unwrap()]].concat(),
    );
    let out_arg = out.to_str().unwrap();
    let recorded = compare("2", &[&common[..], &["--out", out_arg, "--mcap"]].concat());
    assert!(plain == recorded, "recording changed the comparison");
    let json: serde_json::Value = serde_json::from_slice(&plain).expect("valid JSON");
    let cells = json["cells"].as_array().expect("cells");
    assert_eq!(cells.len(), 4 * 2);
    for cell in cells {
        let name = cell["subject"].as_str().unwrap();
        let seed = cell["seed"].as_u64().unwrap();
        let path = out.join("mcap").join(format!("{name}-seed{seed}.mcap"));
        let rec = khepera_record::Recording::open(&path)
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(rec.complete, "{} is not finished", path.display());
        assert_eq!(rec.metadata["command"], "compare");
        let last = rec.indicators.expect("indicators recorded");
        let learner =
            khepera_record::read::messages(&path, khepera_record::topics::before_step::LEARNER)
                .expect("/learner");
        let (_, state) = learner.last().expect("a /learner message per step");
        assert_eq!(state["name"], name);
        match name {
            "braitenberg" | "random" => {
                assert_eq!(last.avoidance_moves, 50, "the first start's test: {cell}");
                assert_eq!(state["phase"], "run");
            }
            _ => {
                assert_eq!(
                    u64::from(last.avoidance_moves),
                    cell["moves"].as_u64().unwrap(),
                    "the learning session's moves: {cell}"
                );
                assert_eq!(state["phase"], "learning");
                assert!(state["q_value"].is_number(), "{name} has Q values");
            }
        }
    }
}

#[test]
fn mcap_needs_out() {
    let out = Command::new(common::KHEPERA)
        .args(["compare", "--runs", "1", "--budget", "50", "--mcap"])
        .output()
        .expect("khepera runs");
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("--out"), "{stderr}");
}

#[test]
fn a_reading_changes_only_its_learner() {
    let cells = |extra: &[&str]| -> Vec<serde_json::Value> {
        let mut args = vec!["--learners", "qtable,dyna,cluster"];
        args.extend_from_slice(extra);
        let json: serde_json::Value =
            serde_json::from_slice(&compare("2", &args)).expect("valid JSON");
        json["cells"].as_array().expect("cells").clone()
    };
    let subject = |c: &serde_json::Value| c["subject"].as_str().unwrap().to_owned();
    let base = cells(&[]);
    let dyna = cells(&["--dyna-planning", "actions-stay"]);
    let cluster = cells(&["--cluster-forward", "all-fewer"]);
    assert_eq!(base.len(), dyna.len());
    for ((b, d), c) in base.iter().zip(&dyna).zip(&cluster) {
        match subject(b).as_str() {
            "dyna" => {
                assert_ne!(b, d, "--dyna-planning changed nothing");
                assert_eq!(b, c);
            }
            "cluster" => {
                assert_ne!(b, c, "--cluster-forward changed nothing");
                assert_eq!(b, d);
            }
            _ => assert!(b == d && b == c, "{} changed", subject(b)),
        }
    }
}
