//! Guards `--test-arena` and `--min-travel` of `khepera train` and `khepera compare`: the JSON
//! names both arenas, the criterion's verdict is reported, and bad values are clear errors.

use std::process::{Command, Output};

fn khepera(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_khepera"))
        .args(args)
        .output()
        .expect("khepera runs")
}

fn json(args: &[&str]) -> serde_json::Value {
    let out = khepera(args);
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("valid JSON")
}

/// `khepera COMMAND` for qtable, briefly, with `extra`, as JSON.
fn brief(command: &str, extra: &[&str]) -> serde_json::Value {
    let (learner, budget) = match command {
        "train" => ("--learner", "--iterations"),
        _ => ("--learners", "--budget"),
    };
    let args = [command, learner, "qtable", budget, "100", "--json"];
    let args: Vec<&str> = args.iter().chain(extra).copied().collect();
    json(&args)
}

#[test]
fn compare_names_both_arenas() {
    let c = brief("compare", &["--runs", "1", "--test-arena", "table"]);
    assert_eq!(c["arena"], "a4");
    assert_eq!(c["test_arena"], "table");
    let home = brief("compare", &["--runs", "1"]);
    assert_eq!(home["test_arena"], "a4");
    let reference = |j: &serde_json::Value| j["cells"][0]["reference_mm"].as_f64().unwrap();
    assert!(
        reference(&c) > 2.0 * reference(&home),
        "the vehicle travels farther on the large table than on the A4 sheet"
    );
}

#[test]
fn train_names_both_arenas_and_reports_the_criterion() {
    let t = brief(
        "train",
        &["--runs", "2", "--test-moves", "50", "--test-arena", "maze"],
    );
    assert_eq!(t["arena"], "a4");
    assert_eq!(t["test_arena"], "maze");
    assert_eq!(t["criterion"]["min_travel"], 0.5);
    for run in t["runs"].as_array().unwrap() {
        let verdict = &run["criterion"];
        assert!(verdict["passed"].is_boolean(), "{run}");
        assert!(verdict["reference_mm"].as_f64().unwrap() > 0.0, "{run}");
    }
    let old = brief("train", &["--runs", "1", "--min-travel", "0"]);
    assert_eq!(old["test_arena"], "a4");
    assert_eq!(old["criterion"]["min_travel"], 0.0);
}

#[test]
fn bad_test_arenas_and_shares_are_refused() {
    for (args, expected) in [
        (
            &["train", "--learner", "qtable", "--test-arena", "nowhere"][..],
            "cannot use --test-arena `nowhere`",
        ),
        (
            &["compare", "--runs", "1", "--test-arena", "nowhere"],
            "cannot use --test-arena `nowhere`",
        ),
        (
            &["train", "--learner", "qtable", "--min-travel", "2"],
            "invalid setting `min-travel`: must be within [0, 1]",
        ),
        (
            &[
                "train",
                "--learner",
                "qtable",
                "--test-arena",
                "maze",
                "--mcap",
                "x.mcap",
            ],
            "--mcap records one arena",
        ),
    ] {
        let out = khepera(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} was accepted");
        assert!(err.contains(expected), "{args:?}: {err}");
    }
}
