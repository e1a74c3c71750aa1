//! One action selection plus one learning step of each tabular learner, on a stream of
//! situations shaped like the avoidance module's (an obstacle drifting around the robot).
//!
//! Target: under 1 µs per step on the host, Dyna-Q's ten planning updates included.

use criterion::{Criterion, criterion_group, criterion_main};
use qlearn::tabular::{
    Clustering, ClusteringConfig, DynaQ, DynaQConfig, Hamming, HammingConfig, QTable, QTableConfig,
};

/// Moves learned before timing, so that the tables and Dyna's model are well populated.
const WARM_UP: usize = 2_000;

mod common;

use common::bench_learner;

fn tabular(c: &mut Criterion) {
    bench_learner(
        c,
        "qtable",
        WARM_UP,
        QTable::new(QTableConfig::default(), 1),
    );
    bench_learner(
        c,
        "hamming_h1",
        WARM_UP,
        Hamming::new(HammingConfig::default(), 1),
    );
    let h2 = HammingConfig {
        radius: 2,
        ..HammingConfig::default()
    };
    bench_learner(c, "hamming_h2", WARM_UP, Hamming::new(h2, 1));
    bench_learner(
        c,
        "clustering",
        WARM_UP,
        Clustering::new(ClusteringConfig::default(), 1),
    );
    bench_learner(c, "dyna_q", WARM_UP, DynaQ::new(DynaQConfig::default(), 1));
}

criterion_group!(benches, tabular);
criterion_main!(benches);
