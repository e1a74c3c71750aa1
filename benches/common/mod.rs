//! What the learner benchmarks share: a stream of situations shaped like the avoidance
//! module's (an obstacle drifting around the robot) and the act + learn timing loop, so that
//! `tabular` and `neural` time their learners on the same input.

use std::hint::black_box;

use criterion::Criterion;
use qlearn::{Experience, Learner, RewardConfig, Situation, SplitRng};

/// Length of the situation stream (a ring, so every benchmark iteration has a next one).
const STREAM: usize = 4_096;
/// Bearing of each sensor from the heading, in degrees (indices 0-5 front left to right,
/// 6 back right, 7 back left).
const BEARINGS: [f32; 8] = [90.0, 45.0, 12.0, -12.0, -45.0, -90.0, -165.0, 165.0];

/// Readings of an obstacle at `bearing` degrees with proximity `near` (0 far, 1 touching):
/// strongest on the sensors facing it.
pub fn readings(bearing: f32, near: f32) -> Situation {
    core::array::from_fn(|k| {
        let facing = (bearing - BEARINGS[k]).to_radians().cos().max(0.0);
        (near * facing.powi(4)).clamp(0.0, 1.0)
    })
}

/// A random walk of the obstacle's bearing and proximity.
pub fn stream() -> Vec<Situation> {
    let mut rng = SplitRng::from_seed(2024);
    let (mut bearing, mut near) = (0.0f32, 0.5f32);
    (0..STREAM)
        .map(|_| {
            bearing += rng.symmetric(25.0);
            near = (near + rng.symmetric(0.15)).clamp(0.15, 1.0);
            readings(bearing, near)
        })
        .collect()
}

/// Times `act` + `learn` of `learner` over the stream, after `warm_up` untimed moves.
pub fn bench_learner<L: Learner>(c: &mut Criterion, name: &str, warm_up: usize, mut learner: L) {
    let situations = stream();
    let reward = RewardConfig::default();
    let mut k = 0;
    let mut step = |l: &mut L| {
        let situation = situations[k % STREAM];
        let next = situations[(k + 1) % STREAM];
        k += 1;
        let action = l.act(black_box(&situation), true);
        l.learn(black_box(&Experience {
            situation,
            action,
            reward: reward.reinforce(&situation, &next),
            next,
        }))
    };
    for _ in 0..warm_up {
        step(&mut learner);
    }
    c.bench_function(name, |b| b.iter(|| black_box(step(&mut learner))));
}
