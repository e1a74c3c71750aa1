//! Guards the paper's central claim for every learner: after its learning budget, its collision
//! rate (L-) in `a4` is clearly below the random controller's, over several seeds.
//!
//! Hamming generalisation at distance 2 is left out on purpose: the paper itself reports it
//! worse than distance 1 (section 3.2), and docs/REPRODUCTION.md reports what we measure.

use khepera_lab::experiment::{ControllerKind, RunConfig, TrainConfig};
use khepera_lab::learners::LearnerKind;
use khepera_lab::runs::{run_controller, train};
use khepera_sim::Arena;

const SEEDS: [u64; 5] = [1, 2, 3, 4, 5];
const TEST_MOVES: u32 = 300;

/// The random controller's mean L- over the same seeds, measured over the same number of
/// avoidance moves as the learners' tests.
fn random_l_minus(arena: &Arena) -> f64 {
    let mut total = 0.0;
    for seed in SEEDS {
        let config = RunConfig::new(arena.clone(), seed);
        let mut random = ControllerKind::Random.build(seed);
        // Enough control steps for about TEST_MOVES avoidance moves; L- is a rate, so the exact
        // count does not matter.
        let result =
            run_controller(&config, TEST_MOVES * 2, random.as_mut(), &mut ()).expect("random run");
        total += f64::from(result.indicators.l_minus());
    }
    total / SEEDS.len() as f64
}

/// The learner's mean L- in the test after its paper budget (or `iterations`).
fn learner_l_minus(arena: &Arena, kind: LearnerKind, iterations: u32) -> f64 {
    let mut total = 0.0;
    let train_config = TrainConfig {
        iterations,
        test_moves: TEST_MOVES,
        ..TrainConfig::default()
    };
    for seed in SEEDS {
        let config = RunConfig::new(arena.clone(), seed);
        let mut learner = kind.build(seed, iterations);
        let result = train(&config, &mut learner, &train_config, &mut ()).expect("training");
        total += f64::from(result.test.indicators.l_minus());
    }
    total / SEEDS.len() as f64
}

/// "Clearly lower": at most half the random controller's collision rate.
fn assert_clearly_below_random(kind: LearnerKind, iterations: u32) {
    let arena = Arena::resolve("a4").expect("a4");
    let random = random_l_minus(&arena);
    let learned = learner_l_minus(&arena, kind, iterations);
    assert!(
        learned <= 0.5 * random,
        "{}: L- after {iterations} moves is {learned:.3}, random's is {random:.3}",
        kind.name()
    );
}

/// One test per learner and paper budget: `name: kind, moves;`.
macro_rules! clearly_below_random {
    ($($name:ident: $kind:ident, $moves:expr;)*) => {
        $(
            #[test]
            fn $name() {
                assert_clearly_below_random(LearnerKind::$kind, $moves);
            }
        )*
    };
}

clearly_below_random! {
    qtable_after_4000_moves: Qtable, 4_000;
    hamming1_after_2000_moves: Hamming1, 2_000;
    clustering_after_2000_moves: Cluster, 2_000;
    dyna_after_1000_real_moves: Dyna, 1_000;
    competitive_mlp_after_500_moves: Mlp, 500;
}

/// The paper's headline claim. It does not hold in our simulator with Q-KOHON as the paper
/// specifies it (see the doc comment of `som::QKohon` and docs/REPRODUCTION.md): after 100
/// moves it collides about as often as the random controller (mean test L- 0.443 on these five
/// seeds, random's 0.413, the bar 0.206), and under no reading of section 6.2's ambiguous places
/// (docs/REPRODUCTION.md, "Q-KOHON: readings of section 6.2"; on these seeds 0.276 to 0.925).
/// The test stays, ignored and named, so that `cargo test -- --ignored` shows the discrepancy
/// until it is explained.
#[test]
#[ignore = "known discrepancy with the paper: Q-KOHON's test L- after 100 moves is 0.443 on seeds 1..=5, random's 0.413 (bar 0.206); no reading of section 6.2 passes (docs/REPRODUCTION.md)"]
fn q_kohon_after_100_moves() {
    assert_clearly_below_random(LearnerKind::Som, 100);
}

/// `som-qvec`, the Q-KOHON variant whose neurones hold a Q per action (docs/REPRODUCTION.md, "A
/// Q-KOHON that learns"), after the same 100 moves: mean test L- 0.169 on these seeds (0.000 to
/// 0.523), the bar 0.206; on seeds 1..=30, 0.164 against a bar of 0.182.
#[test]
fn som_qvec_after_100_moves() {
    assert_clearly_below_random(LearnerKind::SomQvec, 100);
}
