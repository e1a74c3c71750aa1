//! One action selection plus one learning step of each neural learner — Q-KOHON, its variant
//! som-qvec, the competitive multilayer perceptron and QCON — on a stream of situations shaped like the
//! avoidance module's (an obstacle drifting around the robot).
//!
//! Target: Q-KOHON under 300 ns per step on the host.

use criterion::{Criterion, criterion_group, criterion_main};
use qlearn::mlp::{CompetitiveConfig, CompetitiveMlp, Qcon, QconConfig};

use som::{QKohon, QKohonConfig, QVecConfig, QVecKohon};

/// Moves learned before timing: past every learner's exploration horizon but QCON's, so the
/// timed steps are the steady state.
const WARM_UP: usize = 1_000;

mod common;

use common::bench_learner;

fn neural(c: &mut Criterion) {
    bench_learner(
        c,
        "qkohon",
        WARM_UP,
        QKohon::new(QKohonConfig::default(), 1),
    );
    bench_learner(
        c,
        "som_qvec",
        WARM_UP,
        QVecKohon::new(QVecConfig::default(), 1),
    );
    bench_learner(
        c,
        "competitive_mlp",
        WARM_UP,
        CompetitiveMlp::new(CompetitiveConfig::default(), 1),
    );
    bench_learner(c, "qcon", WARM_UP, Qcon::new(QconConfig::default(), 1));
}

criterion_group!(benches, neural);
criterion_main!(benches);
