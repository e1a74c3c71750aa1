//! The candidates for `som-qvec` (docs/REPRODUCTION.md, "A Q-KOHON that learns"), each on the
//! same seeds: the compare criterion (seeds that learn within 5000 moves, median moves to learn),
//! the paper's claim after 100 learning moves (test L- of 300 avoidance moves against the random
//! controller's, the share of seeds whose 16 neurones' Q end non-negative) and the neurones
//! that never won.
//!
//! ```sh
//! cargo run --release -p khepera-lab --example qvec_candidates -- 30
//! ```
//!
//! The argument is the number of seeds (1..=N, default 30). Deterministic: the same seeds print
//! the same table, whatever the number of threads.

use khepera_lab::compare::{CompareConfig, learner_cell_from};
use khepera_lab::experiment::{RunConfig, TrainConfig};
use khepera_lab::learners::AnyLearner;
use khepera_lab::runs::train;
use khepera_lab::stats::MeanStd;
use khepera_lab::stats::{Quartiles, quantile};
use khepera_sim::Arena;
use rayon::prelude::*;

mod common;

use common::{LEARNING_MOVES, TEST_MOVES};
use som::{QVecConfig, QVecKohon};

/// The candidates, in the order of docs/REPRODUCTION.md.
fn candidates() -> [(&'static str, QVecConfig); 3] {
    [
        ("A vector", QVecConfig::vector()),
        ("B vector + novelty", QVecConfig::novelty()),
        (
            "C vector + first situations",
            QVecConfig::first_situations(),
        ),
    ]
}

/// One seed's outcome.
struct Outcome {
    moves_to_learn: Option<f64>,
    test_l_minus: f64,
    all_q_non_negative: bool,
    recruited_q_positive: bool,
    never_won: usize,
}

fn run(arena: &Arena, config: QVecConfig, seed: u64) -> Outcome {
    let base = RunConfig::new(arena.clone(), seed);
    let cell = learner_cell_from(
        &base,
        AnyLearner::SomQvec(Box::new(QVecKohon::new(config, seed))),
        seed,
        &CompareConfig::default(),
        &mut (),
    )
    .expect("compare cell");
    let mut learner = QVecKohon::new(config, seed);
    let train_config = TrainConfig {
        iterations: LEARNING_MOVES,
        test_moves: TEST_MOVES,
        ..TrainConfig::default()
    };
    let result = train(&base, &mut learner, &train_config, &mut ()).expect("training");
    let q = learner.q_values();
    let won = learner.wins().map(|w| w > 0);
    Outcome {
        moves_to_learn: cell.moves_to_learn.map(f64::from),
        test_l_minus: f64::from(result.test.indicators.l_minus()),
        all_q_non_negative: q.iter().all(|&v| v >= 0.0),
        recruited_q_positive: q.iter().zip(won).all(|(&v, won)| !won || v > 0.0),
        never_won: won.iter().filter(|&&w| !w).count(),
    }
}

fn show(v: Option<f64>) -> String {
    v.map_or("never".into(), |v| format!("{v:.0}"))
}

fn main() {
    let seeds = common::seeds(30);
    let n = seeds.len();
    let arena = Arena::resolve("a4").expect("a4");
    let random = MeanStd::of(common::random_l_minus(&arena, &seeds));
    println!(
        "som-qvec candidates, a4, seeds 1..={n}: compare criterion (default, budget 5000); test L- \
         after {LEARNING_MOVES} learning moves ({TEST_MOVES} avoidance moves, exploration off)"
    );
    println!(
        "random controller, {} control steps: L- {random}; the claim's bar: half of it, {:.3}",
        TEST_MOVES * 2,
        0.5 * random.mean
    );
    println!();
    println!(
        "| candidate | seeds that learn | moves to learn median [q1, q3] | test L- after 100 mean ± std | \
         test L- median [q1, q3] | all 16 Q >= 0 | every won neurone's Q > 0 | never-won neurones (mean) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (label, config) in candidates() {
        let outcomes: Vec<Outcome> = seeds.par_iter().map(|&s| run(&arena, config, s)).collect();
        let moves: Vec<Option<f64>> = outcomes.iter().map(|o| o.moves_to_learn).collect();
        let learned = moves.iter().filter(|m| m.is_some()).count();
        let q = Quartiles::of(&moves);
        let test: Vec<Option<f64>> = outcomes.iter().map(|o| Some(o.test_l_minus)).collect();
        let test_mean = MeanStd::of(outcomes.iter().map(|o| o.test_l_minus));
        let at = |p| quantile(&test, p).unwrap_or(f64::NAN);
        let non_negative = outcomes.iter().filter(|o| o.all_q_non_negative).count();
        let positive = outcomes.iter().filter(|o| o.recruited_q_positive).count();
        let never_won = MeanStd::of(outcomes.iter().map(|o| o.never_won as f64)).mean;
        println!(
            "| {label} | {learned}/{n} | {} [{}, {}] | {test_mean} | {:.3} [{:.3}, {:.3}] | \
             {non_negative}/{n} | {positive}/{n} | {never_won:.1} |",
            show(q.median),
            show(q.q1),
            show(q.q3),
            at(0.5),
            at(0.25),
            at(0.75),
        );
    }
}
