//! One `compare` cell: a learner trained from scratch in `a4` under the default criterion until
//! its first passing test or the budget (the unit of work `khepera compare` spreads over the
//! cores). Q-KOHON, which rarely passes, runs its whole budget: the expensive case; QCON, which
//! learns early, the cheap one. A reference cell (the Braitenberg vehicle's test) too.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use khepera_lab::compare::{CompareConfig, learner_cell, reference_cell};
use khepera_lab::experiment::{ControllerKind, RunConfig};
use khepera_lab::learners::LearnerKind;
use khepera_sim::Arena;

fn cells(c: &mut Criterion) {
    let base = RunConfig::new(Arena::resolve("a4").expect("a4"), 1);
    // A 1,000-move budget keeps one measurement under a second.
    let config = CompareConfig {
        budget: 1_000,
        ..CompareConfig::default()
    };
    let mut group = c.benchmark_group("compare_cell");
    group.sample_size(10);
    for kind in [LearnerKind::Som, LearnerKind::Qcon, LearnerKind::Qtable] {
        group.bench_function(kind.name(), |b| {
            b.iter(|| {
                black_box(learner_cell(&base, kind, black_box(3), &config, &mut ()).expect("cell"))
            })
        });
    }
    group.bench_function("braitenberg", |b| {
        b.iter(|| {
            black_box(
                reference_cell(&base, ControllerKind::Braitenberg, 3, &config, &mut ())
                    .expect("cell"),
            )
        })
    });
    group.finish();
}

criterion_group!(benches, cells);
criterion_main!(benches);
