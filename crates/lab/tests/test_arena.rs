//! Learning in one arena and testing frozen in another: `train`'s test and `compare`'s
//! criterion tests (and its references) run in the test arena, the learning where it was.

use khepera_lab::compare::{CompareConfig, compare, travel_reference, unwatched};
use khepera_lab::experiment::{RunConfig, TrainConfig};
use khepera_lab::learners::LearnerKind;
use khepera_lab::runs::train;
use khepera_sim::Arena;

fn arena(name: &str) -> Arena {
    Arena::resolve(name).expect("built-in arena")
}

#[test]
fn a_trained_learner_is_tested_in_the_arena_it_never_saw() {
    let train_config = TrainConfig {
        iterations: 200,
        test_moves: 100,
        ..TrainConfig::default()
    };
    let run = |test_arena: Option<Arena>| {
        let mut config = RunConfig::new(arena("a4"), 4);
        config.test_arena = test_arena;
        config.record_trace = true;
        let mut learner = LearnerKind::Qtable.build(4, train_config.iterations);
        train(&config, &mut learner, &train_config, &mut ()).expect("training")
    };
    let home = run(None);
    let away = run(Some(arena("table")));
    assert_eq!(home.learning, away.learning, "the learning is the same");
    let table = arena("table");
    let start = away.test.trace[0];
    assert!(
        table
            .starts
            .iter()
            .any(|s| (s.x, s.y) == (start.x, start.y)),
        "the test starts at a start pose of the test arena: {start:?}"
    );
    // Out of a4 (297 x 210 mm) and into the table (1000 x 800 mm).
    assert!(away.test.trace.iter().any(|p| p.x > 300.0 || p.y > 220.0));
    assert!(home.test.trace.iter().all(|p| p.x < 297.0 && p.y < 210.0));
    assert_eq!(away.test.indicators.avoidance_moves, 100);
}

#[test]
fn a_comparison_tests_and_references_in_the_test_arena() {
    let config = CompareConfig {
        budget: 100,
        ..CompareConfig::default()
    };
    let seeds = [1, 2];
    let mut base = RunConfig::new(arena("a4"), 1);
    base.test_arena = Some(arena("maze"));
    let c = compare(
        &base,
        &[LearnerKind::Cluster],
        &seeds,
        &config,
        &|| {},
        &|| {},
        &unwatched,
    )
    .expect("comparison");
    assert_eq!((c.arena.as_str(), c.test_arena.as_str()), ("a4", "maze"));
    let at_home = RunConfig::new(arena("a4"), 1);
    for cell in &c.cells {
        let maze = travel_reference(&base, cell.seed, &config).unwrap();
        let a4 = travel_reference(&at_home, cell.seed, &config).unwrap();
        assert_eq!(
            cell.reference_mm, maze,
            "the reference runs in the test arena"
        );
        assert_ne!(maze, a4);
    }
}
