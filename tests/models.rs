//! Guards determinism and model files: the same seed trains the same learner, and a saved model
//! loads back into a learner that acts identically; broken files are reported, never a panic.

use khepera_lab::experiment::{RunConfig, TrainConfig};
use khepera_lab::learners::{AnyLearner, LearnerKind};
use khepera_lab::runs::train;
use khepera_sim::Arena;
use qlearn::{Learner, SplitRng};

fn trained(kind: LearnerKind, seed: u64) -> (AnyLearner, khepera_lab::experiment::TrainResult) {
    let config = RunConfig::new(Arena::resolve("a4").unwrap(), seed);
    let train_config = TrainConfig {
        iterations: 150,
        test_moves: 50,
        ..TrainConfig::default()
    };
    let mut learner = kind.build(seed, train_config.iterations);
    let result = train(&config, &mut learner, &train_config, &mut ()).unwrap();
    (learner, result)
}

fn probe_situations() -> Vec<[f32; 8]> {
    let mut rng = SplitRng::from_seed(99);
    (0..200)
        .map(|_| core::array::from_fn(|_| if rng.unit() < 0.5 { 0.0 } else { rng.unit() }))
        .collect()
}

#[test]
fn training_is_deterministic_per_seed() {
    for kind in LearnerKind::ALL {
        let (a, ra) = trained(kind, 7);
        let (b, rb) = trained(kind, 7);
        assert_eq!(ra, rb, "{}: two trainings with seed 7 differ", kind.name());
        assert_eq!(
            a.to_bytes().unwrap(),
            b.to_bytes().unwrap(),
            "{}",
            kind.name()
        );
        assert_ne!(
            a.to_bytes().unwrap(),
            trained(kind, 8).0.to_bytes().unwrap(),
            "{}: seeds 7 and 8 trained the same learner",
            kind.name()
        );
    }
}

#[test]
fn save_load_gives_the_same_actions() {
    let dir = tempfile::tempdir().unwrap();
    for kind in LearnerKind::ALL {
        let (mut learner, _) = trained(kind, 3);
        let path = dir.path().join(format!("{}.kmodel", kind.name()));
        learner.save(&path).unwrap();
        let mut loaded = AnyLearner::load(&path).unwrap();
        assert_eq!(loaded.kind(), kind);
        for s in probe_situations() {
            assert_eq!(
                learner.act(&s, false),
                loaded.act(&s, false),
                "{}",
                kind.name()
            );
        }
    }
}

#[test]
fn broken_model_files_are_clear_errors() {
    let dir = tempfile::tempdir().unwrap();
    let (learner, _) = trained(LearnerKind::Som, 1);
    let bytes = learner.to_bytes().unwrap();
    let cases: [(&str, Vec<u8>, &str); 4] = [
        ("truncated", bytes[..bytes.len() / 2].to_vec(), "truncated"),
        (
            "corrupted",
            {
                let mut b = bytes.clone();
                let n = b.len();
                b[n / 2] ^= 0xff;
                b
            },
            "corrupted",
        ),
        (
            "version",
            {
                let mut b = bytes.clone();
                b[8] = 42;
                b
            },
            "version 42",
        ),
        (
            "garbage",
            b"hello, world".to_vec(),
            "not a khepera-rl model",
        ),
    ];
    for (name, content, expected) in cases {
        let path = dir.path().join(name);
        std::fs::write(&path, content).unwrap();
        let message = AnyLearner::load(&path).unwrap_err().to_string();
        assert!(message.contains(expected), "{name}: {message}");
        assert!(
            message.contains(&path.display().to_string()),
            "{name}: the error names the file: {message}"
        );
    }
}
