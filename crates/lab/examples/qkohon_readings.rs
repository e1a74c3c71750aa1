//! Q-KOHON under each reading of section 6.2 (docs/REPRODUCTION.md, "Q-KOHON: readings of
//! section 6.2"): for every variant, the test L- after the paper's 100 learning moves (300
//! avoidance moves, exploration off, as `tests/learning.rs`), against the random controller on
//! the same seeds.
//!
//! ```sh
//! cargo run --release -p khepera-lab --example qkohon_readings -- 20
//! ```
//!
//! The argument is the number of seeds (1..=N, default 20). Every variant changes one field of
//! `QKohonConfig::default()` or of `Readings::default()` (som's `readings` feature, which this
//! crate's dev-dependencies turn on); nothing else differs. Deterministic: the same seeds print the
//! same table, whatever the number of threads.

use khepera_lab::experiment::{RunConfig, TrainConfig};
use khepera_lab::runs::train;
use khepera_lab::stats::{MeanStd, quantile};
use khepera_sim::Arena;
use qlearn::Exploration;
use rayon::prelude::*;

mod common;

use common::{LEARNING_MOVES, TEST_MOVES};
use som::qkohon::{ExplorationDecay, NeighbourDecay, NeighbourQ, NextQ, QProbe, Readings, WinnerQ};
use som::{QKohon, QKohonConfig};

/// One variant: a label, the reading it stands for, its configuration and its readings.
struct Variant {
    label: &'static str,
    reading: &'static str,
    config: QKohonConfig,
    readings: Readings,
}

/// The default and every single-field alternative.
fn variants() -> Vec<Variant> {
    let d = QKohonConfig::default();
    let r = Readings::default();
    let v = |label, reading, config, readings| Variant {
        label,
        reading,
        config,
        readings,
    };
    vec![
        v("default", "-", d, r),
        v(
            "a: mu / winner's updates",
            "(a)",
            d,
            Readings {
                neighbour_decay: NeighbourDecay::WinnerUpdates,
                ..r
            },
        ),
        v(
            "a: mu / neighbour's updates",
            "(a)",
            d,
            Readings {
                neighbour_decay: NeighbourDecay::NeighbourUpdates,
                ..r
            },
        ),
        v(
            "b: neighbours' Q toward target",
            "(b)",
            d,
            Readings {
                neighbour_q: NeighbourQ::Target,
                ..r
            },
        ),
        v(
            "b: neighbours' Q unchanged",
            "(b)",
            d,
            Readings {
                neighbour_q: NeighbourQ::Unchanged,
                ..r
            },
        ),
        v(
            "c: max Q from nearest situation",
            "(c)",
            d,
            Readings {
                next_q: NextQ::NearestSituation,
                ..r
            },
        ),
        v(
            "d: winner's Q pulled by lambda",
            "(d)",
            d,
            Readings {
                winner_q: WinnerQ::Pulled,
                ..r
            },
        ),
        v(
            "e: noise width / (1 + t)",
            "(e)",
            d,
            Readings {
                exploration_decay: ExplorationDecay::Inverse,
                ..r
            },
        ),
        v(
            "e: noise half-width 0.5",
            "(e) sens.",
            QKohonConfig {
                exploration: Exploration::new(0.5, d.exploration.horizon),
                ..d
            },
            r,
        ),
        v(
            "e: noise half-width 2.0",
            "(e) sens.",
            QKohonConfig {
                exploration: Exploration::new(2.0, d.exploration.horizon),
                ..d
            },
            r,
        ),
        v(
            "f: max_speed 5",
            "(f) sens.",
            QKohonConfig { max_speed: 5, ..d },
            r,
        ),
        v("g: bounded grid", "(g)", d, Readings { torus: false, ..r }),
        v(
            "i: probe Q term max(0, 1 - Q)",
            "(i)",
            d,
            Readings {
                q_probe: QProbe::OneSided,
                ..r
            },
        ),
        v(
            "h: sensors init 0.5 +- 0.5",
            "(h)",
            QKohonConfig {
                sensor_spread: 0.5,
                ..d
            },
            r,
        ),
    ]
}

/// One seed's outcome.
#[derive(Clone, Copy)]
struct Outcome {
    learning_l_minus: f64,
    test_l_minus: f64,
    test_l_plus: f64,
    all_q_non_negative: bool,
    never_won: usize,
}

