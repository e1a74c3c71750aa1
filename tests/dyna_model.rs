//! Guards Dyna-Q's numbers across changes of its world model's layout: training in `a4` for
//! several seeds and budgets gives bit-identical Q tables, learning and test indicators (pinned
//! by golden digests). The digests were first taken with the original model (one next
//! situation and a 2-bit outcome for every one of the 6,400 pairs, sampled by walking
//! per-situation counts) and are unchanged by the fixed-capacity sorted list that replaced it:
//! within the capacity both models draw the same pair for the same draw.

use std::collections::HashSet;

use khepera_lab::experiment::{RunConfig, RunResult, TrainConfig, TrainResult};
use khepera_lab::learners::{AnyLearner, LearnerKind};
use khepera_lab::runs::train;
use khepera_sim::Arena;
use qlearn::tabular::{MODEL_PAIRS, situation_code};
use qlearn::{Experience, Learner, Memory, Situation, WheelCommand, actions};

/// FNV-1a, 64 bits.
struct Fnv(u64);

impl Fnv {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }

    fn u32(&mut self, value: u32) {
        for byte in value.to_le_bytes() {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }

    fn f32(&mut self, value: f32) {
        self.u32(value.to_bits());
    }

    fn phase(&mut self, phase: &RunResult) {
        let i = &phase.indicators;
        for n in [
            i.avoidance_moves,
            i.steps,
            i.positive,
            i.negative,
            i.encounters,
        ] {
            self.u32(n);
        }
        for v in [i.distance_mm, i.l_plus(), i.l_minus(), i.g()] {
            self.f32(v);
        }
        for p in &phase.curve {
            for v in [p.l_plus, p.l_minus, p.g, p.distance_mm] {
                self.f32(v);
            }
        }
    }
}

/// Trains Dyna-Q in `arena` for `moves` real moves (exploration fading at `moves`).
fn trained(arena: &str, seed: u64, moves: u32, test_moves: u32) -> (AnyLearner, TrainResult) {
    let config = RunConfig::new(Arena::resolve(arena).expect("a built-in arena"), seed);
    let train_config = TrainConfig {
        iterations: moves,
        test_moves,
        ..TrainConfig::default()
    };
    let mut learner = LearnerKind::Dyna.build(seed, moves);
    let result = train(&config, &mut learner, &train_config, &mut ()).expect("training");
    (learner, result)
}

/// The digest of Dyna-Q trained for `moves` real moves (exploration fading at `moves`) and
/// tested for 300, once per seed, and the most pairs any of its models holds.
fn digest(moves: u32, seeds: &[u64]) -> (u64, u32) {
    let mut hash = Fnv::new();
    let mut most = 0;
    for &seed in seeds {
        let (learner, result) = trained("a4", seed, moves, 300);
        let AnyLearner::Dyna(dyna) = &learner else {
            unreachable!("LearnerKind::Dyna builds a Dyna-Q")
        };
        for &q in dyna.table().q_values().iter().flatten() {
            hash.f32(q);
        }
        hash.u32(dyna.table().non_null());
        hash.u32(dyna.model().seen());
        hash.u32(learner.iterations());
        hash.u32(result.updates as u32);
        hash.phase(&result.learning);
        hash.phase(&result.test);
        assert_eq!(
            dyna.model().unmodelled(),
            0,
            "seed {seed}: the model overflowed"
        );
        most = most.max(dyna.model().seen());
    }
    (hash.0, most)
}

/// The budgets and seeds pinned, and their digests. They change whenever Dyna-Q's numbers do
/// (the learner, the table, the simulator, the arena or the training loop); after checking that
/// such a change is intended, regenerate them with
/// `cargo test --test dyna_model -- --nocapture golden` and paste the printed values.
const GOLDEN: [(u32, &[u64], u64); 3] = [
    (1_000, &[1, 2, 3, 4], 0x44b7_c94d_9e09_6336),
    (5_000, &[1, 2, 3], 0x7ebc_a76c_bc57_273e),
    (20_000, &[1, 2], 0x8521_cdab_7c98_855d),
];

#[test]
fn golden_training_digests() {
    let mut wrong = Vec::new();
    for (moves, seeds, golden) in GOLDEN {
        let (value, most) = digest(moves, seeds);
        println!(
            "golden digest of {moves} moves, seeds {seeds:?}: {value:#018x} (at most {most} pairs modelled)"
        );
        if value != golden {
            wrong.push(format!("{moves} moves: {value:#018x}"));
        }
    }
    assert!(wrong.is_empty(), "Dyna-Q's training changed: {wrong:?}");
}

/// Dyna-Q that also notes every distinct situation-action pair it learns from, whether or not
/// its model holds it.
struct Counting {
    inner: AnyLearner,
    pairs: HashSet<(u8, usize)>,
}

impl Learner for Counting {
    fn act(&mut self, situation: &Situation, explore: bool) -> WheelCommand {
        self.inner.act(situation, explore)
    }

    fn learn(&mut self, experience: &Experience) -> u32 {
        self.pairs.insert((
            situation_code(&experience.situation),
            actions::nearest_index(experience.action),
        ));
        self.inner.learn(experience)
    }

    fn memory(&self) -> Memory {
        self.inner.memory()
    }

    fn iterations(&self) -> u32 {
        self.inner.iterations()
    }
}

/// How many distinct situation-action pairs long runs see, against the model's capacity (the
/// figures in the docs of `MODEL_PAIRS` and in docs/EMBEDDED.md).
#[test]
#[ignore = "a measurement, some seconds"]
fn distinct_pairs_of_long_runs() {
    for (arena, moves, seeds) in [
        ("a4", 1_000u32, 5u64),
        ("a4", 20_000, 30),
        ("cluttered", 20_000, 5),
        ("a4", 100_000, 3),
    ] {
        let mut distinct = Vec::new();
        let mut unmodelled = 0;
        for seed in 1..=seeds {
            let config = RunConfig::new(Arena::resolve(arena).expect("a built-in arena"), seed);
            let train_config = TrainConfig {
                iterations: moves,
                test_moves: 10,
                ..TrainConfig::default()
            };
            let mut learner = Counting {
                inner: LearnerKind::Dyna.build(seed, moves),
                pairs: HashSet::new(),
            };
            train(&config, &mut learner, &train_config, &mut ()).expect("training");
            let AnyLearner::Dyna(dyna) = &learner.inner else {
                unreachable!("LearnerKind::Dyna builds a Dyna-Q")
            };
            let held = dyna.model().seen() as usize;
            assert_eq!(held, learner.pairs.len().min(MODEL_PAIRS));
            distinct.push(learner.pairs.len());
            unmodelled += dyna.model().unmodelled();
        }
        let (min, max) = (distinct.iter().min(), distinct.iter().max());
        let mean = distinct.iter().sum::<usize>() as f64 / distinct.len() as f64;
        println!(
            "{arena}, {moves} moves, seeds 1..={seeds}: distinct pairs min {min:?} mean \
             {mean:.0} max {max:?} (capacity {MODEL_PAIRS}; {unmodelled} moves unmodelled)"
        );
    }
}
