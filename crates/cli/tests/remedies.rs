//! `--forbid`, `--reward` and `--reflexes` from the command line: a bad forbidden-sequence file
//! is refused naming its line and field; the remedies reach the learner; the defaults are the
//! paper's.

mod common;

use common::words;

/// Runs `khepera args`: whether it succeeded, its stdout and its stderr.
fn khepera(args: &[&str]) -> (bool, String, String) {
    let out = common::khepera(args);
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// The training every remedy is tried on.
fn train() -> Vec<&'static str> {
    words("train --learner qtable --runs 2 --iterations 100 --test-moves 50")
}

#[test]
fn a_bad_forbidden_sequence_file_names_its_line_and_field() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(
        &path,
        "[[sequence]]\nmoves = [\"forward\", \"backward\"]\n[[sequence]]\nmoves = [\"turn-left\", \"right\"]\n",
    )
    .unwrap();
    let file = path.to_str().unwrap();
    for command in [train(), words("compare --runs 1 --learners qtable")] {
        let mut args = command;
        args.extend(["--forbid", file]);
        let (ok, _, err) = khepera(&args);
        assert!(!ok);
        assert!(
            err.contains(&format!(
                "{file}:4: sequence[1].moves[1]: unknown move `right`: one of forward, \
                 backward, turn-left, turn-right, stop"
            )),
            "{err}"
        );
    }
    let (ok, _, err) = khepera(&["run", "--forbid", "missing.toml"]);
    assert!(!ok && err.contains("missing.toml"), "{err}");
    for command in ["run", "control"] {
        let (ok, _, err) = khepera(&[command, "--reflexes", "braitenberg"]);
        assert!(
            !ok && err.contains("--reflexes relieves a learner"),
            "{command}: {err}"
        );
    }
}

#[test]
fn the_remedies_reach_the_learner_and_the_defaults_are_the_papers() {
    let json = |extra: &[&str]| {
        let mut args = train();
        args.push("--json");
        args.extend(extra);
        let (ok, out, err) = khepera(&args);
        assert!(ok, "{err}");
        out
    };
    let plain = json(&[]);
    assert_eq!(
        plain,
        json(&words("--forbid none --reward paper --reflexes none"))
    );
    assert!(!plain.contains("\"remedies\""));
    for remedy in [
        &["--forbid", "shuttle"][..],
        &["--reward", "forward"],
        &["--reflexes", "braitenberg"],
    ] {
        let out = json(remedy);
        let value: serde_json::Value = serde_json::from_str(&out).unwrap();
        let plain_value: serde_json::Value = serde_json::from_str(&plain).unwrap();
        // The learning itself, not only the report's naming of the remedy, differs.
        assert_ne!(
            (&plain_value["runs"], &plain_value["summary"]),
            (&value["runs"], &value["summary"]),
            "{remedy:?} changes what is learned"
        );
        assert_eq!(
            value["remedies"]["forbid"],
            if remedy[0] == "--forbid" {
                "shuttle"
            } else {
                "none"
            },
            "the JSON names the remedies"
        );
    }
}
