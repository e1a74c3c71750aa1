//! Guards generated arenas on the command line (`khepera arenas SPEC --svg`, `--arena gen:...`),
//! learning through many arenas (`--train-arenas`), testing over a suite (`--test-suite`, its
//! overlap with the learning refused) and who avoided (the reflex's share, `--test-reflex off`),
//! and that none of them shows without its flag.

mod common;

use common::{khepera, succeeds, words};

fn json(args: &[&str]) -> serde_json::Value {
    serde_json::from_slice(&succeeds(args).stdout).expect("valid JSON")
}

fn stderr(args: &[&str]) -> String {
    let out = khepera(args);
    assert!(!out.status.success(), "{args:?} should fail");
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// The forward recipe's remedies, one by one.
const REMEDIES: &str = "--forbid shuttle --reward forward --reflexes braitenberg";
#[test]
fn arenas_lists_the_styles_and_shows_and_draws_one() {
    let list = String::from_utf8(succeeds(&["arenas"]).stdout).unwrap();
    for style in ["rooms", "pillars", "clutter", "corridors"] {
        assert!(list.contains(style), "{list}");
    }
    let dir = tempfile::tempdir().unwrap();
    let svg = dir.path().join("rooms.svg");
    let out = succeeds(&["arenas", "gen:rooms:3", "--svg", svg.to_str().unwrap()]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("gen:rooms:3: "), "{text}");
    assert_eq!(text.matches("start[").count(), 5, "{text}");
    let drawn = std::fs::read_to_string(&svg).unwrap();
    assert!(drawn.starts_with("<svg") && drawn.contains("gen:rooms:3"));
    let e = stderr(&["arenas", "gen:blobs:1"]);
    assert!(
        e.contains("`gen:blobs:1`: style: unknown style `blobs`, expected one of rooms"),
        "{e}"
    );
}

#[test]
fn a_generated_arena_works_wherever_an_arena_name_does() {
    let run = json(&words(
        "run --arena gen:pillars:5 --runs 2 --steps 200 --json",
    ));
    assert_eq!(run["arena"], "gen:pillars:5");
    assert!(run["summary"]["distance_mm"]["mean"].as_f64().unwrap() > 0.0);
    let t = json(&words(
        "train --learner qtable --iterations 100 --test-moves 30 --runs 1 --test-arena \
            gen:corridors:4:900x600 --json",
    ));
    assert_eq!(t["test_arena"], "gen:corridors:4:900x600");
}

#[test]
fn without_the_new_flags_no_new_field_appears() {
    let t = json(&words(
        "train --learner som --runs 2 --test-moves 30 --json",
    ));
    for key in ["reflex_share", "suite", "train_arenas", "learner_alone"] {
        assert!(t.get(key).is_none(), "{key}");
        assert!(t["runs"][0].get(key).is_none(), "{key}");
    }
    let c = json(&["compare", "--learners", "som", "--runs", "1", "--json"]);
    assert!(c.get("suites").is_none() && c.get("learner_alone").is_none());
    assert!(c["rows"][0]["after"].get("reflex_share").is_none());
    assert!(c["cells"][0]["after"].get("reflex_moves").is_none());
}

#[test]
fn train_through_arenas_and_over_a_suite() {
    let mut args = words(
        "train --learner som-qvec --runs 2 --iterations 200 --test-moves 40 --train-arenas \
            a4,gen:clutter:1..4 --test-suite maze,gen:rooms:1001..1003 --json",
    );
    args.extend(words(REMEDIES));
    let t = json(&args);
    assert_eq!(t["arena"], "a4,gen:clutter:1..4");
    assert_eq!(t["train_arenas"].as_array().unwrap().len(), 5);
    let suite = &t["suite"];
    let arenas = suite["arenas"].as_array().unwrap();
    let names: Vec<&str> = arenas
        .iter()
        .map(|a| a["arena"].as_str().unwrap())
        .collect();
    assert_eq!(
        names,
        ["maze", "gen:rooms:1001", "gen:rooms:1002", "gen:rooms:1003"]
    );
    let holding = arenas.iter().filter(|a| a["holds"] == true).count();
    assert_eq!(suite["holding"], holding);
    for a in arenas {
        let share = a["reflex_share"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&share), "{a}");
        let bound = a["l_minus"].as_f64().unwrap() <= a["vehicle_l_minus"].as_f64().unwrap() + 0.02
            && a["distance_mm"].as_f64().unwrap()
                >= 0.5 * a["vehicle_distance_mm"].as_f64().unwrap();
        assert_eq!(a["holds"], bound, "{a}");
    }
    let share = t["reflex_share"]["mean"].as_f64().unwrap();
    assert!((0.0..=1.0).contains(&share));
    // The same command, the same bytes.
    assert_eq!(t, json(&args));
}

#[test]
fn a_suite_that_shares_an_arena_with_the_learning_is_refused() {
    let e = stderr(&words(
        "train --learner qtable --train-arenas a4,gen:clutter:1..50 --test-suite \
            maze,gen:clutter:50:700x700",
    ));
    assert!(
        e.contains("gen:clutter:50:700x700 is also among the learning arenas"),
        "{e}"
    );
    let e = stderr(&words("compare --learners qtable --test-suite table,a4"));
    assert!(e.contains("a4 is also among the learning arenas"), "{e}");
    let e = stderr(&words("train --learner qtable --test-suite gen:rooms:3..1"));
    assert!(
        e.contains("`gen:rooms:3..1`: seed: the range 3..1 is empty"),
        "{e}"
    );
    let e = stderr(&["train", "--learner", "qtable", "--test-reflex", "off"]);
    assert!(e.contains("--reflexes braitenberg"), "{e}");
}

#[test]
fn the_reflex_share_is_reported_and_off_tests_the_learner_alone() {
    let mut args = words("train --learner som --runs 3 --test-moves 100 --json");
    args.extend(words(REMEDIES));
    let on = json(&args);
    let share = on["reflex_share"]["mean"].as_f64().unwrap();
    assert!(share > 0.0 && share <= 1.0, "{share}");
    for run in on["runs"].as_array().unwrap() {
        let n = run["reflex_share"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&n));
    }
    args.extend(["--test-reflex", "off"]);
    let off = json(&args);
    assert_eq!(off["learner_alone"], true);
    assert_eq!(off["reflex_share"]["mean"], 0.0);
    // The same learning, another test: the learning phases are the same, the tests differ.
    assert_eq!(on["runs"][0]["learning"], off["runs"][0]["learning"]);
    assert_ne!(on["summary"], off["summary"]);
    let mut text = words("train --learner som --runs 3 --test-moves 100");
    text.extend(words(REMEDIES));
    let text = String::from_utf8(succeeds(&text).stdout).unwrap();
    assert!(text.contains("the reflex chose"), "{text}");
    let mut c = vec!["compare", "--learners", "som", "--runs", "2", "--json"];
    c.extend(words(REMEDIES));
    let compared = json(&c);
    let row = &compared["rows"][0]["after"]["reflex_share"]["mean"];
    assert!(row.as_f64().unwrap() > 0.0, "{row}");
}
