//! `--recipe`: `paper` is today's default to the byte; `forward` selects section 8's three
//! remedies and, on `train`, learning through its arenas; an explicit flag beside a recipe
//! replaces that one setting of it. And the main job (`train --learner som`) ends on the
//! forward recipe's Q-KOHON-family learner.

mod common;

use common::{fails, stdout, words};

/// The training every recipe is compared on.
fn train() -> Vec<&'static str> {
    words("train --learner qtable --runs 2 --iterations 150 --test-moves 50 --json")
}

fn with(base: &[&str], extra: &[&str]) -> Vec<String> {
    base.iter().chain(extra).map(|s| s.to_string()).collect()
}

fn run(args: &[String]) -> String {
    stdout(&args.iter().map(String::as_str).collect::<Vec<_>>())
}

#[test]
fn the_paper_recipe_is_the_default_to_the_byte() {
    for base in [
        train(),
        words("compare --runs 2 --learners qtable,som --json"),
    ] {
        assert_eq!(
            run(&with(&base, &[])),
            run(&with(&base, &["--recipe", "paper"])),
            "{base:?}"
        );
    }
}

#[test]
fn the_forward_recipe_holds_the_three_remedies_and_a_flag_replaces_one_of_them() {
    let forward = run(&with(&train(), &["--recipe", "forward"]));
    let json: serde_json::Value = serde_json::from_str(&forward).unwrap();
    let remedies = &json["remedies"];
    assert_eq!(remedies["forbid"], "shuttle", "{remedies}");
    assert_eq!(remedies["reflexes"], "braitenberg", "{remedies}");
    assert!(
        remedies["reward"].as_str().unwrap().starts_with("forward"),
        "{remedies}"
    );
    let no_reflex = run(&with(
        &train(),
        &["--recipe", "forward", "--reflexes", "none"],
    ));
    let json: serde_json::Value = serde_json::from_str(&no_reflex).unwrap();
    assert_eq!(json["remedies"]["reflexes"], "none");
    assert_eq!(json["remedies"]["forbid"], "shuttle");
    assert_ne!(forward, no_reflex);
    // Under the paper's recipe a flag is the remedy it always was.
    let paper_forbid = run(&with(
        &train(),
        &["--recipe", "paper", "--forbid", "shuttle"],
    ));
    assert_eq!(paper_forbid, run(&with(&train(), &["--forbid", "shuttle"])));
}

#[test]
fn train_under_the_forward_recipe_learns_through_its_arenas_unless_train_arenas_replaces_them() {
    let forward = run(&with(&train(), &["--recipe", "forward"]));
    let json: serde_json::Value = serde_json::from_str(&forward).unwrap();
    let arenas = json["train_arenas"].as_array().expect("learning arenas");
    assert_eq!(arenas.len(), 81, "{arenas:?}");
    assert_eq!(arenas[0], "a4");
    assert_eq!(arenas[80], "gen:corridors:20");
    // The test after learning is in --arena.
    assert_eq!(json["test_arena"], "a4", "{}", json["test_arena"]);
    let own = run(&with(
        &train(),
        &["--recipe", "forward", "--train-arenas", "gen:clutter:3"],
    ));
    let json: serde_json::Value = serde_json::from_str(&own).unwrap();
    assert_eq!(json["train_arenas"], serde_json::json!(["gen:clutter:3"]));
    assert_ne!(forward, own);
    // The recipe's episode length applies to its own arenas; --episode-moves replaces it.
    let short = run(&with(
        &train(),
        &["--recipe", "forward", "--episode-moves", "50"],
    ));
    assert_ne!(forward, short);
    // Without learning arenas there are no episodes to cut.
    let err = fails(&[&train()[..], &["--episode-moves", "50"]].concat());
    assert!(err.contains("--episode-moves"), "{err}");
}

#[test]
fn the_main_job_ends_on_the_forward_recipe_beside_the_vehicle_and_the_random_controller() {
    let out = stdout(&words("train --learner som --runs 2"));
    assert!(out.contains("the literal Q-KOHON (section 6)"), "{out}");
    assert!(out.contains("under --recipe forward"), "{out}");
    assert!(
        out.contains("learning moves through the recipe's 81 arenas in episodes of 200 moves"),
        "{out}"
    );
    for arena in ["a4", "maze", "table"] {
        assert!(
            out.lines().any(|l| l.starts_with(arena)),
            "no {arena} rows: {out}"
        );
    }
    assert!(
        out.contains("braitenberg") && out.contains("random"),
        "{out}"
    );
    assert!(out.contains("(never learned in)"), "{out}");
    // The learner's rows say how often the reflex chose; a share is between 0 and 1.
    let header = out.lines().find(|l| l.starts_with("arena")).unwrap();
    assert!(header.ends_with("reflex"), "{header}");
    for line in out
        .lines()
        .filter(|l| l.starts_with("a4 ") || l.starts_with("maze "))
    {
        let words: Vec<&str> = line.split_whitespace().collect();
        let last_mean = words.iter().rposition(|w| *w == "±").unwrap() - 1;
        let share: f64 = words[last_mean].parse().unwrap();
        assert!((0.0..=1.0).contains(&share), "{line}");
    }
    assert!(
        out.contains("in 20 generated arenas it never learned in"),
        "{out}"
    );
    assert!(out.contains("the bound holds in "), "{out}");
}