fn run(arena: &Arena, config: QKohonConfig, readings: Readings, seed: u64) -> Outcome {
    let run_config = RunConfig::new(arena.clone(), seed);
    let mut config = config;
    // As `LearnerKind::build(seed, 100)`: the exploration fades over the learning budget.
    config.exploration.horizon = LEARNING_MOVES;
    let mut learner = QKohon::with_rules(config, readings, seed);
    let train_config = TrainConfig {
        iterations: LEARNING_MOVES,
        test_moves: TEST_MOVES,
        ..TrainConfig::default()
    };
    let result = train(&run_config, &mut learner, &train_config, &mut ()).expect("training");
    Outcome {
        learning_l_minus: f64::from(result.learning.indicators.l_minus()),
        test_l_minus: f64::from(result.test.indicators.l_minus()),
        test_l_plus: f64::from(result.test.indicators.l_plus()),
        all_q_non_negative: learner.q_values().iter().all(|&q| q >= 0.0),
        never_won: learner.wins().iter().filter(|&&w| w == 0).count(),
    }
}

/// The seeds `tests/learning.rs` uses.
const TEST_SEEDS: usize = 5;

/// Median and quartiles (linear interpolation between order statistics; NaN without values).
fn quartiles(values: &[f64]) -> (f64, f64, f64) {
    let v: Vec<Option<f64>> = values.iter().copied().map(Some).collect();
    let at = |p: f64| quantile(&v, p).unwrap_or(f64::NAN);
    (at(0.5), at(0.25), at(0.75))
}

fn main() {
    let seeds = common::seeds(20);
    let n = seeds.len();
    let arena = Arena::resolve("a4").expect("a4");
    let random = common::random_l_minus(&arena, &seeds);
    let random_mean = MeanStd::of(random.iter().copied());
    let (rm, rq1, rq3) = quartiles(&random);
    let half = 0.5 * random_mean.mean;
    let test_seeds = TEST_SEEDS.min(random.len());
    let random_test = MeanStd::of(random[..test_seeds].iter().copied()).mean;
    println!(
        "Q-KOHON after {LEARNING_MOVES} learning moves, test {TEST_MOVES} avoidance moves \
         (exploration off), a4, seeds 1..={n}"
    );
    println!(
        "random controller, {} control steps: L- median {rm:.3} [{rq1:.3}, {rq3:.3}], mean {random_mean}; \
         the claim: mean test L- <= half of random's = {half:.3} (seeds 1..={test_seeds}, as \
         tests/learning.rs: random {random_test:.3}, half {:.3})",
        TEST_MOVES * 2,
        0.5 * random_test
    );
    println!();
    println!(
        "| variant | reading | test L- median [q1, q3] | test L- mean ± std | seeds with test L- <= {half:.3} | \
         test L+ mean ± std | learning L- mean ± std | all Q >= 0 at the end | never-won neurones (mean) | \
         claim, {n} seeds | test L- mean, seeds 1..={test_seeds} |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for variant in variants() {
        let outcomes: Vec<Outcome> = seeds
            .par_iter()
            .map(|&s| run(&arena, variant.config, variant.readings, s))
            .collect();
        let test: Vec<f64> = outcomes.iter().map(|o| o.test_l_minus).collect();
        let (m, q1, q3) = quartiles(&test);
        let mean = MeanStd::of(test.iter().copied());
        let below = test.iter().filter(|&&l| l <= half).count();
        let l_plus = MeanStd::of(outcomes.iter().map(|o| o.test_l_plus));
        let learning = MeanStd::of(outcomes.iter().map(|o| o.learning_l_minus));
        let non_negative = outcomes.iter().filter(|o| o.all_q_non_negative).count();
        let never_won = MeanStd::of(outcomes.iter().map(|o| o.never_won as f64)).mean;
        let verdict = |l: f64, h: f64| if l <= h { "holds" } else { "fails" };
        let few = MeanStd::of(test[..test_seeds].iter().copied()).mean;
        println!(
            "| {} | {} | {m:.3} [{q1:.3}, {q3:.3}] | {mean} | {below}/{n} | {l_plus} | {learning} | \
             {non_negative}/{n} | {never_won:.1} | {} | {few:.3} ({}) |",
            variant.label,
            variant.reading,
            verdict(mean.mean, half),
            verdict(few, 0.5 * random_test),
        );
    }
}
