//! Arena validation at the size limits: parsing and validating the arena of
//! `khepera_rl::large_arena_toml` (10,000 wall points, 10,000 obstacles of which 2,000
//! polygons holding 100,000 points, 1,000 start poses; about 3 MB of TOML).
//!
//! Validation is near-linear (parry's BVH over the wall edges and the obstacles' boxes); this
//! measures that the largest accepted arena is still checked in well under a second.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use khepera_sim::{Arena, SimConfig};

fn validation(c: &mut Criterion) {
    let text = khepera_rl::large_arena_toml();
    let arena = Arena::from_toml(&text, "large.toml", "large").expect("the large arena is valid");
    let body = SimConfig::default().body;
    let mut group = c.benchmark_group("arena");
    group.sample_size(10);
    group.bench_function("validate/at_limits", |b| {
        b.iter(|| black_box(&arena).validate(&body).expect("valid"))
    });
    group.bench_function("parse_and_validate/at_limits", |b| {
        b.iter(|| Arena::from_toml(black_box(&text), "large.toml", "large").expect("valid"))
    });
    group.finish();
}

criterion_group!(benches, validation);
criterion_main!(benches);
