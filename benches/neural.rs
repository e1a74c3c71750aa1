//! One action selection plus one learning step of each neural learner — Q-KOHON, the
//! competitive multilayer perceptron and QCON — on a stream of situations shaped like the
//! avoidance module's (an obstacle drifting around the robot).
//!
//! Target: Q-KOHON under 300 ns per step on the host.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use qlearn::mlp::{CompetitiveConfig, CompetitiveMlp, Qcon, QconConfig};
use qlearn::{Experience, Learner, RewardConfig, Situation, SplitRng};
use som::{QKohon, QKohonConfig};

/// Length of the situation stream (a ring, so every benchmark iteration has a next one).
const STREAM: usize = 4_096;
/// Moves learned before timing: past every learner's exploration horizon but QCON's, so the
/// timed steps are the steady state.
const WARM_UP: usize = 1_000;

/// Bearing of each sensor from the heading, in degrees (indices 0-5 front left to right,
/// 6 back right, 7 back left). The same stream as `benches/tabular.rs`, so the two compare.
const BEARINGS: [f32; 8] = [90.0, 45.0, 12.0, -12.0, -45.0, -90.0, -165.0, 165.0];

/// Readings of an obstacle at `bearing` degrees with proximity `near` (0 far, 1 touching):
/// strongest on the sensors facing it.
fn readings(bearing: f32, near: f32) -> Situation {
    core::array::from_fn(|k| {
        let facing = (bearing - BEARINGS[k]).to_radians().cos().max(0.0);
        (near * facing.powi(4)).clamp(0.0, 1.0)
    })
}

/// A random walk of the obstacle's bearing and proximity.
fn stream() -> Vec<Situation> {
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

/// Times `act` + `learn` of `learner` over the stream.
fn bench_learner<L: Learner>(c: &mut Criterion, name: &str, mut learner: L) {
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
    for _ in 0..WARM_UP {
        step(&mut learner);
    }
    c.bench_function(name, |b| b.iter(|| black_box(step(&mut learner))));
}

fn neural(c: &mut Criterion) {
    bench_learner(c, "qkohon", QKohon::new(QKohonConfig::default(), 1));
    bench_learner(
        c,
        "competitive_mlp",
        CompetitiveMlp::new(CompetitiveConfig::default(), 1),
    );
    bench_learner(c, "qcon", Qcon::new(QconConfig::default(), 1));
}

criterion_group!(benches, neural);
criterion_main!(benches);
