//! What the Q-KOHON examples share: their protocol (the paper's 100 learning moves, then the
//! frozen test of `tests/learning.rs`), their seeds and the random controller they are
//! measured against.

use khepera_lab::experiment::{ControllerKind, RunConfig};
use khepera_lab::runs::run_controller;
use khepera_sim::Arena;
use rayon::prelude::*;

/// Learning moves: the paper's budget.
pub const LEARNING_MOVES: u32 = 100;
/// Avoidance moves of the frozen test, as `tests/learning.rs`.
pub const TEST_MOVES: u32 = 300;

/// The seeds 1..=N, N the first argument (`default` without one).
pub fn seeds(default: u64) -> Vec<u64> {
    let n: u64 = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("the number of seeds"))
        .unwrap_or(default);
    (1..=n).collect()
}

/// The random controller's L- over `2 × TEST_MOVES` control steps on each seed, as
/// `tests/learning.rs`.
pub fn random_l_minus(arena: &Arena, seeds: &[u64]) -> Vec<f64> {
    seeds
        .par_iter()
        .map(|&seed| {
            let config = RunConfig::new(arena.clone(), seed);
            let mut random = ControllerKind::Random.build(seed);
            let result = run_controller(&config, TEST_MOVES * 2, random.as_mut(), &mut ())
                .expect("random run");
            f64::from(result.indicators.l_minus())
        })
        .collect()
}
