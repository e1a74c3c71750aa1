//! The simulator's hot path: one full control step (sense, decide with the paper's Braitenberg
//! vehicle, move) and one reading of the eight sensors, in the `a4` arena.
//!
//! Target: at least 200,000 control steps per second on one core, i.e. a
//! full step under 5 µs.

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use khepera_sim::{Arena, Pose, SimConfig, Simulator};
use qlearn::{Arbiter, Behaviour, Braitenberg};

fn control_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("sim");
    for name in ["a4", "cluttered"] {
        let arena = Arena::resolve(name).expect("built-in arena");
        let mut sim = Simulator::new(&arena, SimConfig::default(), 1);
        let arbiter = Arbiter::default();
        let vehicle = Braitenberg::default();
        group.bench_function(format!("control_step/{name}"), |b| {
            b.iter(|| {
                let situation = sim.sensors();
                let command = match arbiter.behaviour(&situation) {
                    Behaviour::Forward => arbiter.forward,
                    Behaviour::Avoidance => vehicle.command(&situation),
                };
                black_box(sim.step(black_box(command)))
            })
        });
    }

    let arena = Arena::resolve("a4").expect("built-in arena");
    let mut sim = Simulator::new(&arena, SimConfig::default(), 1);
    // Near the film can and close to the bottom wall: several sensors see something.
    sim.place(Pose::from_degrees(85.0, 60.0, 60.0))
        .expect("free pose");
    group.bench_function("sensors/a4_near_obstacles", |b| {
        b.iter(|| black_box(sim.sense()))
    });
    // Between the obstacles, nothing within 2 cm: mostly the candidate search and culling.
    sim.place(Pose::from_degrees(120.0, 150.0, 0.0))
        .expect("free pose");
    group.bench_function("sensors/a4_between", |b| b.iter(|| black_box(sim.sense())));
    group.finish();
}

criterion_group!(benches, control_step);
criterion_main!(benches);
